//! Krylov path of the exact linear response: one Lanczos recurrence on the
//! Hessian serves every frequency (shift invariance of Krylov spaces).
//!
//! # Method
//!
//! The response is `G = A + p dsigma/dr . (H + z I)^{-1} Xi` with
//! `z = gamma zeta` and `p` of a [`super::shift::Shift`] (`z = i omega
//! gamma`, `p = 1` in continuous time). The path needs substrate friction
//! alone (`D = gamma I`, so that every shifted system has the same Krylov
//! space); with internal dissipation it is refused and
//! [`super::LinearMethod::Auto`] takes the sparse path. Lanczos on `H`
//! started from `b = P Xi` (`P` removes uniform translations, exact because
//! `H` annihilates them) gives `H V_k = V_k T_k + beta_k v_{k+1} e_k^T`
//! with the *same* real tridiagonal `T_k` for every shift. The Galerkin
//! approximation in the Krylov space,
//! `x_k(z) = |b| V_k (T_k + z I)^{-1} e_1`, is the CG/COCG iterate of the
//! shifted system `(H + z I) x = b`; for `dsigma/dr = -Xi/(c V)` (force
//! balance) `dsigma . x_k` is the Gauss-quadrature estimate
//! `-(|b|^2/(c V)) e_1^T (T_k + z)^{-1} e_1` of the quadratic form, whose
//! error `r_k^T (H + z)^{-1} r_k` is quadratic in the residual.
//!
//! Per shift the estimate is updated in `O(1)` per iteration from the
//! `L D L^T` factorisation of `T_k + z` (which extends row by row):
//! with `d_1 = alpha_1 + z`, `l_j = beta_j / d_j`,
//! `d_{j+1} = alpha_{j+1} + z - l_j beta_j`, `w_1 = 1`,
//! `w_{j+1} = -l_j w_j`, `s_1 = c_1`, `s_{j+1} = c_{j+1} - l_j s_j`
//! (`c_j = dsigma . v_j`), the increment of `dsigma . x` at iteration `j`
//! is `t_j = |b| s_j w_j / d_j`. The pivots cannot vanish for
//! `Im z != 0` (every `T_j + z` is then non-singular); a non-finite or
//! zero pivot is reported as an error. The cost is one sparse
//! matrix-vector product and a few vector operations per iteration plus
//! `O(shifts)` scalar work, with `O(n)` memory (no basis is stored).
//!
//! Without reorthogonalisation, finite-precision Lanczos loses global
//! orthogonality once Ritz values converge; for such quadratic forms this
//! only delays convergence (Greenbaum; Strakos & Tichy), it does not bias
//! the converged estimate. A second local orthogonalisation pass against
//! the current Lanczos vector is done every iteration (cheap). Uniform
//! translations are projected out of every new vector, so round-off cannot
//! excite these exact zero modes; the non-trivial zero modes of a fluid are
//! orthogonal to `Xi` to round-off and contribute `~eps^2 / |z|` at most.
//!
//! # Accuracy criterion
//!
//! Shift `z` is converged once, for `window` consecutive iterations, the
//! increment of the estimate `G_j = A + p S_j` (`S_j = dsigma . x_j`)
//! satisfies `|p t_j| <= max(tolerance |G_j|, ROUNDOFF_FLOOR |G_j - A|)`
//! (units `K A0`; defaults `tolerance = 1e-12`, `window = 8`,
//! [`ROUNDOFF_FLOOR`] `= 1e-16`). Convergence is geometric, so the
//! neglected tail is a few times the last increment; the window guards
//! against short plateaus. The criterion is thus relative to `|G*|`, except
//! where `|G*| < 1e-4 |G* - A|` (a fluid at low frequency, where `G -> 0`
//! by cancellation against `A`): there it is the round-off floor
//! `1e-16 |G* - A|`, which limits every path that forms `A + p S` in
//! floating point. When some shift has not converged after
//! `max_iterations`, the evaluation fails with
//! [`RheologyError::NotConverged`] (never a silent result).
//! Lucky breakdown (`beta_k` at round-off level, an invariant subspace)
//! makes every estimate exact and ends the recurrence.

