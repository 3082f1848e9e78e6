//! LAOS figures from the stored protocol points:
//!
//! * `laos`: the first harmonic relative to the exact linear response of
//!   the scheme, `G'_1/G'_dt` and `G''_1/G''_dt`, and the third-harmonic
//!   intensity `I_3/I_1` against the amplitude, per tissue (an `e0^2`
//!   guide dashed);
//! * `lissajous`: Lissajous–Bowditch cycles of the tissue nearest the
//!   spec's `p0`/`seed` at the swept amplitudes nearest `amplitudes`
//!   (default: smallest, middle, largest), stress `sigma/(e0 |G*_dt|)`
//!   against `e/e0` (elastic) and against `(de/dt)/(omega e0)` (viscous);
//! * `laos-onset`: the onset amplitude (1% departure of `G'_1`) against
//!   `p0`, mean and standard deviation over seeds.

use super::nonlinear::chosen;
use super::{Built, FigureInput};
use crate::plot::{xy_panel, Figure, Marker, Scale, Series, SeriesStyle};
use crate::protocols::{ProtocolData, ProtocolPoint};
use crate::schema::{PlotKind, PlotSpec};

/// Build a LAOS figure.
pub fn figure(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let pts = chosen(input, spec);
    if pts.is_empty() {
        return Ok(None);
    }
    Ok(match spec.kind {
        PlotKind::Laos => sweep(&pts),
        PlotKind::Lissajous => lissajous(&pts, spec),
        PlotKind::LaosOnset => onset(&pts),
        _ => None,
    })
}

fn label(p: &ProtocolPoint) -> String {
    let k = &p.key.tissue;
    format!("{} p0 = {} seed {}", k.family, k.p0, k.seed)
}

fn sweep(pts: &[&ProtocolPoint]) -> Option<Built> {
    let mut first = Vec::new();
    let mut third = Vec::new();
    let mut notes = Vec::new();
    for (c, p) in pts.iter().enumerate() {
        let Some(ProtocolData::Laos {
            rows,
            linear_discrete: [gs, gl],
            onset,
            ..
        }) = p.data.as_ref()
        else {
            continue;
        };
        let a: Vec<f64> = rows.iter().map(|r| r.amplitude).collect();
        let name = label(p);
        first.push(Series::new(
            format!("{name}: G'1/G'"),
            a.clone(),
            rows.iter().map(|r| r.storage1() / gs).collect(),
            SeriesStyle::line_markers(c, Marker::Circle),
        ));
        if gl.abs() > 1e-12 * gs.abs() {
            first.push(Series::new(
                "",
                a.clone(),
                rows.iter().map(|r| r.loss1() / gl).collect(),
                SeriesStyle::line_markers(c, Marker::OpenCircle),
            ));
        }
        let (ta, ti): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .filter(|r| r.i3_i1 > 0.0)
            .map(|r| (r.amplitude, r.i3_i1))
            .unzip();
        if let (Some(&a0), Some(&i0)) = (ta.first(), ti.first()) {
            let guide: Vec<f64> = ta.iter().map(|x| i0 * (x / a0).powi(2)).collect();
            third.push(Series::new("", ta.clone(), guide, SeriesStyle::dashed(c)));
        }
        third.push(Series::new(
            name.clone(),
            ta,
            ti,
            SeriesStyle::line_markers(c, Marker::Square),
        ));
        let t1: usize = rows.iter().map(|r| r.t1_total).sum();
        let unconverged = rows.iter().filter(|r| !r.converged).count();
        let departure = |r: &vertexrheo::rheology::LaosRow| (r.storage1() / gs - 1.0).abs();
        let onset_text = match (onset, rows.first()) {
            (Some(o), _) => format!("{o:.4}"),
            (None, Some(r)) if departure(r) > 0.01 => format!(
                "below the first amplitude {} (G'1 already {:.1}% off)",
                r.amplitude,
                100.0 * departure(r)
            ),
            _ => "beyond the sweep".into(),
        };
        notes.push(format!(
            "{name}: onset amplitude (1% departure of G'1) {onset_text}; {t1} T1 transitions in all; {unconverged} of {} amplitudes not steady",
            rows.len()
        ));
    }
    if first.is_empty() {
        return None;
    }
    first.push(Series::new(
        "G''1/G'' (open)",
        Vec::new(),
        Vec::new(),
        SeriesStyle::markers(0, Marker::OpenCircle).with_colour(crate::plot::Colour::BLACK),
    ));
    third.push(Series::new(
        "e0^2",
        Vec::new(),
        Vec::new(),
        SeriesStyle::dashed(0).with_colour(crate::plot::Colour::BLACK),
    ));
    // ratios span decades when G'' is small (near p_c): log when positive
    let positive = first.iter().all(|s| s.y.iter().all(|v| *v > 0.0));
    let a = xy_panel(
        "first harmonic / linear",
        "strain amplitude e0",
        "G1 / G_lin",
        Scale::Log,
        if positive { Scale::Log } else { Scale::Linear },
        first,
    );
    let b = xy_panel(
        "third harmonic",
        "strain amplitude e0",
        "I3 / I1",
        Scale::Log,
        Scale::Log,
        third,
    );
    super::grid(vec![a, b], 2).map(|f| (f, notes))
}

