//! The time-domain oscillatory protocol of the paper: `e(t) = e0 sin(omega t)`,
//! affine increment then one Euler step per time step, stress sampled 25
//! times a cycle, block Fourier transform over blocks of 3 cycles until the
//! block estimates have reached the steady state.
//!
//! Time step (paper): `dt = 0.00866` for `omega < 29.02`, `0.000866` above
//! (units `gamma/(K A0)`); here it is lowered slightly so that a period is a
//! whole number of steps, that number being a multiple of the samples per
//! cycle (25) and at least 25. Step `n` (1-based) applies the affine
//! increment to `e_n = e0 sin(2 pi n / steps_per_cycle)` (phase computed
//! from the integer step count, so every cycle is sampled at identical
//! phases), then makes the Euler step; it ends at `t_n = n dt`.
//!
//! # Sampling order ([`SampleOrder`])
//!
//! A sample belongs to step `n` and to the strain `e_n`; it is the stress
//! either of the state after the Euler step (`after`, our default:
//! `sigma = A e_n + dsigma/dr . u_n`) or of the strained state *before*
//! it (`before`: `A e_n + dsigma/dr . u_{n-1}`), which is what the
//! paper's code (RheoVM) records: its integrator computes forces and
//! cell stresses at the current positions, then moves the vertices, and
//! the run script writes the stored stresses after the step. The exact
//! steady states of the two orderings differ by the factor `e^{i omega dt}`
//! on the non-affine part ([`crate::rheology::linear`]); both are
//! `O(omega dt)` from the continuous `G*(omega)`.
//!
//! # Steady state
//!
//! After a block closes, the run has reached the steady state when both
//! 1. the successive-block test holds: `|G*_n - G*_{n-1}| <= rel_tol |G*_n|`;
//! 2. the block started after the settling time `t_s`
//!    ([`TimeDomainParams::settle_time`], default [`settling_time`]).
//!
//! Test 1 alone is not sound when a block is short compared with the slow
//! relaxation times: a transient `e^{-t/tau}` changes successive block
//! estimates by only `~ T_block / tau` of its size, so at `omega = 100`
//! (hexagonal solid, 240 cells, `tau = 2.93`, blocks of 0.19) two blocks
//! of 3 cycles agreed to `5e-7` while `G''` was still `7.6e-4` off.
//!
//! Test 2 bounds the transient itself. Starting from rest, the transient of
//! the stress is a sum over the modes coupled to the strain; mode `n`
//! starts at most at `g_n e0` (its relaxation weight: the steady amplitude
//! `g_n lambda_n e0 / |lambda_n + i omega gamma| <= g_n e0`) and decays as
//! `e^{-t/tau_n}`, so a block starting at `t` is off by at most
//! `2 sum_n g_n e^{-t/tau_n}` (the factor 2 is `1/|e~|`). The settling time
//! is the first `t` at which this bound is `<= rel_tol |G*(omega)|`, with
//! the relaxation spectrum `(tau_n, g_n)` and `G*` of the same modes: the
//! Gauss-quadrature spectrum of a Lanczos recurrence from `Xi`
//! ([`crate::rheology::krylov::coupled_relaxation_spectrum`], exact when
//! the strain couples to few distinct eigenvalues, as in the hexagonal
//! solid), or the dense [`crate::rheology::Spectrum`] passed by the caller
//! through [`settling_time`]. The bound is conservative by the factor
//! `|1 + i omega tau_n|` at high frequency, which keeps the small `G''`
//! accurate there too. No coupled mode (an affine response): `t_s = 0`.
//! The test costs nothing when a block is longer than `t_s` (low
//! frequency) and about `t_s / T_cycle` cycles at high frequency
//! (hexagonal solid, 240 cells, `t_s = 39`: 630 cycles at `omega = 100`,
//! 6300 at `1e3`).
//!
//! The discrete scheme's exact steady-state response is
//! [`crate::rheology::linear`]'s `G*_dt` (for either ordering); it differs
//! from the continuous `G*(omega)` by `O(omega dt)`.

