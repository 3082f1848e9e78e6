//! Is a force-free state a minimum? The linear response of a saddle point
//! (a Hessian eigenvalue `< 0`, e.g. the regular honeycomb above `p_c`) is
//! not that of a tissue: its "moduli" grow without bound in time and `G'`
//! can be negative. [`require_stable`] refuses such states, for every
//! linear back end:
//!
//! * dense ([`LinearMethod::Dense`], and `Auto` up to [`DENSE_MAX_DOFS`](super::DENSE_MAX_DOFS)):
//!   the eigendecomposition of [`Spectrum`], whose phase classification the
//!   studies use ([`Phase::Unstable`]: an eigenvalue below
//!   `-zero_tolerance lambda_max`);
//! * sparse and Krylov (`O(nnz of the factor)`, no eigendecomposition): a
//!   sparse Cholesky factorisation of `H + s I` with the shift
//!   `s = zero_tolerance * g`, where `g >= lambda_max` is the Gershgorin
//!   bound (largest absolute row sum). It exists if and only if every
//!   eigenvalue exceeds `-s`, so it decides stability with the dense
//!   criterion up to the bound (translations and zero modes are shifted to
//!   `+s` and pass). When it fails, `lanczos_steps` steps of Lanczos with
//!   full reorthogonalisation from a fixed start vector give the lowest Ritz
//!   value, an upper bound of (and in practice equal to) the most negative
//!   eigenvalue that the error reports.
//!
//! Default relative tolerance `1e-8`, as [`SpectrumOptions`].

use super::backend::LinearMethod;
use super::spectrum::{Phase, Spectrum, SpectrumOptions};
use super::{remove_translations, RheologyError};
use crate::model::{Hessian, SecondDerivatives};
use crate::solvers::shifted::ShiftedHessian;
use serde::{Deserialize, Serialize};

/// Options of the stability check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StabilityOptions {
    /// Relative tolerance: eigenvalues below `-zero_tolerance lambda_max`
    /// are negative (default 1e-8, as [`SpectrumOptions::zero_tolerance`]).
    pub zero_tolerance: f64,
    /// Lanczos steps of the eigenvalue estimate of the sparse check
    /// (default 300).
    pub lanczos_steps: usize,
}

impl Default for StabilityOptions {
    fn default() -> Self {
        StabilityOptions {
            zero_tolerance: SpectrumOptions::default().zero_tolerance,
            lanczos_steps: 300,
        }
    }
}

/// How stability was decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StabilityMethod {
    /// Dense eigendecomposition.
    Dense,
    /// Sparse Cholesky of the shifted Hessian.
    Cholesky,
}

/// Result of the stability check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// How it was decided.
    pub method: StabilityMethod,
    /// No eigenvalue below `-tolerance`.
    pub stable: bool,
    /// Dense: the smallest non-translation eigenvalue; Cholesky: `None`
    /// when stable, else the Lanczos estimate of the lowest eigenvalue
    /// (`K A0`).
    pub lambda_min: Option<f64>,
    /// Absolute tolerance (`K A0`).
    pub tolerance: f64,
}

/// Decide stability with the method matching the linear back end `method`
/// (dense for [`LinearMethod::Dense`] and for `Auto` up to
/// [`DENSE_MAX_DOFS`](super::DENSE_MAX_DOFS), sparse Cholesky otherwise).
pub fn stability(
    sd: &SecondDerivatives,
    method: LinearMethod,
    opts: &StabilityOptions,
) -> Result<Stability, RheologyError> {
    let tol = opts.zero_tolerance;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "stability tolerance {tol} must be finite and > 0"
        )));
    }
    // the dense check where the dense spectrum is affordable (Auto), or asked
    let dense = match method {
        LinearMethod::Auto => sd.hessian.n <= super::DENSE_MAX_DOFS,
        m => m == LinearMethod::Dense,
    };
    if dense {
        let s = Spectrum::from_second_derivatives(
            sd,
            &SpectrumOptions {
                zero_tolerance: tol,
                ..SpectrumOptions::default()
            },
        )?;
        return Ok(Stability {
            method: StabilityMethod::Dense,
            stable: s.phase != Phase::Unstable,
            lambda_min: s.modes.first().map(|m| m.lambda),
            tolerance: s.zero_mode_tolerance,
        });
    }
    sparse_stability(&sd.hessian, tol, opts.lanczos_steps)
}

/// `Err(RheologyError::Unstable)` for a saddle point, else the check.
pub fn require_stable(
    sd: &SecondDerivatives,
    method: LinearMethod,
    opts: &StabilityOptions,
) -> Result<Stability, RheologyError> {
    let s = stability(sd, method, opts)?;
    if s.stable {
        Ok(s)
    } else {
        Err(RheologyError::Unstable {
            lambda_min: s.lambda_min.unwrap_or(-s.tolerance),
            tolerance: s.tolerance,
        })
    }
}

fn sparse_stability(h: &Hessian, tol: f64, steps: usize) -> Result<Stability, RheologyError> {
    let shift = tol * h.gershgorin_bound();
    let positive = ShiftedHessian::new(h)
        .map_err(|e| RheologyError::Factorisation(e.to_string()))?
        .factor(h, shift)
        .is_some();
    Ok(Stability {
        method: StabilityMethod::Cholesky,
        stable: positive,
        lambda_min: if positive {
            None
        } else {
            Some(lanczos_lowest(h, steps)?)
        },
        tolerance: shift,
    })
}

/// Lowest Ritz value of `steps` Lanczos steps (full reorthogonalisation)
/// on the complement of the translations, from a fixed start vector.
fn lanczos_lowest(h: &Hessian, steps: usize) -> Result<f64, RheologyError> {
    let n = h.n;
    let k_max = steps.clamp(1, n.saturating_sub(2).max(1));
    let mut q: Vec<f64> = (0..n)
        .map(|i| ((i as f64 + 1.0) * 0.754_877_666).fract() - 0.5)
        .collect();
    remove_translations(&mut q);
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let q0 = norm(&q);
    q.iter_mut().for_each(|x| *x /= q0);
    let mut basis: Vec<Vec<f64>> = vec![q];
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    for k in 0..k_max {
        let mut w = h.mul_vec(&basis[k]);
        remove_translations(&mut w);
        let a: f64 = w.iter().zip(&basis[k]).map(|(x, y)| x * y).sum();
        alpha.push(a);
        for _ in 0..2 {
            for b in &basis {
                let d: f64 = w.iter().zip(b).map(|(x, y)| x * y).sum();
                w.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let bn = norm(&w);
        if k + 1 == k_max || bn <= 1e-12 * a.abs().max(1e-300) {
            break;
        }
        beta.push(bn);
        w.iter_mut().for_each(|x| *x /= bn);
        basis.push(w);
    }
    let ev = super::lowest_modes::tridiagonal(&alpha, &beta)
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|e| RheologyError::Eigen(format!("{e:?}")))?;
    Ok(ev[0])
}
