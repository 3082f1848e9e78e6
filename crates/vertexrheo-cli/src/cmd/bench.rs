//! `vertexrheo bench [--nx NX]`: throughput of the time-domain engine
//! (single thread and on all threads of the pool, with the per-step
//! breakdown into force, stress and update) and wall time of a 60-point
//! linear sweep (`1e-5..1e3`) on a regular hexagonal solid (`p0 = 3.6`);
//! with `--backends` the same sweep on every linear back end.

use crate::cmd::sweep::PathArg;
use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{
    log_frequencies, sweep_linear, LinearMethod, LinearOptions, OscillatoryEngine, StepProfile,
    DENSE_MAX_DOFS, PARALLEL_MIN_CELLS,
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
    /// Also time the 60-point sweep on every back end (dense up to the
    /// dense size, sparse, Krylov), to check the choice of `auto`.
    #[arg(long)]
    pub backends: bool,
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
    // each back end on the same sweep, and the largest relative difference
    // of its moduli from the first one timed
    let backends = if a.backends {
        let omegas = log_frequencies(1e-5, 1e3, 60)?;
        let mut out = serde_json::Map::new();
        let mut reference: Option<Vec<(f64, f64)>> = None;
        for m in [
            LinearMethod::Dense,
            LinearMethod::Sparse,
            LinearMethod::Krylov,
        ] {
            if m == LinearMethod::Dense && 2 * t.n_vertices() > DENSE_MAX_DOFS {
                out.insert("dense".into(), serde_json::Value::Null);
                continue;
            }
            let opts = LinearOptions {
                method: m,
                ..LinearOptions::default()
            };
            let start = Instant::now();
            let sweep = sweep_linear(&t, StrainMode::Shear, &omegas, &opts)?;
            let seconds = start.elapsed().as_secs_f64();
            let g: Vec<(f64, f64)> = sweep.points.iter().map(|p| (p.storage, p.loss)).collect();
            let diff = reference.as_ref().map(|r| {
                r.iter()
                    .zip(&g)
                    .map(|(a, b)| {
                        (a.0 - b.0).hypot(a.1 - b.1) / a.0.hypot(a.1).max(f64::MIN_POSITIVE)
                    })
                    .fold(0.0, f64::max)
            });
            reference.get_or_insert(g);
            let name = serde_json::to_value(m)?.as_str().unwrap_or("?").to_string();
            out.insert(
                name,
                serde_json::json!({ "seconds": seconds, "max_relative_difference": diff }),
            );
        }
        Some(serde_json::Value::Object(out))
    } else {
        None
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
        "linear_backends": backends,
        "threads": threads,
    });
    emit(a.output.as_deref(), &json(&v)?)
}