use super::blocks::{BlockEstimate, BlockFourier};
use super::engine::OscillatoryEngine;
use super::krylov::{coupled_relaxation_spectrum, COUPLED_RATE_STEPS};
use super::spectrum::{Spectrum, SpectrumOptions};
use super::{RheologyError, C64};
use crate::geometry::{inverse, StrainMode};
use crate::model::second_derivatives;
use crate::t1::{t1_sweep, T1Event, T1Params};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Frequency above which the paper uses the smaller time step.
pub const OMEGA_SMALL_STEP: f64 = 29.02;

pub use super::shift::SampleOrder;

/// Parameters of the time-domain protocol (also the TOML schema; every
/// field has a default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeDomainParams {
    /// Strain amplitude `e0` (default 1e-7).
    pub amplitude: f64,
    /// Largest time step in `gamma/(K A0)`; `None` for the paper's choice
    /// (0.00866 below `omega = 29.02`, 0.000866 above).
    pub dt: Option<f64>,
    /// Stress samples per cycle (default 25).
    pub samples_per_cycle: usize,
    /// Cycles per Fourier block (default 3).
    pub cycles_per_block: usize,
    /// When the stress is sampled: `after` the Euler update (default) or
    /// `before` it, as the paper's code does (module docs).
    pub sample: SampleOrder,
    /// Steady state, test 1: relative change of `G*` between successive
    /// blocks at most this (default 1e-6); also the accuracy the settling
    /// time asks for (module docs, "Steady state").
    pub rel_tol: f64,
    /// Steady state, test 2: the settling time `t_s` (`gamma/(K A0)`) after
    /// which a block must start; `None` (default) to compute it with
    /// [`settling_time`] from a Lanczos estimate of the relaxation spectrum
    /// ([`crate::rheology::krylov::COUPLED_RATE_STEPS`] steps); `Some(0.0)`
    /// turns the test off (the successive-block test alone, as before
    /// issue 14).
    pub settle_time: Option<f64>,
    /// Largest number of cycles (default 100000); reaching it is reported
    /// as `converged = false`, never silently.
    pub max_cycles: usize,
    /// T1 transitions during the protocol (the paper allows them; default
    /// the FIRE rule, threshold `0.01 sqrt(A0)`), checked at every stress
    /// sample; `None` keeps the topology fixed. A T1 is performed on the
    /// current (strained) state, which then becomes the engine's new
    /// reference at the same strain; without short junctions the run is
    /// unchanged.
    pub t1: Option<T1Params>,
}

impl Default for TimeDomainParams {
    fn default() -> Self {
        TimeDomainParams {
            amplitude: 1e-7,
            dt: None,
            samples_per_cycle: 25,
            cycles_per_block: 3,
            sample: SampleOrder::After,
            rel_tol: 1e-6,
            settle_time: None,
            max_cycles: 100_000,
            t1: Some(T1Params::default()),
        }
    }
}

