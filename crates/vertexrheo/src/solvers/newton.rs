//! Newton polishing of a nearly relaxed tissue: a trust-region Newton
//! method on the exact, sparse Hessian.
//!
//! FIRE converges slowly along the soft directions of minima close to the
//! rigidity transition: disordered tilings at p0 ≈ 3.9–4.0 have physical
//! (positive) Hessian eigenvalues down to `3e-11 lambda_max` and fluid
//! minima have hundreds of zero modes. Each step solves the damped Newton
//! system `(H + mu I) d = F` (gradient `g = -F`) with a sparse Cholesky
//! factorisation ([`super::shifted`]; the symbolic analysis is done once per
//! topology), with the smallest shift `mu >= min_shift * s` (`s` the
//! Gershgorin bound of `lambda_max`) for which `H + mu I` is positive
//! definite and the step fits in the trust region `|d| <= radius`. This is
//! the trust-region step of the quadratic model `g.d + 1/2 d.H.d` up to the
//! factor-of-4 resolution of `mu`: `mu = 0` (Newton) when the Newton step
//! fits, `mu > max(0, -lambda_min)` otherwise, so saddles are escaped as
//! well. The uniform translations (exact null vectors of `H`) are removed
//! from every step; the exact floppy modes of fluid minima get at most the
//! trust radius (the shift bounds their coefficients `g_n / mu`).
//!
//! Near the transition the soft modes are nearly floppy mechanisms: moving
//! straight along one stretches stiff edges at second order, so the plain
//! Newton step (up to `3e-2 sqrt(A0)` long there) raises the energy instead
//! of lowering it. Hence the trust region, and after each trial step
//! `corrections` steps `(H + sigma I)^{-1} F` with the stiff shift
//! `sigma = stiff_tol * s`: Newton steps on the modes with `lambda >>
//! sigma`, nearly nothing along the softer ones, which bring the trial point
//! back onto the floor of the curved valley. A trial point is accepted when
//! the energy change along this polygonal path is at least a tenth of the
//! quadratic model's prediction; the radius doubles after good steps and
//! shrinks after poor ones. The energy change is measured as `-int F.dr`
//! along the path with Simpson's rule (forces at both ends and the midpoint
//! of each segment), not as a difference of energies: near convergence the
//! changes (`~1e-24 K A0^2`) are far below the rounding of the energy
//! itself (`~1e-18`), but not below that of `F.dr`.
//!
//! With `t1_threshold` set, the polish stops ([`NewtonError::ShortJunction`])
//! when a step shrinks a junction below it, so that the caller can carry out
//! the T1 (see [`crate::solvers::relax`]).
//!
//! Sparse throughout: a step costs one Hessian assembly and a few sparse
//! Cholesky factorisations (`O(N^1.5)` for a planar network), so the polish
//! scales to large tissues.

use super::fire::FireObserver;
use super::shifted::{ShiftError, ShiftedHessian};
use crate::model::{energy_and_forces, force_unit, hessian, remove_translations, Workspace};
use crate::t1::shortest_junction;
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Newton parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NewtonParams {
    /// Target: max |F_i| / (K A0^{3/2}) <= ftol (default 1e-12).
    pub ftol: f64,
    /// Limit on accepted steps (one Hessian each; default 300).
    pub max_iter: usize,
    /// Smallest shift `mu` of the Newton system, relative to the Gershgorin
    /// bound `s` of the largest eigenvalue (default 1e-14: below the softest
    /// physical modes found, `~3e-11 lambda_max`, and near the rounding of
    /// the factorisation; a singular `H + mu I` is refused by the
    /// factorisation and the shift raised).
    pub min_shift: f64,
    /// Initial trust radius: Euclidean norm of the step over all vertices,
    /// in `sqrt(A0)` (default 0.01).
    pub trust_radius: f64,
    /// Newton corrections on the stiff modes after each trial step
    /// (default 2).
    pub corrections: usize,
    /// Shift of the corrections, `sigma = stiff_tol * s` (default 1e-4):
    /// modes well above it are corrected, softer ones left alone.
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
            max_iter: 300,
            min_shift: 1e-14,
            trust_radius: 0.01,
            corrections: 2,
            stiff_tol: 1e-4,
            t1_threshold: None,
        }
    }
}

