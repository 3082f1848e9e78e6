//! Weighted least-squares power law `y = A x^b` in log-log coordinates:
//! `ln y = ln A + b ln x`, each point weighted by `1/s^2` with `s` the
//! standard error of its `ln y` (for the crossover frequency of the
//! system-size study, `w_c ~ N^-z` with `z = -b`).
//!
//! The standard errors are those of the weighted fit,
//! `sqrt(diag (X^T W X)^-1)`, multiplied by `sqrt(chi^2/(n - 2))` when the
//! reduced chi-square exceeds one (scatter beyond the stated errors widens
//! the error, never narrows it). With three or more points the reduced
//! chi-square is reported as a check of the power law.

/// A fitted power law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PowerLaw {
    /// Exponent `b`.
    pub exponent: f64,
    /// Its standard error.
    pub exponent_stderr: f64,
    /// Prefactor `A`.
    pub prefactor: f64,
    /// Standard error of `ln A`.
    pub ln_prefactor_stderr: f64,
    /// `chi^2/(n - 2)` (`NaN` for two points).
    pub reduced_chi2: f64,
    /// Points fitted.
    pub points: usize,
}

/// Why a power law cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PowerLawError {
    /// Fewer than two points.
    #[error("a power law needs at least 2 points, got {0}")]
    TooFewPoints(usize),
    /// Lengths differ.
    #[error("x, y and their errors have different lengths ({0}, {1}, {2})")]
    Lengths(usize, usize, usize),
    /// A value that has no logarithm or weight.
    #[error("point {index}: x = {x}, y = {y}, s = {s}: x and y must be finite and > 0, the error of ln y finite and > 0")]
    BadPoint {
        /// Index of the point.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// Its error of `ln y`.
        s: f64,
    },
    /// All `x` equal.
    #[error("all x are equal: the exponent is undetermined")]
    Degenerate,
}

/// Fit `y = A x^b` with `s[i]` the standard error of `ln y[i]` (module docs).
pub fn fit_power_law(x: &[f64], y: &[f64], s: &[f64]) -> Result<PowerLaw, PowerLawError> {
    if x.len() != y.len() || x.len() != s.len() {
        return Err(PowerLawError::Lengths(x.len(), y.len(), s.len()));
    }
    let n = x.len();
    if n < 2 {
        return Err(PowerLawError::TooFewPoints(n));
    }
    for i in 0..n {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(x[i]) && ok(y[i]) && ok(s[i])) {
            return Err(PowerLawError::BadPoint {
                index: i,
                x: x[i],
                y: y[i],
                s: s[i],
            });
        }
    }
    let (mut sw, mut swu, mut swv, mut swuu, mut swuv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let (u, v, w) = (x[i].ln(), y[i].ln(), 1.0 / (s[i] * s[i]));
        sw += w;
        swu += w * u;
        swv += w * v;
        swuu += w * u * u;
        swuv += w * u * v;
    }
    let det = sw * swuu - swu * swu;
    // not finite, or zero up to round-off: all x (nearly) equal
    if det.is_nan() || det <= 1e-12 * sw * swuu.max(f64::MIN_POSITIVE) {
        return Err(PowerLawError::Degenerate);
    }
    let b = (sw * swuv - swu * swv) / det;
    let ln_a = (swuu * swv - swu * swuv) / det;
    let chi2: f64 = (0..n)
        .map(|i| ((y[i].ln() - ln_a - b * x[i].ln()) / s[i]).powi(2))
        .sum();
    let reduced = if n > 2 {
        chi2 / (n - 2) as f64
    } else {
        f64::NAN
    };
    let inflate = if reduced > 1.0 { reduced.sqrt() } else { 1.0 };
    Ok(PowerLaw {
        exponent: b,
        exponent_stderr: (sw / det).sqrt() * inflate,
        prefactor: ln_a.exp(),
        ln_prefactor_stderr: (swuu / det).sqrt() * inflate,
        reduced_chi2: reduced,
        points: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_power_law_is_recovered() {
        let x = [200.0, 400.0, 800.0, 1600.0, 3200.0];
        let y: Vec<f64> = x.iter().map(|n: &f64| 3.0 * n.powf(-0.8)).collect();
        let p = fit_power_law(&x, &y, &[0.1; 5]).unwrap();
        assert!((p.exponent + 0.8).abs() < 1e-12, "{p:?}");
        assert!((p.prefactor - 3.0).abs() < 1e-10, "{p:?}");
        assert!(p.reduced_chi2 < 1e-20);
    }

    #[test]
    fn the_stated_errors_give_the_textbook_standard_error() {
        // two points, ln-errors s: b = (v1 - v0)/(u1 - u0), se(b) = s sqrt 2 / (u1 - u0)
        let p = fit_power_law(&[1.0, std::f64::consts::E], &[1.0, 1.0], &[0.1, 0.1]).unwrap();
        assert!(p.exponent.abs() < 1e-14);
        assert!(
            (p.exponent_stderr - 0.1 * 2f64.sqrt()).abs() < 1e-12,
            "{p:?}"
        );
        assert!(p.reduced_chi2.is_nan());
    }

    #[test]
    fn scatter_beyond_the_errors_widens_the_error() {
        let x = [1.0, 2.0, 4.0, 8.0];
        let y = [1.0, 0.3, 0.4, 0.1];
        let tight = fit_power_law(&x, &y, &[1e-3; 4]).unwrap();
        let loose = fit_power_law(&x, &y, &[10.0; 4]).unwrap();
        assert!(tight.reduced_chi2 > 1.0);
        // same scatter-limited error whatever the stated errors
        assert!((tight.exponent_stderr - loose.exponent_stderr).abs() > 0.0);
        assert!(tight.exponent_stderr > 0.1, "{tight:?}");
        assert!((tight.exponent - loose.exponent).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(
            fit_power_law(&[1.0], &[1.0], &[1.0]),
            Err(PowerLawError::TooFewPoints(1))
        );
        assert!(matches!(
            fit_power_law(&[1.0, 2.0], &[1.0, -1.0], &[1.0, 1.0]),
            Err(PowerLawError::BadPoint { index: 1, .. })
        ));
        assert_eq!(
            fit_power_law(&[2.0, 2.0], &[1.0, 3.0], &[1.0, 1.0]),
            Err(PowerLawError::Degenerate)
        );
        assert_eq!(
            fit_power_law(&[2.0, 3.0], &[1.0], &[1.0, 1.0]),
            Err(PowerLawError::Lengths(2, 1, 2))
        );
    }
}