/// Settling time (`gamma/(K A0)`) of the steady-state test 2 (module docs)
/// for relaxation spectrum `relaxation` (`(tau_n, g_n)`, as
/// [`crate::rheology::Spectrum::relaxation_spectrum`]), affine modulus
/// `affine`, frequency `omega` and tolerance `rel_tol`: the first `t >= 0`
/// with `2 sum_n |g_n| e^{-t/tau_n} <= rel_tol |G*(omega)|`,
/// `G* = A - sum_n g_n / (1 + i omega tau_n)`. Modes with `tau <= 0` or
/// non-finite are ignored (zero or negative eigenvalues: no decay to wait
/// for); 0 when nothing is coupled.
pub fn settling_time(relaxation: &[(f64, f64)], affine: f64, omega: f64, rel_tol: f64) -> f64 {
    let modes: Vec<(f64, f64)> = relaxation
        .iter()
        .copied()
        .filter(|&(tau, g)| tau.is_finite() && tau > 0.0 && g.is_finite() && g != 0.0)
        .collect();
    if modes.is_empty() {
        return 0.0;
    }
    let mut g_star = C64::new(affine, 0.0);
    for &(tau, g) in &modes {
        g_star -= C64::new(g, 0.0) / C64::new(1.0, omega * tau);
    }
    let target = rel_tol * g_star.norm().max(f64::MIN_POSITIVE);
    let bound = |t: f64| {
        2.0 * modes
            .iter()
            .map(|&(tau, g)| g.abs() * (-t / tau).exp())
            .sum::<f64>()
    };
    let b0 = bound(0.0);
    if b0 <= target {
        return 0.0;
    }
    // the bound is at most b0 e^{-t/tau_max}
    let tau_max = modes.iter().map(|m| m.0).fold(0.0, f64::max);
    let (mut lo, mut hi) = (0.0, tau_max * (b0 / target).ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if bound(mid) <= target {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    hi
}

/// The time grid of one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Schedule {
    /// Time step used (`gamma/(K A0)`).
    pub dt: f64,
    /// Steps per cycle (a multiple of the samples per cycle).
    pub steps_per_cycle: usize,
    /// Steps between samples.
    pub steps_per_sample: usize,
}

/// The time grid for frequency `omega`: the largest `dt <= dt_max` (paper's
/// default when `dt_max` is `None`) with a whole number of steps per
/// period that is a multiple of `samples_per_cycle`.
pub fn schedule(
    omega: f64,
    dt_max: Option<f64>,
    samples_per_cycle: usize,
) -> Result<Schedule, RheologyError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "frequency {omega} must be finite and > 0"
        )));
    }
    if samples_per_cycle == 0 {
        return Err(RheologyError::BadParameter(
            "samples per cycle must be >= 1".into(),
        ));
    }
    let dt0 = dt_max.unwrap_or(if omega < OMEGA_SMALL_STEP {
        0.00866
    } else {
        0.000866
    });
    if !(dt0.is_finite() && dt0 > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "time step {dt0} must be finite and > 0"
        )));
    }
    let period = 2.0 * std::f64::consts::PI / omega;
    let per = samples_per_cycle as f64;
    // small slack so that an exact multiple is not pushed up by round-off
    let blocks = ((period / dt0) / per * (1.0 - 1e-12)).ceil().max(1.0);
    if blocks * per > 1e12 {
        return Err(RheologyError::BadParameter(format!(
            "omega = {omega} needs {:.1e} steps per cycle",
            blocks * per
        )));
    }
    let steps_per_sample = blocks as usize;
    let steps_per_cycle = steps_per_sample * samples_per_cycle;
    Ok(Schedule {
        dt: period / steps_per_cycle as f64,
        steps_per_cycle,
        steps_per_sample,
    })
}

/// Result of the time-domain protocol at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeDomainResult {
    /// The dissipative part of `storage` (`K A0`), from the dissipative
    /// stress of the same blocks (0 with substrate friction alone); the
    /// elastic part is `storage - dissipative_storage`.
    pub dissipative_storage: f64,
    /// The dissipative part of `loss` (`K A0`).
    pub dissipative_loss: f64,
    /// Frequency `omega` (`K A0 / gamma`).
    pub omega: f64,
    /// Storage modulus `G'` of the last block (`K A0`).
    pub storage: f64,
    /// Loss modulus `G''` of the last block (`K A0`, `>= 0`).
    pub loss: f64,
    /// Time grid used.
    pub schedule: Schedule,
    /// Cycles simulated.
    pub cycles: usize,
    /// Whether the steady state was reached (two successive blocks agreed
    /// within `rel_tol`, the last one starting after the settling time).
    pub converged: bool,
    /// Sampling order used.
    pub sample: SampleOrder,
    /// Settling time used (`gamma/(K A0)`).
    pub settle_time: f64,
    /// Relative change between the last two blocks.
    pub last_change: Option<f64>,
    /// Conjugate stress of the reference state, subtracted from the
    /// samples (`K A0`).
    pub reference_stress: f64,
    /// Every block's estimate.
    pub blocks: Vec<BlockEstimate>,
    /// T1 transitions attempted during the run (time in `gamma/(K A0)`,
    /// vertices, cells, outcome).
    pub t1_events: Vec<T1Event>,
}

impl TimeDomainResult {
    /// `G' + i G''`.
    pub fn modulus(&self) -> C64 {
        C64::new(self.storage, self.loss)
    }
}

