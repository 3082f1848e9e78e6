//! Steady shear (flow curves, issue 13 protocol 5): simple shear at a
//! constant rate `e(t) = rate t` with T1 transitions, run until the block
//! means of the stress have reached a steady state; per rate the steady
//! shear stress, its standard error, the T1 rate and the apparent viscosity
//! `stress/rate`.
//!
//! # Protocol
//!
//! The time-domain engine ([`super::OscillatoryEngine`]) at strain
//! `e_n = rate n dt` after step `n` (the strain from the integer step
//! count): each step applies the affine increment and one Euler step of
//! the overdamped dynamics. The time step is `dt_r = min(dt,
//! max_step_strain / rate)` so that the strain per step stays small at high
//! rates. The stress is sampled after the update `samples_per_block` times
//! per block, evenly; a block lasts `min(block_strain / rate,
//! block_time_max)` (rounded to whole steps, a multiple of the samples), so
//! it is a fixed strain interval at finite rates and a bounded time at tiny
//! ones. The block mean is the mean of its samples.
//!
//! # Flow stress
//!
//! The flow stress is the full shear stress `sigma_xy` of the flowing state
//! (elastic plus, with internal dissipation, dissipative; `K A0`), not the
//! difference to the reference state: a flowing state has lost the memory
//! of its start after T1s. The reference stress `sigma_0` of the input is
//! reported beside it (`reference_stress`); for a force-free fluid minimum
//! (every cell at its preferred area and perimeter) it is 0 to round-off,
//! and for the symmetric honeycomb it is 0 by symmetry.
//!
//! # Steady state
//!
//! After every block, once at least `2K` blocks are closed
//! ([`FlowParams::window_blocks`] `= K`, even: the window is preceded by a
//! burn-in at least as long as itself, which keeps the start-up and its
//! stress overshoot out of it) and the strain is at least
//! [`FlowParams::min_strain`]: with `m_1`, `m_2` the means of the block
//! means in the first and second halves of the last `K` blocks and `s_1`,
//! `s_2` their sample standard deviations, the run is steady when
//!
//! `|m_2 - m_1| <= rel_tol |m| + abs_tol + 2 sqrt((s_1^2 + s_2^2)/(K/2))`
//!
//! (`m` the mean of all `K`): no trend between the halves beyond the
//! tolerance and twice the standard error of the difference estimated from
//! the blocks' scatter. A deterministic transient (no T1s, a smooth
//! approach to the steady state) has a scatter of about 0.14 of its trend
//! per half, so the scatter term cannot accept it; a fluctuating flow
//! (T1s) is accepted once its trend is within its noise. The steady stress
//! is the mean of the last `K` block means and its standard error
//! `s / sqrt(K)` with `s` their standard deviation: block means, not single
//! samples, are treated as independent (the samples within a block are
//! correlated over the strain of a rearrangement, `~0.1`, which a block
//! of the default strain `0.1` spans). The run ends unconverged at
//! [`FlowParams::max_strain`] or [`FlowParams::max_time`] (then the same
//! window is reported with `converged = false`, never silently).
//!
//! # T1 transitions and large strain
//!
//! T1s ([`T1Params`], the relaxation's rule and anti-flip-flop margin) are
//! checked every `t1_check_strain` of strain and at every sample, on the
//! engine's current state, exactly as the step-strain protocol does
//! ([`super::time_domain`]). After a performed T1 the engine is rebuilt
//! with the *current* state as its reference, at strain 0 of the engine
//! (simple shear composes additively, `F(a) F(b) = F(a + b)`, so the total
//! strain is the sum of the bases), and that reference is first
//! lattice-reduced ([`reduce_shear_box`], Lees–Edwards style): the box
//! vector `a2` is replaced by `a2 - k a1` with `k` the nearest integer to
//! `a2.a1 / |a1|^2`, and the image shifts of the corners rewritten so that no
//! corner moves. The reference cells then stay the actual, well-shaped
//! cells and the box tilt stays within half a period however large the
//! accumulated strain, instead of the reference being the current state
//! sheared back by `-e` (cells elongated by `~e^2`, corner vectors that
//! cancel to `~e^2` of round-off). Without T1s the reference is the input
//! and the affine strain grows without bound (a solid's stress then grows
//! as `G e`).
//!
//! # Linear limit
//!
//! For `rate -> 0` (T1s off) the start-up stress is the exact linear
//! `sigma(t) = sigma_0 + rate [G_eq t + sum_n g_n tau_n (1 - e^{-t/tau_n})
//! + eta_inf]` with the relaxation spectrum ([`startup_stress`]); a fluid
//! (`G_eq = 0`) flows at `eta_0 = sum_n g_n tau_n + eta_inf`
//! ([`zero_rate_viscosity`]), which is also `lim G''/omega` of the linear
//! response and the creep viscosity. Checked in `tests/flow.rs`.

