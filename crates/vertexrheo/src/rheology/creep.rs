//! Creep under an imposed stress: the box strain is a dynamical variable,
//! chosen at every step so that the tissue's stress equals `S0`; the creep
//! compliance `J(t) = e(t)/S0` (`1/(K A0)`).
//!
//! # Protocol
//!
//! The time-domain engine ([`super::OscillatoryEngine`]) with stress
//! control ([`super::OscillatoryEngine::step_at_stress`]): at step `n + 1`
//! the strain `e_{n+1}` is the one at which the stress measured by the step
//! (the conjugate stress of the strained state before the Euler update,
//! plus the dissipative stress of the step's velocity: the `before` sample)
//! equals `sigma_0 + S0`, found by Newton iteration with the derivative
//! `d sigma/d e` at fixed vertices (the affine modulus, plus `eta_a/dt`
//! with internal dissipation; initialised by a finite difference and kept
//! up to date by secants), starting from the linear extrapolation of the
//! last two strains; then the Euler step. `sigma_0` is the stress of an
//! unstrained control run of the same steps (as in the step-strain
//! protocol: a residual force of the reference state drifts the stress as
//! `~ f t`), until a T1 changes the topology; then the reference-state
//! stress. T1 transitions are checked at every sample and every
//! [`super::step_strain::T1_CHECK_STEPS`] steps. The run ends at
//! `t_max`, or early when `|e|` exceeds `strain_max` (a fluid flowing, or a
//! solid yielding), which is reported ([`CreepEnd`]).
//!
//! # Exact linear response
//!
//! Continuous: [`super::Retardation`] (`J(t) = J_e + t/eta_0 - sum_k j_k
//! e^{-t/lambda_k}` from the relaxation spectrum). Discrete
//! ([`creep_compliance_discrete`]): with the `D`-normalised modes of
//! [`super::Spectrum::discrete_modes`], the amplitudes obey
//! `c_{n+1} = (1 - lambda dt/gamma) c_n + (dt/gamma)(Xi e_{n+1} - beta r)`,
//! `r = (e_{n+1} - e_n)/dt`, and the held stress
//! `A e_{n+1} + sum dsigma c_n + eta_a r + sum d (c_{n+1} - c_n)/dt = S0` is
//! affine in `e_{n+1}`, which is therefore solved exactly at every step.

use super::engine::OscillatoryEngine;
use super::spectrum::Spectrum;
use super::step_strain::{
    log_sample_steps, t1_check, validate_schedule, STOP_POLL_STEPS, T1_CHECK_STEPS,
};
use super::RheologyError;
use crate::geometry::StrainMode;
use crate::t1::{T1Event, T1Params};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Parameters of the creep protocol (also the TOML schema).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CreepParams {
    /// Imposed stress `S0` above the reference-state stress (`K A0`;
    /// default 1e-7, the linear regime; non-zero, `|S0| <= 10`).
    pub stress: f64,
    /// Last sample time `t_max` (`gamma0/(K A0)`, default 100).
    pub t_max: f64,
    /// Number of samples, log-spaced from `dt` to `t_max` (default 50;
    /// samples that round to the same step are merged).
    pub points: usize,
    /// Time step (`gamma0/(K A0)`, default 0.00866, the paper's).
    pub dt: f64,
    /// Relative tolerance of the stress control (default 1e-9 of `|S0|`;
    /// at the round-off of the stress evaluation, below
    /// [`super::engine::CONTROL_NOISE`], the control stops when it no
    /// longer improves).
    pub rel_tol: f64,
    /// The run ends early when `|e|` exceeds this (default 2).
    pub strain_max: f64,
    /// T1 transitions (default the relaxation's rule at threshold
    /// `0.01 sqrt(A0)`; `None` keeps the topology).
    pub t1: Option<T1Params>,
}

impl Default for CreepParams {
    fn default() -> Self {
        CreepParams {
            stress: 1e-7,
            t_max: 100.0,
            points: 50,
            dt: 0.00866,
            rel_tol: 1e-9,
            strain_max: 2.0,
            t1: Some(T1Params::default()),
        }
    }
}

