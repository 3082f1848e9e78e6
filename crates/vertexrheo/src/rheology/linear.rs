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

use super::krylov::{KrylovOptions, KrylovResponse};
use super::sparse::SparseResponse;
use super::spectrum::{Phase, Spectrum, SpectrumOptions};
use super::stability::{require_stable, StabilityOptions};
use super::time_domain::SampleOrder;
use super::{RheologyError, C64};
use crate::geometry::StrainMode;
use crate::model::second_derivatives;
use crate::tissue::Tissue;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest number of degrees of freedom (`2 Nv`) for which
/// [`LinearMethod::Auto`] uses the dense modal path (measured crossover of
/// a 60-point sweep on 2 cores: 1848 dofs, dense 3.3 s, sparse 5.0 s).
pub const DENSE_MAX_DOFS: usize = 2500;

/// The factors of one frequency in the response of every back end,
/// `G = A + eta_a s + (p dsigma/dr + zeta d)^T (H + zeta D)^{-1} (Xi - s beta)`
/// (module docs, "Dissipation"): `zeta` multiplies the dissipation matrix,
/// `s` the strain-rate couplings, `p` the elastic stress of the non-affine
/// displacement. Continuous time: `zeta = s = i omega`, `p = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Factor of `D` (`K A0 / gamma0`).
    pub zeta: C64,
    /// Factor of the strain rate (`K A0 / gamma0`).
    pub rate: C64,
    /// Prefactor of the elastic non-affine stress.
    pub prefactor: C64,
}

impl Shift {
    /// Continuous time at frequency `omega`.
    pub fn continuous(omega: f64) -> Self {
        let iw = C64::new(0.0, omega);
        Shift {
            zeta: iw,
            rate: iw,
            prefactor: C64::new(1.0, 0.0),
        }
    }

    /// The discrete Euler protocol with step `dt` and sampling order
    /// `order`: `zeta = (e^{i omega dt} - 1)/dt`, `s = (1 - e^{-i omega
    /// dt})/dt` (the strain rate of a step is its strain increment over
    /// `dt`), `p = e^{i omega dt}` (`after`) or 1 (`before`).
    pub fn discrete(omega: f64, dt: f64, order: SampleOrder) -> Self {
        let (sn, c) = (omega * dt).sin_cos();
        // e^{i x} - 1 = (cos x - 1) + i sin x, with cos x - 1 = -2 sin^2(x/2)
        let h = (0.5 * omega * dt).sin();
        let zeta = C64::new(-2.0 * h * h, sn) / dt;
        let z = C64::new(c, sn);
        Shift {
            zeta,
            rate: zeta / z,
            prefactor: match order {
                SampleOrder::After => z,
                SampleOrder::Before => C64::new(1.0, 0.0),
            },
        }
    }

    /// The shift of frequency `omega`: discrete with `dt` when given.
    pub fn of(omega: f64, dt: Option<f64>, order: SampleOrder) -> Self {
        match dt {
            Some(dt) => Shift::discrete(omega, dt, order),
            None => Shift::continuous(omega),
        }
    }
}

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
    /// reports [`LinearMethod::Sparse`] in [`LinearSweep::method`].
    Auto,
    /// Eigendecomposition once, modal sum per frequency.
    Dense,
    /// Sparse complex LU per frequency (symbolic factorisation once).
    Sparse,
    /// One Lanczos recurrence for all frequencies ([`super::krylov`]).
    Krylov,
}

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

/// A request to stop a long computation, polled between its stages and
/// frequencies (e.g. set from a Ctrl-C handler); `true` stops it with
/// [`RheologyError::Interrupted`].
pub type Stop<'a> = dyn Fn() -> bool + Sync + 'a;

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
        require_stable(&sd, method, &so)?;
        check()?;
    }
    let point = |omega: f64, g: C64| LinearPoint {
        omega,
        storage: g.re,
        loss: g.im,
    };
    if method == LinearMethod::Krylov {
        match krylov_points(&sd, omegas, dt_of, opts) {
            Ok(points) => return Ok(LinearSweep { method, points }),
            Err(RheologyError::NotConverged { .. }) if opts.method == LinearMethod::Auto => {
                method = LinearMethod::Sparse;
            }
            Err(e) => return Err(e),
        }
    }
    let points = match method {
        LinearMethod::Krylov => unreachable!("handled above"),
        LinearMethod::Sparse => {
            let solver = SparseResponse::new(&sd)?;
            omegas
                .par_iter()
                .map(|&w| {
                    check()?;
                    let g = solver.response(&Shift::of(w, dt_of(w), opts.sample))?;
                    Ok(point(w, g))
                })
                .collect::<Result<Vec<_>, RheologyError>>()?
        }
        _ => {
            let spec = Spectrum::from_second_derivatives(&sd, &opts.spectrum)?;
            check()?;
            if opts.require_stable && spec.phase == Phase::Unstable {
                return Err(RheologyError::Unstable {
                    lambda_min: spec.modes[0].lambda,
                    tolerance: spec.zero_mode_tolerance,
                });
            }
            omegas
                .iter()
                .map(|&w| point(w, spec.response(&Shift::of(w, dt_of(w), opts.sample))))
                .collect()
        }
    };
    Ok(LinearSweep { method, points })
}

fn krylov_points(
    sd: &crate::model::SecondDerivatives,
    omegas: &[f64],
    dt_of: &(dyn Fn(f64) -> Option<f64> + Sync),
    opts: &LinearOptions,
) -> Result<Vec<LinearPoint>, RheologyError> {
    let solver = KrylovResponse::new(sd, &opts.krylov)?;
    let shifts: Vec<Shift> = omegas
        .iter()
        .map(|&w| Shift::of(w, dt_of(w), opts.sample))
        .collect();
    let sol = solver.responses(&shifts)?;
    Ok(omegas
        .iter()
        .zip(sol.values)
        .map(|(&omega, g)| LinearPoint {
            omega,
            storage: g.re,
            loss: g.im,
        })
        .collect())
}