fn lissajous(pts: &[&ProtocolPoint], spec: &PlotSpec) -> Option<Built> {
    // the tissue nearest the spec's p0 and seed
    let p = pts.iter().min_by(|a, b| {
        let d = |p: &ProtocolPoint| {
            let k = &p.key.tissue;
            let dp = spec.p0.map_or(0.0, |p0| (k.p0 - p0).abs());
            let ds = spec
                .seed
                .map_or(0.0, |s| if k.seed == s { 0.0 } else { 1.0 });
            (dp, ds)
        };
        d(a).partial_cmp(&d(b)).unwrap_or(std::cmp::Ordering::Equal)
    })?;
    let Some(ProtocolData::Laos {
        rows,
        omega,
        linear_discrete: [gs, gl],
        ..
    }) = p.data.as_ref()
    else {
        return None;
    };
    let g = gs.hypot(*gl);
    let wanted: Vec<f64> = if spec.amplitudes.is_empty() {
        let n = rows.len();
        [0, n / 2, n.saturating_sub(1)]
            .iter()
            .filter_map(|&i| rows.get(i).map(|r| r.amplitude))
            .collect()
    } else {
        spec.amplitudes.clone()
    };
    let mut chosen_rows = Vec::new();
    for w in wanted {
        if let Some(r) = rows.iter().min_by(|a, b| {
            (a.amplitude.ln() - w.ln())
                .abs()
                .total_cmp(&(b.amplitude.ln() - w.ln()).abs())
        }) {
            if !chosen_rows
                .iter()
                .any(|c: &&vertexrheo::rheology::LaosRow| c.amplitude == r.amplitude)
            {
                chosen_rows.push(r);
            }
        }
    }
    let mut elastic = Vec::new();
    let mut viscous = Vec::new();
    for (c, r) in chosen_rows.iter().enumerate() {
        let e0 = r.amplitude;
        let x: Vec<f64> = r.last_cycle.iter().map(|s| s.strain / e0).collect();
        let v: Vec<f64> = r
            .last_cycle
            .iter()
            .map(|s| s.strain_rate / (omega * e0))
            .collect();
        let y: Vec<f64> = r.last_cycle.iter().map(|s| s.stress / (e0 * g)).collect();
        let name = format!("e0 = {e0:.3}");
        elastic.push(Series::new(
            name.clone(),
            x,
            y.clone(),
            SeriesStyle::line(c),
        ));
        viscous.push(Series::new(name, v, y, SeriesStyle::line(c)));
    }
    if elastic.is_empty() {
        return None;
    }
    let title = label(p);
    let a = xy_panel(
        &format!("{title}: elastic"),
        "e / e0",
        "σ / (e0 |G*_lin|)",
        Scale::Linear,
        Scale::Linear,
        elastic,
    );
    let b = xy_panel(
        &format!("{title}: viscous"),
        "(de/dt) / (ω e0)",
        "σ / (e0 |G*_lin|)",
        Scale::Linear,
        Scale::Linear,
        viscous,
    );
    let notes = chosen_rows
        .iter()
        .map(|r| {
            format!(
                "{title}, e0 = {:.4}: e3/e1 = {:.3e}, v3/v1 = {:.3e}, I3/I1 = {:.3e}",
                r.amplitude,
                r.e3_e1(),
                r.v3_v1(),
                r.i3_i1
            )
        })
        .collect();
    super::grid(vec![a, b], 2).map(|f| (f, notes))
}

fn onset(pts: &[&ProtocolPoint]) -> Option<Built> {
    let values = |p: &ProtocolPoint| match p.data.as_ref() {
        Some(ProtocolData::Laos { onset, .. }) => Some(*onset),
        _ => None,
    };
    let (series, notes) = super::nonlinear::per_p0(pts, "onset amplitude", |p| values(p).flatten());
    if series.is_empty() {
        return None;
    }
    let panel = xy_panel(
        "LAOS onset",
        "p0",
        "onset amplitude (G'1 1% off)",
        Scale::Linear,
        Scale::Log,
        series,
    );
    Some((Figure::single(panel), notes))
}
