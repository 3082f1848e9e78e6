//! Newton polishing of a nearly relaxed tissue: a trust-region Newton
//! method on the exact Hessian.
//!
//! FIRE converges slowly along the soft directions of minima close to the
//! rigidity transition: disordered tilings at p0 ≈ 3.9–4.0 have physical
//! (positive) Hessian eigenvalues down to `3e-11 lambda_max` and fluid
//! minima have hundreds of zero modes. With the eigen-decomposition
//! `H = sum lambda_n v_n v_n^T` and the gradient `g = -F`, each step is the
//! exact solution of the trust-region subproblem
//! `min g.d + 1/2 d.H.d, |d| <= radius`:
//! `d = -sum g_n / (lambda_n + mu) v_n` over the modes with
//! `|lambda_n| > rank_tol lambda_max` (the numerically zero modes, i.e. the
//! translations and exact floppy modes, are left alone), with `mu = 0` when
//! the Newton step fits in the trust region and `mu > max(0, -lambda_min)`
//! otherwise (so saddles are escaped as well).
//!
//! Near the transition the soft modes are nearly floppy mechanisms: moving
//! straight along one stretches stiff edges at second order, so the plain
//! Newton step (up to `3e-2 sqrt(A0)` long there) raises the energy instead
//! of lowering it. Hence the trust region, and after each trial step
//! `corrections` Newton steps restricted to the stiff modes
//! (`lambda > stiff_tol lambda_max`, same eigenbasis), which bring the trial
//! point back onto the floor of the curved valley. A trial point is
//! accepted when the energy change along this polygonal path is at least a
//! tenth of the quadratic model's prediction; the radius doubles after good
//! steps and shrinks after poor ones. The energy change is measured as
//! `-int F.dr` along the path with Simpson's rule (forces at both ends and
//! the midpoint of each segment), not as a difference of energies: near
//! convergence the changes (`~1e-24 K A0^2`) are far below the rounding of
//! the energy itself (`~1e-18`), but not below that of `F.dr`.
//!
//! With `t1_threshold` set, the polish stops ([`NewtonError::ShortJunction`])
//! when a step shrinks a junction below it, so that the caller can carry out
//! the T1 (see [`crate::solvers::relax`]).
//!
//! Dense, so for systems up to a few thousand degrees of freedom.

use crate::model::{energy_and_forces, force_unit, hessian, Workspace};
use crate::t1::shortest_junction;
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Newton parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NewtonParams {
    /// Target: max |F_i| / (K A0^{3/2}) <= ftol (default 1e-12).
    pub ftol: f64,
    /// Eigenvalues with `|lambda| <= rank_tol * lambda_max` are treated as
    /// zero modes and left alone (default 1e-13, above the rounding of the
    /// dense eigen-decomposition, `~1e-16 lambda_max`, and below the
    /// softest physical modes found, `~3e-11 lambda_max`; the former 1e-7
    /// discarded physical soft modes carrying most of the residual force).
    pub rank_tol: f64,
    /// Limit on accepted steps (one eigen-decomposition each; default 300).
    pub max_iter: usize,
    /// Largest system, in degrees of freedom (default 4000).
    pub max_dofs: usize,
    /// Initial trust radius: Euclidean norm of the step over all vertices,
    /// in `sqrt(A0)` (default 0.01).
    pub trust_radius: f64,
    /// Newton corrections on the stiff modes after each trial step
    /// (default 2).
    pub corrections: usize,
    /// Stiff modes for the corrections: `lambda > stiff_tol * lambda_max`
    /// (default 1e-4).
    pub stiff_tol: f64,
    /// Stop with [`NewtonError::ShortJunction`] as soon as an accepted step
    /// leaves a junction shorter than this (in `sqrt(A0)`; default `None`:
    /// no check). [`crate::solvers::relax`] sets it to the T1 threshold, so
    /// that a minimum which wants a neighbour exchange gets one.
    pub t1_threshold: Option<f64>,
}

impl Default for NewtonParams {
    fn default() -> Self {
        NewtonParams {
            ftol: 1e-12,
            rank_tol: 1e-13,
            max_iter: 300,
            max_dofs: 4000,
            trust_radius: 0.01,
            corrections: 2,
            stiff_tol: 1e-4,
            t1_threshold: None,
        }
    }
}

