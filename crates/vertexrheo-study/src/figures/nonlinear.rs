//! Figures of the protocol points (`study::protocols`): pure functions of
//! the stored points, nothing is computed here but means over seeds.
//!
//! * `relaxation`: `G(t)` per `p0` and strain step (mean over seeds), the
//!   exact linear `G(t)` dashed;
//! * `creep`: `J(t)` per `p0` and stress, the exact linear `J(t)` dashed;
//! * `stress-strain`: quasistatic stress against strain, one curve per
//!   tissue, the steps with T1s marked, `G_eq e` dashed;
//! * `yield`: yield strain and stress against `p0` (mean and standard
//!   deviation over the seeds that yielded);
//! * `creep-flow`: creep at several stresses, the late strain rate against
//!   `S0` per tissue (runs that reached the strain limit open), and the
//!   bracket of the stress above which the tissue flows.

use super::{selected, Built, FigureInput};
use crate::plot::{xy_panel, Figure, Marker, Scale, Series, SeriesStyle};
use crate::protocols::{ProtocolData, ProtocolPoint};
use crate::schema::{PlotKind, PlotSpec};

/// The points a figure draws: its protocol entry, its families, finished.
pub(super) fn chosen<'a>(input: &FigureInput<'a>, spec: &PlotSpec) -> Vec<&'a ProtocolPoint> {
    input
        .protocols
        .iter()
        .filter(|p| Some(&p.key.protocol) == spec.protocol.as_ref())
        .filter(|p| selected(spec, &p.key.tissue.family) && p.data.is_some())
        .collect()
}

/// A curve of a point: abscissa, ordinate, linear prediction (continuous),
/// exact discrete response of the scheme.
type Curve = (Vec<f64>, Vec<f64>, Option<Vec<f64>>, Option<Vec<f64>>);

/// Mean of curves on one abscissa grid (`None` if the grids differ).
fn mean(curves: &[&Curve]) -> Option<Curve> {
    let first = curves.first()?;
    if curves.iter().any(|c| c.0 != first.0) {
        return None;
    }
    let n = curves.len() as f64;
    let avg = |pick: &dyn Fn(&Curve) -> Option<&Vec<f64>>| -> Option<Vec<f64>> {
        let all: Option<Vec<&Vec<f64>>> = curves.iter().map(|c| pick(c)).collect();
        let all = all?;
        Some(
            (0..first.0.len())
                .map(|i| all.iter().map(|v| v[i]).sum::<f64>() / n)
                .collect(),
        )
    };
    Some((
        first.0.clone(),
        avg(&|c| Some(&c.1))?,
        avg(&|c| c.2.as_ref()),
        avg(&|c| c.3.as_ref()),
    ))
}

/// Groups of points with equal family, `p0` and value, in order.
fn groups<'a>(pts: &[&'a ProtocolPoint]) -> Vec<(String, Vec<&'a ProtocolPoint>)> {
    let mut out: Vec<(String, Vec<&ProtocolPoint>)> = Vec::new();
    for p in pts {
        let k = &p.key.tissue;
        let mut label = format!("{} p0 = {}", k.family, k.p0);
        if let Some(pd) = &k.predeform {
            label.push_str(&format!(" {pd}"));
        }
        if let Some(v) = value(p) {
            let name = match p.data.as_ref() {
                Some(ProtocolData::Creep { .. }) => "S0",
                _ => "E0",
            };
            label.push_str(&format!(", {name} = {v:e}"));
        }
        match out.iter_mut().find(|g| g.0 == label) {
            Some(g) => g.1.push(p),
            None => out.push((label, vec![p])),
        }
    }
    out
}

/// The strain step or stress of a point.
fn value(p: &ProtocolPoint) -> Option<f64> {
    match p.data.as_ref()? {
        ProtocolData::Step { strain, .. } => Some(*strain),
        ProtocolData::Creep { stress, .. } => Some(*stress),
        _ => None,
    }
}

/// Build a protocol figure.
pub fn figure(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let pts = chosen(input, spec);
    if pts.is_empty() {
        return Ok(None);
    }
    Ok(match spec.kind {
        PlotKind::Relaxation | PlotKind::Creep => time_curves(&pts, spec.kind),
        PlotKind::StressStrain => stress_strain(&pts),
        PlotKind::Yield => yield_figure(&pts),
        PlotKind::CreepFlow => creep_flow(&pts),
        _ => None,
    })
}

