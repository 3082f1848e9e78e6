//! Local exponents `d ln G'/d ln omega` and `d ln G''/d ln omega`.
//!
//! On the (possibly non-uniform) grid `u_i = ln omega_i`, interior points use
//! the centred three-point difference of second order for unequal spacings,
//! `f'_i = [h-^2 f_{i+1} - h+^2 f_{i-1} + (h+^2 - h-^2) f_i] / (h- h+ (h- + h+))`
//! with `h- = u_i - u_{i-1}`, `h+ = u_{i+1} - u_i` (exact for a power law and
//! for quadratics in `u`); the end points use one-sided two-point differences.
//! Every modulus must be `> 0` (its logarithm is taken): data with a value
//! `<= 0` are an error naming the channel and the frequency, never a `NaN`
//! in the output.

use super::{FitError, ModuliData};
use std::io::Write;

/// Local exponents at each frequency of the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Slopes {
    pub omega: Vec<f64>,
    pub storage: Vec<f64>,
    pub loss: Vec<f64>,
}

fn log_or_nan(v: f64) -> f64 {
    if v > 0.0 {
        v.ln()
    } else {
        f64::NAN
    }
}

/// `d ln f / d ln omega` by finite differences (see module docs).
fn slope(u: &[f64], f: &[f64]) -> Vec<f64> {
    let n = u.len();
    let f: Vec<f64> = f.iter().map(|&v| log_or_nan(v)).collect();
    (0..n)
        .map(|i| {
            if i == 0 {
                (f[1] - f[0]) / (u[1] - u[0])
            } else if i == n - 1 {
                (f[n - 1] - f[n - 2]) / (u[n - 1] - u[n - 2])
            } else {
                let (hm, hp) = (u[i] - u[i - 1], u[i + 1] - u[i]);
                (hm * hm * f[i + 1] - hp * hp * f[i - 1] + (hp * hp - hm * hm) * f[i])
                    / (hm * hp * (hm + hp))
            }
        })
        .collect()
}

/// Local exponents of storage and loss moduli.
pub fn local_slopes(data: &ModuliData) -> Result<Slopes, FitError> {
    if data.len() < 2 {
        return Err(FitError::TooFewFrequencies(data.len()));
    }
    for (channel, values) in [("G' (storage)", &data.storage), ("G'' (loss)", &data.loss)] {
        if let Some(i) = values.iter().position(|v| v.is_nan() || *v <= 0.0) {
            return Err(FitError::NonPositive {
                channel,
                omega: data.omega[i],
                value: values[i],
            });
        }
    }
    let u: Vec<f64> = data.omega.iter().map(|w| w.ln()).collect();
    Ok(Slopes {
        omega: data.omega.clone(),
        storage: slope(&u, &data.storage),
        loss: slope(&u, &data.loss),
    })
}

/// One row of a slopes CSV (header `omega,slope_storage,slope_loss`).
#[derive(serde::Serialize)]
struct SlopeRow {
    omega: f64,
    slope_storage: f64,
    slope_loss: f64,
}

/// Write slopes as CSV with header `omega,slope_storage,slope_loss`.
pub fn write_slopes_csv(s: &Slopes, out: impl Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    for i in 0..s.omega.len() {
        w.serialize(SlopeRow {
            omega: s.omega[i],
            slope_storage: s.storage[i],
            slope_loss: s.loss[i],
        })?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_slopes_are_exact_on_irregular_grid() {
        let omega: Vec<f64> = [1e-3, 2e-3, 1e-2, 0.3, 0.31, 5.0, 100.0].to_vec();
        let d = ModuliData {
            storage: omega.iter().map(|w| 2.0 * w.powf(2.0)).collect(),
            loss: omega.iter().map(|w| 0.5 * w.powf(0.73)).collect(),
            omega,
        };
        let s = local_slopes(&d).unwrap();
        for i in 0..s.omega.len() {
            assert!((s.storage[i] - 2.0).abs() < 1e-12, "{}", s.storage[i]);
            assert!((s.loss[i] - 0.73).abs() < 1e-12, "{}", s.loss[i]);
        }
    }

    #[test]
    fn non_positive_values_are_an_error_not_nan() {
        // regression: a modulus <= 0 gave NaN slopes in the CSV
        let d = ModuliData {
            omega: vec![1.0, 2.0, 3.0],
            storage: vec![1.0, 0.0, 1.0],
            loss: vec![1.0, 2.0, 3.0],
        };
        let e = local_slopes(&d).unwrap_err();
        assert_eq!(
            e,
            FitError::NonPositive {
                channel: "G' (storage)",
                omega: 2.0,
                value: 0.0
            }
        );
        assert!(e.to_string().contains("omega = 2e0"), "{e}");
    }
}