/// Result of a successful polish.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonReport {
    /// Newton steps taken (accepted steps).
    pub iterations: usize,
    /// Final largest force (relative to `K A0^{3/2}`).
    pub max_force: f64,
    /// Final energy.
    pub energy: f64,
}

/// Failures of the polish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NewtonError {
    /// Too large for the dense eigen-decomposition.
    #[error(
        "Newton polish needs a dense eigen-decomposition; {0} degrees of freedom exceed the limit"
    )]
    TooLarge(usize),
    /// Did not reach the tolerance.
    #[error("Newton polish did not converge in {iterations} steps: max force {max_force:.3e}")]
    NotConverged {
        /// Steps taken.
        iterations: usize,
        /// Largest force reached.
        max_force: f64,
    },
    /// Eigen-decomposition failed.
    #[error("eigen-decomposition of the Hessian failed")]
    Eigen,
    /// A junction became shorter than `t1_threshold` (a T1 is due; the
    /// tissue is left in that state).
    #[error("Newton polish stopped after {iterations} steps: a junction shrank to {length:.3e} (below the T1 threshold) at max force {max_force:.3e}")]
    ShortJunction {
        /// Steps taken.
        iterations: usize,
        /// The junction's length.
        length: f64,
        /// Largest force at that point.
        max_force: f64,
    },
}

fn max_force(t: &Tissue, ws: &mut Workspace, f: &mut [[f64; 2]]) -> (f64, f64) {
    let e = energy_and_forces(t, ws, f);
    let unit = force_unit(t);
    (
        e,
        f.iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
            .fold(0.0, f64::max)
            / unit,
    )
}

