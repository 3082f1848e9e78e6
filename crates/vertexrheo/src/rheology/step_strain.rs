//! Step strain (stress relaxation): an affine step of box and vertices to
//! strain `E0` at `t = 0`, then overdamped relaxation at fixed box; the
//! relaxation modulus `G(t) = (sigma(t) - sigma_0)/E0` (`K A0`).
//!
//! # Protocol
//!
//! The time-domain engine ([`super::OscillatoryEngine`]): its first step
//! applies the affine increment `0 -> E0` and one Euler step, every later
//! step only an Euler step (the strain is held). The stress is sampled
//! after the update at the step nearest each requested time, minus that of
//! an unstrained control run of the same steps (which removes the drift
//! from a residual force of the reference state). With internal
//! dissipation the first step has the strain rate `E0/dt`, whose
//! dissipative stress is the discrete image of the parallel dashpot's
//! `eta_inf delta(t)`; it is in the first sample only. T1 transitions are
//! checked at every sample and every [`T1_CHECK_STEPS`] steps.
//!
//! # Exact linear response
//!
//! From the relaxation spectrum ([`super::Spectrum`]):
//! `G(t) = G_eq + sum_n g_n e^{-t/tau_n}` for `t > 0`
//! ([`relaxation_modulus`]). The discrete Euler scheme with step `dt` is
//! exact mode by mode ([`relaxation_modulus_discrete`]): with
//! `D`-normalised modes (`H v = lambda (D/gamma) v`), the amplitude obeys
//! `c_{n+1} = (1 - lambda dt/gamma) c_n + (dt/gamma)(Xi_n E0 - beta_n s_n)`,
//! `s_0 = E0/dt`, `s_n = 0` after, and the sample after step `n + 1` is
//! `A E0 + sum (dsigma_n c_{n+1} + d_n (c_{n+1} - c_n)/dt) + eta_a s_n`.

use super::engine::OscillatoryEngine;
use super::spectrum::Spectrum;
use super::time_domain::t1_on_current_state;
use super::RheologyError;
use crate::geometry::StrainMode;
use crate::t1::{T1Event, T1Params};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Parameters of the step-strain protocol (also the TOML schema).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepStrainParams {
    /// Strain step `E0` (default 1e-7, the linear regime; `|E0| <= 1`,
    /// non-zero).
    pub strain: f64,
    /// Last sample time `t_max` (`gamma0/(K A0)`, default 100).
    pub t_max: f64,
    /// Number of samples, log-spaced from `dt` to `t_max` (default 50;
    /// samples that round to the same step are merged).
    pub points: usize,
    /// Time step (`gamma0/(K A0)`, default 0.00866, the paper's).
    pub dt: f64,
    /// T1 transitions during the relaxation (default the relaxation's rule
    /// at threshold `0.01 sqrt(A0)`; `None` keeps the topology).
    pub t1: Option<T1Params>,
}

impl Default for StepStrainParams {
    fn default() -> Self {
        StepStrainParams {
            strain: 1e-7,
            t_max: 100.0,
            points: 50,
            dt: 0.00866,
            t1: Some(T1Params::default()),
        }
    }
}

/// The measured relaxation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepStrainResult {
    /// Strain mode.
    pub mode: StrainMode,
    /// Strain step.
    pub strain: f64,
    /// Time step used.
    pub dt: f64,
    /// Step index of each sample (its time is `step dt`).
    pub steps: Vec<usize>,
    /// Sample times (`gamma0/(K A0)`).
    pub time: Vec<f64>,
    /// `G(t) = (sigma(t) - sigma_0)/E0` (`K A0`).
    pub relaxation_modulus: Vec<f64>,
    /// T1 transitions performed or skipped, with their times.
    pub t1_events: Vec<T1Event>,
}