use super::engine::OscillatoryEngine;
use super::spectrum::Spectrum;
use super::step_strain::STOP_POLL_STEPS;
use super::time_domain::t1_on_current_state;
use super::RheologyError;
use crate::geometry::{PeriodicBox, StrainMode};
use crate::t1::{T1Event, T1Params};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};
use serde::{Deserialize, Serialize};

/// Parameters of the steady-shear protocol (also the TOML schema). Units:
/// rates in `K A0 / gamma0`, times in `gamma0 / (K A0)`, stresses in
/// `K A0`, strains dimensionless.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowParams {
    /// Lowest shear rate (default 1e-3; `> 0`).
    pub rate_min: f64,
    /// Highest shear rate (default 0.1; `>= rate_min`, at most 100).
    pub rate_max: f64,
    /// Number of rates, log-spaced from `rate_min` to `rate_max` inclusive
    /// (default 5; one point runs `rate_min`).
    pub points: usize,
    /// Largest time step (default 0.00866, the paper's).
    pub dt: f64,
    /// Largest strain per step (default 1e-3): the step used at rate `r` is
    /// `min(dt, max_step_strain / r)`.
    pub max_step_strain: f64,
    /// Strain per block (default 0.1; module docs, "Steady state").
    pub block_strain: f64,
    /// Longest block (default 200): at rates below `block_strain /
    /// block_time_max` a block is this long in time instead.
    pub block_time_max: f64,
    /// Stress samples per block (default 20).
    pub samples_per_block: usize,
    /// Blocks `K` of the steady-state window (default 10; even, >= 4).
    pub window_blocks: usize,
    /// Relative tolerance of the trend between the window's halves
    /// (default 1e-3).
    pub rel_tol: f64,
    /// Absolute tolerance of that trend (default 1e-12 `K A0`).
    pub abs_tol: f64,
    /// Smallest strain before the steady state may be declared (default 0).
    pub min_strain: f64,
    /// Largest strain of one rate (default 20); reaching it ends the run
    /// with `converged = false`.
    pub max_strain: f64,
    /// Largest time of one rate (default 1e5); reaching it ends the run
    /// with `converged = false`.
    pub max_time: f64,
    /// Strain between two T1 checks (default 1e-3; at least every step and
    /// at every sample).
    pub t1_check_strain: f64,
    /// T1 transitions (default the relaxation's rule at threshold
    /// `0.01 sqrt(A0)`, new junctions three times longer; `None` keeps the
    /// topology).
    pub t1: Option<T1Params>,
}

impl Default for FlowParams {
    fn default() -> Self {
        FlowParams {
            rate_min: 1e-3,
            rate_max: 0.1,
            points: 5,
            dt: 0.00866,
            max_step_strain: 1e-3,
            block_strain: 0.1,
            block_time_max: 200.0,
            samples_per_block: 20,
            window_blocks: 10,
            rel_tol: 1e-3,
            abs_tol: 1e-12,
            min_strain: 0.0,
            max_strain: 20.0,
            max_time: 1e5,
            t1_check_strain: 1e-3,
            t1: Some(T1Params::default()),
        }
    }
}

/// Most steps one rate may take (`max_time / dt_r`).
pub const MAX_STEPS: f64 = 1e10;

