//! FIRE minimisation (Bitzek, Koskinen, Gähler, Moseler, Gumbsch,
//! PRL 97, 170201 (2006)) with the standard parameters.
//!
//! Convergence is relative: the largest vertex force, divided by the force
//! unit `K A0^{3/2}` (mean over cells), must fall below `ftol` (default
//! 1e-12, the paper's relative accuracy). Hitting the iteration limit is an
//! error, never a silently unconverged state.
//!
//! T1 transitions are off by default (`FireParams::t1 = None`, the original
//! behaviour). With `t1 = Some(T1Params)`, a [`crate::t1::t1_sweep`] runs
//! every `t1.every` iterations and always before convergence is accepted;
//! when it changes the topology, the FIRE velocities, time step and mixing
//! are reset (the old velocities belong to the old configuration). Every
//! T1 candidate (performed or skipped) is passed to
//! [`FireObserver::t1_events`] and counted in the [`FireReport`].

use crate::geometry::Vec2;
use crate::model::{energy_and_forces, force_unit, Workspace};
use crate::t1::{merge_junction, t1_sweep, T1Event, T1Params};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// FIRE parameters (TOML table `[fire]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FireParams {
    /// Convergence: max |F_i| / (K A0^{3/2}) <= ftol (default 1e-12).
    pub ftol: f64,
    /// Initial MD time step (default 0.01, unit mass, time in
    /// `gamma/(K A0)` formally; FIRE's dynamics is fictitious).
    pub dt_start: f64,
    /// Largest time step (default 0.1).
    pub dt_max: f64,
    /// Largest displacement of any vertex in one step, in `sqrt(A0)`
    /// (default 0.02), which keeps cells from inverting.
    pub max_step: f64,
    /// Steps with `P = F.v > 0` before the time step may grow (default 5).
    pub n_min: usize,
    /// Time-step growth factor (default 1.1).
    pub f_inc: f64,
    /// Time-step reduction factor (default 0.5).
    pub f_dec: f64,
    /// Initial mixing parameter (default 0.1).
    pub alpha_start: f64,
    /// Mixing decay factor (default 0.99).
    pub f_alpha: f64,
    /// Iteration limit (default 2 000 000).
    pub max_iter: usize,
    /// T1 transitions during the minimisation (default `None`: topology
    /// fixed). See the module documentation.
    pub t1: Option<T1Params>,
    /// The integrator and restart rule (default [`FireVariant::Classic`]).
    pub variant: FireVariant,
    /// Smallest time step after reductions (FIRE 2.0 only; default 0:
    /// none; FIRE 2.0 recommends `0.02 dt_start`).
    pub dt_min: f64,
    /// Stop early, with [`Termination::Handoff`], for a second-order method
    /// to finish (default `None`; [`crate::solvers::relax`] sets it).
    pub handoff: Option<Handoff>,
}

/// When FIRE hands a nearly relaxed state over (to the Newton polish).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Handoff {
    /// After at least this many iterations,
    pub after: usize,
    /// as soon as the largest relative force is at most this.
    pub below: f64,
}

/// Which FIRE.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FireVariant {
    /// Bitzek et al. 2006: mixing before the velocity update, velocities
    /// zeroed when `P <= 0`.
    #[default]
    Classic,
    /// Guenole et al., Comput. Mater. Sci. 173, 109584 (2020), "FIRE 2.0":
    /// semi-implicit Euler with the mixing after the velocity update, a
    /// half step back when `P <= 0`, no time-step reduction during the first
    /// `n_min` iterations, and `dt >= dt_min`.
    Fire2,
}

impl Default for FireParams {
    fn default() -> Self {
        FireParams {
            ftol: 1e-12,
            dt_start: 0.01,
            dt_max: 0.1,
            max_step: 0.02,
            n_min: 5,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.1,
            f_alpha: 0.99,
            max_iter: 2_000_000,
            t1: None,
            variant: FireVariant::Classic,
            dt_min: 0.0,
            handoff: None,
        }
    }
}

/// Why the minimiser stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The force criterion was met.
    Converged,
    /// The observer asked to stop.
    ObserverStop,
    /// The [`Handoff`] criterion was met (not converged).
    Handoff,
}

/// Snapshot passed to observers every iteration.
#[derive(Debug, Clone, Copy)]
pub struct FireStatus {
    /// Iteration number.
    pub iteration: usize,
    /// Energy (`K A0^2`).
    pub energy: f64,
    /// Largest force relative to the force unit.
    pub max_force: f64,
    /// Current FIRE time step.
    pub dt: f64,
}

