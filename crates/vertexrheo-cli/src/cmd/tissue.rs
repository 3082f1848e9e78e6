//! `vertexrheo tissue hex ...`

use crate::output::{command_line, emit};
use anyhow::Context;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use vertexrheo::geometry::Predeformation;
use vertexrheo::io::{tissue_to_json, Provenance};
use vertexrheo::model::ModelParams;
use vertexrheo::solvers::{fire, FireParams};
use vertexrheo::tiling::{hexagonal, HexOptions};

/// Tiling generators.
#[derive(Debug, Subcommand)]
pub enum TissueCommand {
    /// Regular hexagonal tiling (Nx cells per row, Nx+1 rows for odd Nx).
    Hex(HexArgs),
}

/// Options of `tissue hex`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct HexArgs {
    /// Cells per row (15 -> 240 cells, 37 -> 1406, 51 -> 2652).
    #[arg(long, default_value_t = 15)]
    pub nx: usize,
    /// Target shape index p0 = P0/sqrt(A0).
    #[arg(long, default_value_t = 3.6)]
    pub p0: f64,
    /// Perimeter modulus Gamma in K A0 (default 1/(2 sqrt 3)).
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Standard deviation of the Gaussian vertex perturbation, in sqrt(A0).
    #[arg(long, default_value_t = 0.0)]
    pub perturb: f64,
    /// Seed of the perturbation.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Pre-deformation uniaxial:A, biaxial:A or pure-shear:A (A > 0).
    #[arg(long, value_parser = Predeformation::parse)]
    pub predeform: Option<Predeformation>,
    /// Rescale the box to remove the residual hydrostatic stress.
    #[arg(long)]
    pub stress_free: bool,
    /// Relax with FIRE (to max force 1e-12) after building.
    #[arg(long)]
    pub relax: bool,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run a tissue generator.
pub fn run(c: &TissueCommand) -> anyhow::Result<()> {
    match c {
        TissueCommand::Hex(a) => {
            let mut model = ModelParams::default().with_p0(a.p0);
            if let Some(g) = a.gamma {
                model.gamma = g;
            }
            let opts = HexOptions {
                nx: a.nx,
                model,
                perturb: a.perturb,
                seed: a.seed,
                predeform: a.predeform,
                stress_free: a.stress_free,
            };
            let mut t = hexagonal(&opts).context("cannot build the hexagonal tiling")?;
            let mut options = serde_json::to_value(&opts)?;
            if a.relax {
                let report = fire::minimize(&FireParams::default(), &mut t, &mut ())
                    .context("relaxation failed")?;
                options["relax"] = serde_json::to_value(&report)?;
            }
            let prov = Provenance {
                generator: "hex".into(),
                command: command_line(),
                seed: (a.perturb > 0.0).then_some(a.seed),
                version: env!("CARGO_PKG_VERSION").into(),
                options,
            };
            emit(a.output.as_deref(), &tissue_to_json(&t, &prov))
        }
    }
}