/// `G(t)` or `J(t)` against time, linear prediction dashed.
fn time_curves(pts: &[&ProtocolPoint], kind: PlotKind) -> Option<Built> {
    let curve = |p: &ProtocolPoint| -> Option<Curve> {
        match p.data.as_ref()? {
            ProtocolData::Step {
                time,
                modulus,
                linear,
                discrete,
                ..
            } => Some((
                time.clone(),
                modulus.clone(),
                linear.clone(),
                discrete.clone(),
            )),
            ProtocolData::Creep {
                time,
                compliance,
                linear,
                discrete,
                ..
            } => Some((
                time.clone(),
                compliance.clone(),
                linear.clone(),
                discrete.clone(),
            )),
            _ => None,
        }
    };
    let mut series = Vec::new();
    let mut notes = Vec::new();
    let mut all_positive = true;
    let mut drawn = Vec::new();
    for (label, members) in groups(pts) {
        let curves: Vec<Curve> = members.iter().filter_map(|p| curve(p)).collect();
        let refs: Vec<&Curve> = curves.iter().collect();
        let Some((x, y, lin, discrete)) = mean(&refs) else {
            notes.push(format!(
                "{label}: members on different time grids, not averaged"
            ));
            continue;
        };
        all_positive &= y.iter().all(|v| *v > 0.0);
        if let Some(l) = &lin {
            all_positive &= l.iter().all(|v| *v > 0.0);
        }
        if let Some(d) = &discrete {
            let dev = y
                .iter()
                .zip(d)
                .map(|(a, b)| ((a - b) / b).abs())
                .fold(0.0, f64::max);
            notes.push(format!(
                "{label} ({} seeds): largest relative departure from the exact linear response of the time-stepping scheme {dev:.2e}",
                members.len()
            ));
        }
        let t1: usize = members
            .iter()
            .map(|p| match p.data.as_ref() {
                Some(ProtocolData::Step { t1_events, .. })
                | Some(ProtocolData::Creep { t1_events, .. }) => *t1_events,
                _ => 0,
            })
            .sum();
        if t1 > 0 {
            notes.push(format!("{label}: {t1} T1 transitions in all"));
        }
        for p in &members {
            if let Some(ProtocolData::Creep {
                apparent_viscosity: Some(eta),
                linear_viscosity: Some(eta0),
                time,
                discrete,
                stress,
                ..
            }) = p.data.as_ref()
            {
                // the linear prediction's own apparent viscosity at the
                // same two last samples: the retarded modes still creep
                let n = time.len();
                let linear_late = discrete.as_ref().filter(|_| n >= 2).map(|d| {
                    stress * (time[n - 1] - time[n - 2]) / (stress * (d[n - 1] - d[n - 2]))
                });
                notes.push(format!(
                    "{} seed {}: creep viscosity S0/rate at t = {:.0}: {eta:.4} gamma0 (the exact linear response at the same times: {}); eta_0 = {eta0:.4} is its limit t -> inf",
                    label,
                    p.key.tissue.seed,
                    time.last().copied().unwrap_or(0.0),
                    linear_late.map_or("-".into(), |v| format!("{v:.4}"))
                ));
            }
        }
        drawn.push((label, x, y, lin));
    }
    for (i, (label, x, y, lin)) in drawn.into_iter().enumerate() {
        if let Some(l) = lin {
            series.push(Series::new("", x.clone(), l, SeriesStyle::dashed(i)));
        }
        series.push(Series::new(
            label,
            x,
            y,
            SeriesStyle::line_markers(i, Marker::Circle),
        ));
    }
    if series.is_empty() {
        return None;
    }
    series.push(Series::new(
        "exact linear",
        Vec::new(),
        Vec::new(),
        SeriesStyle::dashed(0).with_colour(crate::plot::Colour::BLACK),
    ));
    let y_scale = if all_positive {
        Scale::Log
    } else {
        Scale::Linear
    };
    let (title, y_label) = match kind {
        PlotKind::Creep => ("creep", "J(t) [1/(K A0)]"),
        _ => ("stress relaxation", "G(t) [K A0]"),
    };
    let panel = xy_panel(title, "t [γ/(K A0)]", y_label, Scale::Log, y_scale, series);
    Some((Figure::single(panel), notes))
}

