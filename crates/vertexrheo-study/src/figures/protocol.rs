//! The time-domain protocol made visible: the stress signal (paper Fig. S2)
//! and the block Fourier steady-state analysis (Fig. S3), checked against
//! the exact steady state of the discrete Euler scheme; drawn from the
//! plot's figure points ([`crate::figure_points`]).

use super::{figure_points_of, grid, Built, FigureInput};
use crate::figure_points::{FigureData, Oscillation};
use crate::plot::{xy_panel, Colour, Figure, Marker, Panel, Scale, Series, SeriesStyle};
use crate::schema::PlotSpec;
use crate::store::csv_text;
use serde::Serialize;
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::Sample;

const STRAIN_COLOUR: Colour = Colour::rgb(0x00, 0x72, 0xB2);
const STRESS_COLOUR: Colour = Colour::rgb(0xD5, 0x1E, 0x1E);

/// One row of `data/<figure>.csv`: a sample of a tissue's signal (time in
/// `gamma/(K A0)`, stress in `K A0`).
#[derive(Serialize, Default)]
struct SampleRow<'a> {
    tissue: &'a str,
    time: f64,
    strain: f64,
    stress: f64,
}

fn csv(rows: &[(String, &[Sample])]) -> String {
    csv_text(rows.iter().flat_map(|(id, samples)| {
        samples.iter().map(move |p| SampleRow {
            tissue: id,
            time: p.time,
            strain: p.strain,
            stress: p.stress,
        })
    }))
}

