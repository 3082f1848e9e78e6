//! Shards that finish together: a cost model of each tissue's work and the
//! assignment of tissues to shards by it (`vertexrheo plan study.toml
//! --shards N`, and `run --shard K/N`, which use the same assignment).
//!
//! A tissue's cost is the time to build and relax it plus the time of its
//! points, in seconds on one core of the machine the constants were
//! measured on (a 2-core x86-64 machine, release build):
//!
//! - relaxation: [`FIRE_SECONDS_PER_CELL_ITERATION`] per cell and FIRE
//!   iteration, with [`SOLID_ITERATIONS`] iterations far from the
//!   transition, rising to [`TRANSITION_ITERATIONS`] at it (a Lorentzian in
//!   `p0 - p_c` of width [`TRANSITION_WIDTH`]; `p_c` of the hexagonal
//!   tiling, [`vertexrheo::theory::p_c`], or [`DISORDERED_P_C`]); a
//!   hexagonal tiling without perturbation is built at its minimum, and a
//!   family with `relax = false` is not relaxed;
//! - a linear point: the dense eigendecomposition ([`DENSE_SECONDS`] at
//!   [`vertexrheo::rheology::DENSE_MAX_DOFS`] degrees of freedom, growing
//!   as their cube) where the point takes it, else the sparse or Krylov
//!   sweep ([`SWEEP_SECONDS_PER_DOF_FREQUENCY`]);
//! - a time-domain point or a protocol point:
//!   [`TIME_SECONDS_PER_VERTEX_STEP`] per vertex and step, with the steps
//!   the protocol asks (a time sweep: [`TIME_STEPS_PER_FREQUENCY`] per
//!   frequency); a figure point: the cycles of its signal, a tenth of
//!   [`BLOCKS_MAX_CYCLES`] and a linear point for blocks, a relaxation in
//!   the solid for an overlay.
//!
//! The model orders the work; it does not promise wall times on another
//! machine. Shards are filled longest first, each tissue to the shard with
//! the least work so far (ties to the lower shard, equal costs in study
//! order), which is deterministic, so every shard of a job computes the
//! same assignment from the study file alone.

use super::figure_points::{figure_keys, BLOCKS_MAX_CYCLES, SIGNAL_CYCLES};
use super::points::{tissues, TissueKey};
use super::protocols::{protocol_keys, spec_of, ProtocolParams};
use super::schema::{Method, PlotKind, PlotSpec, Study, TilingKind, TissueFamily};
use vertexrheo::resources;
use vertexrheo::rheology::DENSE_MAX_DOFS;

/// Seconds per cell and FIRE iteration (force evaluation and update;
/// measured: 10^4 cells, about 1 ms per iteration).
pub const FIRE_SECONDS_PER_CELL_ITERATION: f64 = 1.0e-7;
/// FIRE iterations of a relaxation deep in the solid or the fluid.
pub const SOLID_ITERATIONS: f64 = 3_000.0;
/// FIRE iterations of a relaxation at the transition (measured: 52 000 at
/// 2652 cells and 82 000 at 10^4 cells, p0 = 3.85).
pub const TRANSITION_ITERATIONS: f64 = 80_000.0;
/// Width in `p0` of the slow-down near the transition.
pub const TRANSITION_WIDTH: f64 = 0.05;
/// Transition of the default disordered ensemble (`docs/paper-notes.md`).
pub const DISORDERED_P_C: f64 = 3.893;
/// Seconds of the dense eigendecomposition at `DENSE_MAX_DOFS`.
pub const DENSE_SECONDS: f64 = 3.0;
/// Seconds per degree of freedom and frequency of a sparse or Krylov sweep.
pub const SWEEP_SECONDS_PER_DOF_FREQUENCY: f64 = 2.0e-7;
/// Seconds per vertex and time step of the time-domain engine (about
/// 25 ns, one core).
pub const TIME_SECONDS_PER_VERTEX_STEP: f64 = 2.5e-8;
/// Time steps per frequency of a time-domain sweep (about 40 cycles of 25
/// samples; more at low frequency, fewer at high).
pub const TIME_STEPS_PER_FREQUENCY: f64 = 1_000.0;

/// Cells of a family (the study's defaults when the file does not say).
fn cells_of(fam: &TissueFamily) -> f64 {
    super::size::cells_of(fam) as f64
}

