//! Quasistatic shear (or bulk) strain: strain increments `de = E/N`, each
//! applied affinely to box and vertices and followed by a full relaxation
//! (FIRE with T1 transitions and Newton polishing,
//! [`crate::solvers::relax`]); after every step the conjugate stress
//! (`K A0`), the energy per cell (`K A0^2`), the pressure and whether a T1
//! changed the topology.
//!
//! # Linear limit
//!
//! A strain `e` relaxed to its minimum gives `sigma(e) - sigma(0) = G_eq e
//! + O(e^2)` with the equilibrium modulus of the exact linear response
//! (`Spectrum::equilibrium_modulus`, the relaxed `G'(omega -> 0)`); checked
//! in `tests/quasistatic.rs`.

use super::RheologyError;
use crate::geometry::{inverse, mat_mul, StrainMode};
use crate::model::{average_stress, energy};
use crate::solvers::{relax, RelaxParams};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Parameters of the quasistatic protocol (also the TOML schema).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuasistaticParams {
    /// Largest strain `E` (default 0.2; `0 < |E| <= 2`, negative for the
    /// opposite direction).
    pub strain_max: f64,
    /// Number of strain increments (default 40).
    pub steps: usize,
    /// The relaxation after each increment (default: the relaxation's
    /// defaults with T1 transitions on).
    pub relax: RelaxParams,
}

impl Default for QuasistaticParams {
    fn default() -> Self {
        QuasistaticParams {
            strain_max: 0.2,
            steps: 40,
            relax: RelaxParams::for_tiling(crate::solvers::TilingClass::Disordered),
        }
    }
}

impl QuasistaticParams {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), RheologyError> {
        if !(self.strain_max.is_finite() && self.strain_max != 0.0 && self.strain_max.abs() <= 2.0)
        {
            return Err(RheologyError::BadParameter(format!(
                "largest strain {} must be non-zero, finite and |E| <= 2",
                self.strain_max
            )));
        }
        if self.steps == 0 || self.steps > 1_000_000 {
            return Err(RheologyError::BadParameter(format!(
                "steps {} must be in 1..=1000000",
                self.steps
            )));
        }
        Ok(())
    }
}

/// One relaxed step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuasistaticStep {
    /// Strain.
    pub strain: f64,
    /// Conjugate stress of the relaxed state (`K A0`).
    pub stress: f64,
    /// Energy per cell (`K A0^2`).
    pub energy: f64,
    /// Pressure `-(sigma_xx + sigma_yy)/2` (`K A0`).
    pub pressure: f64,
    /// Whether T1 transitions changed the topology in this step.
    pub t1: bool,
    /// Net T1 transitions of this step ([`net_t1_transitions`]).
    pub t1_events: usize,
    /// Largest force after the relaxation (`K A0^{3/2}`).
    pub max_force: f64,
}

/// Run the protocol on `t` (left unchanged); the first row is the
/// unstrained state (relaxed as given).
pub fn quasistatic(
    t: &Tissue,
    mode: StrainMode,
    p: &QuasistaticParams,
) -> Result<Vec<QuasistaticStep>, RheologyError> {
    p.validate()?;
    let mut state = t.clone();
    let row = |s: &Tissue, e: f64, t1_events: usize| {
        let sigma = average_stress(s);
        QuasistaticStep {
            strain: e,
            stress: mode.conjugate_stress(&sigma),
            energy: energy(s) / s.n_cells() as f64,
            pressure: -0.5 * (sigma[0][0] + sigma[1][1]),
            t1: t1_events > 0,
            t1_events,
            max_force: super::max_force(s),
        }
    };
    let mut out = vec![row(&state, 0.0, 0)];
    let mut e_old = 0.0;
    for k in 1..=p.steps {
        let e = p.strain_max * k as f64 / p.steps as f64;
        let finv = inverse(&mode.gradient(e_old))
            .ok_or_else(|| RheologyError::BadParameter(format!("strain {e_old} is degenerate")))?;
        let inc = mat_mul(&mode.gradient(e), &finv);
        state
            .deform(&inc)
            .map_err(|err| RheologyError::BadParameter(format!("strain {e}: {err}")))?;
        let (before, before_pairs) = (contacts(&state), neighbour_pairs(&state));
        relax(&p.relax, &mut state).map_err(|err| {
            RheologyError::BadParameter(format!("relaxation at strain {e} failed: {err}"))
        })?;
        let net = neighbour_pairs(&state)
            .symmetric_difference(&before_pairs)
            .count()
            / 2;
        // a T1 that joins the same vertex pairs through other images (tiny
        // tilings) changes neither count's sets equally: either marks it
        let r = row(&state, e, net);
        let r = QuasistaticStep {
            t1: r.t1 || contacts(&state) != before,
            ..r
        };
        if !(r.stress.is_finite() && r.energy.is_finite()) {
            return Err(RheologyError::NonFinite(k));
        }
        out.push(r);
        e_old = e;
    }
    Ok(out)
}

