//! The lowest non-trivial eigenvalues of the Hessian of a large tissue by
//! shift-invert Lanczos (a partial spectrum, where the dense
//! eigendecomposition of [`super::Spectrum`], `O(n^3)`, is too large).
//!
//! # Method
//!
//! The sparse Cholesky factorisation `L L^T = H + s I` (faer, fill-reducing
//! ordering) is computed once, with the shift `s > 0` (`K A0`) set to
//! [`LowestModesOptions::relative_shift`] times the Gershgorin bound of
//! `lambda_max`, so that `H + s I` is positive definite at a minimum (solid
//! or fluid: zero modes become `s`). Lanczos with full (twice repeated)
//! reorthogonalisation runs on `(H + s I)^{-1}` restricted to the
//! complement of the two uniform translations (`H + s I` maps translations
//! to `s` times themselves, so the complement is invariant: the start
//! vector and every new vector are projected onto it). The largest Ritz
//! values `theta_i` of the inverse are the lowest eigenvalues
//! `lambda_i = 1/theta_i - s` of `H`, found in a few times `count` steps.
//!
//! A Ritz pair counts as converged when its residual `beta_m |y_{m,i}|` is
//! at most `tolerance * theta_i`; the relative error of `lambda_i` is then
//! at most about `tolerance (lambda_i + s)/lambda_i` (the eigenvalue error
//! is bounded by the residual). The run stops when the `count` largest
//! Ritz values have converged (or the Krylov space is invariant, e.g. the
//! whole complement of the translations: the Ritz values are then the
//! eigenvalues up to round-off; measured: the lower half of them, which is
//! all that may be asked for, to `1e-8`), or fails with
//! [`RheologyError::LanczosNotConverged`] after `max_steps` steps. The
//! inverse operator is applied to round-off relative to its largest
//! eigenvalue `1/(lambda_1 + s)`, so the relative error of `lambda_i` grows
//! with `lambda_i/lambda_1`: `1e-8` or better for the lowest 20 modes of
//! relaxed disordered tilings (tests/partial_spectrum.rs).
//!
//! Limitations: a single start vector finds one vector per eigenspace in
//! exact arithmetic, so an exactly degenerate eigenvalue (symmetric tilings,
//! e.g. the regular honeycomb; the exact zero modes of a fluid) may be
//! listed fewer times than its multiplicity. Disordered tilings have no
//! degeneracies. A state with an eigenvalue below `-s` (a saddle) has no
//! Cholesky factor and is refused with [`RheologyError::Unstable`] (no
//! estimate of the negative eigenvalue: see [`super::stability`]).
//!
//! Memory: the Lanczos basis, `8 n m` bytes for `m` steps of `n` degrees
//! of freedom (`m` about `2 count + 40`), plus the Cholesky factor.

use super::{remove_translations, RheologyError};
use crate::model::Hessian;
use crate::solvers::shifted::{Factor, ShiftedHessian};
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// Parameters of [`lowest_modes`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LowestModesOptions {
    /// Number of lowest non-trivial eigenvalues wanted (default 50, at
    /// least 1, at most half the `2 Nv - 2` non-trivial modes: the upper
    /// end of a Krylov space that fills the whole space is not reliable in
    /// floating point; the dense spectrum gives more).
    pub count: usize,
    /// Shift `s` of the factorised `H + s I` relative to the Gershgorin
    /// bound of `lambda_max` (default 1e-8, as the zero-mode tolerance of
    /// [`super::SpectrumOptions`]); finite, `> 0`.
    pub relative_shift: f64,
    /// Relative residual of a converged Ritz value of `(H + s I)^{-1}`
    /// (default 1e-10); finite, `> 0`, `< 1`.
    pub tolerance: f64,
    /// Largest number of Lanczos steps (default 0: `3 count + 100`, at most
    /// `2 Nv - 2`).
    pub max_steps: usize,
    /// Seed of the random start vector (default 1).
    pub seed: u64,
}

