//! The flow-curve figure from the stored protocol points: steady stress
//! against shear rate per tissue (standard error of the block means as
//! bars), its Herschel–Bulkley fit dashed, and for a fluid the linear
//! Newtonian limit `eta_0 rate` dotted.

use super::nonlinear::chosen;
use super::{Built, FigureInput};
use crate::plot::{xy_panel, Figure, Line, Marker, Scale, Series, SeriesStyle};
use crate::protocols::ProtocolData;
use crate::schema::PlotSpec;

/// Build the flow-curve figure.
pub fn figure(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let pts = chosen(input, spec);
    let mut series = Vec::new();
    let mut notes = Vec::new();
    // one colour per family and p0 (its seeds share it; the first is named)
    let mut groups: Vec<(String, f64)> = Vec::new();
    for p in pts.iter() {
        let Some(ProtocolData::Flow {
            points,
            fit,
            fit_error,
            linear_viscosity,
        }) = p.data.as_ref()
        else {
            continue;
        };
        let k = &p.key.tissue;
        let name = format!("{} p0 = {} seed {}", k.family, k.p0, k.seed);
        let group = (k.family.clone(), k.p0);
        let (c, first) = match groups.iter().position(|g| *g == group) {
            Some(c) => (c, false),
            None => {
                groups.push(group);
                (groups.len() - 1, true)
            }
        };
        let members = pts
            .iter()
            .filter(|q| q.key.tissue.family == k.family && q.key.tissue.p0 == k.p0)
            .count();
        let legend = if first {
            format!("{} p0 = {} ({members} seeds)", k.family, k.p0)
        } else {
            String::new()
        };
        let ok: Vec<_> = points
            .iter()
            .filter(|q| q.converged && q.stress > 0.0)
            .collect();
        let rates: Vec<f64> = ok.iter().map(|q| q.rate).collect();
        series.push(
            Series::new(
                legend,
                rates.clone(),
                ok.iter().map(|q| q.stress).collect(),
                SeriesStyle::markers(c, Marker::Circle),
            )
            .with_err(ok.iter().map(|q| q.stress_sem).collect()),
        );
        let unconverged = points.len() - points.iter().filter(|q| q.converged).count();
        if unconverged > 0 {
            notes.push(format!(
                "{name}: {unconverged} of {} rates did not reach the steady state (left out)",
                points.len()
            ));
        }
        let (lo, hi) = rates
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
        if let Some(f) = fit {
            let par = |n: &str| f.parameters.get(n).copied();
            if let (Some(sy), Some(kk), Some(n)) = (par("sigma_y"), par("k"), par("n")) {
                if lo < hi {
                    let grid: Vec<f64> = (0..40)
                        .map(|i| lo * (hi / lo).powf(i as f64 / 39.0))
                        .collect();
                    let y = grid.iter().map(|r| sy + kk * r.powf(n)).collect();
                    series.push(Series::new("", grid, y, SeriesStyle::dashed(c)));
                }
                let err = |n: &str| {
                    f.stderr
                        .get(n)
                        .copied()
                        .flatten()
                        .map_or(String::new(), |e| format!(" ± {e:.3}"))
                };
                notes.push(format!(
                    "{name}: Herschel–Bulkley sigma_y = {sy:.4}{} K A0, k = {kk:.4}{}, n = {n:.3}{} (rms relative residual {:.3}{})",
                    err("sigma_y"),
                    err("k"),
                    err("n"),
                    f.rms_relative_residual,
                    if f.good { "" } else { ", poor fit" }
                ));
            }
        }
        if let Some(e) = fit_error {
            notes.push(format!("{name}: no Herschel–Bulkley fit: {e}"));
        }
        if let (Some(eta0), Some(q)) = (linear_viscosity, ok.first()) {
            series.push(Series::new(
                "",
                vec![lo, hi],
                vec![eta0 * lo, eta0 * hi],
                SeriesStyle {
                    line: Line::Dotted,
                    ..SeriesStyle::line(c)
                },
            ));
            notes.push(format!(
                "{name}: lowest-rate viscosity stress/rate = {:.4} gamma0 at rate {:.1e}, linear eta_0 = {eta0:.4} gamma0",
                q.stress / q.rate,
                q.rate
            ));
        }
    }
    if series.is_empty() {
        return Ok(None);
    }
    series.push(Series::new(
        "Herschel–Bulkley",
        Vec::new(),
        Vec::new(),
        SeriesStyle::dashed(0).with_colour(crate::plot::Colour::BLACK),
    ));
    series.push(Series::new(
        "linear η0 rate (fluid)",
        Vec::new(),
        Vec::new(),
        SeriesStyle {
            line: Line::Dotted,
            ..SeriesStyle::line(0).with_colour(crate::plot::Colour::BLACK)
        },
    ));
    let panel = xy_panel(
        "flow curve",
        "shear rate [K A0/γ]",
        "steady stress [K A0]",
        Scale::Log,
        Scale::Log,
        series,
    );
    Ok(Some((Figure::single(panel), notes)))
}