/// Quasistatic stress against strain, T1 steps marked.
fn stress_strain(pts: &[&ProtocolPoint]) -> Option<Built> {
    let mut series = Vec::new();
    let mut notes = Vec::new();
    let mut colour = 0;
    for (label, members) in groups(pts) {
        for (j, p) in members.iter().enumerate() {
            let Some(ProtocolData::Quasistatic {
                steps,
                analysis,
                equilibrium_modulus,
            }) = p.data.as_ref()
            else {
                continue;
            };
            let s0 = steps.first().map_or(0.0, |s| s.stress);
            let x: Vec<f64> = steps.iter().map(|s| s.strain).collect();
            let y: Vec<f64> = steps.iter().map(|s| s.stress - s0).collect();
            let (tx, ty): (Vec<f64>, Vec<f64>) = steps
                .iter()
                .filter(|s| s.t1)
                .map(|s| (s.strain, s.stress - s0))
                .unzip();
            let name = if j == 0 { label.clone() } else { String::new() };
            series.push(Series::new(name, x.clone(), y, SeriesStyle::line(colour)));
            if !tx.is_empty() {
                series.push(Series::new(
                    "",
                    tx,
                    ty,
                    SeriesStyle::markers(colour, Marker::OpenTriangle),
                ));
            }
            if let (0, Some(g)) = (j, equilibrium_modulus) {
                let xm = x.last().copied().unwrap_or(0.0) * 0.25;
                series.push(Series::new(
                    "",
                    vec![0.0, xm],
                    vec![0.0, g * xm],
                    SeriesStyle::dashed(colour),
                ));
            }
            notes.push(format!(
                "{label} seed {}: {} stress drops, {} steps with T1s{}",
                p.key.tissue.seed,
                analysis.drops.len(),
                analysis.t1_steps,
                match (analysis.yield_strain, analysis.yield_stress) {
                    (Some(e), Some(s)) => format!(", yield at strain {e:.4}, stress {s:.4} K A0"),
                    _ => ", not yielded".into(),
                }
            ));
        }
        colour += 1;
    }
    if series.is_empty() {
        return None;
    }
    series.push(Series::new(
        "T1 in the step",
        Vec::new(),
        Vec::new(),
        SeriesStyle::markers(0, Marker::OpenTriangle).with_colour(crate::plot::Colour::BLACK),
    ));
    series.push(Series::new(
        "G_eq e (linear)",
        Vec::new(),
        Vec::new(),
        SeriesStyle::dashed(0).with_colour(crate::plot::Colour::BLACK),
    ));
    let panel = xy_panel(
        "quasistatic strain",
        "strain",
        "σ - σ0 [K A0]",
        Scale::Linear,
        Scale::Linear,
        series,
    );
    Some((Figure::single(panel), notes))
}

/// One `p0` of a family: the values of its seeds and its member count.
type P0Values = (f64, Vec<f64>, usize);

/// Mean and standard deviation over the seeds of `value` (skipping points
/// without one) against `p0`, one series per family; notes per `p0`.
pub(super) fn per_p0(
    pts: &[&ProtocolPoint],
    what: &str,
    value: impl Fn(&ProtocolPoint) -> Option<f64>,
) -> (Vec<Series>, Vec<String>) {
    // family -> p0 -> (values, members), in order of appearance
    let mut fams: Vec<(String, Vec<P0Values>)> = Vec::new();
    for p in pts {
        let k = &p.key.tissue;
        let i = match fams.iter().position(|f| f.0 == k.family) {
            Some(i) => i,
            None => {
                fams.push((k.family.clone(), Vec::new()));
                fams.len() - 1
            }
        };
        let rows = &mut fams[i].1;
        let j = match rows.iter().position(|r| r.0 == k.p0) {
            Some(j) => j,
            None => {
                rows.push((k.p0, Vec::new(), 0));
                rows.len() - 1
            }
        };
        rows[j].2 += 1;
        if let Some(v) = value(p).filter(|v| v.is_finite()) {
            rows[j].1.push(v);
        }
    }
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for (c, (fam, mut rows)) in fams.into_iter().enumerate() {
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut x, mut m, mut sd) = (vec![], vec![], vec![]);
        for (p0, vals, members) in &rows {
            if vals.is_empty() {
                notes.push(format!("{fam} p0 = {p0}: no {what} (none of {members})"));
                continue;
            }
            let n = vals.len() as f64;
            let mean = vals.iter().sum::<f64>() / n;
            let dev = (vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
            notes.push(format!(
                "{fam} p0 = {p0}: {what} {mean:.4} ± {dev:.4} (sd over {} of {members} seeds)",
                vals.len()
            ));
            x.push(*p0);
            m.push(mean);
            sd.push(dev);
        }
        series.push(
            Series::new(fam, x, m, SeriesStyle::line_markers(c, Marker::Circle)).with_err(sd),
        );
    }
    (series, notes)
}