/// Observer of a FIRE run, or of a relaxation (FIRE rounds and the Newton
/// polish; progress, logging, snapshots).
pub trait FireObserver {
    /// Called every iteration before the convergence check; return
    /// `ControlFlow::Break(())` to stop early.
    fn observe(&mut self, _tissue: &Tissue, _status: &FireStatus) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    /// Called after every T1 sweep that found candidates, with the FIRE
    /// iteration and the candidates' outcomes (`time` = iteration).
    fn t1_events(&mut self, _iteration: usize, _events: &[T1Event]) {}

    /// Called after every accepted step of a Newton polish that follows
    /// FIRE ([`crate::solvers::relax`], [`crate::solvers::newton::polish_observed`]);
    /// return `ControlFlow::Break(())` to stop.
    fn polish_step(&mut self, _status: &crate::solvers::newton::NewtonStatus) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// The observer that does nothing.
impl FireObserver for () {}

/// Outcome of a converged (or observer-stopped) run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FireReport {
    /// Why it stopped.
    pub termination: Termination,
    /// Iterations used.
    pub iterations: usize,
    /// Final energy (`K A0^2`).
    pub energy: f64,
    /// Final largest force relative to the force unit.
    pub max_force: f64,
    /// Final relative energy change over the last 100 iterations.
    pub relative_energy_change: f64,
    /// T1 transitions carried out (0 when T1s are off).
    #[serde(default)]
    pub t1_transitions: usize,
    /// T1 candidates skipped (would-be 2-gons, inversions, non-three-fold),
    /// counted at every sweep in which they are found (a junction that stays
    /// short and unflippable is counted once per sweep).
    #[serde(default)]
    pub t1_skipped: usize,
    /// Junctions merged into four-fold vertices after cycling.
    #[serde(default)]
    pub four_fold_merges: usize,
}

/// Failures of the minimiser.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FireError {
    /// Iteration limit reached.
    #[error("FIRE did not converge in {iterations} iterations: max force {max_force:.3e} > ftol {ftol:.1e}")]
    NotConverged {
        /// Iterations used.
        iterations: usize,
        /// Largest relative force reached.
        max_force: f64,
        /// Requested tolerance.
        ftol: f64,
    },
    /// Energy or forces became NaN or infinite.
    #[error("FIRE produced a non-finite energy or force at iteration {0}")]
    NonFinite(usize),
    /// Invalid parameters.
    #[error("invalid FIRE parameter: {0}")]
    BadParams(String),
    /// The same four cells keep exchanging neighbours (a stable four-fold
    /// vertex) and the junction could not be merged into a four-fold vertex.
    #[error("T1 cycling: cells {cells:?} exchanged neighbours {count} times by iteration {iteration} (a stable four-fold vertex?)")]
    T1Cycling {
        /// The four cells (sorted).
        cells: [u32; 4],
        /// T1s among them so far.
        count: usize,
        /// Iteration.
        iteration: usize,
    },
}

impl FireParams {
    fn validate(&self) -> Result<(), FireError> {
        let pos = [
            ("ftol", self.ftol),
            ("dt_start", self.dt_start),
            ("dt_max", self.dt_max),
            ("max_step", self.max_step),
            ("f_inc", self.f_inc),
            ("f_dec", self.f_dec),
            ("alpha_start", self.alpha_start),
            ("f_alpha", self.f_alpha),
        ];
        for (name, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(FireError::BadParams(format!("{name} = {v} must be > 0")));
            }
        }
        if !(self.dt_min.is_finite() && self.dt_min >= 0.0) {
            return Err(FireError::BadParams(format!(
                "dt_min = {} must be >= 0",
                self.dt_min
            )));
        }
        if let Some(h) = &self.handoff {
            if !(h.below.is_finite() && h.below > 0.0) {
                return Err(FireError::BadParams(format!(
                    "handoff.below = {} must be > 0",
                    h.below
                )));
            }
        }
        if let Some(t1) = &self.t1 {
            t1.validate().map_err(FireError::BadParams)?;
        }
        Ok(())
    }
}

fn max_norm(f: &[Vec2]) -> f64 {
    f.iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
        .fold(0.0, f64::max)
}

