//! The slow modes against system size: does the number of slow modes
//! explain the crossover of `G''`? Reads the slow-modes figure points
//! ([`crate::figure_points::SlowModes`]) of every tissue of the selected
//! families (one family per size) and, for the crossover frequency, the
//! same families' moduli points ([`super::system_size`]).
//!
//! - (a) the cumulative number of non-trivial modes per cell,
//!   `N(lambda)/N`, against the relaxation rate `lambda/gamma`, mean over
//!   seeds: exact below the largest of the lowest eigenvalues found by
//!   shift-invert Lanczos (the count of those at or below `lambda`), the
//!   dense count (up to `DENSE_MAX_DOFS`) or the kernel polynomial estimate
//!   above it, where it is resolved (`lambda >= ` [`KPM_RESOLVED`]; the
//!   curve has a gap between the two otherwise);
//! - (b) against `N`: the lowest relaxation rate `lambda_1/gamma`
//!   (geometric mean and standard error of `ln` over seeds) beside the
//!   crossover frequency `w_c`, with the fit `lambda_1 ~ N^-z1`.
//!
//! The notes give, per size, the lowest rates and the number of modes with
//! rate below `w_c` (mean over seeds): if the crossover is the slowest
//! modes' terminal regime, that number stays of order one at every `N`.
//! Data: `data/<stem>.csv` (per family and grid point).

use super::system_size::{crossover_series, mean_se, size_rows};
use super::{figure_points_of, grid, Built, FigureInput};
use crate::figure_points::{FigureData, SlowModes};
use crate::plot::{xy_panel, Marker, Scale, Series, SeriesStyle};
use crate::schema::PlotSpec;
use std::fmt::Write;
use vertexrheo::fit::fit_power_law;

/// Smallest `lambda` (`K A0`) at which the kernel polynomial count of a
/// slow-modes figure point (2000 moments) is drawn. Measured on a relaxed
/// 12800-cell tiling at p0 = 3.71 (expansion interval `[0, 27.4]`,
/// `vertexrheo spectrum --kpm --moments 2000|8000 --vectors 4`): the
/// count per cell and per `lambda` is within 10% of its value at `1e-2`
/// (4.4, and of the Lanczos-exact count below) from `3e-3` up, but biased
/// up below it by the kernel's resolution at the spectral edge (70 modes
/// counted at `lambda = 1.3e-4` with 2000 moments, 18 with 8000, where
/// there are 4 to 8).
pub const KPM_RESOLVED: f64 = 3e-3;

/// The exact-below, estimate-above count of one tissue on its grid
/// (`None` where neither is available: above the Lanczos modes and below
/// [`KPM_RESOLVED`] for a kernel polynomial count).
pub fn combined_count(m: &SlowModes) -> Vec<Option<f64>> {
    let top = m.lowest.last().copied().unwrap_or(f64::NEG_INFINITY);
    m.lambda
        .iter()
        .zip(&m.count)
        .map(|(&l, &c)| {
            if l <= top {
                Some(m.lowest.iter().filter(|&&x| x <= l).count() as f64)
            } else if m.counted_by == "kpm" && l < KPM_RESOLVED {
                None
            } else {
                Some(c)
            }
        })
        .collect()
}

