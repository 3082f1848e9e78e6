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

/// Largest number of degrees of freedom (`2 Nv`) for which the full dense
/// spectrum is computed where it is asked for (a study's phase, density of
/// states and mode elements; the exact linear predictions of protocols; the
/// dense stability check of [`LinearMethod::Auto`]); the dense
/// eigendecomposition takes about 3 s here and grows as the cube.
pub const DENSE_MAX_DOFS: usize = 2500;

/// Largest number of degrees of freedom for which [`LinearMethod::Auto`]
/// takes the dense path with internal dissipation (where the Krylov path,
/// which needs `D = gamma I`, is not available). Measured, 60-point sweeps
/// `1e-5..1e3` of relaxed disordered tilings at p0 = 3.7 with junction
/// viscosity 1, release build, 2 cores: 240 cells (960 dofs) dense 0.37 s,
/// sparse 0.68 s; 600 cells (2400 dofs) dense 3.26 s, sparse 2.38 s; 1200
/// cells dense 24.2 s, sparse 4.9 s.
pub const AUTO_DENSE_MAX_DOFS_INTERNAL: usize = 1800;

/// How to evaluate the linear response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LinearMethod {
    /// The fastest path by measured cost: Krylov with substrate friction
    /// alone, at every size (60-point sweeps `1e-5..1e3` of relaxed
    /// disordered tilings, release build, 2 cores, dense / Krylov / sparse:
    /// 100 cells 0.048 / 0.020 / 0.13 s; 240 cells 0.28 / 0.044 / 0.80 s, a
    /// fluid at p0 = 3.95 0.22 / 0.066 / 0.70 s; 600 cells 2.8 / 0.10 /
    /// 3.2 s; 1200 cells 16.9 / 0.19 / 5.5 s; Krylov within 2e-11 of dense
    /// everywhere; hexagonal Nx = 51, 10608 dofs, Krylov 0.06-0.08 s vs
    /// sparse 26-31 s). With internal dissipation: dense up to
    /// [`AUTO_DENSE_MAX_DOFS_INTERNAL`], sparse above. Should the Krylov
    /// recurrence not converge within its iteration limit (e.g. an unstable
    /// state with eigenvalues `< 0` at low frequency), `Auto` falls back to
    /// the sparse path and reports [`LinearMethod::Sparse`] in
    /// [`super::LinearSweep::method`]. Where the full spectrum is wanted
    /// (phase, density of states, modes) ask for it: [`Spectrum`], or
    /// [`LinearMethod::Dense`].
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
        LinearMethod::Auto if !internal => LinearMethod::Krylov,
        LinearMethod::Auto if dofs <= AUTO_DENSE_MAX_DOFS_INTERNAL => LinearMethod::Dense,
        LinearMethod::Auto => LinearMethod::Sparse,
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