/// Expected seconds to build and relax one tissue.
pub fn relax_seconds(key: &TissueKey, fam: &TissueFamily) -> f64 {
    let cells = cells_of(fam);
    if fam.relax == Some(false) {
        return cells * FIRE_SECONDS_PER_CELL_ITERATION;
    }
    let p_c = match fam.kind {
        TilingKind::Hex => {
            if fam.perturb.unwrap_or(0.0) == 0.0 && key.predeform.is_none() {
                return cells * FIRE_SECONDS_PER_CELL_ITERATION;
            }
            vertexrheo::theory::p_c()
        }
        TilingKind::Disordered => DISORDERED_P_C,
    };
    let x = (key.p0 - p_c) / TRANSITION_WIDTH;
    let iterations = SOLID_ITERATIONS + (TRANSITION_ITERATIONS - SOLID_ITERATIONS) / (1.0 + x * x);
    cells * iterations * FIRE_SECONDS_PER_CELL_ITERATION
}

/// Expected seconds of one moduli point of a tissue of `fam`.
pub fn point_seconds(study: &Study, fam: &TissueFamily) -> f64 {
    let dofs = resources::dofs_of_cells(cells_of(fam) as u64) as f64;
    let freqs = study.frequencies.points as f64;
    let vertices = dofs / 2.0;
    match study.analysis.method {
        Method::Time => vertices * freqs * TIME_STEPS_PER_FREQUENCY * TIME_SECONDS_PER_VERTEX_STEP,
        Method::Linear => {
            let dense = (dofs / DENSE_MAX_DOFS as f64).powi(3) * DENSE_SECONDS;
            if dofs <= super::compute::PHASE_MAX_DOFS as f64 {
                dense + dofs * freqs * SWEEP_SECONDS_PER_DOF_FREQUENCY
            } else {
                dofs * freqs * SWEEP_SECONDS_PER_DOF_FREQUENCY
            }
        }
    }
}

/// Time steps of a protocol's parameters.
fn protocol_steps(p: &ProtocolParams) -> f64 {
    let steps = |t_max: f64, dt: f64| (t_max / dt.max(1e-12)).min(1e12);
    match p {
        ProtocolParams::Step(s) => steps(s.t_max, s.dt),
        ProtocolParams::Creep(c) => steps(c.t_max, c.dt),
        ProtocolParams::Quasistatic(q) => q.steps as f64 * SOLID_ITERATIONS,
        // at most max_cycles a point; a third of it on average
        ProtocolParams::Laos(l) => {
            l.points as f64 * (l.max_cycles as f64 / 3.0) * l.samples_per_cycle as f64
        }
        // each rate until its strain or time limit, whichever comes first
        ProtocolParams::Flow(f) => f
            .rates()
            .iter()
            .map(|&r| steps((f.max_strain / r.max(1e-300)).min(f.max_time), f.dt))
            .sum(),
    }
}

/// Expected seconds of one figure point of plot `spec`.
fn figure_seconds(study: &Study, spec: &PlotSpec, fam: &TissueFamily) -> f64 {
    let cells = cells_of(fam);
    let vertices = resources::dofs_of_cells(cells as u64) as f64 / 2.0;
    let steps = |cycles: f64| vertices * cycles * 25.0 * TIME_SECONDS_PER_VERTEX_STEP;
    match spec.kind {
        PlotKind::StressSignal => steps(spec.cycles.unwrap_or(SIGNAL_CYCLES) as f64),
        // to steady state (a few tens of cycles, at most BLOCKS_MAX_CYCLES)
        // and one exact linear point
        PlotKind::Blocks => steps(BLOCKS_MAX_CYCLES as f64 / 10.0) + point_seconds(study, fam),
        PlotKind::Overlay => cells * SOLID_ITERATIONS * FIRE_SECONDS_PER_CELL_ITERATION,
        // Lanczos and 10 x 1000 Hessian products of the KPM estimate
        // (measured about 0.5 ms per degree of freedom at 25600 cells)
        PlotKind::SlowModes => 2.0 * vertices * 5e-4,
        _ => cells * FIRE_SECONDS_PER_CELL_ITERATION,
    }
}

/// Expected seconds of every point of one tissue (moduli, protocol and the
/// figure points of `figure_plots`) plus building and relaxing it.
pub fn tissue_seconds(
    study: &Study,
    key: &TissueKey,
    fam: &TissueFamily,
    figure_plots: &[&PlotSpec],
) -> f64 {
    let vertices = resources::dofs_of_cells(cells_of(fam) as u64) as f64 / 2.0;
    let moduli = study.analysis.modes.len() as f64 * point_seconds(study, fam);
    let protocols: f64 = protocol_keys(study, key)
        .iter()
        .filter_map(|k| spec_of(study, k).params_of(k.index).ok())
        .map(|p| vertices * protocol_steps(&p) * TIME_SECONDS_PER_VERTEX_STEP)
        .sum();
    let figures: f64 = figure_plots
        .iter()
        .map(|p| figure_seconds(study, p, fam))
        .sum();
    relax_seconds(key, fam) + moduli + protocols + figures
}