use super::shift::Shift;
use super::{remove_translations, RheologyError, C64};
use crate::model::{Hessian, SecondDerivatives};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Relative round-off floor of the convergence test: `G = A + p S` cannot
/// be formed to better than `~1e-16 |p S|` in double precision (by any
/// path), so the increment test never asks for less than
/// `ROUNDOFF_FLOOR |G - A|`.
pub const ROUNDOFF_FLOOR: f64 = 1e-16;

/// Options of the Krylov path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KrylovOptions {
    /// Relative tolerance on `G` per frequency (default `1e-12`); see the
    /// module documentation for the criterion.
    pub tolerance: f64,
    /// Number of consecutive iterations the increment must stay below the
    /// tolerance (default 8).
    pub window: usize,
    /// Iteration limit (default 10000; force-free tissues up to 92000
    /// dofs needed at most ~400); exceeding it is an error.
    pub max_iterations: usize,
}

impl Default for KrylovOptions {
    fn default() -> Self {
        KrylovOptions {
            tolerance: 1e-12,
            window: 8,
            max_iterations: 10_000,
        }
    }
}

/// Result of a multi-shift evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct KrylovSolution {
    /// `A + p dsigma . (H + z)^{-1} Xi` per shift, in input order (`K A0`).
    pub values: Vec<C64>,
    /// Lanczos iterations (matrix-vector products) used.
    pub iterations: usize,
    /// Iteration at which each shift converged.
    pub converged_at: Vec<usize>,
}

/// Reusable Krylov linear-response solver (holds a copy of the Hessian and
/// of the projected couplings).
#[derive(Debug, Clone)]
pub struct KrylovResponse {
    hessian: Hessian,
    xi: Vec<f64>,
    dsigma: Vec<f64>,
    affine: f64,
    friction: f64,
    opts: KrylovOptions,
}

/// Per-shift state of the `L D L^T` recurrence.
#[derive(Debug, Clone, Copy)]
struct ShiftState {
    z: C64,
    p: C64,
    d: C64,
    w: C64,
    s: C64,
    sum: C64,
    streak: usize,
    done: Option<usize>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `y = H x` in gather form (`H` stores both triangles and is symmetric,
/// so column `i` holds row `i`); parallel over rows for large systems.
fn mul_into(h: &Hessian, x: &[f64], y: &mut [f64]) {
    let row = |i: usize| -> f64 {
        let mut s = 0.0;
        for k in h.col_ptr[i]..h.col_ptr[i + 1] {
            s += h.values[k] * x[h.row_idx[k]];
        }
        s
    };
    const CHUNK: usize = 4096;
    if h.n >= 2 * CHUNK {
        y.par_chunks_mut(CHUNK).enumerate().for_each(|(c, ys)| {
            for (j, yi) in ys.iter_mut().enumerate() {
                *yi = row(c * CHUNK + j);
            }
        });
    } else {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = row(i);
        }
    }
}

impl KrylovResponse {
    /// Build the solver from second derivatives (their dissipation must be
    /// substrate friction alone).
    pub fn new(sd: &SecondDerivatives, opts: &KrylovOptions) -> Result<Self, RheologyError> {
        let diss = &sd.dissipation;
        diss.params
            .validate()
            .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
        if !diss.is_substrate_only() {
            return Err(RheologyError::BadParameter(
                "the Krylov path needs substrate friction alone (one Krylov space serves every frequency only when the dissipation matrix is gamma I); with internal dissipation use the dense or sparse path".into(),
            ));
        }
        let friction = diss.params.friction;
        if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
            return Err(RheologyError::BadParameter(format!(
                "Krylov tolerance {} must be finite and > 0",
                opts.tolerance
            )));
        }
        if opts.max_iterations == 0 || opts.window == 0 {
            return Err(RheologyError::BadParameter(
                "Krylov max_iterations and window must be >= 1".into(),
            ));
        }
        let mut xi = sd.xi.clone();
        let mut dsigma = sd.dsigma_dr.clone();
        remove_translations(&mut xi);
        remove_translations(&mut dsigma);
        Ok(KrylovResponse {
            hessian: sd.hessian.clone(),
            xi,
            dsigma,
            affine: sd.affine_modulus,
            friction,
            opts: *opts,
        })
    }