impl Default for LowestModesOptions {
    fn default() -> Self {
        LowestModesOptions {
            count: 50,
            relative_shift: 1e-8,
            tolerance: 1e-10,
            max_steps: 0,
            seed: 1,
        }
    }
}

/// The lowest non-trivial eigenvalues of a Hessian.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowestModes {
    /// The `count` lowest eigenvalues, ascending, translations excluded
    /// (`K A0`; relaxation rates `lambda/gamma` with substrate friction).
    pub eigenvalues: Vec<f64>,
    /// Each one's relative residual `beta_m |y_{m,i}| / theta_i` of the
    /// inverse operator (module docs).
    pub residuals: Vec<f64>,
    /// The shift `s` used (`K A0`).
    pub shift: f64,
    /// Gershgorin bound of the largest eigenvalue (`K A0`).
    pub lambda_max_bound: f64,
    /// Lanczos steps done.
    pub steps: usize,
    /// Degrees of freedom (`2 Nv`).
    pub dofs: usize,
}

/// Gershgorin bound of the largest absolute eigenvalue of `h`
/// ([`Hessian::gershgorin_bound`]).
pub fn gershgorin_bound(h: &Hessian) -> f64 {
    h.gershgorin_bound()
}

/// Sparse Cholesky factor of `H + s I` ([`ShiftedHessian`]).
fn factor(h: &Hessian, s: f64) -> Result<Factor, RheologyError> {
    ShiftedHessian::new(h)
        .map_err(|e| RheologyError::Factorisation(e.to_string()))?
        .factor(h, s)
        .ok_or(RheologyError::Unstable {
            lambda_min: -s,
            tolerance: s,
        })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Check the options against `n` degrees of freedom; the step limit.
fn checked_steps(opts: &LowestModesOptions, n: usize) -> Result<usize, RheologyError> {
    if n < 4 {
        return Err(RheologyError::BadParameter(
            "need at least two vertices".into(),
        ));
    }
    let r = n - 2;
    let most = (r / 2).max(1);
    if opts.count == 0 || opts.count > most {
        return Err(RheologyError::BadParameter(format!(
            "lowest-mode count {} must be in 1..={most} (half the {r} non-trivial modes of {n} degrees of freedom; use the dense spectrum for more)",
            opts.count
        )));
    }
    if !(opts.relative_shift.is_finite() && opts.relative_shift > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "relative shift {} must be finite and > 0",
            opts.relative_shift
        )));
    }
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0 && opts.tolerance < 1.0) {
        return Err(RheologyError::BadParameter(format!(
            "Lanczos tolerance {} must be in (0, 1)",
            opts.tolerance
        )));
    }
    let steps = if opts.max_steps == 0 {
        3 * opts.count + 100
    } else {
        opts.max_steps
    };
    if steps < opts.count {
        return Err(RheologyError::BadParameter(format!(
            "max_steps {steps} must be at least the count {}",
            opts.count
        )));
    }
    Ok(steps.min(r))
}

/// The symmetric tridiagonal matrix of a Lanczos run (diagonal `alpha`,
/// off-diagonal `beta`, `beta.len() >= alpha.len() - 1`).
pub(crate) fn tridiagonal(alpha: &[f64], beta: &[f64]) -> faer::Mat<f64> {
    let m = alpha.len();
    let mut t = faer::Mat::<f64>::zeros(m, m);
    for i in 0..m {
        t[(i, i)] = alpha[i];
        if i + 1 < m {
            t[(i + 1, i)] = beta[i];
            t[(i, i + 1)] = beta[i];
        }
    }
    t
}