impl FlowParams {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), RheologyError> {
        let bad = |m: String| Err(RheologyError::BadParameter(m));
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !(pos(self.rate_min) && pos(self.rate_max) && self.rate_max >= self.rate_min) {
            return bad(format!(
                "shear rates need 0 < rate_min <= rate_max (got {}, {})",
                self.rate_min, self.rate_max
            ));
        }
        if self.rate_max > 100.0 {
            return bad(format!("shear rate {} is above 100", self.rate_max));
        }
        if self.points == 0 {
            return bad("at least one shear rate is needed".into());
        }
        if self.points == 1 && self.rate_min != self.rate_max {
            return bad(format!(
                "one point for the rate range {}..{}: give one rate (rate_min = rate_max) or more points",
                self.rate_min, self.rate_max
            ));
        }
        for (name, v) in [
            ("time step", self.dt),
            ("max_step_strain", self.max_step_strain),
            ("block_strain", self.block_strain),
            ("block_time_max", self.block_time_max),
            ("rel_tol", self.rel_tol),
            ("max_strain", self.max_strain),
            ("max_time", self.max_time),
            ("t1_check_strain", self.t1_check_strain),
        ] {
            if !pos(v) {
                return bad(format!("{name} {v} must be finite and > 0"));
            }
        }
        if !(self.abs_tol.is_finite() && self.abs_tol >= 0.0) {
            return bad(format!("abs_tol {} must be finite and >= 0", self.abs_tol));
        }
        if !(self.min_strain.is_finite() && self.min_strain >= 0.0) {
            return bad(format!(
                "min_strain {} must be finite and >= 0",
                self.min_strain
            ));
        }
        if self.samples_per_block == 0 {
            return bad("samples_per_block must be >= 1".into());
        }
        if self.window_blocks < 4
            || !self.window_blocks.is_multiple_of(2)
            || self.window_blocks > 10_000
        {
            return bad(format!(
                "window_blocks {} must be even and in 4..=10000",
                self.window_blocks
            ));
        }
        if self.min_strain > self.max_strain {
            return bad(format!(
                "min_strain {} is above max_strain {}",
                self.min_strain, self.max_strain
            ));
        }
        if self.max_time / self.step(self.rate_max) > MAX_STEPS {
            return bad(format!(
                "max_time/dt = {:.3e} steps is more than {MAX_STEPS:.0e}",
                self.max_time / self.step(self.rate_max)
            ));
        }
        if let Some(t1) = &self.t1 {
            t1.validate().map_err(RheologyError::BadParameter)?;
        }
        Ok(())
    }

    /// The rates: `points` log-spaced from `rate_min` to `rate_max`
    /// inclusive.
    pub fn rates(&self) -> Vec<f64> {
        if self.points == 1 {
            return vec![self.rate_min];
        }
        let (a, b) = (self.rate_min.ln(), self.rate_max.ln());
        (0..self.points)
            .map(|k| match k {
                0 => self.rate_min,
                k if k == self.points - 1 => self.rate_max,
                k => (a + (b - a) * k as f64 / (self.points - 1) as f64).exp(),
            })
            .collect()
    }

    /// The time step at `rate`: `min(dt, max_step_strain / rate)`.
    pub fn step(&self, rate: f64) -> f64 {
        self.dt.min(self.max_step_strain / rate)
    }
}

/// The steady state at one shear rate (one row of the flow curve).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlowPoint {
    /// Shear rate (`K A0 / gamma0`).
    pub rate: f64,
    /// Steady shear stress `sigma_xy`: the mean of the window's block
    /// means (`K A0`).
    pub stress: f64,
    /// Its standard error from the scatter of the block means (`K A0`).
    pub stress_sem: f64,
    /// Performed T1s per cell per unit time in the window (`K A0 /
    /// gamma0`).
    pub t1_rate: f64,
    /// Apparent viscosity `stress / rate` (`gamma0`).
    pub viscosity: f64,
    /// Total strain run.
    pub strain: f64,
    /// Total time run (`gamma0 / (K A0)`).
    pub time: f64,
    /// Whether the steady-state criterion held (module docs).
    pub converged: bool,
    /// Performed T1s per cell per unit strain in the window.
    pub t1_per_strain: f64,
    /// Performed T1s in the whole run.
    pub t1_count: usize,
    /// Blocks run.
    pub blocks: usize,
    /// Time step used (`gamma0 / (K A0)`).
    pub dt: f64,
    /// Block length used (`gamma0 / (K A0)`).
    pub block_time: f64,
    /// Relative trend `|m_2 - m_1| / |m|` between the window's halves.
    pub trend: f64,
    /// Shear stress of the input state (`K A0`).
    pub reference_stress: f64,
}