/// Yield strain and stress against `p0`.
fn yield_figure(pts: &[&ProtocolPoint]) -> Option<Built> {
    let analysis = |p: &ProtocolPoint| match p.data.as_ref() {
        Some(ProtocolData::Quasistatic { analysis, .. }) => Some(analysis.clone()),
        _ => None,
    };
    let (strain_series, mut notes) = per_p0(pts, "yield strain", |p| {
        analysis(p).and_then(|a| a.yield_strain)
    });
    let (stress_series, stress_notes) = per_p0(pts, "yield stress [K A0]", |p| {
        analysis(p).and_then(|a| a.yield_stress)
    });
    notes.extend(stress_notes);
    let a = xy_panel(
        "yield strain",
        "p0",
        "yield strain",
        Scale::Linear,
        Scale::Linear,
        strain_series,
    );
    let b = xy_panel(
        "yield stress",
        "p0",
        "yield stress [K A0]",
        Scale::Linear,
        Scale::Linear,
        stress_series,
    );
    super::grid(vec![a, b], 2).map(|f| (f, notes))
}

/// One creep run: `S0`, its late strain rate, whether it flowed.
type CreepRun = (f64, f64, bool);

/// The late strain rate of creep runs against `S0`, and the flow bracket.
fn creep_flow(pts: &[&ProtocolPoint]) -> Option<Built> {
    // per tissue: (S0, late rate, flowed)
    let mut tissues: Vec<(String, Vec<CreepRun>)> = Vec::new();
    for p in pts {
        let Some(ProtocolData::Creep {
            stress,
            time,
            compliance,
            end,
            ..
        }) = p.data.as_ref()
        else {
            continue;
        };
        let n = time.len();
        if n < 2 {
            continue;
        }
        let rate = stress * (compliance[n - 1] - compliance[n - 2]) / (time[n - 1] - time[n - 2]);
        let k = &p.key.tissue;
        let name = format!("{} p0 = {} seed {}", k.family, k.p0, k.seed);
        let flowed = *end == vertexrheo::rheology::CreepEnd::StrainLimit;
        match tissues.iter_mut().find(|t| t.0 == name) {
            Some(t) => t.1.push((*stress, rate.abs(), flowed)),
            None => tissues.push((name, vec![(*stress, rate.abs(), flowed)])),
        }
    }
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for (c, (name, mut rows)) in tissues.into_iter().enumerate() {
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let positive = |v: &[CreepRun], flowed: bool| -> (Vec<f64>, Vec<f64>) {
            v.iter()
                .filter(|r| r.2 == flowed && r.1 > 0.0)
                .map(|r| (r.0, r.1))
                .unzip()
        };
        let (xa, ya) = positive(&rows, false);
        let (xf, yf) = positive(&rows, true);
        series.push(Series::new(
            name.clone(),
            xa,
            ya,
            SeriesStyle::line_markers(c, Marker::Circle),
        ));
        if !xf.is_empty() {
            series.push(Series::new(
                "",
                xf,
                yf,
                SeriesStyle::markers(c, Marker::OpenCircle),
            ));
        }
        let held = rows
            .iter()
            .filter(|r| !r.2)
            .map(|r| r.0)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
        let flows = rows
            .iter()
            .filter(|r| r.2)
            .map(|r| r.0)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))));
        notes.push(format!(
            "{name}: {}",
            match (held, flows) {
                (Some(h), Some(f)) if h < f => format!(
                    "below the strain limit at t_max for S0 <= {h}, reached it (flows) for S0 >= {f} K A0"
                ),
                (Some(h), Some(f)) => format!(
                    "not monotonic: below the strain limit up to {h}, reached it from {f} K A0 (T1 history)"
                ),
                (Some(h), None) => format!("below the strain limit at every S0 up to {h} K A0"),
                (None, Some(f)) => format!("reached the strain limit at every S0, from {f} K A0"),
                (None, None) => "no runs".into(),
            }
        ));
    }
    if series.is_empty() {
        return None;
    }
    series.push(Series::new(
        "reached the strain limit (flows)",
        Vec::new(),
        Vec::new(),
        SeriesStyle::markers(0, Marker::OpenCircle).with_colour(crate::plot::Colour::BLACK),
    ));
    let panel = xy_panel(
        "creep: late strain rate",
        "imposed stress S0 [K A0]",
        "late strain rate [K A0/γ]",
        Scale::Log,
        Scale::Log,
        series,
    );
    Some((Figure::single(panel), notes))
}
