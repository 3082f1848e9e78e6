//! Relaxation to a force-free state: FIRE (optionally with T1s), then, once
//! FIRE is close to a minimum but slow, trust-region Newton polishing on the
//! sparse Hessian ([`super::newton`]), in rounds.
//!
//! One round is a FIRE run of at most `fire.max_iter` iterations. If it
//! converges within `newton_after` iterations, the relaxation is done. After
//! `newton_after` iterations FIRE hands over to the Newton polish as soon as
//! its largest force is at most `polish_below` ([`Termination::Handoff`]):
//! near the transition FIRE needs hundreds of thousands of iterations along
//! the soft modes, which Newton resolves in a few (issue 15, section 2;
//! `docs/performance.md`). It also polishes when FIRE stops at its iteration
//! limit below `polish_below`. With T1s on, the polish stops as soon as a
//! junction shrinks below the T1 threshold, a T1 sweep runs, and the next
//! round starts with FIRE on the new topology (the same when the polish
//! itself stalls). A polished state is accepted only after a T1 sweep that
//! changes nothing, as in FIRE. When the polish has to exchange the same
//! four cells a second time (both topologies collapse the junction: a
//! stable four-fold vertex, which FIRE flips back and forth), the junction
//! is merged into a four-fold vertex, as FIRE does after `t1.max_repeats`
//! flips; [`FireError::T1Cycling`] if that is impossible.
//!
//! # One relaxation everywhere
//!
//! [`relax`] with [`RelaxParams::for_tiling`] is the relaxation of
//! `vertexrheo relax`, `vertexrheo tissue ... --relax` and of the studies
//! (`study::compute::build_tissue`), with the same defaults. The one default
//! that depends on the tiling is a rule, [`TilingClass`]: T1 transitions
//! ([`T1Params::default`]: threshold `0.01 sqrt(A0)`, new junction `3x`
//! the threshold) are on for disordered (and any other) tilings and off for
//! hexagonal tilings, whose states in the paper (the honeycomb, and the
//! fluid local minima of perturbed honeycombs) are minima of the fixed
//! honeycomb topology. [`RelaxParams::record`] is what goes into a tissue's
//! provenance.

use super::fire::{
    minimize, FireError, FireObserver, FireParams, FireReport, Handoff, Termination,
};
use super::newton::{polish_observed, NewtonError, NewtonParams, NewtonReport};
use crate::model::{energy_and_forces, force_unit, Workspace};
use crate::t1::{merge_junction, t1_sweep, T1Params};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Relaxation parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxParams {
    /// FIRE stage (its `ftol` is the target of the whole relaxation; its
    /// `max_iter` is the length of one round).
    pub fire: FireParams,
    /// Newton stage, used when FIRE reaches its iteration limit with a
    /// largest force below `polish_below` (default 1e-6).
    pub newton: NewtonParams,
    /// Largest relative force from which Newton polishing is attempted.
    pub polish_below: f64,
    /// FIRE iterations (per round) after which FIRE hands a state with a
    /// largest force below `polish_below` over to the Newton polish
    /// (default 5000).
    pub newton_after: usize,
    /// Largest number of FIRE + Newton rounds (default 50; a round ends
    /// with a T1 the polish runs into, and tissues near the transition need
    /// up to a few tens of them).
    pub max_rounds: usize,
    /// Newton polishing on (default `true`); off, the relaxation is one FIRE
    /// run of `fire.max_iter` iterations.
    pub polish: bool,
}

/// The tiling classes the relaxation defaults distinguish (see the module
/// documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TilingClass {
    /// Hexagonal tilings (regular or perturbed): topology fixed, no T1s.
    Hexagonal,
    /// Disordered and any other tilings: T1 transitions on.
    Disordered,
}

impl RelaxParams {
    /// The defaults of every relaxation of a tiling of class `class`:
    /// [`RelaxParams::default`] with `fire.t1 = Some(T1Params::default())`
    /// except for [`TilingClass::Hexagonal`] (`None`).
    pub fn for_tiling(class: TilingClass) -> Self {
        let mut p = RelaxParams::default();
        p.fire.t1 = match class {
            TilingClass::Hexagonal => None,
            TilingClass::Disordered => Some(T1Params::default()),
        };
        p
    }

