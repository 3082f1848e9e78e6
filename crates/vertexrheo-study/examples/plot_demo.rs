//! Demonstration of the plotting module: a two-panel figure with
//! SLS-shaped storage and loss moduli over seven decades of frequency (with
//! dashed fits and error bars) and a linear panel of fitted constants against
//! `p0` with a shaded intermediate regime.
//!
//! ```text
//! cargo run -p vertexrheo-study --example plot_demo -- /tmp/plot_demo
//! ```
//! writes `/tmp/plot_demo.svg` and `/tmp/plot_demo.png` (default stem
//! `plot_demo` in the system temporary directory).

use std::path::PathBuf;

use vertexrheo_study::plot::{
    moduli_panel, write_figure, xy_panel, Figure, Marker, ModuliCurve, Scale, Series, SeriesStyle,
};

/// Storage and loss moduli of the standard linear solid
/// `G*(ω) = E2 + E1 iωτ / (1 + iωτ)`.
fn sls(omega: &[f64], e1: f64, e2: f64, tau: f64) -> (Vec<f64>, Vec<f64>) {
    omega
        .iter()
        .map(|&w| {
            let wt = w * tau;
            let d = 1.0 + wt * wt;
            (e2 + e1 * wt * wt / d, e1 * wt / d)
        })
        .unzip()
}

/// A deterministic ±`amp` relative wiggle standing in for measurement noise.
fn wiggle(v: &[f64], amp: f64, phase: f64) -> Vec<f64> {
    v.iter()
        .enumerate()
        .map(|(i, &x)| x * (1.0 + amp * (1.7 * i as f64 + phase).sin()))
        .collect()
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let stem = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("plot_demo"));

    let omega = logspace(-4.0, 3.0, 22);
    let omega_fit = logspace(-4.0, 3.0, 200);
    let params = [("p0 = 3.70", 0.6, 0.25, 2.0), ("p0 = 3.85", 0.4, 0.0, 30.0)];
    let curves: Vec<ModuliCurve> = params
        .iter()
        .enumerate()
        .map(|(i, &(label, e1, e2, tau))| {
            let (gs, gl) = sls(&omega, e1, e2, tau);
            let (fs, fl) = sls(&omega_fit, e1, e2, tau);
            let storage = wiggle(&gs, 0.08, i as f64);
            let loss = wiggle(&gl, 0.08, 1.0 + i as f64);
            ModuliCurve {
                label: label.into(),
                omega: omega.clone(),
                storage_err: Some(storage.iter().map(|g| 0.1 * g).collect()),
                loss_err: None,
                storage,
                loss,
                fit: Some((omega_fit.clone(), fs, fl)),
            }
        })
        .collect();
    let moduli = moduli_panel("(a) SLS-shaped shear moduli", &curves);

    let p0: Vec<f64> = (0..13).map(|i| 3.60 + 0.025 * i as f64).collect();
    let spring: Vec<f64> = p0
        .iter()
        .map(|&p| if p < 3.722 { 2.5 * (3.722 - p) } else { 0.0 })
        .collect();
    let dashpot: Vec<f64> = p0.iter().map(|&p| 0.2 + 0.8 * (p - 3.6)).collect();
    let theory_p0: Vec<f64> = (0..=50).map(|i| 3.60 + 0.3 * i as f64 / 50.0).collect();
    let theory: Vec<f64> = theory_p0
        .iter()
        .map(|&p| 2.5 * (3.722 - p).max(0.0))
        .collect();
    let mut constants = xy_panel(
        "(b) Fitted constants",
        "p0",
        "E [K A0], η [γ]",
        Scale::Linear,
        Scale::Linear,
        vec![
            Series::new(
                "E1",
                p0.clone(),
                spring,
                SeriesStyle::line_markers(0, Marker::Square),
            )
            .with_err(vec![0.02; p0.len()]),
            Series::new(
                "η1",
                p0.clone(),
                dashpot,
                SeriesStyle::line_markers(1, Marker::Triangle),
            )
            .with_err(p0.iter().map(|p| 0.01 + 0.05 * (p - 3.6)).collect()),
            Series::new("theory", theory_p0, theory, SeriesStyle::dashed(6)),
        ],
    );
    constants.shaded_x_ranges.push((3.70, 3.76));

    let fig = Figure {
        title: "vertexrheo plot demo".into(),
        panels: vec![moduli, constants],
        columns: 2,
    };
    for path in write_figure(&fig, &stem)? {
        println!("{}", path.display());
    }
    Ok(())
}
