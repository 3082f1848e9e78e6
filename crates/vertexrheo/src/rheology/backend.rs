//! The three back ends of the exact linear response behind one interface:
//! the dense modes ([`Spectrum`]), the sparse LU per frequency
//! ([`SparseResponse`]) and the Krylov recurrence ([`KrylovResponse`]),
//! each evaluating `G` at a list of [`Shift`]s, and the rule that picks
//! one by size ([`resolve`]). [`super::linear`] orchestrates a sweep on top
//! of it; nothing here depends on the sweep.

use super::krylov::{KrylovOptions, KrylovResponse};
use super::shift::Shift;
use super::sparse::SparseResponse;
use super::spectrum::{Spectrum, SpectrumOptions};
use super::{RheologyError, C64};
use crate::model::SecondDerivatives;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest number of degrees of freedom (`2 Nv`) for which
/// [`LinearMethod::Auto`] uses the dense modal path (measured crossover of
/// a 60-point sweep on 2 cores: 1848 dofs, dense 3.3 s, sparse 5.0 s).
pub const DENSE_MAX_DOFS: usize = 2500;

/// How to evaluate the linear response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LinearMethod {
    /// Dense up to [`DENSE_MAX_DOFS`] degrees of freedom, Krylov above
    /// (measured 60-point sweeps, `1e-5..1e3`, release, 2 cores: Nx = 51,
    /// 10608 dofs, Krylov 0.06-0.08 s vs sparse 26-31 s at a relative
    /// difference <= 4e-11). Should the Krylov recurrence not converge
    /// within its iteration limit (e.g. an unstable state with eigenvalues
    /// `< 0` at low frequency), `Auto` falls back to the sparse path and
    /// reports [`LinearMethod::Sparse`] in [`super::LinearSweep::method`].
    Auto,
    /// Eigendecomposition once, modal sum per frequency.
    Dense,
    /// Sparse complex LU per frequency (symbolic factorisation once).
    Sparse,
    /// One Lanczos recurrence for all frequencies ([`super::krylov`]).
    Krylov,
}

/// The path [`LinearMethod::Auto`] picks for `dofs` degrees of freedom,
/// with `internal` dissipation or substrate friction alone (the Krylov
/// path needs `D = gamma I`; with internal dissipation large systems take
/// the sparse path).
pub fn resolve(method: LinearMethod, dofs: usize, internal: bool) -> LinearMethod {
    match method {
        LinearMethod::Auto if dofs <= DENSE_MAX_DOFS => LinearMethod::Dense,
        LinearMethod::Auto if internal => LinearMethod::Sparse,
        LinearMethod::Auto => LinearMethod::Krylov,
        m => m,
    }
}

/// A request to stop a long computation, polled between its stages and
/// frequencies (e.g. set from a Ctrl-C handler); `true` stops it with
/// [`RheologyError::Interrupted`].
pub type Stop<'a> = dyn Fn() -> bool + Sync + 'a;

/// A back end of the linear response: `G` at every shift, in order.
pub trait ResponseBackend: Sync {
    /// `G` at every shift; `stop` is polled between frequencies where the
    /// path evaluates them one by one.
    fn responses(&self, shifts: &[Shift], stop: &Stop<'_>) -> Result<Vec<C64>, RheologyError>;
}

fn stopped(stop: &Stop<'_>) -> Result<(), RheologyError> {
    if stop() {
        Err(RheologyError::Interrupted)
    } else {
        Ok(())
    }
}

impl ResponseBackend for Spectrum {
    fn responses(&self, shifts: &[Shift], stop: &Stop<'_>) -> Result<Vec<C64>, RheologyError> {
        stopped(stop)?;
        Ok(shifts.iter().map(|s| self.response(s)).collect())
    }
}

impl ResponseBackend for SparseResponse {
    fn responses(&self, shifts: &[Shift], stop: &Stop<'_>) -> Result<Vec<C64>, RheologyError> {
        shifts
            .par_iter()
            .map(|s| {
                stopped(stop)?;
                self.response(s)
            })
            .collect()
    }
}

impl ResponseBackend for KrylovResponse {
    fn responses(&self, shifts: &[Shift], stop: &Stop<'_>) -> Result<Vec<C64>, RheologyError> {
        stopped(stop)?;
        Ok(KrylovResponse::responses(self, shifts)?.values)
    }
}

/// The back end of `method` (not [`LinearMethod::Auto`]: [`resolve`] it
/// first) for second derivatives `sd`.
pub fn backend(
    sd: &SecondDerivatives,
    method: LinearMethod,
    spectrum: &SpectrumOptions,
    krylov: &KrylovOptions,
) -> Result<Box<dyn ResponseBackend>, RheologyError> {
    Ok(match method {
        LinearMethod::Dense | LinearMethod::Auto => {
            Box::new(Spectrum::from_second_derivatives(sd, spectrum)?)
        }
        LinearMethod::Sparse => Box::new(SparseResponse::new(sd)?),
        LinearMethod::Krylov => Box::new(KrylovResponse::new(sd, krylov)?),
    })
}