    /// The record of a relaxation for a tissue's provenance: tolerance,
    /// iteration limit per round, polish on/off and when FIRE hands over
    /// to it, the FIRE variant, T1 threshold and
    /// new-junction length (`sqrt(A0)`; `null` without T1s), the T1
    /// parameters, the final largest force and the report.
    pub fn record(&self, report: &RelaxReport, t: &Tissue) -> serde_json::Value {
        serde_json::json!({
            "ftol": self.fire.ftol,
            "max_iter": self.fire.max_iter,
            "polish": self.polish,
            "newton_after": self.newton_after,
            "fire_variant": self.fire.variant,
            "t1_threshold": self.fire.t1.map(|t1| t1.threshold),
            "new_junction_length": self.fire.t1.map(|t1| t1.threshold * t1.new_length_factor),
            "t1": self.fire.t1,
            "max_force": max_relative_force(t),
            "report": report,
        })
    }
}

fn max_relative_force(t: &Tissue) -> f64 {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces(t, &mut Workspace::new(), &mut f);
    f.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max) / force_unit(t)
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
            newton_after: 5000,
            max_rounds: 50,
            polish: true,
        }
    }
}

/// What the relaxation did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RelaxReport {
    /// FIRE's report, when FIRE converged.
    pub fire: Option<FireReport>,
    /// FIRE's iterations (including stalled runs, all rounds).
    pub fire_iterations: usize,
    /// Newton's report, when the final polish converged.
    pub newton: Option<NewtonReport>,
    /// T1 transitions carried out by FIRE, over all rounds.
    #[serde(default)]
    pub fire_t1_transitions: usize,
    /// Rounds used (1 when FIRE converged at once).
    #[serde(default)]
    pub rounds: usize,
    /// Newton steps over all rounds.
    #[serde(default)]
    pub newton_steps: usize,
    /// T1 transitions carried out between rounds (after a polish; those
    /// within FIRE are in the FIRE report).
    #[serde(default)]
    pub polish_t1_transitions: usize,
    /// Junctions merged into four-fold vertices between rounds.
    #[serde(default)]
    pub four_fold_merges: usize,
}

/// Relaxation failures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RelaxError {
    /// FIRE failed for another reason than its iteration limit, or stalled
    /// too far from a minimum to polish.
    #[error(transparent)]
    Fire(#[from] FireError),
    /// Newton polishing failed (in the last round).
    #[error(
        "FIRE stalled at max force {fire_force:.3e} after {fire_iterations} iterations; {source}"
    )]
    Newton {
        /// Force where FIRE stopped (last round).
        fire_force: f64,
        /// FIRE iterations (all rounds).
        fire_iterations: usize,
        /// Newton's error.
        source: NewtonError,
    },
    /// The observer asked to stop (e.g. on Ctrl-C); the tissue is left
    /// where the relaxation stood.
    #[error("relaxation stopped by its observer after {iterations} FIRE iterations")]
    Stopped {
        /// FIRE iterations (all rounds).
        iterations: usize,
    },
}

/// Relax `t` in place.
pub fn relax(params: &RelaxParams, t: &mut Tissue) -> Result<RelaxReport, RelaxError> {
    relax_observed(params, t, &mut ())
}