/// Snapshot passed to the observer after every accepted step.
#[derive(Debug, Clone, Copy)]
pub struct NewtonStatus {
    /// Accepted steps so far.
    pub step: usize,
    /// Energy (`K A0^2`).
    pub energy: f64,
    /// Largest force relative to the force unit.
    pub max_force: f64,
    /// Trust radius (`sqrt(A0)`).
    pub radius: f64,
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
    /// Did not reach the tolerance.
    #[error("Newton polish did not converge in {iterations} steps: max force {max_force:.3e}")]
    NotConverged {
        /// Steps taken.
        iterations: usize,
        /// Largest force reached.
        max_force: f64,
    },
    /// The Hessian could not be analysed for factorisation.
    #[error("Newton polish: {0}")]
    Factorisation(#[from] ShiftError),
    /// The observer asked to stop (the tissue is left at the last accepted
    /// step).
    #[error("Newton polish stopped by its observer after {0} steps")]
    Stopped(usize),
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

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn flat(f: &[[f64; 2]]) -> Vec<f64> {
    f.iter().flat_map(|v| *v).collect()
}

/// A step of [`damped_step`].
struct Damped {
    /// The step (translations removed).
    d: Vec<f64>,
    /// Its shift.
    mu: f64,
    /// Whether a smaller shift gave a step longer than the radius (the
    /// trust region is active).
    constrained: bool,
}

/// The trust-region step: the smallest shift from `mu` up (factors of 4)
/// with a positive definite `H + mu I` and a step `(H + mu I)^{-1} F`
/// (translations removed) no longer than `radius`; `None` when 64 factors
/// of 4 do not give one (a non-finite Hessian).
fn damped_step(
    sh: &mut ShiftedHessian,
    h: &crate::model::Hessian,
    f: &[f64],
    mut mu: f64,
    radius: f64,
) -> Option<Damped> {
    let mut constrained = false;
    // from `min_shift` a factor 4^64 covers any scale of the spectrum
    for _ in 0..64 {
        if !mu.is_finite() {
            break;
        }
        if let Some(fac) = sh.factor(h, mu) {
            let mut d = fac.solve(f);
            remove_translations(&mut d);
            if d.iter().all(|x| x.is_finite()) {
                if norm(&d) <= radius {
                    return Some(Damped { d, mu, constrained });
                }
                constrained = true;
            }
        }
        mu *= 4.0;
    }
    None
}

/// Polish `t` with trust-region Newton steps (module documentation).
pub fn polish(params: &NewtonParams, t: &mut Tissue) -> Result<NewtonReport, NewtonError> {
    polish_observed(params, t, &mut ())
}

/// [`polish`], with `observer` told of every accepted step
/// ([`FireObserver::polish_step`]).
pub fn polish_observed(
    params: &NewtonParams,
    t: &mut Tissue,
    observer: &mut dyn FireObserver,
) -> Result<NewtonReport, NewtonError> {
    let nv = t.n_vertices();
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; nv];
    let mut f_mid = vec![[0.0; 2]; nv];
    let mut f_end = vec![[0.0; 2]; nv];
    let mut f_from = vec![[0.0; 2]; nv];
    let (mut e, mut fmax) = max_force(t, &mut ws, &mut f);
    let mut radius = params.trust_radius;
    let mut steps = 0;
    let mut shifted: Option<ShiftedHessian> = None;
    // the last accepted shift relative to the scale (a warm start)
    let mut mu_rel = params.min_shift;
    // junctions already short (T1s that were skipped) do not stop the polish
    // unless they shrink further
    let shortest_at_start = shortest_junction(t);
    while steps < params.max_iter && fmax > params.ftol {
        let h = hessian(t);
        if !shifted.as_ref().is_some_and(|s| s.fits(&h)) {
            shifted = Some(ShiftedHessian::new(&h)?);
        }
        let sh = shifted.as_mut().expect("analysed above");
        let scale = h.gershgorin_bound().max(f64::MIN_POSITIVE);
        let stiff = if params.corrections > 0 {
            sh.factor(&h, params.stiff_tol * scale)
        } else {
            None
        };
        let start = t.positions.clone();
        let mut accepted = false;
        let mut mu = (0.25 * mu_rel).max(params.min_shift) * scale;
        for _ in 0..60 {
            let fv = flat(&f);
            let Some(Damped {
                d,
                mu: mu_used,
                constrained,
            }) = damped_step(sh, &h, &fv, mu, radius)
            else {
                break;
            };
            mu = mu_used;
            let hd = h.mul_vec(&d);
            let pred: f64 = d
                .iter()
                .zip(&fv)
                .zip(&hd)
                .map(|((di, fi), hdi)| -fi * di + 0.5 * di * hdi)
                .sum();
            let dnorm = norm(&d);
            if !(pred < 0.0 && dnorm > 0.0) {
                break;
            }
            // the trial point: the step, then `corrections` stiff Newton
            // steps (back onto the floor of a curved valley); the energy
            // change is integrated along this polygonal path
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
                let Some(corrector) = &stiff else { break };
                if corr == params.corrections || !f_new.is_finite() {
                    break;
                }
                seg = corrector.solve(&flat(&f_end));
                remove_translations(&mut seg);
                from.copy_from_slice(&t.positions);
                f_from.copy_from_slice(&f_end);
            }
            let rho = de / pred;
            if de.is_finite() && f_new.is_finite() && rho > 0.1 {
                if rho > 0.75 && (constrained || dnorm > 0.9 * radius) {
                    radius *= 2.0;
                } else if rho < 0.25 {
                    radius = 0.5 * dnorm;
                }
                std::mem::swap(&mut f, &mut f_end);
                e = e_new;
                fmax = f_new;
                mu_rel = mu / scale;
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
        let status = NewtonStatus {
            step: steps,
            energy: e,
            max_force: fmax,
            radius,
        };
        if observer.polish_step(&status).is_break() {
            return Err(NewtonError::Stopped(steps));
        }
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