/// Net T1 transitions between two topologies of the same tissue: half the
/// neighbouring cell pairs that differ (a T1 on the junction of cells `A`,
/// `B` separates them and joins the two cells at its ends, `C`, `D`); a T1
/// undone within the step is not counted.
pub fn net_t1_transitions(before: &Tissue, after: &Tissue) -> usize {
    neighbour_pairs(before)
        .symmetric_difference(&neighbour_pairs(after))
        .count()
        / 2
}

/// The pairs of neighbouring cells (those sharing a junction).
fn neighbour_pairs(t: &Tissue) -> std::collections::BTreeSet<(u32, u32)> {
    t.topology
        .junctions()
        .iter()
        .map(|j| (j.cells[0].min(j.cells[1]), j.cells[0].max(j.cells[1])))
        .collect()
}

/// The vertex pairs joined by a junction (independent of image shifts, so
/// re-wrapping vertices is not a change; a T1 is).
fn contacts(t: &Tissue) -> std::collections::BTreeSet<(u32, u32)> {
    t.topology
        .junctions()
        .iter()
        .map(|j| (j.a.min(j.b), j.a.max(j.b)))
        .collect()
}

/// A stress drop of a quasistatic run: the stress fell from one relaxed
/// step to the next (a plastic event, an avalanche of T1s in a disordered
/// tiling).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StressDrop {
    /// Strain after the drop.
    pub strain: f64,
    /// Size `sigma_{k-1} - sigma_k > 0` (`K A0`, along the loading).
    pub size: f64,
    /// Change of the energy per cell across the drop, `E_{k-1} - E_k`
    /// (`K A0^2`; positive when the event released more energy than the
    /// strain increment stored).
    pub energy: f64,
    /// Whether T1 transitions changed the topology in that step.
    pub t1: bool,
}

/// Stress drops and yield point of a quasistatic run
/// ([`analyse_quasistatic`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuasistaticAnalysis {
    /// Every drop larger than `DROP_FLOOR` times the largest stress.
    pub drops: Vec<StressDrop>,
    /// The yield point: strain and stress of the stress maximum along the
    /// loading (`None` if the stress still rises at the last step: not
    /// yielded within the run).
    pub yield_strain: Option<f64>,
    /// The yield stress (`K A0`, minus that of the unstrained state).
    pub yield_stress: Option<f64>,
    /// Steps in which T1s changed the topology.
    pub t1_steps: usize,
}

/// Drops smaller than this fraction of the largest stress are relaxation
/// noise, not events.
pub const DROP_FLOOR: f64 = 1e-6;

/// Stress drops (along the loading direction, the sign of the strain) and
/// the yield point of `steps` (as [`quasistatic`] returns them).
pub fn analyse_quasistatic(steps: &[QuasistaticStep]) -> QuasistaticAnalysis {
    let sign = steps
        .last()
        .map_or(1.0, |s| if s.strain < 0.0 { -1.0 } else { 1.0 });
    let s0 = steps.first().map_or(0.0, |s| s.stress);
    let load = |s: &QuasistaticStep| sign * (s.stress - s0);
    let scale = steps.iter().map(|s| load(s).abs()).fold(0.0, f64::max);
    let drops = steps
        .windows(2)
        .filter(|w| load(&w[0]) - load(&w[1]) > DROP_FLOOR * scale)
        .map(|w| StressDrop {
            strain: w[1].strain,
            size: load(&w[0]) - load(&w[1]),
            energy: w[0].energy - w[1].energy,
            t1: w[1].t1,
        })
        .collect();
    let peak = steps
        .iter()
        .enumerate()
        .max_by(|a, b| load(a.1).total_cmp(&load(b.1)));
    let (yield_strain, yield_stress) = match peak {
        Some((k, s)) if k + 1 < steps.len() && k > 0 => (Some(s.strain), Some(s.stress - s0)),
        _ => (None, None),
    };
    QuasistaticAnalysis {
        drops,
        yield_strain,
        yield_stress,
        t1_steps: steps.iter().filter(|s| s.t1).count(),
    }
}