/// The figure (module docs).
pub(super) fn figure(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let (pts, mut notes) = figure_points_of(input, stem);
    let (rows, _) = size_rows(input, spec);
    let mut by_family: Vec<(&crate::schema::TissueFamily, Vec<&SlowModes>)> = Vec::new();
    for (fam, _, d) in pts {
        let FigureData::SlowModes(m) = d else {
            continue;
        };
        match by_family.iter_mut().find(|(f, _)| f.name == fam.name) {
            Some((_, v)) => v.push(m),
            None => by_family.push((fam, vec![m])),
        }
    }
    if by_family.is_empty() {
        return Ok((!notes.is_empty()).then(|| {
            (
                crate::plot::Figure::single(crate::plot::Panel::new("", "", "")),
                notes,
            )
        }));
    }
    let mut csv = String::from("family,cells,lambda,count_per_cell,count_se_per_cell,counted_by\n");
    let mut curves = Vec::new();
    let (mut nn, mut l1, mut l1_se) = (Vec::new(), Vec::new(), Vec::new());
    for (i, (fam, ms)) in by_family.iter().enumerate() {
        let gamma = fam.friction.unwrap_or(1.0);
        let cells = ms[0].cells as f64;
        let lambda = ms[0].lambda.clone();
        if ms.iter().any(|m| m.lambda != lambda) {
            notes.push(format!(
                "`{}`: members on different grids, skipped",
                fam.name
            ));
            continue;
        }
        let counts: Vec<Vec<Option<f64>>> = ms.iter().map(|m| combined_count(m)).collect();
        let (mut x, mut y) = (Vec::new(), Vec::new());
        let mut runs = Vec::new();
        for (j, &l) in lambda.iter().enumerate() {
            let Some(v) = counts
                .iter()
                .map(|c| c[j].map(|x| x / cells))
                .collect::<Option<Vec<f64>>>()
            else {
                // a gap: close the drawn run
                if !x.is_empty() {
                    runs.push((std::mem::take(&mut x), std::mem::take(&mut y)));
                }
                continue;
            };
            let (m, se) = mean_se(&v).expect("members exist");
            let _ = writeln!(
                csv,
                "{},{},{l:.6e},{m:.6e},{:.6e},{}",
                fam.name,
                ms[0].cells,
                se.unwrap_or(0.0),
                ms[0].counted_by
            );
            if m > 0.0 {
                x.push(l / gamma);
                y.push(m);
            }
        }
        if !x.is_empty() {
            runs.push((x, y));
        }
        let label = format!(
            "N = {} ({} seeds, {})",
            ms[0].cells,
            ms.len(),
            ms[0].counted_by
        );
        for (r, (x, y)) in runs.into_iter().enumerate() {
            // one legend entry per size
            let l = if r == 0 { label.clone() } else { String::new() };
            curves.push(Series::new(l, x, y, SeriesStyle::line(i)));
        }
        let lows: Vec<f64> = ms
            .iter()
            .filter_map(|m| m.lowest.first().copied())
            .filter(|l| *l > 0.0)
            .map(|l| (l / gamma).ln())
            .collect();
        let row = rows.iter().find(|r| r.family == fam.name);
        let wc = row.and_then(|r| r.crossover).map(|c| c.0);
        let below = wc.map(|w| {
            ms.iter()
                .map(|m| m.lowest.iter().filter(|&&l| l / gamma <= w).count() as f64)
                .sum::<f64>()
                / ms.len() as f64
        });
        let top = ms
            .iter()
            .map(|m| m.lowest.last().copied().unwrap_or(0.0) / gamma)
            .fold(f64::INFINITY, f64::min);
        if let Some((m, se)) = mean_se(&lows) {
            notes.push(format!(
                "N = {} (`{}`, {} seeds): lowest relaxation rate lambda_1/gamma = {:.3e}{} (geometric mean); second {:.3e}; modes with rate below w_c = {}: {}",
                ms[0].cells,
                fam.name,
                ms.len(),
                m.exp(),
                se.map_or(String::new(), |s| format!(" (ln ± {s:.3})")),
                ms.iter().filter_map(|m| m.lowest.get(1)).map(|l| l / gamma).sum::<f64>() / ms.len() as f64,
                wc.map_or("none".into(), |w| format!("{w:.3e}")),
                match below {
                    Some(b) if wc.is_some_and(|w| w <= top) => format!("{b:.2} (mean over seeds)"),
                    Some(_) => format!("more than the {} lowest modes computed", ms[0].lowest.len()),
                    None => "no crossover".into(),
                }
            ));
            nn.push(cells);
            l1.push(m.exp());
            l1_se.push(se.unwrap_or(0.0));
        }
    }
    input
        .store
        .write_text(&format!("data/{stem}.csv"), &csv)
        .map_err(|e| e.to_string())?;
    let a = xy_panel(
        "(a)",
        "λ/γ [K A0/γ]",
        "modes per cell below λ",
        Scale::Log,
        Scale::Log,
        curves,
    );
    let mut b_series = vec![Series::new(
        "λ1/γ, lowest mode (geometric mean ± s.e.)",
        nn.clone(),
        l1.clone(),
        SeriesStyle::markers(0, Marker::Circle),
    )
    .with_err(l1.iter().zip(&l1_se).map(|(l, s)| l * s).collect())];
    b_series.extend(crossover_series(
        &rows,
        "ω_c, crossover of G″ (geometric mean ± s.e.)",
    ));
    let errs: Vec<f64> = l1_se.iter().map(|s| s.max(1e-3)).collect();
    if let Ok(f) = fit_power_law(&nn, &l1, &errs) {
        notes.push(format!(
            "fit lambda_1/gamma = A N^-z1 over {} sizes: z1 = {:.3} ± {:.3}, A = {:.3e}, reduced chi^2 = {:.2}",
            f.points, -f.exponent, f.exponent_stderr, f.prefactor, f.reduced_chi2
        ));
        let lo = nn.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = nn.iter().cloned().fold(0.0, f64::max);
        b_series.push(Series::new(
            format!("fit λ1 ~ N^-{:.2}", -f.exponent),
            vec![lo, hi],
            vec![
                f.prefactor * lo.powf(f.exponent),
                f.prefactor * hi.powf(f.exponent),
            ],
            SeriesStyle::reference(0),
        ));
    }
    let b = xy_panel(
        "(b)",
        "N (cells)",
        "rate [K A0/γ]",
        Scale::Log,
        Scale::Log,
        b_series,
    );
    Ok(grid(vec![a, b], 2).map(|f| (f, notes)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_count_is_exact_below_the_lanczos_modes_and_estimated_above() {
        let m = SlowModes {
            cells: 10,
            dofs: 44,
            lowest: vec![0.01, 0.02, 0.05],
            residuals: vec![0.0; 3],
            lambda: vec![0.005, 0.015, 0.05, 0.1],
            count: vec![0.3, 0.9, 2.5, 7.0],
            count_stderr: vec![0.0; 4],
            counted_by: "kpm".into(),
            seconds: 0.0,
        };
        // exact below 0.05; above it the estimate, not drawn below KPM_RESOLVED
        assert_eq!(
            combined_count(&m),
            vec![Some(0.0), Some(1.0), Some(3.0), Some(7.0)]
        );
        let m2 = SlowModes {
            lowest: vec![1e-4, 2e-4],
            lambda: vec![1e-4, 1e-3, 1e-2],
            count: vec![0.5, 9.0, 40.0],
            count_stderr: vec![0.0; 3],
            ..m.clone()
        };
        assert_eq!(combined_count(&m2), vec![Some(1.0), None, Some(40.0)]);
        let dense = SlowModes {
            counted_by: "dense".into(),
            ..m2
        };
        assert_eq!(
            combined_count(&dense),
            vec![Some(1.0), Some(9.0), Some(40.0)]
        );
    }
}
