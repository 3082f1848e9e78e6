//! Newton polishing of a nearly relaxed tissue.
//!
//! FIRE converges slowly along the soft directions of fluid minima (which
//! have many exact zero modes). Close to a minimum, Newton steps on the
//! range of the Hessian converge quadratically: with the eigen-decomposition
//! `H = sum lambda_n v_n v_n^T`, the step is
//! `d = sum_{lambda_n > tol lambda_max} (v_n . F / lambda_n) v_n` (halved
//! until it lowers the largest force without raising the energy), i.e. the
//! minimum-norm solution of `H d = F` that leaves zero modes and
//! translations alone. Dense, so for systems up to a few thousand degrees of
//! freedom.

use crate::model::{energy_and_forces, force_unit, hessian, Workspace};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Newton parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NewtonParams {
    /// Target: max |F_i| / (K A0^{3/2}) <= ftol (default 1e-12).
    pub ftol: f64,
    /// Eigenvalues below `rank_tol * lambda_max` are treated as zero modes
    /// (default 1e-7).
    pub rank_tol: f64,
    /// Iteration limit (default 30).
    pub max_iter: usize,
    /// Largest system, in degrees of freedom (default 4000).
    pub max_dofs: usize,
}

impl Default for NewtonParams {
    fn default() -> Self {
        NewtonParams {
            ftol: 1e-12,
            rank_tol: 1e-7,
            max_iter: 30,
            max_dofs: 4000,
        }
    }
}

/// Result of a successful polish.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonReport {
    /// Newton steps taken.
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

/// Polish `t` with Newton steps on the range of the Hessian (with step
/// halving if a step raises the energy).
pub fn polish(params: &NewtonParams, t: &mut Tissue) -> Result<NewtonReport, NewtonError> {
    let n = 2 * t.n_vertices();
    if n > params.max_dofs {
        return Err(NewtonError::TooLarge(n));
    }
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    let (mut e, mut fmax) = max_force(t, &mut ws, &mut f);
    for it in 0..params.max_iter {
        if fmax <= params.ftol {
            t.wrap_vertices();
            return Ok(NewtonReport {
                iterations: it,
                max_force: fmax,
                energy: e,
            });
        }
        let evd = hessian(t)
            .to_dense()
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|_| NewtonError::Eigen)?;
        let (s, u) = (evd.S(), evd.U());
        let lmax = (0..n).map(|k| s[k].abs()).fold(0.0, f64::max);
        let mut d = vec![0.0; n];
        for k in 0..n {
            let lam = s[k];
            if lam <= params.rank_tol * lmax {
                continue;
            }
            let c: f64 = (0..n).map(|i| u[(i, k)] * f[i / 2][i % 2]).sum::<f64>() / lam;
            for (i, di) in d.iter_mut().enumerate() {
                *di += c * u[(i, k)];
            }
        }
        let start = t.positions.clone();
        let mut step = 1.0;
        loop {
            for (v, r) in t.positions.iter_mut().enumerate() {
                r[0] = start[v][0] + step * d[2 * v];
                r[1] = start[v][1] + step * d[2 * v + 1];
            }
            let (e_new, f_new) = max_force(t, &mut ws, &mut f);
            // accept steps that lower the force without raising the energy
            let ok = f_new < fmax && e_new <= e + 1e-12 * e.abs().max(1.0);
            if ok || step < 1e-6 {
                e = e_new;
                fmax = f_new;
                break;
            }
            step *= 0.5;
        }
    }
    if fmax <= params.ftol {
        t.wrap_vertices();
        return Ok(NewtonReport {
            iterations: params.max_iter,
            max_force: fmax,
            energy: e,
        });
    }
    Err(NewtonError::NotConverged {
        iterations: params.max_iter,
        max_force: fmax,
    })
}
