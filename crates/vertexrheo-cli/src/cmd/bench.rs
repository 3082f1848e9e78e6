//! `vertexrheo bench [--nx NX]`: throughput of the time-domain engine
//! (single thread) and wall time of a 60-point linear sweep
//! (`1e-5..1e3`) on a regular hexagonal solid (`p0 = 3.6`).

use crate::cmd::sweep::PathArg;
use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{log_frequencies, sweep_linear, LinearOptions, OscillatoryEngine};
use vertexrheo::tiling::{hexagonal, HexOptions};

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
    /// Output JSON (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run the benchmark.
pub fn run(a: &BenchArgs) -> anyhow::Result<()> {
    let t = hexagonal(&HexOptions {
        nx: a.nx,
        model: ModelParams::default().with_p0(3.6),
        ..HexOptions::default()
    })?;
    let nv = t.n_vertices();
    let vertex_steps_per_second = if a.no_time {
        None
    } else {
        let mut eng = OscillatoryEngine::new(&t, StrainMode::Shear)?;
        let steps = (4_000_000 / nv).max(20);
        let start = Instant::now();
        for k in 0..steps {
            let e = 1e-7 * (0.01 * k as f64).sin();
            eng.step(e, 0.00866);
        }
        Some((steps * nv) as f64 / start.elapsed().as_secs_f64())
    };
    let omegas = log_frequencies(1e-5, 1e3, 60)?;
    let opts = LinearOptions {
        method: a.path.into(),
        ..LinearOptions::default()
    };
    let start = Instant::now();
    let sweep = sweep_linear(&t, StrainMode::Shear, &omegas, &opts)?;
    let linear_sweep_seconds = start.elapsed().as_secs_f64();
    let v = serde_json::json!({
        "cells": t.n_cells(),
        "vertices": nv,
        "vertex_steps_per_second": vertex_steps_per_second,
        "linear_sweep_seconds": linear_sweep_seconds,
        "linear_method": sweep.method,
        "threads": rayon::current_num_threads(),
    });
    emit(a.output.as_deref(), &json(&v)?)
}
