//! `vertexrheo run`: the built-in quick-start job.

use crate::output::{emit, json};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::measure::Measurements;
use vertexrheo::solvers::{fire, FireParams};
use vertexrheo::tiling::{hexagonal, HexOptions};

/// Options of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Build the default hexagonal tissue (Nx = 15, p0 = 3.6), relax it and
/// report its measurements.
pub fn run(a: &RunArgs) -> anyhow::Result<()> {
    let opts = HexOptions::default();
    let mut t = hexagonal(&opts).context("cannot build the default tiling")?;
    let relax =
        fire::minimize(&FireParams::default(), &mut t, &mut ()).context("relaxation failed")?;
    let out = serde_json::json!({
        "tiling": opts,
        "relax": relax,
        "measurements": Measurements::of(&t),
    });
    emit(a.output.as_deref(), &json(&out)?)
}
