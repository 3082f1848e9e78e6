//! The system-size question (paper SI, "System size"; issue 15): each
//! selected family is one size `N` (its `cells`); its points are the seeds.
//!
//! Per seed, the local exponent `s(w) = d ln G''/d ln w`
//! ([`vertexrheo::fit::local_slopes`]) gives two numbers, with the
//! definitions of [`super::slopes::plateau_and_crossover`]:
//! - the **plateau slope**: the mean of `s` over the window of 5 adjacent
//!   grid frequencies (a decade on a 5-per-decade grid) where `s` varies
//!   least (smallest max - min) among the windows with every `s` in
//!   `(0, 0.95)`;
//! - the **crossover frequency** `w_c`: walking down in frequency from the
//!   plateau window, the first frequency where `s` reaches
//!   `(1 + plateau)/2`, half-way to the terminal `G'' ~ w`, interpolated
//!   linearly in `ln w` (none if it never does within the grid).
//!
//! - the **fixed-decade exponent**: the mean of `s` over the grid
//!   frequencies in [`FIXED_DECADE`] (`1e-3 <= w <= 1e-2`, where the
//!   paper's `G'' ~ w^0.73` lies for its sizes), the same window for every
//!   `N` (none if the grid has no frequency there).
//!
//! Per `N`: the mean plateau slope with its standard error over seeds
//! (`sd/sqrt(n)`, sample standard deviation), the geometric mean of `w_c`
//! with the standard error of `ln w_c`, and the same two numbers of the
//! seed-mean curve `s(w)`. The weighted fit `w_c = A N^-z`
//! ([`vertexrheo::fit::fit_power_law`], weights from the standard errors
//! of `ln w_c`) over the sizes with at least two seeds' crossovers.
//!
//! The figure: (a) `s(w)` of each `N`, mean over seeds with standard
//! errors; (b) the plateau slope against `N` (the paper's 0.73 as a
//! reference line); (c) `w_c` against `N` with the fit. Data:
//! `data/<stem>.csv` (one row per `N`) and `data/<stem>-seeds.csv` (one
//! row per seed).

use super::grid;
use super::slopes::plateau_and_crossover;
use super::{selected, Built, FigureInput};
use crate::compute::PointResult;
use crate::plot::{xy_panel, Marker, Scale, Series, SeriesStyle};
use crate::schema::PlotSpec;
use std::fmt::Write;
use vertexrheo::fit::{fit_power_law, local_slopes, ModuliData, PowerLaw};
use vertexrheo::geometry::StrainMode;

/// The paper's intermediate-frequency exponent of `G''` (SI, system size).
pub const PAPER_EXPONENT: f64 = 0.73;

/// The frequency window of the fixed-decade exponent (`K A0/gamma`).
pub const FIXED_DECADE: (f64, f64) = (1e-3, 1e-2);

/// The mean of `slope` over the frequencies in [`FIXED_DECADE`] (with a
/// relative margin of `1e-9` for grid round-off).
pub fn fixed_decade_exponent(omega: &[f64], slope: &[f64]) -> Option<f64> {
    let (lo, hi) = FIXED_DECADE;
    let v: Vec<f64> = omega
        .iter()
        .zip(slope)
        .filter(|(w, _)| **w >= lo * (1.0 - 1e-9) && **w <= hi * (1.0 + 1e-9))
        .map(|(_, s)| *s)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// One seed's exponent profile and its numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedExponent {
    /// Seed.
    pub seed: u64,
    /// Frequencies (`K A0/gamma`).
    pub omega: Vec<f64>,
    /// `d ln G''/d ln w`.
    pub slope: Vec<f64>,
    /// Plateau slope (`None`: no plateau window).
    pub plateau: Option<f64>,
    /// Crossover frequency (`K A0/gamma`).
    pub crossover: Option<f64>,
    /// Fixed-decade exponent.
    pub fixed: Option<f64>,
}

/// Mean and standard error of the mean (`None` for the error below two
/// values).
pub fn mean_se(v: &[f64]) -> Option<(f64, Option<f64>)> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let se = (v.len() >= 2).then(|| {
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        (var / n).sqrt()
    });
    Some((m, se))
}

