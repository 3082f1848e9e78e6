//! `vertexrheo bench [--nx NX]`: throughput of the time-domain engine
//! (single thread and on all threads of the pool, with the per-step
//! breakdown into force, stress and update) and wall time of a 60-point
//! linear sweep (`1e-5..1e3`) on a regular hexagonal solid (`p0 = 3.6`).

use crate::cmd::sweep::PathArg;
use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{
    log_frequencies, sweep_linear, LinearOptions, OscillatoryEngine, StepProfile,
    PARALLEL_MIN_CELLS,
};
use vertexrheo::tiling::{hexagonal, HexOptions};
use vertexrheo::tissue::Tissue;

/// Options of `bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Cells per row of the hexagonal tiling (15: 240 cells, 51: 2652).
    #[arg(long, default_value_t = 15, value_parser = crate::args::count)]
    pub nx: usize,
    /// Linear-response path.
    #[arg(long, value_enum, default_value_t = PathArg::Auto)]
    pub path: PathArg,
    /// Skip the time-domain measurement.
    #[arg(long)]
    pub no_time: bool,
    /// Skip the linear sweep.
    #[arg(long)]
    pub no_linear: bool,
    /// Output JSON (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Time-domain figures on a pool of `threads` threads: vertex-steps per
/// second of the plain step (the best of 5 rounds of `steps` steps), and
/// the breakdown (ns per vertex-step) of force evaluation, the extra of a
/// stress sample, and the update, from one round of profiled steps
/// alternating with and without a stress sample.
fn time_domain(t: &Tissue, threads: usize, steps: usize) -> anyhow::Result<serde_json::Value> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let mut eng = OscillatoryEngine::new(t, StrainMode::Shear)?;
    let nv = t.n_vertices() as f64;
    let strain = |k: usize| 1e-7 * (0.01 * k as f64).sin();
    Ok(pool.install(|| {
        let mut best = f64::INFINITY;
        for round in 0..5 {
            let start = Instant::now();
            for k in 0..steps {
                eng.step(strain(round * steps + k), 0.00866);
            }
            best = best.min(start.elapsed().as_secs_f64());
        }
        let mut p = StepProfile::default();
        for k in 0..steps {
            eng.step_profiled(strain(k), 0.00866, k % 2 == 1, &mut p);
        }
        let ns = |d: std::time::Duration, n: usize| d.as_secs_f64() * 1e9 / (n as f64 * nv);
        let force = ns(p.force, p.force_steps);
        serde_json::json!({
            "threads": threads,
            "vertex_steps_per_second": steps as f64 * nv / best,
            "ns_per_vertex_step": best * 1e9 / (steps as f64 * nv),
            "force_ns": force,
            "stress_ns": ns(p.force_and_stress, p.stress_steps) - force,
            "update_ns": ns(p.update, p.force_steps + p.stress_steps),
        })
    }))
}

/// Run the benchmark.
pub fn run(a: &BenchArgs) -> anyhow::Result<()> {
    let t = hexagonal(&HexOptions {
        nx: a.nx,
        model: ModelParams::default().with_p0(3.6),
        ..HexOptions::default()
    })?;
    let nv = t.n_vertices();
    let threads = rayon::current_num_threads();
    let (single, multi) = if a.no_time {
        (None, None)
    } else {
        let steps = (4_000_000 / nv).max(20);
        let single = time_domain(&t, 1, steps)?;
        let multi = if threads > 1 {
            Some(time_domain(&t, threads, steps)?)
        } else {
            None
        };
        (Some(single), multi)
    };
    let (linear_sweep_seconds, linear_method) = if a.no_linear {
        (None, None)
    } else {
        let omegas = log_frequencies(1e-5, 1e3, 60)?;
        let opts = LinearOptions {
            method: a.path.into(),
            ..LinearOptions::default()
        };
        let start = Instant::now();
        let sweep = sweep_linear(&t, StrainMode::Shear, &omegas, &opts)?;
        (Some(start.elapsed().as_secs_f64()), Some(sweep.method))
    };
    let v = serde_json::json!({
        "cells": t.n_cells(),
        "vertices": nv,
        "vertex_steps_per_second": single.as_ref().map(|s| s["vertex_steps_per_second"].clone()),
        "time_domain_single_thread": single,
        "time_domain_all_threads": multi,
        "parallel_min_cells": PARALLEL_MIN_CELLS,
        "linear_sweep_seconds": linear_sweep_seconds,
        "linear_method": linear_method,
        "threads": threads,
    });
    emit(a.output.as_deref(), &json(&v)?)
}