/// One stress sample of the protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since the start (`gamma/(K A0)`).
    pub time: f64,
    /// Applied strain `e0 sin(omega t)`.
    pub strain: f64,
    /// Measured conjugate stress (elastic plus dissipative) minus that of
    /// the reference state (`K A0`).
    pub stress: f64,
    /// Its dissipative part (`K A0`; 0 with substrate friction alone).
    pub dissipative: f64,
}

/// Run the oscillatory protocol on `t` (taken as the reference state, which
/// should be force-free) at frequency `omega`.
pub fn oscillate(
    t: &Tissue,
    mode: StrainMode,
    omega: f64,
    params: &TimeDomainParams,
) -> Result<TimeDomainResult, RheologyError> {
    oscillate_observed(t, mode, omega, params, &mut |_| {})
}

/// [`oscillate`], handing every stress sample to `on_sample` as it is
/// taken (for plots of the signal; the protocol is unchanged).
pub fn oscillate_observed(
    t: &Tissue,
    mode: StrainMode,
    omega: f64,
    params: &TimeDomainParams,
    on_sample: &mut dyn FnMut(Sample),
) -> Result<TimeDomainResult, RheologyError> {
    let r = oscillate_interruptible(t, mode, omega, params, on_sample, &|| false)?;
    Ok(r.expect("never stopped"))
}