/// Coefficients `c_n = -g_n / (lambda_n + mu)` of the trust-region step of
/// radius `radius` (exact subproblem solution in the eigenbasis), and the
/// predicted energy change `g.c + 1/2 sum lambda_n c_n^2`.
fn trust_step(lam: &[f64], g: &[f64], radius: f64) -> (Vec<f64>, f64) {
    let norm = |mu: f64| -> f64 {
        lam.iter()
            .zip(g)
            .map(|(l, gi)| (gi / (l + mu)).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let lmin = lam.iter().copied().fold(f64::INFINITY, f64::min);
    let gnorm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let lmax = lam.iter().map(|l| l.abs()).fold(0.0, f64::max);
    let mut mu = 0.0;
    if lmin <= 0.0 || norm(0.0) > radius {
        // |c(mu)| decreases on (max(0, -lmin), inf); bisect |c(mu)| = radius
        let floor = (-lmin).max(0.0);
        let mut lo = floor;
        let mut hi = floor + gnorm / radius + lmax * f64::EPSILON;
        if norm(lo + f64::EPSILON * lmax.max(f64::MIN_POSITIVE)) <= radius {
            // hard case: the step along the lowest mode alone fills the
            // trust region; stay just above the floor
            mu = lo + f64::EPSILON * lmax.max(f64::MIN_POSITIVE);
        } else {
            for _ in 0..200 {
                let mid = if lo > 0.0 && hi / lo > 4.0 {
                    (lo * hi).sqrt()
                } else {
                    0.5 * (lo + hi)
                };
                if norm(mid) > radius {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo <= 1e-12 * hi {
                    break;
                }
            }
            mu = hi;
        }
    }
    let c: Vec<f64> = lam.iter().zip(g).map(|(l, gi)| -gi / (l + mu)).collect();
    let pred = c
        .iter()
        .zip(lam.iter().zip(g))
        .map(|(ci, (l, gi))| gi * ci + 0.5 * l * ci * ci)
        .sum();
    (c, pred)
}

/// Polish `t` with trust-region Newton steps (module documentation).
pub fn polish(params: &NewtonParams, t: &mut Tissue) -> Result<NewtonReport, NewtonError> {
    let n = 2 * t.n_vertices();
    if n > params.max_dofs {
        return Err(NewtonError::TooLarge(n));
    }
    let nv = t.n_vertices();
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; nv];
    let mut f_mid = vec![[0.0; 2]; nv];
    let mut f_end = vec![[0.0; 2]; nv];
    let mut f_from = vec![[0.0; 2]; nv];
    let (mut e, mut fmax) = max_force(t, &mut ws, &mut f);
    let mut radius = params.trust_radius;
    let mut steps = 0;
    // junctions already short (T1s that were skipped) do not stop the polish
    // unless they shrink further
    let shortest_at_start = shortest_junction(t);
    while steps < params.max_iter && fmax > params.ftol {
        let evd = hessian(t)
            .to_dense()
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|_| NewtonError::Eigen)?;
        let (s, u) = (evd.S(), evd.U());
        let lmax = (0..n).map(|k| s[k].abs()).fold(0.0, f64::max);
        let modes: Vec<usize> = (0..n)
            .filter(|&k| s[k].abs() > params.rank_tol * lmax)
            .collect();
        let lam: Vec<f64> = modes.iter().map(|&k| s[k]).collect();
        // gradient g = -F in the eigenbasis
        let g: Vec<f64> = modes
            .iter()
            .map(|&k| -(0..n).map(|i| u[(i, k)] * f[i / 2][i % 2]).sum::<f64>())
            .collect();
        let stiff: Vec<usize> = (0..n).filter(|&k| s[k] > params.stiff_tol * lmax).collect();
        let start = t.positions.clone();
        let mut accepted = false;
        for _ in 0..60 {
            let (c, pred) = trust_step(&lam, &g, radius);
            let mut d = vec![0.0; n];
            for (&k, ck) in modes.iter().zip(&c) {
                for (i, di) in d.iter_mut().enumerate() {
                    *di += ck * u[(i, k)];
                }
            }
            let dnorm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(pred < 0.0 && dnorm > 0.0) {
                break;
            }
            // the trial point: the step, then `corrections` Newton steps on
            // the stiff modes only (back onto the floor of a curved valley);
            // the energy change is integrated along this polygonal path
            let mut from = start.clone();
            f_from.copy_from_slice(&f);
            let mut seg = d.clone();
            let mut de = 0.0;
            let (mut e_new, mut f_new) = (e, fmax);
            for corr in 0..=params.corrections {
                let place = |t: &mut Tissue, h: f64| {
                    for (v, r) in t.positions.iter_mut().enumerate() {
                        r[0] = from[v][0] + h * seg[2 * v];
                        r[1] = from[v][1] + h * seg[2 * v + 1];
                    }
                };
                place(t, 0.5);
                energy_and_forces(t, &mut ws, &mut f_mid);
                place(t, 1.0);
                (e_new, f_new) = max_force(t, &mut ws, &mut f_end);
                // Simpson: dE = -int_0^1 F(from + s seg).seg ds
                de -= (0..nv)
                    .map(|v| {
                        (0..2)
                            .map(|k| {
                                (f_from[v][k] + 4.0 * f_mid[v][k] + f_end[v][k]) * seg[2 * v + k]
                            })
                            .sum::<f64>()
                    })
                    .sum::<f64>()
                    / 6.0;
                if corr == params.corrections || !f_new.is_finite() {
                    break;
                }
                seg.iter_mut().for_each(|x| *x = 0.0);
                for &k in &stiff {
                    let c: f64 =
                        (0..n).map(|i| u[(i, k)] * f_end[i / 2][i % 2]).sum::<f64>() / s[k];
                    for (i, si) in seg.iter_mut().enumerate() {
                        *si += c * u[(i, k)];
                    }
                }
                from.copy_from_slice(&t.positions);
                f_from.copy_from_slice(&f_end);
            }
            let rho = de / pred;
            if de.is_finite() && f_new.is_finite() && rho > 0.1 {
                if rho > 0.75 && dnorm > 0.9 * radius {
                    radius *= 2.0;
                } else if rho < 0.25 {
                    radius = 0.5 * dnorm;
                }
                std::mem::swap(&mut f, &mut f_end);
                e = e_new;
                fmax = f_new;
                accepted = true;
                break;
            }
            t.positions.copy_from_slice(&start);
            radius = 0.25 * dnorm;
        }
        if !accepted {
            t.positions.copy_from_slice(&start);
            break;
        }
        steps += 1;
        if let Some(th) = params.t1_threshold {
            let length = shortest_junction(t);
            if length < th && length < shortest_at_start {
                return Err(NewtonError::ShortJunction {
                    iterations: steps,
                    length,
                    max_force: fmax,
                });
            }
        }
    }
    if fmax <= params.ftol {
        t.wrap_vertices();
        return Ok(NewtonReport {
            iterations: steps,
            max_force: fmax,
            energy: e,
        });
    }
    Err(NewtonError::NotConverged {
        iterations: steps,
        max_force: fmax,
    })
}