/// The numbers of one size.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeRow {
    /// Family.
    pub family: String,
    /// Cells `N`.
    pub cells: usize,
    /// The seeds.
    pub seeds: Vec<SeedExponent>,
    /// Frequencies of the seed-mean exponent.
    pub omega: Vec<f64>,
    /// Seed-mean exponent and its standard error.
    pub mean_slope: Vec<f64>,
    /// Standard error of `mean_slope` (0 for one seed).
    pub slope_se: Vec<f64>,
    /// Mean plateau slope over seeds and its standard error.
    pub plateau: Option<(f64, Option<f64>)>,
    /// Geometric mean of the seeds' `w_c` and the standard error of
    /// `ln w_c`.
    pub crossover: Option<(f64, Option<f64>)>,
    /// Plateau slope and crossover of the seed-mean exponent.
    pub of_mean: Option<(f64, Option<f64>)>,
    /// Mean fixed-decade exponent over seeds and its standard error.
    pub fixed: Option<(f64, Option<f64>)>,
}

/// The seeds of one family: finished shear points with positive moduli.
fn seed_exponents(points: &[&PointResult]) -> (Vec<SeedExponent>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for p in points {
        let data = ModuliData {
            omega: p.omega.clone(),
            storage: p.storage.clone(),
            loss: p.loss.clone(),
        };
        match local_slopes(&data) {
            Ok(s) => {
                let pc = plateau_and_crossover(&s.omega, &s.loss);
                out.push(SeedExponent {
                    seed: p.key.tissue.seed,
                    plateau: pc.map(|x| x.0),
                    crossover: pc.and_then(|x| x.2),
                    fixed: fixed_decade_exponent(&s.omega, &s.loss),
                    omega: s.omega,
                    slope: s.loss,
                });
            }
            Err(e) => notes.push(format!(
                "`{}` seed {}: no local exponent ({e})",
                p.key.tissue.family, p.key.tissue.seed
            )),
        }
    }
    (out, notes)
}

/// The rows of the selected families (study order) and notes.
pub fn size_rows(input: &FigureInput, spec: &PlotSpec) -> (Vec<SizeRow>, Vec<String>) {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    for fam in input
        .study
        .tissues
        .iter()
        .filter(|f| selected(spec, &f.name))
    {
        let pts: Vec<&PointResult> = input
            .points
            .iter()
            .filter(|p| p.key.mode == mode && p.key.tissue.family == fam.name)
            .filter(|p| p.failure.is_none() && !p.omega.is_empty())
            .collect();
        let (seeds, n) = seed_exponents(&pts);
        notes.extend(n);
        if seeds.is_empty() {
            continue;
        }
        let omega = seeds[0].omega.clone();
        let same_grid = seeds.iter().all(|s| s.omega == omega);
        if !same_grid {
            notes.push(format!(
                "`{}`: seeds on different frequency grids, no seed mean",
                fam.name
            ));
            continue;
        }
        let (mut mean_slope, mut slope_se) = (Vec::new(), Vec::new());
        for i in 0..omega.len() {
            let v: Vec<f64> = seeds.iter().map(|s| s.slope[i]).collect();
            let (m, se) = mean_se(&v).expect("seeds exist");
            mean_slope.push(m);
            slope_se.push(se.unwrap_or(0.0));
        }
        let plateaus: Vec<f64> = seeds.iter().filter_map(|s| s.plateau).collect();
        let ln_c: Vec<f64> = seeds
            .iter()
            .filter_map(|s| s.crossover.map(f64::ln))
            .collect();
        let of_mean = plateau_and_crossover(&omega, &mean_slope).map(|(p, _, c)| (p, c));
        let fixed: Vec<f64> = seeds.iter().filter_map(|s| s.fixed).collect();
        rows.push(SizeRow {
            fixed: mean_se(&fixed),
            family: fam.name.clone(),
            cells: crate::size::cells_of(fam) as usize,
            omega,
            mean_slope,
            slope_se,
            plateau: mean_se(&plateaus),
            crossover: mean_se(&ln_c).map(|(m, se)| (m.exp(), se)),
            of_mean,
            seeds,
        });
    }
    (rows, notes)
}

