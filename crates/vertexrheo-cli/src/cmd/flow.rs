//! `vertexrheo flow tissue.json --rates R1..R2 --points N -o flow.csv`
//!
//! Steady shear (`vertexrheo::rheology::flow`): at each of `N` log-spaced
//! shear rates from `R1` to `R2` (`K A0/gamma0`), simple shear at that
//! constant rate with T1 transitions (`--no-t1` keeps the topology) from
//! the input state until the block means of the stress are steady. CSV
//! `rate,stress,stress_sem,t1_rate,viscosity,strain,time,converged,
//! t1_per_strain,t1_count,blocks,dt,block_time,trend,reference_stress`:
//! the steady shear stress `sigma_xy` and its standard error (`K A0`), the
//! performed T1s per cell per unit time in the steady window, the apparent
//! viscosity `stress/rate` (`gamma0`), the strain and time run, whether the
//! steady state was reached (1/0), T1s per cell per unit strain, the
//! run's T1 count, blocks, time step and block length used, the relative
//! trend between the window's halves and the input's shear stress. Fit
//! it with `vertexrheo fit flow.csv --model herschel-bulkley`. The input
//! must be force-free.

use crate::output::emit_csv;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{flow, require_force_free, FlowParams, FORCE_TOLERANCE};
use vertexrheo::t1::T1Params;

/// `--rates` default: `FlowParams::default()`'s `rate_min..rate_max`
/// (tested).
const DEFAULT_RATES: &str = "0.001..0.1";

/// Options of `flow` (defaults from `FlowParams`).
#[derive(Debug, Args)]
pub struct FlowArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Dissipation (each option overrides the tissue's).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Shear rates R1..R2 (K A0/gamma0, 0 < R1 <= R2 <= 100).
    #[arg(long, default_value = DEFAULT_RATES, value_parser = crate::args::positive_range)]
    pub rates: crate::args::NumberRange,
    /// Number of rates, log-spaced from R1 to R2.
    #[arg(long, default_value_t = FlowParams::default().points, value_parser = crate::args::count)]
    pub points: usize,
    /// Largest time step (gamma0/(K A0)).
    #[arg(long, default_value_t = FlowParams::default().dt, value_parser = crate::args::positive)]
    pub dt: f64,
    /// Largest strain per step (the step is min(dt, this/rate)).
    #[arg(long, default_value_t = FlowParams::default().max_step_strain, value_parser = crate::args::positive)]
    pub max_step_strain: f64,
    /// Strain per block.
    #[arg(long, default_value_t = FlowParams::default().block_strain, value_parser = crate::args::positive)]
    pub block_strain: f64,
    /// Longest block (gamma0/(K A0)), for tiny rates.
    #[arg(long, default_value_t = FlowParams::default().block_time_max, value_parser = crate::args::positive)]
    pub block_time_max: f64,
    /// Blocks of the steady-state window (even, >= 4).
    #[arg(long, default_value_t = FlowParams::default().window_blocks, value_parser = crate::args::count)]
    pub window_blocks: usize,
    /// Relative tolerance of the trend between the window's halves.
    #[arg(long, default_value_t = FlowParams::default().rel_tol, value_parser = crate::args::positive)]
    pub rel_tol: f64,
    /// Smallest strain before the steady state may be declared.
    #[arg(long, default_value_t = FlowParams::default().min_strain, value_parser = crate::args::non_negative)]
    pub min_strain: f64,
    /// Largest strain per rate (then converged = 0).
    #[arg(long, default_value_t = FlowParams::default().max_strain, value_parser = crate::args::positive)]
    pub max_strain: f64,
    /// Largest time per rate (gamma0/(K A0); then converged = 0).
    #[arg(long, default_value_t = FlowParams::default().max_time, value_parser = crate::args::positive)]
    pub max_time: f64,
    /// Keep the topology fixed (no T1 transitions).
    #[arg(long)]
    pub no_t1: bool,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// One row of the CSV.
#[derive(serde::Serialize)]
struct Row {
    rate: f64,
    stress: f64,
    stress_sem: f64,
    t1_rate: f64,
    viscosity: f64,
    strain: f64,
    time: f64,
    converged: u8,
    t1_per_strain: f64,
    t1_count: usize,
    blocks: usize,
    dt: f64,
    block_time: f64,
    trend: f64,
    reference_stress: f64,
}

/// Run `flow`.
pub fn run(a: &FlowArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    let t = a.dissipation.applied(&t)?;
    let p = FlowParams {
        rate_min: a.rates.lo,
        rate_max: a.rates.hi,
        points: a.points,
        dt: a.dt,
        max_step_strain: a.max_step_strain,
        block_strain: a.block_strain,
        block_time_max: a.block_time_max,
        window_blocks: a.window_blocks,
        rel_tol: a.rel_tol,
        min_strain: a.min_strain,
        max_strain: a.max_strain,
        max_time: a.max_time,
        t1: (!a.no_t1).then(T1Params::default),
        ..FlowParams::default()
    };
    p.validate()?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    crate::budget().check(&vertexrheo::resources::tissue(
        t.n_cells() as u64,
        "the steady-shear protocol",
    ))?;
    let points = flow(&t, vertexrheo::geometry::StrainMode::Shear, &p, &|| false)?;
    let mut rows = Vec::with_capacity(points.len());
    for r in &points {
        for (name, v) in [
            ("stress", r.stress),
            ("stress sem", r.stress_sem),
            ("viscosity", r.viscosity),
            ("trend", r.trend),
            ("reference stress", r.reference_stress),
        ] {
            crate::cmd::check_finite("flow", v, || format!("{name} at rate {:e}", r.rate))?;
        }
        rows.push(Row {
            rate: r.rate,
            stress: r.stress,
            stress_sem: r.stress_sem,
            t1_rate: r.t1_rate,
            viscosity: r.viscosity,
            strain: r.strain,
            time: r.time,
            converged: u8::from(r.converged),
            t1_per_strain: r.t1_per_strain,
            t1_count: r.t1_count,
            blocks: r.blocks,
            dt: r.dt,
            block_time: r.block_time,
            trend: r.trend,
            reference_stress: r.reference_stress,
        });
    }
    emit_csv(a.output.as_deref(), &rows)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_default_rates_are_the_library_defaults() {
        let p = super::FlowParams::default();
        assert_eq!(
            crate::args::positive_range(super::DEFAULT_RATES),
            Ok(crate::args::NumberRange {
                lo: p.rate_min,
                hi: p.rate_max
            })
        );
    }
}