impl CreepParams {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), RheologyError> {
        let bad = |m: String| Err(RheologyError::BadParameter(m));
        if !(self.stress.is_finite() && self.stress != 0.0 && self.stress.abs() <= 10.0) {
            return bad(format!(
                "imposed stress {} must be non-zero, finite and |S0| <= 10 K A0",
                self.stress
            ));
        }
        validate_schedule(self.dt, self.t_max, self.points)?;
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return bad(format!(
                "stress-control tolerance {} must be in (0, 1)",
                self.rel_tol
            ));
        }
        if !(self.strain_max.is_finite() && self.strain_max > 0.0 && self.strain_max <= 100.0) {
            return bad(format!(
                "strain limit {} must be in (0, 100]",
                self.strain_max
            ));
        }
        if let Some(t1) = &self.t1 {
            t1.validate().map_err(RheologyError::BadParameter)?;
        }
        Ok(())
    }

    /// The sampled step indices (as [`super::StepStrainParams::sample_steps`]).
    pub fn sample_steps(&self) -> Vec<usize> {
        log_sample_steps(self.dt, self.t_max, self.points)
    }
}

/// Why a creep run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CreepEnd {
    /// It reached `t_max`.
    Completed,
    /// `|e|` exceeded `strain_max` (the last sample is the step that did).
    StrainLimit,
}

/// The measured creep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CreepResult {
    /// Strain mode.
    pub mode: StrainMode,
    /// Imposed stress `S0` (`K A0`).
    pub stress: f64,
    /// Time step used.
    pub dt: f64,
    /// Step index of each sample.
    pub steps: Vec<usize>,
    /// Sample times (`gamma0/(K A0)`).
    pub time: Vec<f64>,
    /// Strain `e(t)`.
    pub strain: Vec<f64>,
    /// `J(t) = e(t)/S0` (`1/(K A0)`).
    pub compliance: Vec<f64>,
    /// Strain rate of the sampled step, `(e_n - e_{n-1})/dt`
    /// (`K A0/gamma0`).
    pub strain_rate: Vec<f64>,
    /// Held stress minus the control's (`K A0`; `S0` within the tolerance).
    pub held_stress: Vec<f64>,
    /// T1 transitions performed or skipped, with their times.
    pub t1_events: Vec<T1Event>,
    /// Why the run ended.
    pub end: CreepEnd,
    /// Stress evaluations of the control, in all.
    pub evaluations: usize,
}

impl CreepResult {
    /// The late-time strain rate: the slope of `e(t)` between the last two
    /// samples (`K A0/gamma0`; `None` with fewer than two samples).
    pub fn late_rate(&self) -> Option<f64> {
        let n = self.time.len();
        (n >= 2).then(|| {
            (self.strain[n - 1] - self.strain[n - 2]) / (self.time[n - 1] - self.time[n - 2])
        })
    }

    /// The apparent viscosity `S0 / late rate` (`gamma0`): the zero-shear
    /// viscosity `eta_0` of a fluid once it flows steadily (`None` if the
    /// rate is not positive along the stress).
    pub fn apparent_viscosity(&self) -> Option<f64> {
        self.late_rate()
            .map(|r| self.stress / r)
            .filter(|v| v.is_finite() && *v > 0.0)
    }
}

/// Run the creep protocol on `t` (the reference state, force-free).
pub fn creep(t: &Tissue, mode: StrainMode, p: &CreepParams) -> Result<CreepResult, RheologyError> {
    creep_stoppable(t, mode, p, &|| false)
}