/// The fit `w_c = A N^-z` over the rows with a crossover error.
/// The crossover frequency against N (geometric mean over seeds, error bar
/// its standard error), over the sizes that have one; `None` when none has.
pub fn crossover_series(rows: &[SizeRow], label: &str) -> Option<Series> {
    let with_c: Vec<&SizeRow> = rows.iter().filter(|r| r.crossover.is_some()).collect();
    if with_c.is_empty() {
        return None;
    }
    let wc: Vec<f64> = with_c.iter().map(|r| r.crossover.unwrap().0).collect();
    let err = with_c
        .iter()
        .zip(&wc)
        .map(|(r, w)| w * r.crossover.unwrap().1.unwrap_or(0.0))
        .collect();
    Some(
        Series::new(
            label,
            with_c.iter().map(|r| r.cells as f64).collect(),
            wc,
            SeriesStyle::markers(1, Marker::Square),
        )
        .with_err(err),
    )
}

pub fn crossover_fit(rows: &[SizeRow]) -> Option<PowerLaw> {
    let use_rows: Vec<(f64, f64, f64)> = rows
        .iter()
        .filter_map(|r| {
            let (c, se) = r.crossover?;
            Some((r.cells as f64, c, se?))
        })
        .filter(|(_, _, se)| *se > 0.0)
        .collect();
    let x: Vec<f64> = use_rows.iter().map(|r| r.0).collect();
    let y: Vec<f64> = use_rows.iter().map(|r| r.1).collect();
    let s: Vec<f64> = use_rows.iter().map(|r| r.2).collect();
    fit_power_law(&x, &y, &s).ok()
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}")).unwrap_or_default()
}

fn pm(v: Option<(f64, Option<f64>)>, digits: usize) -> String {
    match v {
        Some((m, Some(se))) => format!("{m:.digits$} ± {se:.digits$}"),
        Some((m, None)) => format!("{m:.digits$} (one value)"),
        None => "none".into(),
    }
}

/// The CSV tables (per size, per seed).
fn tables(rows: &[SizeRow]) -> (String, String) {
    let mut a = String::from("family,cells,seeds,plateau_mean,plateau_se,plateau_seeds,crossover_geomean,ln_crossover_se,crossover_seeds,plateau_of_mean,crossover_of_mean,fixed_decade_mean,fixed_decade_se\n");
    let mut b = String::from("family,cells,seed,plateau,crossover,fixed_decade\n");
    for r in rows {
        let _ = writeln!(
            a,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.family,
            r.cells,
            r.seeds.len(),
            opt(r.plateau.map(|p| p.0)),
            opt(r.plateau.and_then(|p| p.1)),
            r.seeds.iter().filter(|s| s.plateau.is_some()).count(),
            opt(r.crossover.map(|p| p.0)),
            opt(r.crossover.and_then(|p| p.1)),
            r.seeds.iter().filter(|s| s.crossover.is_some()).count(),
            opt(r.of_mean.map(|p| p.0)),
            opt(r.of_mean.and_then(|p| p.1)),
            opt(r.fixed.map(|p| p.0)),
            opt(r.fixed.and_then(|p| p.1)),
        );
        for s in &r.seeds {
            let _ = writeln!(
                b,
                "{},{},{},{},{},{}",
                r.family,
                r.cells,
                s.seed,
                opt(s.plateau),
                opt(s.crossover),
                opt(s.fixed)
            );
        }
    }
    (a, b)
}