/// Ritz values (descending) of the tridiagonal `(alpha, beta)` with the
/// last components of their eigenvectors.
fn ritz(alpha: &[f64], beta: &[f64]) -> Result<Vec<(f64, f64)>, RheologyError> {
    let m = alpha.len();
    let evd = tridiagonal(alpha, beta)
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| RheologyError::Eigen(format!("{e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let mut out: Vec<(f64, f64)> = (0..m).map(|i| (s[i], u[(m - 1, i)])).collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    Ok(out)
}

/// The lowest `opts.count` non-trivial eigenvalues of `h` (module docs).
pub fn lowest_modes(h: &Hessian, opts: &LowestModesOptions) -> Result<LowestModes, RheologyError> {
    let n = h.n;
    let max_steps = checked_steps(opts, n)?;
    let bound = gershgorin_bound(h);
    if !(bound.is_finite() && bound > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "the Hessian has no finite non-zero entries (Gershgorin bound {bound})"
        )));
    }
    let s = opts.relative_shift * bound;
    let llt = factor(h, s)?;
    let apply = |v: &[f64]| -> Vec<f64> {
        let mut w = llt.solve(v);
        remove_translations(&mut w);
        w
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed);
    let mut q: Vec<f64> = (0..n).map(|_| rng.gen::<f64>() - 0.5).collect();
    remove_translations(&mut q);
    let q0 = dot(&q, &q).sqrt();
    q.iter_mut().for_each(|x| *x /= q0);
    let mut basis = vec![q];
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let k = opts.count;
    let check_every = 10;
    for step in 0..max_steps {
        let mut w = apply(&basis[step]);
        let w0 = dot(&w, &w).sqrt();
        let a = dot(&w, &basis[step]);
        alpha.push(a);
        for _ in 0..2 {
            for b in &basis {
                let d = dot(&w, b);
                w.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let bn = dot(&w, &w).sqrt();
        let m = alpha.len();
        // an invariant subspace ends the recurrence: the whole complement of
        // the translations spanned (the Ritz values are then the
        // eigenvalues), or a new vector that is round-off of the old ones
        let exhausted = m == n - 2 || bn <= 1e-12 * w0;
        if exhausted && m < k {
            // an invariant subspace smaller than the count (degenerate
            // eigenvalues, module docs)
            return Err(RheologyError::LanczosNotConverged {
                converged: 0,
                wanted: k,
                steps: m,
                tolerance: opts.tolerance,
            });
        }
        if m >= k && (m % check_every == 0 || m == max_steps || exhausted) {
            let r = ritz(&alpha, &beta)?;
            let res: Vec<f64> = r
                .iter()
                .take(k)
                .map(|&(theta, last)| (bn * last).abs() / theta.abs().max(f64::MIN_POSITIVE))
                .collect();
            // in an invariant subspace the Ritz values are eigenvalues: the
            // residuals are round-off
            let converged = if exhausted {
                k
            } else {
                res.iter().filter(|&&x| x <= opts.tolerance).count()
            };
            if converged == k {
                let mut pairs: Vec<(f64, f64)> = r
                    .iter()
                    .take(k)
                    .zip(&res)
                    .map(|(&(theta, _), &e)| (1.0 / theta - s, e))
                    .collect();
                pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
                return Ok(LowestModes {
                    eigenvalues: pairs.iter().map(|p| p.0).collect(),
                    residuals: pairs.iter().map(|p| p.1).collect(),
                    shift: s,
                    lambda_max_bound: bound,
                    steps: m,
                    dofs: n,
                });
            }
            if m == max_steps || exhausted {
                return Err(RheologyError::LanczosNotConverged {
                    converged,
                    wanted: k,
                    steps: m,
                    tolerance: opts.tolerance,
                });
            }
        }
        if m == max_steps {
            break;
        }
        beta.push(bn);
        w.iter_mut().for_each(|x| *x /= bn);
        basis.push(w);
    }
    Err(RheologyError::LanczosNotConverged {
        converged: 0,
        wanted: k,
        steps: alpha.len(),
        tolerance: opts.tolerance,
    })
}