/// Strain (scaled to 1) and stress (scaled to its largest value) against
/// time in periods.
fn signal_panel(title: String, samples: &[Sample], omega: f64, amplitude: f64) -> Panel {
    let period = 2.0 * std::f64::consts::PI / omega;
    let x: Vec<f64> = samples.iter().map(|s| s.time / period).collect();
    let smax = samples
        .iter()
        .map(|s| s.stress.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    xy_panel(
        &title,
        "t / T0",
        "strain / e0, stress / max|stress|",
        Scale::Linear,
        Scale::Linear,
        vec![
            Series::new(
                "strain e(t)/e0",
                x.clone(),
                samples.iter().map(|s| s.strain / amplitude).collect(),
                SeriesStyle::line(0).with_colour(STRAIN_COLOUR),
            ),
            Series::new(
                format!("stress / {smax:.3e} K A0"),
                x,
                samples.iter().map(|s| s.stress / smax).collect(),
                SeriesStyle::line(1).with_colour(STRESS_COLOUR),
            ),
        ],
    )
}

fn oscillation(d: &FigureData) -> Option<&Oscillation> {
    match d {
        FigureData::Oscillation(o) => Some(o),
        _ => None,
    }
}

/// Strain and stress of the first `cycles` cycles, one panel per family
/// (the figure points of the plot).
pub(super) fn stress_signal(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let (found, mut notes) = figure_points_of(input, stem);
    for (fam, p, d) in found {
        let Some(r) = oscillation(d) else { continue };
        let key = &p.key.tissue;
        let omega = r.omega;
        notes.push(format!(
            "`{}` p0 = {}, omega = {omega}: after {} cycles G' = {:.6e}, G'' = {:.6e} (dt = {:.5})",
            fam.name, key.p0, r.cycles, r.modulus[0], r.modulus[1], r.dt
        ));
        panels.push(signal_panel(
            format!(
                "{} p0 = {} ({}, omega = {omega})",
                fam.name,
                key.p0,
                mode.name()
            ),
            &r.samples,
            omega,
            r.amplitude,
        ));
        rows.push((key.id(), r.samples.as_slice()));
    }
    finish(input, stem, &rows, panels, notes)
}

/// Write the samples to `data/<stem>.csv` and lay the panels out in two
/// columns.
fn finish(
    input: &FigureInput,
    stem: &str,
    rows: &[(String, &[Sample])],
    panels: Vec<Panel>,
    notes: Vec<String>,
) -> Result<Option<Built>, String> {
    if panels.is_empty() {
        // failed figure points: an empty frame with their notes
        return Ok((!notes.is_empty()).then(|| (Figure::single(Panel::new("", "", "")), notes)));
    }
    input
        .store
        .write_text(&format!("data/{stem}.csv"), &csv(rows))
        .map_err(|e| e.to_string())?;
    Ok(grid(panels, 2).map(|f| (f, notes)))
}

/// The steady-state analysis of one tissue per family: (a) the signal with
/// the block boundaries, (b) each block's `G*_n` against `n`, with the exact
/// steady state of the Euler scheme dashed; the next family's panels are
/// (c), (d), and so on (letters unique within the figure).
pub(super) fn blocks(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    // panel letters run through the figure: (a), (b) for the first family,
    // (c), (d) for the second, ...
    let letter = |i: usize| char::from(b'a' + (i % 26) as u8);
    let (found, mut notes) = figure_points_of(input, stem);
    for (f, (fam, p, d)) in found.into_iter().enumerate() {
        let Some(r) = oscillation(d) else { continue };
        let key = &p.key.tissue;
        let (la, lb) = (letter(2 * f), letter(2 * f + 1));
        let per_block = r.samples_per_block.max(1);
        // (a): the stored first blocks of the signal
        let shown = r.samples.len();
        let mut a = signal_panel(
            format!("({la}) {} p0 = {}: signal and blocks", fam.name, key.p0),
            &r.samples,
            r.omega,
            r.amplitude,
        );
        for b in 1..shown / per_block {
            let x = (b * r.cycles_per_block) as f64;
            a = a.with_series(Series::new(
                "",
                vec![x, x],
                vec![-1.05, 1.05],
                SeriesStyle::dashed(6).with_colour(Colour::GREY),
            ));
        }
        // (b): G*_n against n, exact discrete steady state dashed
        let n: Vec<f64> = r.blocks.iter().map(|b| b.block as f64).collect();
        let flat = |v: f64| vec![v; n.len()];
        let sym = if mode == StrainMode::Shear { "G" } else { "B" };
        let mut series = vec![
            Series::new(
                format!("{sym}'_n"),
                n.clone(),
                r.blocks.iter().map(|b| b.storage).collect(),
                SeriesStyle::line_markers(0, Marker::Circle),
            ),
            Series::new(
                format!("{sym}''_n"),
                n.clone(),
                r.blocks.iter().map(|b| b.loss).collect(),
                SeriesStyle::line_markers(1, Marker::Square),
            ),
        ];
        if let Some(e) = r.exact {
            series.push(Series::new(
                "exact steady state (Hessian)",
                n.clone(),
                flat(e[0]),
                SeriesStyle::dashed(0),
            ));
            series.push(Series::new(
                "",
                n.clone(),
                flat(e[1]),
                SeriesStyle::dashed(1),
            ));
        }
        let b = xy_panel(
            &format!("({lb}) {} p0 = {}: block estimates", fam.name, key.p0),
            "block n",
            &format!("{sym}'_n, {sym}''_n [K A0]"),
            Scale::Linear,
            Scale::Linear,
            series,
        );
        let g = r.modulus;
        let exact = match r.exact {
            Some(e) => {
                let rel =
                    ((g[0] - e[0]).hypot(g[1] - e[1])) / e[0].hypot(e[1]).max(f64::MIN_POSITIVE);
                format!(
                    "exact discrete steady state {:.6e} + {:.6e} i (relative difference {rel:.2e})",
                    e[0], e[1]
                )
            }
            None => "no exact steady state (the linear response failed)".into(),
        };
        notes.push(format!(
            "`{}` p0 = {}, omega = {}: {} after {} blocks ({} cycles): {sym}' = {:.6e}, {sym}'' = {:.6e}; {exact}",
            fam.name,
            key.p0,
            r.omega,
            if r.converged { "steady" } else { "NOT steady" },
            r.blocks.len(),
            r.cycles,
            g[0],
            g[1],
        ));
        panels.push(a);
        panels.push(b);
        rows.push((key.id(), r.samples.as_slice()));
    }
    finish(input, stem, &rows, panels, notes)
}