/// The figure (module docs).
pub(super) fn figure(
    input: &FigureInput,
    spec: &PlotSpec,
    name: &str,
) -> Result<Option<Built>, String> {
    let (rows, mut notes) = size_rows(input, spec);
    if rows.is_empty() {
        return Ok(None);
    }
    let (per_size, per_seed) = tables(&rows);
    input
        .store
        .write_text(&format!("data/{name}.csv"), &per_size)
        .map_err(|e| e.to_string())?;
    input
        .store
        .write_text(&format!("data/{name}-seeds.csv"), &per_seed)
        .map_err(|e| e.to_string())?;
    let mut curves = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        curves.push(
            Series::new(
                format!("N = {} ({} seeds)", r.cells, r.seeds.len()),
                r.omega.clone(),
                r.mean_slope.clone(),
                SeriesStyle::line_markers(i, Marker::Circle),
            )
            .with_err(r.slope_se.clone()),
        );
        notes.push(format!(
            "N = {} (`{}`, {} seeds): plateau slope {} (mean ± s.e. over the {} seeds with a plateau); crossover w_c = {} (geometric mean and s.e. of ln w_c over the {} seeds with a crossover); of the seed-mean exponent: plateau {}, w_c {}; fixed-decade exponent (w = 1e-3 .. 1e-2) {}",
            r.cells,
            r.family,
            r.seeds.len(),
            pm(r.plateau, 3),
            r.seeds.iter().filter(|s| s.plateau.is_some()).count(),
            match r.crossover {
                Some((c, Some(se))) => format!("{c:.3e} (ln w_c ± {se:.3})"),
                Some((c, None)) => format!("{c:.3e} (one value)"),
                None => "none".into(),
            },
            r.seeds.iter().filter(|s| s.crossover.is_some()).count(),
            r.of_mean.map_or("none".into(), |p| format!("{:.3}", p.0)),
            r.of_mean
                .and_then(|p| p.1)
                .map_or("none".into(), |c| format!("{c:.3e}")),
            pm(r.fixed, 3),
        ));
    }
    let a = xy_panel(
        "(a)",
        "ω [K A0/γ]",
        "d ln G″ / d ln ω",
        Scale::Log,
        Scale::Linear,
        curves,
    );
    let with_plateau: Vec<&SizeRow> = rows.iter().filter(|r| r.plateau.is_some()).collect();
    let n_p: Vec<f64> = with_plateau.iter().map(|r| r.cells as f64).collect();
    let mut bsr = vec![Series::new(
        "plateau slope (mean ± s.e. over seeds)",
        n_p.clone(),
        with_plateau.iter().map(|r| r.plateau.unwrap().0).collect(),
        SeriesStyle::markers(0, Marker::Circle),
    )
    .with_err(
        with_plateau
            .iter()
            .map(|r| r.plateau.unwrap().1.unwrap_or(0.0))
            .collect(),
    )];
    let with_fixed: Vec<&SizeRow> = rows.iter().filter(|r| r.fixed.is_some()).collect();
    if !with_fixed.is_empty() {
        bsr.push(
            Series::new(
                "exponent over w = 1e-3 .. 1e-2 (mean ± s.e.)",
                with_fixed.iter().map(|r| r.cells as f64).collect(),
                with_fixed.iter().map(|r| r.fixed.unwrap().0).collect(),
                SeriesStyle::markers(2, Marker::Triangle),
            )
            .with_err(
                with_fixed
                    .iter()
                    .map(|r| r.fixed.unwrap().1.unwrap_or(0.0))
                    .collect(),
            ),
        );
    }
    if let (Some(lo), Some(hi)) = (
        n_p.iter().cloned().reduce(f64::min),
        n_p.iter().cloned().reduce(f64::max),
    ) {
        bsr.push(Series::new(
            format!("paper, {PAPER_EXPONENT}"),
            vec![lo, hi],
            vec![PAPER_EXPONENT; 2],
            SeriesStyle::reference(0),
        ));
    }
    let b = xy_panel(
        "(b)",
        "N (cells)",
        "plateau slope",
        Scale::Log,
        Scale::Linear,
        bsr,
    );
    let n_c: Vec<f64> = rows
        .iter()
        .filter(|r| r.crossover.is_some())
        .map(|r| r.cells as f64)
        .collect();
    let mut csr: Vec<Series> = crossover_series(&rows, "w_c (geometric mean ± s.e.)")
        .into_iter()
        .collect();
    match crossover_fit(&rows) {
        Some(f) => {
            notes.push(format!(
                "fit w_c = A N^-z over {} sizes (weights 1/s.e.(ln w_c)^2): z = {:.3} ± {:.3}, A = {:.3e}, reduced chi^2 = {:.2}",
                f.points, -f.exponent, f.exponent_stderr, f.prefactor, f.reduced_chi2
            ));
            let lo = n_c.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = n_c.iter().cloned().fold(0.0, f64::max);
            csr.push(Series::new(
                format!("fit, z = {:.2} ± {:.2}", -f.exponent, f.exponent_stderr),
                vec![lo, hi],
                vec![
                    f.prefactor * lo.powf(f.exponent),
                    f.prefactor * hi.powf(f.exponent),
                ],
                SeriesStyle::reference(0),
            ));
        }
        None => {
            notes.push("no fit of w_c ~ N^-z (fewer than two sizes with a crossover error)".into())
        }
    }
    let c = xy_panel(
        "(c)",
        "N (cells)",
        "ω_c [K A0/γ]",
        Scale::Log,
        Scale::Log,
        csr,
    );
    Ok(grid(vec![a, b, c], 3).map(|f| (f, notes)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_standard_error() {
        let (m, se) = mean_se(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((m - 2.5).abs() < 1e-15);
        // sample sd sqrt(5/3), over sqrt 4
        assert!((se.unwrap() - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(mean_se(&[2.0]), Some((2.0, None)));
        assert_eq!(mean_se(&[]), None);
    }

    /// A synthetic loss modulus with a terminal `G'' ~ w` below `w1`, a
    /// power law `w^a` above it up to a decay: `G'' = w / (1 + (w/w1))^(1 - a)`.
    fn synthetic(w1: f64, a: f64, omega: &[f64]) -> Vec<f64> {
        omega
            .iter()
            .map(|w| w / (1.0 + w / w1).powf(1.0 - a) / (1.0 + (w / 100.0).powi(2)))
            .collect()
    }

    #[test]
    fn plateau_and_crossover_of_synthetic_moduli_with_known_answers() {
        // d ln G''/d ln w = 1 - (1 - a) (w/w1)/(1 + w/w1) (below the decay):
        // half-way to 1 where (w/w1)/(1 + w/w1) = 1/2 exactly when the
        // plateau is a, i.e. at w = w1; the plateau (far above w1) is a
        let omega: Vec<f64> = (0..101)
            .map(|i| 10f64.powf(-7.0 + 0.1 * i as f64))
            .collect();
        for w1 in [1e-5, 1e-4, 1e-3] {
            let loss = synthetic(w1, 0.73, &omega);
            let s = local_slopes(&ModuliData {
                omega: omega.clone(),
                storage: vec![1.0; omega.len()],
                loss,
            })
            .unwrap();
            let (p, _, c) = plateau_and_crossover(&s.omega, &s.loss).unwrap();
            // the plateau window sits where the slope is flattest, at
            // w >> w1 but below the decay: within 0.01 of 0.73
            assert!((p - 0.73).abs() < 0.01, "w1 {w1}: plateau {p}");
            // half-way between that plateau and 1: within 10% of w1
            let c = c.unwrap();
            let want = {
                // exact: (w/w1)/(1 + w/w1) = (1 - p)/(2 (1 - 0.73))
                let f = (1.0 - p) / (2.0 * (1.0 - 0.73));
                w1 * f / (1.0 - f)
            };
            assert!(
                (c / want - 1.0).abs() < 0.02,
                "w1 {w1}: crossover {c}, want {want}"
            );
        }
    }

    #[test]
    fn fixed_decade_exponent_of_a_known_profile() {
        // 5 per decade from 1e-4: 1e-3 .. 1e-2 holds six grid points
        let omega: Vec<f64> = (0..16).map(|i| 10f64.powf(-4.0 + 0.2 * i as f64)).collect();
        let slope: Vec<f64> = omega
            .iter()
            .map(|w| if *w < 1e-3 * 0.999 { 1.0 } else { 0.7 })
            .collect();
        assert!((fixed_decade_exponent(&omega, &slope).unwrap() - 0.7).abs() < 1e-15);
        assert_eq!(fixed_decade_exponent(&[1.0, 2.0], &[0.5, 0.5]), None);
    }

    #[test]
    fn the_crossover_fit_recovers_a_known_exponent() {
        let mk = |cells: usize, c: f64| SizeRow {
            family: format!("N{cells}"),
            cells,
            seeds: Vec::new(),
            omega: Vec::new(),
            mean_slope: Vec::new(),
            slope_se: Vec::new(),
            plateau: None,
            crossover: Some((c, Some(0.05))),
            of_mean: None,
            fixed: None,
        };
        let rows: Vec<SizeRow> = [200usize, 800, 3200, 12800]
            .iter()
            .map(|&n| mk(n, 0.5 * (n as f64).powf(-0.9)))
            .collect();
        let f = crossover_fit(&rows).unwrap();
        assert!((f.exponent + 0.9).abs() < 1e-12, "{f:?}");
        // four points, error 0.05 each in ln: se(b) = 0.05/sqrt(sum (u - ubar)^2)
        let u: Vec<f64> = [200f64, 800.0, 3200.0, 12800.0]
            .iter()
            .map(|x| x.ln())
            .collect();
        let ub = u.iter().sum::<f64>() / 4.0;
        let sxx: f64 = u.iter().map(|x| (x - ub).powi(2)).sum();
        assert!((f.exponent_stderr - 0.05 / sxx.sqrt()).abs() < 1e-12);
    }
}