impl StepStrainParams {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), RheologyError> {
        let bad = |m: String| Err(RheologyError::BadParameter(m));
        if !(self.strain.is_finite() && self.strain != 0.0 && self.strain.abs() <= 1.0) {
            return bad(format!(
                "strain step {} must be non-zero, finite and |E0| <= 1",
                self.strain
            ));
        }
        validate_schedule(self.dt, self.t_max, self.points)?;
        if let Some(t1) = &self.t1 {
            t1.validate().map_err(RheologyError::BadParameter)?;
        }
        Ok(())
    }

    /// The sampled step indices: `points` log-spaced times from `dt` to
    /// `t_max`, rounded to steps, duplicates merged.
    pub fn sample_steps(&self) -> Vec<usize> {
        log_sample_steps(self.dt, self.t_max, self.points)
    }
}

/// Check a sampling schedule: time step `dt > 0`, `t_max >= dt`, at most
/// `1e9` steps, at least one sample.
pub(super) fn validate_schedule(dt: f64, t_max: f64, points: usize) -> Result<(), RheologyError> {
    let bad = |m: String| Err(RheologyError::BadParameter(m));
    if !(dt.is_finite() && dt > 0.0) {
        return bad(format!("time step {dt} must be finite and > 0"));
    }
    if !(t_max.is_finite() && t_max >= dt) {
        return bad(format!(
            "t_max {t_max} must be finite and >= the time step {dt}"
        ));
    }
    if t_max / dt > 1e9 {
        return bad(format!(
            "t_max/dt = {:.3e} steps is more than 1e9",
            t_max / dt
        ));
    }
    if points == 0 {
        return bad("at least one sample is needed".into());
    }
    Ok(())
}

/// `points` log-spaced sample steps from `1` to `round(t_max/dt)`,
/// duplicates merged.
pub(super) fn log_sample_steps(dt: f64, t_max: f64, points: usize) -> Vec<usize> {
    let last = (t_max / dt).round().max(1.0) as usize;
    let mut out: Vec<usize> = (0..points)
        .map(|k| {
            if points == 1 {
                return last;
            }
            let x = k as f64 / (points - 1) as f64;
            ((last as f64).powf(x)).round().max(1.0) as usize
        })
        .collect();
    out.dedup();
    out
}

/// Run the step-strain protocol on `t` (the reference state, force-free).
pub fn step_strain(
    t: &Tissue,
    mode: StrainMode,
    p: &StepStrainParams,
) -> Result<StepStrainResult, RheologyError> {
    step_strain_stoppable(t, mode, p, &|| false)
}

/// Steps between two polls of the stop request of
/// [`step_strain_stoppable`].
pub const STOP_POLL_STEPS: usize = 1000;

/// Steps between two T1 checks of the step-strain and creep protocols
/// (besides the check at every sample): the samples are log-spaced, so
/// late gaps hold thousands of steps in which a junction could shrink
/// through zero unchecked.
pub const T1_CHECK_STEPS: usize = 25;

/// The T1 check of the step-strain and creep protocols on the engine's
/// current state at strain `e`: if a T1 was performed, the changed state
/// becomes the engine's reference at the same strain and `true` is
/// returned (the caller's control run no longer applies).
pub(super) fn t1_check(
    reference: &mut Tissue,
    engine: &mut OscillatoryEngine,
    mode: StrainMode,
    e: f64,
    t1: &T1Params,
    time: f64,
    log: &mut Vec<T1Event>,
) -> Result<bool, RheologyError> {
    match t1_on_current_state(reference, engine, mode, e, t1, time, log) {
        Some(next) => {
            *engine = OscillatoryEngine::new(&next, mode)?.at_strain(e);
            *reference = next;
            Ok(true)
        }
        None => Ok(false),
    }
}

