//! The time-domain protocol made visible: the stress signal (paper Fig. S2)
//! and the block Fourier steady-state analysis (Fig. S3), checked against
//! the exact steady state of the discrete Euler scheme.

use super::{grid, picked_tissues, Built, FigureInput};
use crate::geometry::StrainMode;
use crate::plot::{xy_panel, Colour, Marker, Panel, Scale, Series, SeriesStyle};
use crate::rheology::{
    oscillate_observed, Sample, Spectrum, SpectrumOptions, TimeDomainParams, TimeDomainResult,
};
use crate::study::schema::PlotSpec;
use crate::tissue::Tissue;
use std::fmt::Write;

/// Largest number of cycles a blocks figure simulates.
const BLOCKS_MAX_CYCLES: usize = 600;

const STRAIN_COLOUR: Colour = Colour::rgb(0x00, 0x72, 0xB2);
const STRESS_COLOUR: Colour = Colour::rgb(0xD5, 0x1E, 0x1E);

fn run(
    t: &Tissue,
    mode: StrainMode,
    omega: f64,
    params: &TimeDomainParams,
) -> Result<(TimeDomainResult, Vec<Sample>), String> {
    let mut samples = Vec::new();
    let r = oscillate_observed(t, mode, omega, params, &mut |s| samples.push(s))
        .map_err(|e| e.to_string())?;
    Ok((r, samples))
}

fn csv(rows: &[(String, Vec<Sample>)]) -> String {
    let mut s = String::from("tissue,time,strain,stress\n");
    for (id, samples) in rows {
        for p in samples {
            let _ = writeln!(s, "{id},{:e},{:e},{:e}", p.time, p.strain, p.stress);
        }
    }
    s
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

/// Strain and stress of the first `cycles` cycles, one panel per family.
pub(super) fn stress_signal(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let omega = spec.omega.unwrap_or(1.0);
    let cycles = spec.cycles.unwrap_or(6);
    let params = TimeDomainParams {
        max_cycles: cycles,
        // never "converged": exactly `cycles` cycles are simulated
        rel_tol: f64::MIN_POSITIVE,
        ..TimeDomainParams::default()
    };
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    for (fam, key, t) in picked_tissues(input, spec)? {
        let (r, samples) = run(&t, mode, omega, &params)?;
        let g = r.modulus();
        notes.push(format!(
            "`{}` p0 = {}, omega = {omega}: after {} cycles G' = {:.6e}, G'' = {:.6e} (dt = {:.5})",
            fam.name, key.p0, r.cycles, g.re, g.im, r.schedule.dt
        ));
        panels.push(signal_panel(
            format!(
                "{} p0 = {} ({}, omega = {omega})",
                fam.name,
                key.p0,
                mode.name()
            ),
            &samples,
            omega,
            params.amplitude,
        ));
        rows.push((key.id(), samples));
    }
    finish(input, stem, &rows, panels, notes)
}

/// Write the samples to `data/<stem>.csv` and lay the panels out in two
/// columns.
fn finish(
    input: &FigureInput,
    stem: &str,
    rows: &[(String, Vec<Sample>)],
    panels: Vec<Panel>,
    notes: Vec<String>,
) -> Result<Option<Built>, String> {
    if panels.is_empty() {
        return Ok(None);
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
    let omega = spec.omega.unwrap_or(1.0);
    let params = TimeDomainParams {
        max_cycles: BLOCKS_MAX_CYCLES,
        ..TimeDomainParams::default()
    };
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    // panel letters run through the figure: (a), (b) for the first family,
    // (c), (d) for the second, ...
    let letter = |i: usize| char::from(b'a' + (i % 26) as u8);
    for (f, (fam, key, t)) in picked_tissues(input, spec)?.into_iter().enumerate() {
        let (la, lb) = (letter(2 * f), letter(2 * f + 1));
        let (r, samples) = run(&t, mode, omega, &params)?;
        let per_block = params.samples_per_cycle * params.cycles_per_block;
        // (a): at most the first 4 blocks of the signal
        let shown = samples.len().min(4 * per_block);
        let mut a = signal_panel(
            format!("({la}) {} p0 = {}: signal and blocks", fam.name, key.p0),
            &samples[..shown],
            omega,
            params.amplitude,
        );
        for b in 1..shown / per_block {
            let x = (b * params.cycles_per_block) as f64;
            a = a.with_series(Series::new(
                "",
                vec![x, x],
                vec![-1.05, 1.05],
                SeriesStyle::dashed(6).with_colour(Colour::GREY),
            ));
        }
        // (b): G*_n against n, exact discrete steady state dashed
        let n: Vec<f64> = r.blocks.iter().map(|b| b.block as f64).collect();
        let exact = Spectrum::compute(&t, mode, &SpectrumOptions::default())
            .map(|s| s.modulus_dt(omega, r.schedule.dt))
            .map_err(|e| e.to_string())?;
        let flat = |v: f64| vec![v; n.len()];
        let sym = if mode == StrainMode::Shear { "G" } else { "B" };
        let b = xy_panel(
            &format!("({lb}) {} p0 = {}: block estimates", fam.name, key.p0),
            "block n",
            &format!("{sym}'_n, {sym}''_n [K A0]"),
            Scale::Linear,
            Scale::Linear,
            vec![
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
                Series::new(
                    "exact steady state (Hessian)",
                    n.clone(),
                    flat(exact.re),
                    SeriesStyle::dashed(0),
                ),
                Series::new("", n.clone(), flat(exact.im), SeriesStyle::dashed(1)),
            ],
        );
        let g = r.modulus();
        let rel = (g - exact).norm() / exact.norm().max(f64::MIN_POSITIVE);
        notes.push(format!(
            "`{}` p0 = {}, omega = {omega}: {} after {} blocks ({} cycles): {sym}' = {:.6e}, {sym}'' = {:.6e}; exact discrete steady state {:.6e} + {:.6e} i (relative difference {rel:.2e})",
            fam.name,
            key.p0,
            if r.converged { "steady" } else { "NOT steady" },
            r.blocks.len(),
            r.cycles,
            g.re,
            g.im,
            exact.re,
            exact.im
        ));
        panels.push(a);
        panels.push(b);
        rows.push((key.id(), samples));
    }
    finish(input, stem, &rows, panels, notes)
}