/// Minimise the energy of `tissue` in place; vertices are wrapped into the
/// box at the end.
pub fn minimize(
    params: &FireParams,
    tissue: &mut Tissue,
    observer: &mut dyn FireObserver,
) -> Result<FireReport, FireError> {
    params.validate()?;
    let n = tissue.n_vertices();
    let unit = force_unit(tissue);
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; n];
    let mut v = vec![[0.0; 2]; n];
    let mut dt = params.dt_start;
    let mut alpha = params.alpha_start;
    let mut n_pos = 0usize;
    // iteration of the last restart (FIRE 2.0's initial delay)
    let mut restart = 0usize;
    let mut history = std::collections::VecDeque::with_capacity(101);
    let (mut n_t1, mut n_skip, mut n_merged) = (0usize, 0usize, 0usize);
    let mut repeats: std::collections::HashMap<[u32; 4], usize> = Default::default();
    for it in 0..=params.max_iter {
        let mut e = energy_and_forces(tissue, &mut ws, &mut f);
        let mut fmax = max_norm(&f) / unit;
        if !(e.is_finite() && fmax.is_finite()) {
            return Err(FireError::NonFinite(it));
        }
        if let Some(t1) = &params.t1 {
            if it % t1.every == 0 || fmax <= params.ftol {
                let mut events = t1_sweep(tissue, t1);
                if !events.is_empty() {
                    events.iter_mut().for_each(|ev| ev.time = it as f64);
                    observer.t1_events(it, &events);
                    // flips, and the merges and splits of the two-stage rule
                    let done = events.iter().filter(|ev| ev.changed_topology()).count();
                    n_t1 += done;
                    n_skip += events.len() - done;
                    let mut merged = false;
                    for ev in events.iter().filter(|ev| ev.performed()) {
                        let mut cells = ev.cells;
                        cells.sort_unstable();
                        let count = repeats.entry(cells).or_default();
                        *count += 1;
                        if *count > t1.max_repeats {
                            // a stable four-fold vertex: stop flipping and
                            // represent it as one
                            merge_junction(tissue, ev.vertices[0], ev.vertices[1]).map_err(
                                |_| FireError::T1Cycling {
                                    cells,
                                    count: *count,
                                    iteration: it,
                                },
                            )?;
                            n_merged += 1;
                            merged = true;
                            repeats.clear();
                            break;
                        }
                    }
                    if merged || tissue.n_vertices() != f.len() {
                        f = vec![[0.0; 2]; tissue.n_vertices()];
                        v = vec![[0.0; 2]; tissue.n_vertices()];
                    }
                    if done > 0 {
                        v.iter_mut().for_each(|vi| *vi = [0.0; 2]);
                        dt = params.dt_start;
                        alpha = params.alpha_start;
                        n_pos = 0;
                        restart = it;
                        history.clear();
                        e = energy_and_forces(tissue, &mut ws, &mut f);
                        fmax = max_norm(&f) / unit;
                        if !(e.is_finite() && fmax.is_finite()) {
                            return Err(FireError::NonFinite(it));
                        }
                    }
                }
            }
        }
        if history.len() == 101 {
            history.pop_front();
        }
        history.push_back(e);
        let rel_de =
            (history.front().copied().unwrap_or(e) - e).abs() / e.abs().max(f64::MIN_POSITIVE);
        let status = FireStatus {
            iteration: it,
            energy: e,
            max_force: fmax,
            dt,
        };
        let stop = observer.observe(tissue, &status).is_break();
        let handoff = params
            .handoff
            .is_some_and(|h| it >= h.after && fmax <= h.below);
        if fmax <= params.ftol || stop || handoff {
            tissue.wrap_vertices();
            return Ok(FireReport {
                termination: if fmax <= params.ftol {
                    Termination::Converged
                } else if stop {
                    Termination::ObserverStop
                } else {
                    Termination::Handoff
                },
                iterations: it,
                energy: e,
                max_force: fmax,
                relative_energy_change: rel_de,
                t1_transitions: n_t1,
                t1_skipped: n_skip,
                four_fold_merges: n_merged,
            });
        }
        if it == params.max_iter {
            return Err(FireError::NotConverged {
                iterations: it,
                max_force: fmax,
                ftol: params.ftol,
            });
        }
        match params.variant {
            FireVariant::Classic => {
                classic_step(params, &mut v, &f, &mut dt, &mut alpha, &mut n_pos);
            }
            FireVariant::Fire2 => {
                fire2_step(
                    params,
                    it - restart,
                    &mut v,
                    &f,
                    &mut tissue.positions,
                    &mut dt,
                    &mut alpha,
                    &mut n_pos,
                );
            }
        }
        // capped displacement
        let big = v
            .iter()
            .map(|vi| (vi[0] * vi[0] + vi[1] * vi[1]).sqrt() * dt)
            .fold(0.0, f64::max);
        let scale = if big > params.max_step {
            params.max_step / big
        } else {
            1.0
        };
        for (r, vi) in tissue.positions.iter_mut().zip(&v) {
            r[0] += scale * dt * vi[0];
            r[1] += scale * dt * vi[1];
        }
    }
    unreachable!("the loop returns at max_iter")
}