/// [`step_strain`], polling `stop` every [`STOP_POLL_STEPS`] steps and at
/// every sample; `true` ends it with [`RheologyError::Interrupted`].
pub fn step_strain_stoppable(
    t: &Tissue,
    mode: StrainMode,
    p: &StepStrainParams,
    stop: &super::Stop<'_>,
) -> Result<StepStrainResult, RheologyError> {
    p.validate()?;
    let steps = p.sample_steps();
    let mut engine = OscillatoryEngine::new(t, mode)?;
    // the unstrained control: a residual force `f` of the reference state
    // drifts the stress by `~ f t`, which does not drop out of a step
    // response as it does out of the oscillatory transform; the control
    // runs the same steps at zero strain and its stress is subtracted
    // (until a T1 changes the topology; then the reference stress is)
    let mut control = Some(OscillatoryEngine::new(t, mode)?);
    let reference_stress = engine.stress();
    let mut reference = t.clone();
    let mut t1_events = Vec::new();
    let mut modulus = Vec::with_capacity(steps.len());
    let last = steps.last().copied().unwrap_or(0);
    let mut samples = steps.iter().copied().peekable();
    for n in 1..=last {
        engine.step(p.strain, p.dt);
        if let Some(c) = control.as_mut() {
            c.step(0.0, p.dt);
        }
        if n.is_multiple_of(STOP_POLL_STEPS) && stop() {
            return Err(RheologyError::Interrupted);
        }
        let sampled = samples.next_if_eq(&n).is_some();
        if sampled {
            if stop() {
                return Err(RheologyError::Interrupted);
            }
            if engine.failed() || control.as_ref().is_some_and(|c| c.failed()) {
                return Err(RheologyError::DissipationSolve(n));
            }
            let base = match control.as_mut() {
                Some(c) => c.stress(),
                None => reference_stress,
            };
            let g = (engine.stress() - base) / p.strain;
            if !g.is_finite() {
                return Err(RheologyError::NonFinite(n));
            }
            modulus.push(g);
        }
        if let Some(t1) =
            p.t1.as_ref()
                .filter(|_| sampled || n.is_multiple_of(T1_CHECK_STEPS))
        {
            let time = n as f64 * p.dt;
            if t1_check(
                &mut reference,
                &mut engine,
                mode,
                p.strain,
                t1,
                time,
                &mut t1_events,
            )? {
                control = None;
            }
        }
    }
    Ok(StepStrainResult {
        mode,
        strain: p.strain,
        dt: p.dt,
        time: steps.iter().map(|&s| s as f64 * p.dt).collect(),
        steps,
        relaxation_modulus: modulus,
        t1_events,
    })
}

/// The exact linear relaxation modulus `G_eq + sum_n g_n e^{-t/tau_n}` at
/// each `t > 0` (`K A0`).
pub fn relaxation_modulus(s: &Spectrum, times: &[f64]) -> Vec<f64> {
    let modes = s.relaxation_spectrum();
    let g_eq = s.equilibrium_modulus();
    times
        .iter()
        .map(|&t| {
            g_eq + modes
                .iter()
                .map(|&(tau, g)| g * (-t / tau).exp())
                .sum::<f64>()
        })
        .collect()
}

/// The exact linear response of the discrete protocol (module docs) after
/// each step in `steps` (ascending), time step `dt`.
pub fn relaxation_modulus_discrete(s: &Spectrum, dt: f64, steps: &[usize]) -> Vec<f64> {
    let gamma = s.friction;
    let modes = s.discrete_modes();
    let mut c = vec![0.0; modes.len()];
    let mut out = Vec::with_capacity(steps.len());
    let mut n = 0usize;
    // per unit strain step: s_0 = 1/dt
    let mut delta_stress = 0.0;
    for &target in steps {
        while n < target {
            let rate = if n == 0 { 1.0 / dt } else { 0.0 };
            delta_stress = s.affine_modulus + s.affine_viscosity * rate;
            for (ck, &[lambda, xi, dsigma, beta, d]) in c.iter_mut().zip(&modes) {
                let next = (1.0 - lambda * dt / gamma) * *ck + (dt / gamma) * (xi - beta * rate);
                delta_stress += dsigma * next + d * (next - *ck) / dt;
                *ck = next;
            }
            n += 1;
        }
        out.push(delta_stress);
    }
    out
}