/// [`oscillate_observed`] that gives up, returning `Ok(None)`, as soon as
/// `stop()` returns true; it is asked at every stress sample (25 times a
/// cycle), so that a caller can interrupt a long run (the Python package's
/// Ctrl-C). The protocol is otherwise unchanged.
pub fn oscillate_interruptible(
    t: &Tissue,
    mode: StrainMode,
    omega: f64,
    params: &TimeDomainParams,
    on_sample: &mut dyn FnMut(Sample),
    stop: &dyn Fn() -> bool,
) -> Result<Option<TimeDomainResult>, RheologyError> {
    let p = params;
    if !(p.amplitude.is_finite() && p.amplitude > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "strain amplitude {} must be finite and > 0",
            p.amplitude
        )));
    }
    t.dissipation
        .validate()
        .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
    if p.cycles_per_block == 0 || p.max_cycles < 2 * p.cycles_per_block {
        return Err(RheologyError::BadParameter(format!(
            "need cycles_per_block >= 1 and max_cycles >= 2 blocks (got {} and {})",
            p.cycles_per_block, p.max_cycles
        )));
    }
    if !(p.rel_tol.is_finite() && p.rel_tol > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "relative tolerance {} must be finite and > 0",
            p.rel_tol
        )));
    }
    if let Some(ts) = p.settle_time {
        if !(ts.is_finite() && ts >= 0.0) {
            return Err(RheologyError::BadParameter(format!(
                "settling time {ts} must be finite and >= 0"
            )));
        }
    }
    if let Some(t1) = &p.t1 {
        t1.validate().map_err(RheologyError::BadParameter)?;
    }
    let sched = schedule(omega, p.dt, p.samples_per_cycle)?;
    let settle_time = match p.settle_time {
        Some(ts) => ts,
        None => {
            let sd = second_derivatives(t, mode);
            let spectrum = if sd.dissipation.is_substrate_only() {
                coupled_relaxation_spectrum(&sd, sd.dissipation.params.friction, COUPLED_RATE_STEPS)
            } else if sd.hessian.n <= super::DENSE_MAX_DOFS {
                // internal dissipation: the exact spectrum of H v = lambda D v
                Spectrum::from_second_derivatives(&sd, &SpectrumOptions::default())?
                    .relaxation_spectrum()
            } else {
                // the relaxation times of `D V = -H u` are at most those with
                // the friction `d_max >= lambda_max(D)`: a conservative bound
                coupled_relaxation_spectrum(&sd, sd.dissipation.d_max, COUPLED_RATE_STEPS)
            };
            settling_time(&spectrum, sd.affine_modulus, omega, p.rel_tol)
        }
    };
    let block_time = sched.dt * (sched.steps_per_cycle * p.cycles_per_block) as f64;
    let mut engine = OscillatoryEngine::new(t, mode)?;
    // the engine's reference state (replaced after a T1)
    let mut reference = t.clone();
    let mut t1_events = Vec::new();
    // reference-state stress, subtracted from every sample (the transform
    // over whole cycles would also remove it; subtracting keeps the summed
    // signal at the size of the response, ~A e0)
    let reference_stress = engine.stress();
    let mut fourier = BlockFourier::new(p.samples_per_cycle * p.cycles_per_block);
    let mut fourier_d = BlockFourier::new(p.samples_per_cycle * p.cycles_per_block);
    let two_pi = 2.0 * std::f64::consts::PI;
    let nc = sched.steps_per_cycle;
    let mut converged = false;
    let mut cycles = 0;
    'outer: while cycles < p.max_cycles {
        let mut until_sample = sched.steps_per_sample;
        for k in 1..=nc {
            let phase = two_pi * k as f64 / nc as f64;
            let e = p.amplitude * phase.sin();
            until_sample -= 1;
            let sampled = if until_sample > 0 {
                engine.step(e, sched.dt);
                None
            } else if p.sample == SampleOrder::Before {
                Some(engine.step_sampling_before(e, sched.dt))
            } else {
                engine.step(e, sched.dt);
                Some(engine.stress())
            };
            if let Some(stress) = sampled {
                until_sample = sched.steps_per_sample;
                if stop() {
                    return Ok(None);
                }
                if engine.failed() {
                    return Err(RheologyError::DissipationSolve(cycles));
                }
                let s = stress - reference_stress;
                if !s.is_finite() {
                    return Err(RheologyError::NonFinite(cycles));
                }
                let dissipative = engine.dissipative_stress();
                let time = (cycles * nc + k) as f64 * sched.dt;
                on_sample(Sample {
                    time,
                    strain: e,
                    stress: s,
                    dissipative,
                });
                if let Some(t1) = &p.t1 {
                    if let Some(next) =
                        t1_on_current_state(&reference, &engine, mode, e, t1, time, &mut t1_events)
                    {
                        engine = OscillatoryEngine::new(&next, mode)?.at_strain(e);
                        reference = next;
                    }
                }
                fourier_d.push(phase, e, dissipative);
                if let Some(b) = fourier.push(phase, e, s) {
                    // the block's start time (blocks are numbered from 1)
                    let started = (b.block - 1) as f64 * block_time;
                    if b.rel_change.is_some_and(|c| c <= p.rel_tol) && started >= settle_time {
                        converged = true;
                        cycles += 1;
                        break 'outer;
                    }
                }
            }
        }
        cycles += 1;
    }
    let last = *fourier.last().expect("at least two blocks were closed");
    let last_d = fourier_d.last().map(|b| b.modulus()).unwrap_or_default();
    Ok(Some(TimeDomainResult {
        omega,
        storage: last.storage,
        loss: last.loss,
        dissipative_storage: last_d.re,
        dissipative_loss: last_d.im,
        schedule: sched,
        cycles,
        converged,
        sample: p.sample,
        settle_time,
        last_change: last.rel_change,
        reference_stress,
        blocks: fourier.blocks().to_vec(),
        t1_events,
    }))
}

/// T1s due in the current state `F(e) (R + w)` of the engine. If one was
/// performed, returns the new reference state `F(e)^{-1}` of the changed
/// tissue (so that the engine continues at the same strain).
pub(super) fn t1_on_current_state(
    reference: &Tissue,
    engine: &OscillatoryEngine,
    mode: StrainMode,
    e: f64,
    params: &T1Params,
    time: f64,
    log: &mut Vec<T1Event>,
) -> Option<Tissue> {
    // cheap test first, on the engine's own state
    if engine.shortest_junction(e) >= params.threshold {
        return None;
    }
    let w = engine.nonaffine();
    let mut current = reference.clone();
    for (r, d) in current.positions.iter_mut().zip(w) {
        r[0] += d[0];
        r[1] += d[1];
    }
    let f = mode.gradient(e);
    current.deform(&f).ok()?;
    let events = t1_sweep(&mut current, params);
    let performed = events.iter().any(|ev| ev.changed_topology());
    log.extend(events.into_iter().map(|ev| T1Event { time, ..ev }));
    if !performed {
        return None;
    }
    current.deform(&inverse(&f)?).ok()?;
    Some(current)
}