/// [`relax`], with `observer` watching every FIRE iteration of every round
/// (progress, or a request to stop: [`RelaxError::Stopped`]).
pub fn relax_observed(
    params: &RelaxParams,
    t: &mut Tissue,
    observer: &mut dyn FireObserver,
) -> Result<RelaxReport, RelaxError> {
    let mut report = RelaxReport {
        fire: None,
        fire_iterations: 0,
        newton: None,
        fire_t1_transitions: 0,
        rounds: 0,
        newton_steps: 0,
        polish_t1_transitions: 0,
        four_fold_merges: 0,
    };
    let newton = NewtonParams {
        ftol: params.fire.ftol,
        t1_threshold: params.fire.t1.map(|t1| t1.threshold),
        ..params.newton
    };
    let fire = FireParams {
        handoff: params.polish.then_some(Handoff {
            after: params.newton_after,
            below: params.polish_below,
        }),
        ..params.fire.clone()
    };
    let mut last_error = None;
    let mut repeats: std::collections::HashMap<[u32; 4], usize> = Default::default();
    for _ in 0..params.max_rounds.max(1) {
        report.rounds += 1;
        let (iterations, max_force) = match minimize(&fire, t, observer) {
            Ok(r) if r.termination == Termination::ObserverStop => {
                return Err(RelaxError::Stopped {
                    iterations: report.fire_iterations + r.iterations,
                })
            }
            Ok(r) if r.termination == Termination::Handoff => {
                report.fire_t1_transitions += r.t1_transitions;
                (r.iterations, r.max_force)
            }
            Ok(r) => {
                report.fire_t1_transitions += r.t1_transitions;
                report.fire_iterations += r.iterations;
                report.fire = Some(r);
                return Ok(report);
            }
            Err(FireError::NotConverged {
                iterations,
                max_force,
                ..
            }) if params.polish && max_force <= params.polish_below => (iterations, max_force),
            Err(e) => return Err(e.into()),
        };
        report.fire_iterations += iterations;
        let outcome = polish_observed(&newton, t, observer);
        report.newton_steps += match &outcome {
            Ok(n) => n.iterations,
            Err(NewtonError::NotConverged { iterations, .. })
            | Err(NewtonError::ShortJunction { iterations, .. }) => *iterations,
            Err(NewtonError::Stopped(_)) => {
                return Err(RelaxError::Stopped {
                    iterations: report.fire_iterations,
                })
            }
            Err(NewtonError::Factorisation(_)) => {
                return Err(RelaxError::Newton {
                    fire_force: max_force,
                    fire_iterations: report.fire_iterations,
                    source: outcome.unwrap_err(),
                })
            }
        };
        // T1s that are due (a junction the polish shrank), as FIRE does
        // before accepting convergence; a junction whose four cells the
        // polish has already had to exchange in an earlier round collapses
        // in both topologies (a stable four-fold vertex, which FIRE keeps
        // flipping back and forth): merge it, as FIRE does after cycling
        let mut done = 0;
        if let Some(t1p) = &params.fire.t1 {
            let events = t1_sweep(t, t1p);
            // merges and splits of the two-stage rule change the topology
            // too (the next round relaxes it); only flips can cycle
            done += events
                .iter()
                .filter(|ev| ev.changed_topology() && !ev.performed())
                .count();
            for ev in events.iter().filter(|ev| ev.performed()) {
                done += 1;
                let mut cells = ev.cells;
                cells.sort_unstable();
                let count = repeats.entry(cells).or_insert(0usize);
                *count += 1;
                if *count > 1 {
                    merge_junction(t, ev.vertices[0], ev.vertices[1]).map_err(|_| {
                        FireError::T1Cycling {
                            cells,
                            count: *count,
                            iteration: report.fire_iterations,
                        }
                    })?;
                    report.four_fold_merges += 1;
                    repeats.remove(&cells);
                    // vertex indices changed: later events are stale
                    break;
                }
            }
        }
        report.polish_t1_transitions += done;
        match outcome {
            Ok(n) if done == 0 => {
                report.newton = Some(n);
                return Ok(report);
            }
            Ok(_) => {}
            Err(e) => {
                last_error = Some(RelaxError::Newton {
                    fire_force: max_force,
                    fire_iterations: report.fire_iterations,
                    source: e,
                })
            }
        }
    }
    // the last round ended with T1s after a converged polish
    Err(last_error.unwrap_or_else(|| {
        RelaxError::Fire(FireError::NotConverged {
            iterations: report.fire_iterations,
            max_force: max_relative_force(t),
            ftol: params.fire.ftol,
        })
    }))
}
