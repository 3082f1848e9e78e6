//! Relaxation to a force-free state: FIRE (optionally with T1s), then, if
//! FIRE stalls along the soft directions of a fluid minimum, Newton
//! polishing on the range of the Hessian.

use super::fire::{minimize, FireError, FireParams, FireReport};
use super::newton::{polish, NewtonError, NewtonParams, NewtonReport};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Relaxation parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxParams {
    /// FIRE stage (its `ftol` is the target of the whole relaxation).
    pub fire: FireParams,
    /// Newton stage, used when FIRE reaches its iteration limit with a
    /// largest force below `polish_below` (default 1e-6).
    pub newton: NewtonParams,
    /// Largest relative force from which Newton polishing is attempted.
    pub polish_below: f64,
}

impl Default for RelaxParams {
    fn default() -> Self {
        RelaxParams {
            fire: FireParams {
                max_iter: 300_000,
                ..FireParams::default()
            },
            newton: NewtonParams::default(),
            polish_below: 1e-6,
        }
    }
}

/// What the relaxation did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RelaxReport {
    /// FIRE's report, when FIRE converged.
    pub fire: Option<FireReport>,
    /// FIRE's iterations (including a stalled run).
    pub fire_iterations: usize,
    /// Newton's report, when polishing was needed.
    pub newton: Option<NewtonReport>,
}

/// Relaxation failures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RelaxError {
    /// FIRE failed for another reason than its iteration limit, or stalled
    /// too far from a minimum to polish.
    #[error(transparent)]
    Fire(#[from] FireError),
    /// Newton polishing failed.
    #[error(
        "FIRE stalled at max force {fire_force:.3e} after {fire_iterations} iterations; {source}"
    )]
    Newton {
        /// Force where FIRE stopped.
        fire_force: f64,
        /// FIRE iterations.
        fire_iterations: usize,
        /// Newton's error.
        source: NewtonError,
    },
}

/// Relax `t` in place.
pub fn relax(params: &RelaxParams, t: &mut Tissue) -> Result<RelaxReport, RelaxError> {
    match minimize(&params.fire, t, &mut ()) {
        Ok(r) => Ok(RelaxReport {
            fire_iterations: r.iterations,
            fire: Some(r),
            newton: None,
        }),
        Err(FireError::NotConverged {
            iterations,
            max_force,
            ..
        }) if max_force <= params.polish_below => {
            let newton = NewtonParams {
                ftol: params.fire.ftol,
                ..params.newton
            };
            let n = polish(&newton, t).map_err(|source| RelaxError::Newton {
                fire_force: max_force,
                fire_iterations: iterations,
                source,
            })?;
            Ok(RelaxReport {
                fire: None,
                fire_iterations: iterations,
                newton: Some(n),
            })
        }
        Err(e) => Err(e.into()),
    }
}