    /// Friction `gamma`.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// `A + p_i dsigma . (H + z_i I)^{-1} Xi` for every `(z_i, p_i)` from
    /// one Lanczos recurrence.
    pub fn responses(&self, shifts: &[Shift]) -> Result<KrylovSolution, RheologyError> {
        let shifts: Vec<(C64, C64)> = shifts
            .iter()
            .map(|s| (s.zeta * self.friction, s.prefactor))
            .collect();
        let shifts = &shifts[..];
        let n = self.hessian.n;
        let zero = C64::new(0.0, 0.0);
        let mut st: Vec<ShiftState> = shifts
            .iter()
            .map(|&(z, p)| ShiftState {
                z,
                p,
                d: zero,
                w: zero,
                s: zero,
                sum: zero,
                streak: 0,
                done: None,
            })
            .collect();
        for &(z, p) in shifts {
            if !(z.re.is_finite() && z.im.is_finite() && p.re.is_finite() && p.im.is_finite()) {
                return Err(RheologyError::BadParameter(format!(
                    "non-finite shift {z} or prefactor {p}"
                )));
            }
        }
        let finish = |st: &[ShiftState], iterations: usize| KrylovSolution {
            values: st
                .iter()
                .zip(shifts)
                .map(|(s, &(_, p))| C64::new(self.affine, 0.0) + p * s.sum)
                .collect(),
            iterations,
            converged_at: st.iter().map(|s| s.done.unwrap_or(iterations)).collect(),
        };
        let beta0 = dot(&self.xi, &self.xi).sqrt();
        if beta0 == 0.0 || shifts.is_empty() {
            return Ok(finish(&st, 0));
        }
        let tol = self.opts.tolerance;
        let mut v: Vec<f64> = self.xi.iter().map(|x| x / beta0).collect();
        let mut v_prev = vec![0.0; n];
        let mut u = vec![0.0; n];
        let mut beta_prev = 0.0;
        let mut remaining = st.len();
        let mut norm_scale: f64 = 0.0;
        for k in 1..=self.opts.max_iterations {
            let c = dot(&self.dsigma, &v);
            mul_into(&self.hessian, &v, &mut u);
            remove_translations(&mut u);
            let mut alpha = dot(&v, &u);
            for i in 0..n {
                u[i] -= alpha * v[i] + beta_prev * v_prev[i];
            }
            // second local pass against v (keeps the three-term recurrence
            // locally orthogonal at negligible cost)
            let a2 = dot(&v, &u);
            for i in 0..n {
                u[i] -= a2 * v[i];
            }
            alpha += a2;
            let beta = dot(&u, &u).sqrt();
            norm_scale = norm_scale.max(alpha.abs() + beta + beta_prev);
            for s in st.iter_mut().filter(|s| s.done.is_none()) {
                if k == 1 {
                    s.d = C64::new(alpha, 0.0) + s.z;
                    s.w = C64::new(1.0, 0.0);
                    s.s = C64::new(c, 0.0);
                } else {
                    let l = C64::new(beta_prev, 0.0) / s.d;
                    s.d = C64::new(alpha, 0.0) + s.z - l * beta_prev;
                    s.w = -l * s.w;
                    s.s = C64::new(c, 0.0) - l * s.s;
                }
                let t = s.s * s.w * beta0 / s.d;
                if !(t.re.is_finite() && t.im.is_finite()) || s.d == zero {
                    return Err(RheologyError::Factorisation(format!(
                        "Krylov recurrence broke down for shift {} at iteration {k} \
                         (singular H + z I?)",
                        s.z
                    )));
                }
                s.sum += t;
                let relax = (s.p * s.sum).norm();
                let g = (C64::new(self.affine, 0.0) + s.p * s.sum).norm();
                if (s.p * t).norm() <= (tol * g).max(ROUNDOFF_FLOOR * relax) {
                    s.streak += 1;
                } else {
                    s.streak = 0;
                }
                if s.streak >= self.opts.window {
                    s.done = Some(k);
                    remaining -= 1;
                }
            }
            if remaining == 0 {
                return Ok(finish(&st, k));
            }
            if beta <= 1e-14 * norm_scale {
                // invariant subspace: the Galerkin estimates are exact
                for s in st.iter_mut().filter(|s| s.done.is_none()) {
                    s.done = Some(k);
                }
                return Ok(finish(&st, k));
            }
            for i in 0..n {
                let next = u[i] / beta;
                v_prev[i] = v[i];
                v[i] = next;
            }
            beta_prev = beta;
        }
        Err(RheologyError::NotConverged {
            iterations: self.opts.max_iterations,
            unconverged: remaining,
            tolerance: tol,
        })
    }