/// One stress sample (for plots of the start-up, and the linear check).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlowSample {
    /// Time since the start (`gamma0 / (K A0)`).
    pub time: f64,
    /// Total strain `rate t`.
    pub strain: f64,
    /// Shear stress (`K A0`).
    pub stress: f64,
    /// Performed T1s so far.
    pub t1_count: usize,
}

/// Steady shear at every rate of `p` (module docs) on `t`, the
/// (force-free) reference state, which is left unchanged; each rate starts
/// from `t`. `stop` is polled every [`STOP_POLL_STEPS`] steps and at every
/// block; `true` ends it with [`RheologyError::Interrupted`].
pub fn flow(
    t: &Tissue,
    mode: StrainMode,
    p: &FlowParams,
    stop: &super::Stop<'_>,
) -> Result<Vec<FlowPoint>, RheologyError> {
    p.validate()?;
    p.rates()
        .into_iter()
        .map(|rate| steady_shear(t, mode, rate, p, &mut |_| {}, stop))
        .collect()
}

/// Steady shear at one `rate` (the rate fields of `p` are not used),
/// handing every stress sample to `on_sample`.
pub fn steady_shear(
    t: &Tissue,
    mode: StrainMode,
    rate: f64,
    p: &FlowParams,
    on_sample: &mut dyn FnMut(FlowSample),
    stop: &super::Stop<'_>,
) -> Result<FlowPoint, RheologyError> {
    if mode != StrainMode::Shear {
        return Err(RheologyError::BadParameter(
            "steady flow needs the shear mode: a steady bulk rate is an unbounded dilation".into(),
        ));
    }
    FlowParams {
        rate_min: rate,
        rate_max: rate,
        points: 1,
        ..p.clone()
    }
    .validate()?;
    let dt = p.step(rate);
    let per = p.samples_per_block;
    let block_time = (p.block_strain / rate).min(p.block_time_max);
    let stride = ((block_time / dt / per as f64).round() as usize).max(1);
    let block_steps = stride * per;
    let block_time = block_steps as f64 * dt;
    let t1_stride = ((p.t1_check_strain / (rate * dt)).floor() as usize).clamp(1, stride);
    let last_step = (p.max_time / dt).min(p.max_strain / (rate * dt)).floor() as usize;
    let k = p.window_blocks;
    if last_step < 2 * k * block_steps {
        return Err(RheologyError::BadParameter(format!(
            "at rate {rate:e} max_strain {} and max_time {} allow {} blocks of {block_time:.4e}, fewer than the 2 x {k} of the steady-state test",
            p.max_strain,
            p.max_time,
            last_step / block_steps
        )));
    }
    let cells = t.n_cells() as f64;

    let mut engine = OscillatoryEngine::new(t, mode)?;
    let reference_stress = engine.stress();
    let mut reference = t.clone();
    // total strain of the engine's reference state
    let mut base = 0.0;
    let mut t1_events: Vec<T1Event> = Vec::new();
    let mut t1_count = 0usize;
    let mut means: Vec<f64> = Vec::new();
    let mut t1_per_block: Vec<usize> = Vec::new();
    let (mut sum, mut block_t1) = (0.0, 0usize);
    let mut n = 0usize;
    let mut converged = false;
    let mut trend = f64::INFINITY;
    while n + block_steps <= last_step {
        for j in 1..=block_steps {
            n += 1;
            let e = rate * n as f64 * dt;
            engine.step(e - base, dt);
            if n.is_multiple_of(STOP_POLL_STEPS) && stop() {
                return Err(RheologyError::Interrupted);
            }
            let sample = j.is_multiple_of(stride);
            if sample {
                if engine.failed() {
                    return Err(RheologyError::DissipationSolve(n));
                }
                let s = engine.stress();
                if !s.is_finite() {
                    return Err(RheologyError::NonFinite(n));
                }
                sum += s;
                on_sample(FlowSample {
                    time: n as f64 * dt,
                    strain: e,
                    stress: s,
                    t1_count,
                });
            }
            if let (Some(t1), true) = (&p.t1, sample || n.is_multiple_of(t1_stride)) {
                let before = t1_events.len();
                if let Some(next) = t1_on_current_state(
                    &reference,
                    &engine,
                    mode,
                    e - base,
                    t1,
                    n as f64 * dt,
                    &mut t1_events,
                ) {
                    reference = rebase(next, mode, e - base)?;
                    base = e;
                    engine = OscillatoryEngine::new(&reference, mode)?;
                }
                let done = t1_events[before..]
                    .iter()
                    .filter(|ev| ev.changed_topology())
                    .count();
                t1_count += done;
                block_t1 += done;
                // only the counts are kept
                t1_events.clear();
            }
        }
        if stop() {
            return Err(RheologyError::Interrupted);
        }
        means.push(sum / per as f64);
        t1_per_block.push(block_t1);
        (sum, block_t1) = (0.0, 0);
        if means.len() >= 2 * k {
            let (test, tr) = steady(&means[means.len() - k..], p);
            trend = tr;
            if test && rate * n as f64 * dt >= p.min_strain {
                converged = true;
                break;
            }
        }
    }
    let window = &means[means.len() - k..];
    let stress = window.iter().sum::<f64>() / k as f64;
    let sd = std_dev(window, stress);
    let window_t1: usize = t1_per_block[t1_per_block.len() - k..].iter().sum();
    let window_time = k as f64 * block_time;
    Ok(FlowPoint {
        rate,
        stress,
        stress_sem: sd / (k as f64).sqrt(),
        t1_rate: window_t1 as f64 / (cells * window_time),
        viscosity: stress / rate,
        strain: rate * n as f64 * dt,
        time: n as f64 * dt,
        converged,
        t1_per_strain: window_t1 as f64 / (cells * rate * window_time),
        t1_count,
        blocks: means.len(),
        dt,
        block_time,
        trend: if trend.is_finite() { trend } else { 0.0 },
        reference_stress,
    })
}

