//! Exact linear response `G*(omega)` of a force-free tissue, and of the
//! discrete Euler protocol `G*_dt(omega)`.
//!
//! # Continuous time
//!
//! `gamma du/dt = -H u + Xi e(t)` with `e = e0 e^{i omega t}` gives
//! `u = (H + i omega gamma)^{-1} Xi e` and
//! `G*(omega) = A + dsigma/dr . (H + i omega gamma)^{-1} Xi`.
//!
//! # Discrete Euler protocol
//!
//! Per step the affine increment to `e_{n+1}` is applied first, then
//! `r += (dt/gamma) F`; linearised in reference coordinates,
//! `u_{n+1} = u_n + (dt/gamma)(-H u_n + Xi e_{n+1})`. With
//! `e_n = e0 e^{i omega n dt}` and `u_n = U e^{i omega n dt}`:
//! `(gamma/dt)(e^{i omega dt} - 1) U + H U = Xi e0 e^{i omega dt}`, i.e.
//! `u_n = e^{i omega dt} (H + z I)^{-1} Xi e_n` with
//! `z = (gamma/dt)(e^{i omega dt} - 1)`. The sample of step `n + 1`
//! belongs to `e_{n+1}` and is ([`SampleOrder`]):
//! * `after` the step, `sigma = A e_{n+1} + dsigma/dr . u_{n+1}`:
//!   `G*_dt = A + e^{i omega dt} dsigma/dr . (H + z I)^{-1} Xi`;
//! * `before` it (the paper's code), `sigma = A e_{n+1} + dsigma/dr . u_n`:
//!   `G*_dt = A + dsigma/dr . (H + z I)^{-1} Xi` (prefactor 1).
//!
//! Both tend to `G*` as `dt -> 0` with an `O(omega dt)` error; they
//! differ from each other by the factor `e^{i omega dt}` on the
//! non-affine part.
//!
//! # Dissipation
//!
//! With the dissipation matrix `D` ([`crate::model::dissipation`]) the step
//! is `u_{n+1} = u_n + dt D^{-1}(-H u_n + Xi e_{n+1} - beta s_n)` with the
//! strain rate of the step `s_n = (e_{n+1} - e_n)/dt`, and the sample adds
//! the dissipative stress `d . (u_{n+1} - u_n)/dt + eta_a s_n` of that step
//! in both orderings. With `zeta = (e^{i omega dt} - 1)/dt`,
//! `s = zeta e^{-i omega dt}` and `p` as above:
//! `G*_dt = A + eta_a s + (p dsigma/dr + zeta d)^T (H + zeta D)^{-1}
//! (Xi - s beta)` ([`Shift::discrete`]); `D = gamma I`, `beta = d = 0`
//! gives the formulas above with `z = gamma zeta`.

use super::backend::{backend, ResponseBackend};
pub use super::backend::{
    resolve, LinearMethod, Stop, AUTO_DENSE_MAX_DOFS_INTERNAL, DENSE_MAX_DOFS,
};
use super::krylov::KrylovOptions;
pub use super::shift::{SampleOrder, Shift};
use super::spectrum::{Phase, Spectrum, SpectrumOptions};
use super::stability::{require_stable, StabilityOptions};
use super::RheologyError;
use crate::geometry::StrainMode;
use crate::model::second_derivatives;
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Options of a linear sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinearOptions {
    /// Evaluation path (default auto).
    pub method: LinearMethod,
    /// `Some(dt)`: the discrete Euler response `G*_dt`; `None`: continuous.
    pub dt: Option<f64>,
    /// Sampling order of the discrete response (default `after`; ignored
    /// in continuous time).
    pub sample: SampleOrder,
    /// Mode-analysis options of the dense path.
    pub spectrum: SpectrumOptions,
    /// Options of the Krylov path.
    pub krylov: KrylovOptions,
    /// Refuse a saddle point with [`RheologyError::Unstable`] (default
    /// `false`): the dense path reads the phase off the spectrum it computes
    /// anyway, the sparse and Krylov paths run the sparse check of
    /// [`super::stability`] first (relative tolerance
    /// `spectrum.zero_tolerance` on every path).
    pub require_stable: bool,
}

impl Default for LinearOptions {
    fn default() -> Self {
        LinearOptions {
            method: LinearMethod::Auto,
            dt: None,
            sample: SampleOrder::After,
            spectrum: SpectrumOptions::default(),
            krylov: KrylovOptions::default(),
            require_stable: false,
        }
    }
}

/// The modulus at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearPoint {
    /// Frequency (`K A0 / gamma`).
    pub omega: f64,
    /// `G'` (`K A0`).
    pub storage: f64,
    /// `G''` (`K A0`).
    pub loss: f64,
}

/// Result of a linear sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearSweep {
    /// Path actually used (dense, sparse or Krylov).
    pub method: LinearMethod,
    /// One point per frequency, in input order.
    pub points: Vec<LinearPoint>,
}

