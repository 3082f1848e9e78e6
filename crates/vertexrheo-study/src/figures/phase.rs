//! Pre-deformation phase diagrams (paper Fig. 8a, S7): Hessian stability of
//! pre-deformed hexagonal tilings in the `(p0, a)` plane against the
//! closed-form boundary `p_c(a)` at which the affine shear modulus
//! vanishes.

use super::{selected, Built, FigureInput};
use crate::plot::{xy_panel, Colour, Marker, Scale, Series, SeriesStyle};
use crate::schema::PlotSpec;
use crate::store::csv_text;
use std::collections::BTreeMap;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::rheology::Phase;
use vertexrheo::theory::{p_c, p_c_predeformed};

/// Kind name of a pre-deformation (`none` for none).
fn kind_name(p: Option<&Predeformation>) -> &'static str {
    match p {
        None => "none",
        Some(Predeformation::Uniaxial(_)) => "uniaxial",
        Some(Predeformation::Biaxial(_)) => "biaxial",
        Some(Predeformation::PureShear(_)) => "pure-shear",
    }
}

fn with_factor(kind: &str, a: f64) -> Option<Predeformation> {
    match kind {
        "uniaxial" => Some(Predeformation::Uniaxial(a)),
        "biaxial" => Some(Predeformation::Biaxial(a)),
        "pure-shear" => Some(Predeformation::PureShear(a)),
        _ => None,
    }
}

/// One tissue's stability: `(kind, a, p0, stable, lambda_min)`.
type Row = (&'static str, f64, f64, bool, f64);

/// One row of `data/<figure>.csv`: a tissue's kind of pre-deformation,
/// factor `a`, `p0`, Hessian stability, lowest non-trivial eigenvalue
/// (`K A0`) and the closed-form `p_c(a)` (empty where it has none).
#[derive(serde::Serialize, Default)]
struct PhaseDiagramRow<'a> {
    kind: &'a str,
    a: f64,
    p0: f64,
    stable: bool,
    lambda_min_nontrivial: f64,
    p_c_closed_form: Option<f64>,
}

/// Mean cell shape index `P / sqrt(A0)` of a stored tissue.
fn mean_shape_index(t: &vertexrheo::tissue::Tissue) -> f64 {
    let n = t.n_cells();
    let a0 = t.params.as_uniform().map_or(1.0, |m| m.a0);
    (0..n)
        .map(|c| vertexrheo::model::cell::CellCorners::gather(t, c).perimeter())
        .sum::<f64>()
        / n as f64
        / a0.sqrt()
}