/// Sample standard deviation of `x` about `mean` (0 for fewer than two).
fn std_dev(x: &[f64], mean: f64) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// The steady-state test on the window's block means (module docs), and
/// the relative trend `|m_2 - m_1| / |m|` (the absolute trend when `m = 0`).
fn steady(window: &[f64], p: &FlowParams) -> (bool, f64) {
    let h = window.len() / 2;
    let (a, b) = window.split_at(h);
    let m1 = a.iter().sum::<f64>() / h as f64;
    let m2 = b.iter().sum::<f64>() / h as f64;
    let m = 0.5 * (m1 + m2);
    let (s1, s2) = (std_dev(a, m1), std_dev(b, m2));
    let se = ((s1 * s1 + s2 * s2) / h as f64).sqrt();
    let d = (m2 - m1).abs();
    let ok = d <= p.rel_tol * m.abs() + p.abs_tol + 2.0 * se;
    (ok, if m != 0.0 { d / m.abs() } else { d })
}

/// The engine's new reference after a T1: `next` (the changed tissue in
/// the frame of the old reference) strained by the engine's strain `e` to
/// the current state, with its box lattice-reduced.
fn rebase(mut next: Tissue, mode: StrainMode, e: f64) -> Result<Tissue, RheologyError> {
    next.deform(&mode.gradient(e))
        .map_err(|err| RheologyError::BadParameter(format!("strain {e}: {err}")))?;
    reduce_shear_box(&mut next)?;
    Ok(next)
}