/// [`creep`], polling `stop` every [`STOP_POLL_STEPS`] steps and at every
/// sample; `true` ends it with [`RheologyError::Interrupted`].
pub fn creep_stoppable(
    t: &Tissue,
    mode: StrainMode,
    p: &CreepParams,
    stop: &super::Stop<'_>,
) -> Result<CreepResult, RheologyError> {
    p.validate()?;
    let steps = p.sample_steps();
    let mut engine = OscillatoryEngine::new(t, mode)?;
    let mut control = Some(OscillatoryEngine::new(t, mode)?);
    let reference_stress = engine.stress();
    let tol = p.rel_tol * p.stress.abs();
    // d sigma/d e at fixed vertices, by a finite difference on a copy
    let mut slope = {
        let mut probe = engine.clone();
        let h = 1e-6;
        let s0 = probe.trial_stress(0.0, 0.0, p.dt);
        (probe.trial_stress(0.0, h, p.dt) - s0) / h
    };
    let mut reference = t.clone();
    let mut out = CreepResult {
        mode,
        stress: p.stress,
        dt: p.dt,
        steps: Vec::with_capacity(steps.len()),
        time: Vec::with_capacity(steps.len()),
        strain: Vec::with_capacity(steps.len()),
        compliance: Vec::with_capacity(steps.len()),
        strain_rate: Vec::with_capacity(steps.len()),
        held_stress: Vec::with_capacity(steps.len()),
        t1_events: Vec::new(),
        end: CreepEnd::Completed,
        evaluations: 0,
    };
    let mut e_prev = 0.0;
    let last = steps.last().copied().unwrap_or(0);
    let mut samples = steps.iter().copied().peekable();
    for n in 1..=last {
        let base = match control.as_mut() {
            Some(c) => c.step_sampling_before(0.0, p.dt),
            None => reference_stress,
        };
        let e_old = engine.strain();
        let guess = if n == 1 {
            p.stress / slope
        } else {
            2.0 * e_old - e_prev
        };
        let (s, evals) = engine.step_at_stress(base + p.stress, guess, &mut slope, tol, p.dt)?;
        out.evaluations += evals;
        let held = s - base;
        e_prev = e_old;
        if n.is_multiple_of(STOP_POLL_STEPS) && stop() {
            return Err(RheologyError::Interrupted);
        }
        if engine.failed() || control.as_ref().is_some_and(|c| c.failed()) {
            return Err(RheologyError::DissipationSolve(n));
        }
        let e = engine.strain();
        if !e.is_finite() {
            return Err(RheologyError::NonFinite(n));
        }
        if e.abs() > p.strain_max {
            out.end = CreepEnd::StrainLimit;
            record(&mut out, n, e, e_prev, held, p);
            break;
        }
        let sampled = samples.next_if_eq(&n).is_some();
        if sampled {
            if stop() {
                return Err(RheologyError::Interrupted);
            }
            record(&mut out, n, e, e_prev, held, p);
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
                e,
                t1,
                time,
                &mut out.t1_events,
            )? {
                control = None;
            }
        }
    }
    Ok(out)
}

fn record(out: &mut CreepResult, n: usize, e: f64, e_prev: f64, held: f64, p: &CreepParams) {
    out.steps.push(n);
    out.time.push(n as f64 * p.dt);
    out.strain.push(e);
    out.compliance.push(e / p.stress);
    out.strain_rate.push((e - e_prev) / p.dt);
    out.held_stress.push(held);
}

/// The exact creep compliance of the discrete protocol (module docs) after
/// each step in `steps` (ascending), time step `dt` (`1/(K A0)`).
pub fn creep_compliance_discrete(s: &Spectrum, dt: f64, steps: &[usize]) -> Vec<f64> {
    let gamma = s.friction;
    let modes = s.discrete_modes();
    let mut c = vec![0.0; modes.len()];
    let mut next = vec![0.0; modes.len()];
    let mut out = Vec::with_capacity(steps.len());
    let (mut e, mut n) = (0.0, 0usize);
    // the held stress at strain x for unit S0, from the amplitudes c
    let held = |x: f64, e_old: f64, c: &[f64], next: &mut [f64]| -> f64 {
        let r = (x - e_old) / dt;
        let mut sigma = s.affine_modulus * x + s.affine_viscosity * r;
        for ((ck, nk), &[lambda, xi, dsigma, beta, d]) in c.iter().zip(next.iter_mut()).zip(&modes)
        {
            *nk = (1.0 - lambda * dt / gamma) * ck + (dt / gamma) * (xi * x - beta * r);
            sigma += dsigma * ck + d * (*nk - ck) / dt;
        }
        sigma
    };
    for &target in steps {
        while n < target {
            // affine in x: two evaluations give it exactly
            let h0 = held(0.0, e, &c, &mut next);
            let h1 = held(1.0, e, &c, &mut next);
            let x = (1.0 - h0) / (h1 - h0);
            held(x, e, &c, &mut next);
            std::mem::swap(&mut c, &mut next);
            e = x;
            n += 1;
        }
        out.push(e);
    }
    out
}