/// The phase diagram of the selected families, one panel per kind of
/// pre-deformation (tissues without one join every panel at `a = 1`).
pub(super) fn phase_diagram(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    // one row per tissue: the shear point carries the Hessian spectrum
    let mut rows: Vec<Row> = Vec::new();
    for p in input.points.iter().filter(|p| {
        p.failure.is_none()
            && p.key.mode == StrainMode::Shear
            && selected(spec, &p.key.tissue.family)
    }) {
        let (Some(phase), Some(lmin)) = (p.phase, p.lambda_min_nontrivial) else {
            continue;
        };
        let pd = p
            .key
            .tissue
            .predeform
            .as_deref()
            .map(Predeformation::parse)
            .transpose()?;
        let a = pd.as_ref().map_or(1.0, Predeformation::factor);
        rows.push((
            kind_name(pd.as_ref()),
            a,
            p.key.tissue.p0,
            phase == Phase::Solid,
            lmin,
        ));
    }
    if rows.is_empty() {
        return Ok(None);
    }
    let mut kinds: Vec<&str> = rows.iter().map(|r| r.0).filter(|k| *k != "none").collect();
    kinds.sort_unstable();
    kinds.dedup();
    if kinds.is_empty() {
        kinds.push("none");
    }
    let mut csv = Vec::new();
    let mut notes = Vec::new();
    let mut panels = Vec::new();
    for kind in kinds {
        let mine: Vec<&Row> = rows
            .iter()
            .filter(|r| r.0 == kind || r.0 == "none")
            .collect();
        // a line tension moves the boundary by Lambda/(2 Gamma) (that of the
        // first selected family)
        let shift = input
            .study
            .tissues
            .iter()
            .find(|t| selected(spec, &t.name))
            .map_or(0.0, super::line_tension_shift);
        let closed = |a: f64| match with_factor(kind, a) {
            Some(pd) => p_c_predeformed(&pd).unwrap_or(f64::NAN) + shift,
            None => p_c() + shift,
        };
        for r in &mine {
            let pc = closed(r.1);
            csv.push(PhaseDiagramRow {
                kind,
                a: r.1,
                p0: r.2,
                stable: r.3,
                lambda_min_nontrivial: r.4,
                p_c_closed_form: pc.is_finite().then_some(pc),
            });
        }
        let pick = |stable: bool| -> (Vec<f64>, Vec<f64>) {
            mine.iter()
                .filter(|r| r.3 == stable)
                .map(|r| (r.2, r.1))
                .unzip()
        };
        let (sx, sy) = pick(true);
        let (ux, uy) = pick(false);
        let amin = mine.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        let amax = mine.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
        let ga: Vec<f64> = (0..60)
            .map(|i| amin + (amax - amin) * i as f64 / 59.0)
            .collect();
        let series = vec![
            Series::new(
                "stable (all non-trivial eigenvalues > 0)",
                sx,
                sy,
                SeriesStyle::markers(0, Marker::Circle),
            ),
            Series::new(
                "not stable (zero or negative modes)",
                ux,
                uy,
                SeriesStyle::markers(1, Marker::OpenCircle)
                    .with_colour(Colour::rgb(0xD5, 0x1E, 0x1E)),
            ),
            Series::new(
                "p_c(a), closed form (affine shear modulus = 0)",
                ga.iter().map(|&a| closed(a)).collect(),
                ga.clone(),
                SeriesStyle::reference(0),
            ),
        ];
        panels.push(xy_panel(
            &format!("{kind} pre-deformation"),
            "p0",
            "a",
            Scale::Linear,
            Scale::Linear,
            series,
        ));
        // Hessian boundary per a: between the largest stable and the
        // smallest unstable p0
        let mut by_a: BTreeMap<u64, (f64, f64, f64)> = BTreeMap::new();
        for r in &mine {
            let e = by_a
                .entry(r.1.to_bits())
                .or_insert((r.1, f64::NEG_INFINITY, f64::INFINITY));
            if r.3 {
                e.1 = e.1.max(r.2);
            } else {
                e.2 = e.2.min(r.2);
            }
        }
        // the relaxed boundary: P = P0 with P the perimeter of the stable
        // (tension-balanced) relaxed tiling at this a
        let mut relaxed: Vec<(f64, f64)> = Vec::new();
        for (a, hi_stable, _) in by_a.values() {
            let key = input.points.iter().find(|p| {
                let pd = p
                    .key
                    .tissue
                    .predeform
                    .as_deref()
                    .and_then(|l| Predeformation::parse(l).ok());
                p.key.mode == StrainMode::Shear
                    && p.failure.is_none()
                    && selected(spec, &p.key.tissue.family)
                    && p.key.tissue.p0 == *hi_stable
                    && [kind, "none"].contains(&kind_name(pd.as_ref()))
                    && pd.map_or(1.0, |pd| pd.factor()) == *a
            });
            if let Some(p) = key {
                let t = super::load_tissue(input.store, &p.key.tissue)?;
                relaxed.push((*a, mean_shape_index(&t) + shift));
            }
        }
        let mut agree = (0, 0);
        let mut total = 0;
        for (a, hi_stable, lo_unstable) in by_a.values() {
            let pc = closed(*a);
            let pr = relaxed.iter().find(|r| r.0 == *a).map(|r| r.1);
            if hi_stable.is_finite() && lo_unstable.is_finite() {
                total += 1;
                let inside = |x: f64| *hi_stable < x && x <= *lo_unstable;
                agree.0 += usize::from(inside(pc));
                agree.1 += usize::from(pr.is_some_and(inside));
                notes.push(format!(
                    "{kind} a = {a}: Hessian boundary in ({hi_stable}, {lo_unstable}]; closed form (affine) p_c(a){} = {pc:.5}{}; relaxed-tiling P/sqrt(A0){} = {}",
                    if shift == 0.0 { "" } else { " + Lambda/(2 Gamma)" },
                    if inside(pc) { "" } else { " (outside)" },
                    if shift == 0.0 { "" } else { " + Lambda/(2 Gamma)" },
                    pr.map_or("-".into(), |x| format!("{x:.5}{}", if inside(x) { "" } else { " (outside)" }))
                ));
            }
        }
        notes.push(format!(
            "{kind}: inside the Hessian bracket for {} of {total} values of a (affine closed form) and {} of {total} (perimeter of the relaxed tiling)",
            agree.0, agree.1
        ));
        if !relaxed.is_empty() {
            let last = panels.len() - 1;
            let label = if shift == 0.0 {
                "P/sqrt(A0) of the relaxed stable tiling"
            } else {
                "P/sqrt(A0) + Lambda/(2 Gamma) of the relaxed stable tiling"
            };
            panels[last].series.push(Series::new(
                label,
                relaxed.iter().map(|r| r.1).collect(),
                relaxed.iter().map(|r| r.0).collect(),
                SeriesStyle::line_markers(2, Marker::Square),
            ));
        }
    }
    input
        .store
        .write_text(&format!("data/{stem}.csv"), &csv_text(csv))
        .map_err(|e| e.to_string())?;
    Ok(super::grid(panels, 2).map(|f| (f, notes)))
}