/// Lees–Edwards-style lattice reduction of a sheared box (module docs):
/// `a2 -> a2 - k a1`, `k = round(a2.a1 / |a1|^2)`, every corner's image
/// shift `(n1, n2) -> (n1 + k n2, n2)` so that no corner moves, then the
/// vertices wrapped into the new primary cell. Returns `k`. The geometry
/// (every cell's corners) is unchanged; the box tilt `a2.a1/|a1|^2` ends
/// in `[-1/2, 1/2]`.
pub fn reduce_shear_box(t: &mut Tissue) -> Result<i32, RheologyError> {
    let (a1, a2) = t.pbox.vectors();
    let ratio = (a2[0] * a1[0] + a2[1] * a1[1]) / (a1[0] * a1[0] + a1[1] * a1[1]);
    let k = ratio.round();
    if !k.is_finite() || k.abs() > 1e6 {
        return Err(RheologyError::BadParameter(format!(
            "box tilt {ratio} cannot be reduced"
        )));
    }
    let k = k as i32;
    if k == 0 {
        return Ok(0);
    }
    let b = PeriodicBox::new([
        [a1[0], a2[0] - k as f64 * a1[0]],
        [a1[1], a2[1] - k as f64 * a1[1]],
    ])
    .ok_or_else(|| RheologyError::BadParameter("the reduced box is degenerate".into()))?;
    let cells: Vec<Vec<Corner>> = t
        .topology
        .cells()
        .map(|c| {
            c.iter()
                .map(|q| Corner::new(q.vertex, [q.shift[0] + k * q.shift[1], q.shift[1]]))
                .collect()
        })
        .collect();
    let topology = Topology::from_cells(t.n_vertices(), &cells)
        .map_err(|err| RheologyError::BadParameter(format!("box reduction: {err}")))?;
    t.pbox = b;
    t.topology = topology;
    t.wrap_vertices();
    Ok(k)
}

/// The exact linear start-up stress minus `sigma_0` at each time `t > 0`:
/// `rate [G_eq t + sum_n g_n tau_n (1 - e^{-t/tau_n}) + eta_inf]` (`K A0`).
pub fn startup_stress(s: &Spectrum, rate: f64, times: &[f64]) -> Vec<f64> {
    let modes = s.relaxation_spectrum();
    let (g_eq, eta_inf) = (s.equilibrium_modulus(), s.high_frequency_viscosity());
    times
        .iter()
        .map(|&t| {
            rate * (g_eq * t
                + eta_inf
                + modes
                    .iter()
                    .map(|&(tau, g)| g * tau * -(-t / tau).exp_m1())
                    .sum::<f64>())
        })
        .collect()
}

/// The zero-rate viscosity of a fluid, `eta_0 = sum_n g_n tau_n + eta_inf`
/// (`gamma0`): `lim G''/omega` of the linear response, the low-rate
/// viscosity of steady shear. Meaningful only when `G_eq = 0`.
pub fn zero_rate_viscosity(s: &Spectrum) -> f64 {
    s.relaxation_spectrum()
        .iter()
        .map(|&(tau, g)| g * tau)
        .sum::<f64>()
        + s.high_frequency_viscosity()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_are_log_spaced_with_exact_ends() {
        let p = FlowParams {
            rate_min: 1e-3,
            rate_max: 1e-1,
            points: 3,
            ..FlowParams::default()
        };
        let r = p.rates();
        assert_eq!(r[0], 1e-3);
        assert_eq!(r[2], 1e-1);
        assert!((r[1] - 1e-2).abs() < 1e-15);
        assert_eq!(p.step(1.0), 1e-3);
        assert_eq!(p.step(1e-3), 0.00866);
    }

    #[test]
    fn the_steady_test_refuses_a_trend_and_accepts_noise() {
        let p = FlowParams::default();
        let ramp: Vec<f64> = (0..10).map(|i| 1.0 + 0.01 * i as f64).collect();
        assert!(!steady(&ramp, &p).0);
        let noise = [1.0, 1.1, 0.9, 1.05, 0.95, 1.02, 0.98, 1.1, 0.92, 1.0];
        assert!(steady(&noise, &p).0);
        let flat = [2.0; 10];
        assert_eq!(steady(&flat, &p), (true, 0.0));
    }
}