    /// Continuous-time `G*(omega)` (`K A0`) at every frequency
    /// (`K A0 / gamma`).
    pub fn moduli(&self, omegas: &[f64]) -> Result<Vec<C64>, RheologyError> {
        let shifts: Vec<Shift> = omegas.iter().map(|&w| Shift::continuous(w)).collect();
        Ok(self.responses(&shifts)?.values)
    }

    /// Discrete-Euler `G*_dt(omega)` (`K A0`) at every `(omega, dt)`.
    pub fn moduli_dt(&self, points: &[(f64, f64)]) -> Result<Vec<C64>, RheologyError> {
        let shifts: Vec<Shift> = points
            .iter()
            .map(|&(w, dt)| Shift::discrete(w, dt, super::SampleOrder::After))
            .collect();
        Ok(self.responses(&shifts)?.values)
    }
}

/// Lanczos steps of [`coupled_relaxation_spectrum`] and
/// [`slowest_coupled_rate`] as the time-domain protocol uses them (capped
/// at the number of degrees of freedom).
pub const COUPLED_RATE_STEPS: usize = 200;

/// Smallest relative weight `(w_j / lambda_j) / sum_i (w_i / lambda_i)` of
/// a Ritz pair counted as coupled by [`slowest_coupled_rate`] (`w_j` the
/// squared first component of its eigenvector: the share of `|Xi|^2` it
/// represents, so `w_j / lambda_j` is its share of the relaxation
/// strength).
pub const COUPLED_WEIGHT_FLOOR: f64 = 1e-12;