/// `G*(omega)` (or `G*_dt`) of `t` at every frequency. The tissue should be
/// force-free (see [`super::require_force_free`]).
pub fn sweep_linear(
    t: &Tissue,
    mode: StrainMode,
    omegas: &[f64],
    opts: &LinearOptions,
) -> Result<LinearSweep, RheologyError> {
    sweep_linear_stoppable(t, mode, omegas, opts, &|| false)
}

/// [`sweep_linear`], polling `stop` before each stage (second derivatives,
/// stability check, factorisation or eigendecomposition) and frequency.
pub fn sweep_linear_stoppable(
    t: &Tissue,
    mode: StrainMode,
    omegas: &[f64],
    opts: &LinearOptions,
    stop: &Stop<'_>,
) -> Result<LinearSweep, RheologyError> {
    if let Some(dt) = opts.dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(RheologyError::BadParameter(format!(
                "time step {dt} must be finite and > 0"
            )));
        }
    }
    sweep_impl(t, mode, omegas, &|_| opts.dt, opts, stop)
}

/// `G*_dt(omega)` of the discrete protocol with, at every frequency, the
/// time step the time-domain protocol uses ([`super::schedule`] with
/// `dt_max`, `None` for the paper's steps, and 25 samples a cycle) and the
/// sampling order `opts.sample`: the exact steady state of
/// [`super::oscillate`] with the same `dt` and `sample`. `opts.dt` is
/// ignored.
pub fn sweep_linear_discrete(
    t: &Tissue,
    mode: StrainMode,
    omegas: &[f64],
    dt_max: Option<f64>,
    opts: &LinearOptions,
) -> Result<LinearSweep, RheologyError> {
    sweep_linear_discrete_stoppable(t, mode, omegas, dt_max, opts, &|| false)
}

/// [`sweep_linear_discrete`], polling `stop` as [`sweep_linear_stoppable`].
pub fn sweep_linear_discrete_stoppable(
    t: &Tissue,
    mode: StrainMode,
    omegas: &[f64],
    dt_max: Option<f64>,
    opts: &LinearOptions,
    stop: &Stop<'_>,
) -> Result<LinearSweep, RheologyError> {
    let mut dts = Vec::with_capacity(omegas.len());
    for &w in omegas {
        dts.push(super::schedule(w, dt_max, 25)?.dt);
    }
    let lookup = |w: f64| omegas.iter().position(|&x| x == w).map(|i| dts[i]);
    sweep_impl(t, mode, omegas, &lookup, opts, stop)
}

fn sweep_impl(
    t: &Tissue,
    mode: StrainMode,
    omegas: &[f64],
    dt_of: &(dyn Fn(f64) -> Option<f64> + Sync),
    opts: &LinearOptions,
    stop: &Stop<'_>,
) -> Result<LinearSweep, RheologyError> {
    let check = || {
        if stop() {
            Err(RheologyError::Interrupted)
        } else {
            Ok(())
        }
    };
    check()?;
    let sd = second_derivatives(t, mode);
    let mut method = resolve(
        opts.method,
        sd.hessian.n,
        !sd.dissipation.is_substrate_only(),
    );
    check()?;
    if opts.require_stable && method != LinearMethod::Dense {
        let so = StabilityOptions {
            zero_tolerance: opts.spectrum.zero_tolerance,
            ..StabilityOptions::default()
        };
        // the check of the path taken (sparse Cholesky for Krylov and
        // sparse: a dense spectrum here would cost more than a small
        // system's whole Krylov sweep)
        require_stable(&sd, method, &so)?;
        check()?;
    }
    let shifts: Vec<Shift> = omegas
        .iter()
        .map(|&w| Shift::of(w, dt_of(w), opts.sample))
        .collect();
    let values = match method {
        LinearMethod::Dense | LinearMethod::Auto => {
            let spec = Spectrum::from_second_derivatives(&sd, &opts.spectrum)?;
            check()?;
            if opts.require_stable && spec.phase == Phase::Unstable {
                return Err(RheologyError::Unstable {
                    lambda_min: spec.modes[0].lambda,
                    tolerance: spec.zero_mode_tolerance,
                });
            }
            spec.responses(&shifts, stop)?
        }
        _ => {
            let run = |m| backend(&sd, m, &opts.spectrum, &opts.krylov)?.responses(&shifts, stop);
            match run(method) {
                // the Krylov recurrence may not converge (e.g. an unstable
                // state at low frequency): auto falls back to the sparse path
                Err(RheologyError::NotConverged { .. })
                    if method == LinearMethod::Krylov && opts.method == LinearMethod::Auto =>
                {
                    method = LinearMethod::Sparse;
                    run(method)?
                }
                r => r?,
            }
        }
    };
    let points = omegas
        .iter()
        .zip(values)
        .map(|(&omega, g)| LinearPoint {
            omega,
            storage: g.re,
            loss: g.im,
        })
        .collect();
    Ok(LinearSweep { method, points })
}