/// The work of one shard.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardLoad {
    /// Tissues (indices into [`tissues`]).
    pub tissues: Vec<usize>,
    /// Points (moduli, protocol and figure).
    pub points: usize,
    /// Expected seconds (module docs).
    pub seconds: f64,
}

/// The assignment of a study's tissues to `count` shards.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Shard (0-based) of every tissue, in study order.
    pub shard_of: Vec<usize>,
    /// Every shard's load.
    pub shards: Vec<ShardLoad>,
    /// Expected seconds of each tissue, in study order.
    pub costs: Vec<f64>,
}

impl Plan {
    /// Expected seconds of the slowest shard.
    pub fn makespan(&self) -> f64 {
        self.shards.iter().map(|s| s.seconds).fold(0.0, f64::max)
    }
}

/// Fill `count` shards with items of cost `costs`: longest first, each to
/// the shard with the least work so far (ties to the lower shard; equal
/// costs in index order). Returns the shard of every item.
pub fn assign(costs: &[f64], count: usize) -> Vec<usize> {
    let count = count.max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut load = vec![0.0f64; count];
    let mut shard_of = vec![0; costs.len()];
    for i in order {
        let (k, _) = load
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |best, (k, &l)| if l < best.1 { (k, l) } else { best },
            );
        shard_of[i] = k;
        load[k] += costs[i];
    }
    shard_of
}

/// The plan of `study` over `count` shards (at most one per tissue: the
/// shards beyond take nothing).
pub fn plan(study: &Study, count: usize) -> Plan {
    let all = tissues(study);
    let count = count.clamp(1, all.len().max(1));
    let figures = figure_keys(study);
    let plots_of = |k: &TissueKey| -> Vec<&PlotSpec> {
        figures
            .iter()
            .filter(|(f, _)| f.tissue == *k)
            .map(|(_, p)| *p)
            .collect()
    };
    let costs: Vec<f64> = all
        .iter()
        .map(|(k, fam)| tissue_seconds(study, k, fam, &plots_of(k)))
        .collect();
    let shard_of = assign(&costs, count);
    let mut shards = vec![
        ShardLoad {
            tissues: Vec::new(),
            points: 0,
            seconds: 0.0,
        };
        count.max(1)
    ];
    for (i, (k, _)) in all.iter().enumerate() {
        let s = &mut shards[shard_of[i]];
        s.tissues.push(i);
        s.seconds += costs[i];
        s.points += study.analysis.modes.len() + protocol_keys(study, k).len() + plots_of(k).len();
    }
    Plan {
        shard_of,
        shards,
        costs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignment_is_a_partition_and_balances_longest_first() {
        // one expensive item and many cheap ones: round-robin puts the
        // expensive one beside a third of the cheap ones
        let mut costs = vec![100.0];
        costs.extend([1.0; 99]);
        let a = assign(&costs, 3);
        assert_eq!(a.len(), costs.len());
        let load = |k| {
            a.iter()
                .zip(&costs)
                .filter(|(s, _)| **s == k)
                .map(|(_, c)| c)
                .sum::<f64>()
        };
        assert_eq!(load(0), 100.0, "the expensive item alone");
        assert!((load(1) - load(2)).abs() <= 1.0);
        let round_robin: f64 = costs.iter().step_by(3).sum();
        assert!(round_robin > load(0) + 30.0);
        // deterministic, and one shard takes everything
        assert_eq!(assign(&costs, 3), a);
        assert!(assign(&costs, 1).iter().all(|&s| s == 0));
    }

    #[test]
    fn the_transition_costs_more_than_the_solid() {
        let s = Study::from_toml(
            "name = \"s\"\n[[tissues]]\nname = \"d\"\nkind = \"disordered\"\ncells = 400\np0 = [3.6, 3.893]\n",
            "t",
        )
        .unwrap();
        let p = plan(&s, 2);
        let all = tissues(&s);
        let relax: Vec<f64> = all.iter().map(|(k, f)| relax_seconds(k, f)).collect();
        assert!(relax[1] > 10.0 * relax[0], "{relax:?}");
        assert!(p.costs[1] > p.costs[0], "{:?}", p.costs);
        assert_ne!(p.shard_of[0], p.shard_of[1]);
        assert_eq!(
            p.shards.iter().map(|s| s.points).sum::<usize>(),
            2 * s.analysis.modes.len()
        );
    }
}