fn dot(a: &[Vec2], b: &[Vec2]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x[0] * y[0] + x[1] * y[1])
        .sum()
}

/// Bitzek et al.: mix `v` towards `F` when `P = F.v > 0` (else stop), then
/// the velocity half of the semi-implicit Euler step.
fn classic_step(
    params: &FireParams,
    v: &mut [Vec2],
    f: &[Vec2],
    dt: &mut f64,
    alpha: &mut f64,
    n_pos: &mut usize,
) {
    if dot(v, f) > 0.0 {
        let mix = *alpha * dot(v, v).sqrt() / dot(f, f).sqrt().max(f64::MIN_POSITIVE);
        for (vi, fi) in v.iter_mut().zip(f) {
            vi[0] = (1.0 - *alpha) * vi[0] + mix * fi[0];
            vi[1] = (1.0 - *alpha) * vi[1] + mix * fi[1];
        }
        if *n_pos > params.n_min {
            *dt = (*dt * params.f_inc).min(params.dt_max);
            *alpha *= params.f_alpha;
        }
        *n_pos += 1;
    } else {
        v.iter_mut().for_each(|vi| *vi = [0.0; 2]);
        *dt *= params.f_dec;
        *alpha = params.alpha_start;
        *n_pos = 0;
    }
    for (vi, fi) in v.iter_mut().zip(f) {
        vi[0] += *dt * fi[0];
        vi[1] += *dt * fi[1];
    }
}

/// FIRE 2.0 (Guenole et al. 2020, algorithm 2): when `P <= 0`, a half step
/// back and `v = 0` (the time step is not reduced during the first `n_min`
/// iterations, nor below `dt_min`); then `v += dt F` and the mixing.
#[allow(clippy::too_many_arguments)]
fn fire2_step(
    params: &FireParams,
    it: usize,
    v: &mut [Vec2],
    f: &[Vec2],
    x: &mut [Vec2],
    dt: &mut f64,
    alpha: &mut f64,
    n_pos: &mut usize,
) {
    if dot(v, f) > 0.0 {
        *n_pos += 1;
        if *n_pos > params.n_min {
            *dt = (*dt * params.f_inc).min(params.dt_max);
            *alpha *= params.f_alpha;
        }
    } else {
        *n_pos = 0;
        if it >= params.n_min {
            if *dt * params.f_dec >= params.dt_min {
                *dt *= params.f_dec;
            }
            *alpha = params.alpha_start;
        }
        for (xi, vi) in x.iter_mut().zip(v.iter()) {
            xi[0] -= 0.5 * *dt * vi[0];
            xi[1] -= 0.5 * *dt * vi[1];
        }
        v.iter_mut().for_each(|vi| *vi = [0.0; 2]);
    }
    for (vi, fi) in v.iter_mut().zip(f) {
        vi[0] += *dt * fi[0];
        vi[1] += *dt * fi[1];
    }
    let mix = *alpha * dot(v, v).sqrt() / dot(f, f).sqrt().max(f64::MIN_POSITIVE);
    for (vi, fi) in v.iter_mut().zip(f) {
        vi[0] = (1.0 - *alpha) * vi[0] + mix * fi[0];
        vi[1] = (1.0 - *alpha) * vi[1] + mix * fi[1];
    }
}

impl FireParams {
    /// These parameters with FIRE 2.0 and its recommended values (Guenole
    /// et al. 2020, table 1): `alpha_start` 0.25, `n_min` (the delay) 20,
    /// `dt_max = 10 dt_start`, `dt_min = 0.02 dt_start`, `f_inc` 1.1,
    /// `f_dec` 0.5, `f_alpha` 0.99. The tolerance, step cap, iteration
    /// limit and T1s are kept.
    pub fn fire2(&self) -> FireParams {
        FireParams {
            variant: FireVariant::Fire2,
            alpha_start: 0.25,
            n_min: 20,
            dt_max: 10.0 * self.dt_start,
            dt_min: 0.02 * self.dt_start,
            f_inc: 1.1,
            f_dec: 0.5,
            f_alpha: 0.99,
            ..self.clone()
        }
    }
}