/// Ritz pairs `(lambda_j, w_j)` of `steps` Lanczos steps on `H` from
/// `P Xi` (fully reorthogonalised; an invariant subspace ends the
/// recurrence early and makes them exact), without zero modes
/// (`|lambda| <= 1e-8 lambda_max`, never coupled at a minimum) and
/// negative values; `w_j` sum to one over all pairs. `None` when `Xi` is at
/// round-off level, below `1e-10 max|H_ij| sqrt(2 Nv)` (an affine
/// response: no coupled mode; `Xi ~ H x length`, lengths ~ 1).
fn ritz_pairs(sd: &SecondDerivatives, steps: usize) -> Option<Vec<(f64, f64)>> {
    let h = &sd.hessian;
    let n = h.n;
    let mut v = sd.xi.clone();
    remove_translations(&mut v);
    let b = dot(&v, &v).sqrt();
    let hmax = h.values.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if !(b.is_finite() && b > 1e-10 * hmax * (n as f64).sqrt()) || steps == 0 {
        return None;
    }
    v.iter_mut().for_each(|x| *x /= b);
    let mut basis: Vec<Vec<f64>> = vec![v];
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut u = vec![0.0; n];
    let mut scale: f64 = 0.0;
    let steps = steps.min(n);
    for k in 0..steps {
        mul_into(h, &basis[k], &mut u);
        remove_translations(&mut u);
        let a = dot(&basis[k], &u);
        alpha.push(a);
        // full reorthogonalisation, twice (classical Gram-Schmidt)
        for _ in 0..2 {
            for q in &basis {
                let c = dot(q, &u);
                u.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
            }
        }
        let bk = dot(&u, &u).sqrt();
        scale = scale.max(a.abs() + bk);
        if k + 1 == steps || bk.is_nan() || bk <= 1e-12 * scale {
            break;
        }
        beta.push(bk);
        basis.push(u.iter().map(|x| x / bk).collect());
    }
    let m = alpha.len();
    let t = faer::Mat::<f64>::from_fn(m, m, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let evd = t.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let s = evd.S().column_vector();
    let q = evd.U();
    let lmax = (0..m).map(|j| s[j].abs()).fold(0.0f64, f64::max);
    Some(
        (0..m)
            .map(|j| (s[j], q[(0, j)] * q[(0, j)]))
            .filter(|&(l, _)| l > 1e-8 * lmax)
            .collect(),
    )
}

/// Estimate of the smallest eigenvalue of `H` among the modes coupled to
/// the strain (`K A0`): the smallest Ritz value of `steps` Lanczos steps
/// from `Xi` with a relative weight of at least [`COUPLED_WEIGHT_FLOOR`]
/// (`None` without coupled modes). The Krylov space of `Xi` holds exactly
/// the modes that the strain excites and the stress reads. The value is an
/// upper bound of the exact one (Ritz values lie inside the spectrum) and
/// converges to it with the number of steps (a 240-cell fluid: 60 steps
/// give 1/79, 120 give 1/109.3, exact 1/109.4); modes of tiny weight are
/// found last.
pub fn slowest_coupled_rate(sd: &SecondDerivatives, steps: usize) -> Option<f64> {
    let ritz = ritz_pairs(sd, steps)?;
    let strength: f64 = ritz.iter().map(|&(l, w)| w / l).sum();
    ritz.iter()
        .filter(|&&(l, w)| w / l > COUPLED_WEIGHT_FLOOR * strength)
        .map(|&(l, _)| l)
        .reduce(f64::min)
}

/// Gauss-quadrature estimate of the relaxation spectrum `(tau_j, g_j)`
/// (`gamma/(K A0)`, `K A0`) from `steps` Lanczos steps on `H` from `Xi`
/// (friction `gamma`): `tau_j = gamma / lambda_j`,
/// `g_j = -(dsigma/dr . Xi) w_j / lambda_j` for the Ritz pairs
/// `(lambda_j, w_j)` (at force balance `dsigma/dr = -Xi/(c V)`, so
/// `sum_j g_j e^{-t/tau_j}` is the quadrature of
/// `(1/(c V)) Xi^T H^{-1} e^{-H t/gamma} Xi`, exact once the recurrence
/// has reached an invariant subspace). Empty without coupled modes.
pub fn coupled_relaxation_spectrum(
    sd: &SecondDerivatives,
    friction: f64,
    steps: usize,
) -> Vec<(f64, f64)> {
    let Some(ritz) = ritz_pairs(sd, steps) else {
        return Vec::new();
    };
    let mut xi = sd.xi.clone();
    let mut ds = sd.dsigma_dr.clone();
    remove_translations(&mut xi);
    remove_translations(&mut ds);
    let c = -dot(&ds, &xi);
    ritz.iter()
        .map(|&(l, w)| (friction / l, c * w / l))
        .collect()
}
