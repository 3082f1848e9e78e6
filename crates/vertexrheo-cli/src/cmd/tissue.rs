//! `vertexrheo tissue hex ...`, `vertexrheo tissue disordered ...`

use crate::cmd::relax::RelaxOptions;
use crate::output::{command_line, emit};
use anyhow::Context;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use vertexrheo::geometry::Predeformation;
use vertexrheo::io::{tissue_to_json, Provenance};
use vertexrheo::model::ModelParams;
use vertexrheo::resources;
use vertexrheo::solvers::TilingClass;
use vertexrheo::tiling::{disordered, hexagonal, DisorderedOptions, HexOptions};

/// Tiling generators.
#[derive(Debug, Subcommand)]
pub enum TissueCommand {
    /// Regular hexagonal tiling (Nx cells per row, Nx+1 rows for odd Nx).
    Hex(HexArgs),
    /// Disordered tiling as in the paper: random sequential addition of N
    /// seeds in an L x L periodic box, periodic Voronoi, A0 = L^2/N; the
    /// file is in units of sqrt(A0) (box side sqrt(N)).
    Disordered(DisorderedArgs),
}

/// Options of `tissue disordered`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DisorderedArgs {
    /// Dissipation stored in the tissue file (used by `sweep` and
    /// `spectrum` unless they override it).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Number of cells N (>= 3).
    #[arg(long, default_value_t = DisorderedOptions::default().cells, value_parser = crate::args::count)]
    pub cells: usize,
    /// Box side L in input units (A0 = L^2/N).
    #[arg(long = "box", default_value_t = DisorderedOptions::default().side, value_parser = crate::args::positive)]
    pub side: f64,
    /// Seed of the random sequential addition (ChaCha8).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Target shape index p0 = P0/sqrt(A0).
    #[arg(long, default_value_t = ModelParams::default().p0, value_parser = crate::args::positive)]
    pub p0: f64,
    /// Perimeter modulus Gamma in K A0 (default 1/(2 sqrt 3)).
    #[arg(long, value_parser = crate::args::positive)]
    pub gamma: Option<f64>,
    /// Junction line tension Lambda in K A0^(3/2) (energy sum_j Lambda l_j
    /// over junctions; may be negative, |Lambda| <= 1e6).
    #[arg(long, default_value_t = 0.0, value_parser = crate::args::line_tension)]
    pub line_tension: f64,
    /// RSA exclusion distance in input units (default 0.5 L/sqrt(N)).
    #[arg(long, value_parser = crate::args::non_negative)]
    pub exclusion: Option<f64>,
    /// Limit on rejected RSA candidates.
    #[arg(long, default_value_t = DisorderedOptions::default().max_attempts)]
    pub max_attempts: u64,
    /// Relax after building (as `vertexrheo relax`: FIRE with T1
    /// transitions and Newton polishing, to max force 1e-12).
    #[arg(long)]
    pub relax: bool,
    /// Options of --relax.
    #[command(flatten)]
    pub relax_options: RelaxOptions,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

fn run_disordered(a: &DisorderedArgs) -> anyhow::Result<()> {
    crate::budget().check(&if a.relax {
        resources::relaxation(a.cells as u64, "a disordered tiling")
    } else {
        resources::tissue(a.cells as u64, "a disordered tiling")
    })?;
    let mut model = ModelParams::default()
        .with_p0(a.p0)
        .with_line_tension(a.line_tension);
    if let Some(g) = a.gamma {
        model.gamma = g;
    }
    let opts = DisorderedOptions {
        cells: a.cells,
        side: a.side,
        exclusion: a.exclusion,
        max_attempts: a.max_attempts,
        seed: a.seed,
        model,
    };
    let mut t = disordered(&opts).context("cannot build the disordered tiling")?;
    let mut options = serde_json::to_value(&opts)?;
    options["exclusion_distance"] = serde_json::json!(opts.exclusion_distance());
    options["a0_input_units"] = serde_json::json!(a.side * a.side / a.cells as f64);
    if a.relax {
        options["relax"] = a.relax_options.relax(&mut t, TilingClass::Disordered)?;
    }
    let prov = Provenance {
        generator: "disordered".into(),
        command: command_line(),
        seed: Some(a.seed),
        version: env!("CARGO_PKG_VERSION").into(),
        options,
        ..Provenance::default()
    };
    let t = a.dissipation.applied(&t)?;
    emit(a.output.as_deref(), &tissue_to_json(&t, &prov))
}

/// Options of `tissue hex`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct HexArgs {
    /// Dissipation stored in the tissue file (used by `sweep` and
    /// `spectrum` unless they override it).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Cells per row (15 -> 240 cells, 37 -> 1406, 51 -> 2652).
    #[arg(long, default_value_t = HexOptions::default().nx, value_parser = crate::args::count)]
    pub nx: usize,
    /// Target shape index p0 = P0/sqrt(A0).
    #[arg(long, default_value_t = ModelParams::default().p0, value_parser = crate::args::positive)]
    pub p0: f64,
    /// Perimeter modulus Gamma in K A0 (default 1/(2 sqrt 3)).
    #[arg(long, value_parser = crate::args::positive)]
    pub gamma: Option<f64>,
    /// Junction line tension Lambda in K A0^(3/2) (energy sum_j Lambda l_j
    /// over junctions; may be negative, |Lambda| <= 1e6).
    #[arg(long, default_value_t = 0.0, value_parser = crate::args::line_tension)]
    pub line_tension: f64,
    /// Standard deviation of the Gaussian vertex perturbation, in sqrt(A0).
    #[arg(long, default_value_t = HexOptions::default().perturb, value_parser = crate::args::non_negative)]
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
    /// Relax after building (as `vertexrheo relax`: FIRE and Newton
    /// polishing to max force 1e-12; T1s off for the hexagonal tiling
    /// unless --t1 on).
    #[arg(long)]
    pub relax: bool,
    /// Options of --relax.
    #[command(flatten)]
    pub relax_options: RelaxOptions,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run a tissue generator.
pub fn run(c: &TissueCommand) -> anyhow::Result<()> {
    match c {
        TissueCommand::Disordered(a) => run_disordered(a),
        TissueCommand::Hex(a) => {
            crate::budget().check(&resources::tissue(
                resources::hex_cells(a.nx),
                "a hexagonal tiling",
            ))?;
            let mut model = ModelParams::default()
                .with_p0(a.p0)
                .with_line_tension(a.line_tension);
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
                options["relax"] = a.relax_options.relax(&mut t, TilingClass::Hexagonal)?;
            }
            let prov = Provenance {
                generator: "hex".into(),
                command: command_line(),
                seed: (a.perturb > 0.0).then_some(a.seed),
                version: env!("CARGO_PKG_VERSION").into(),
                options,
                ..Provenance::default()
            };
            let t = a.dissipation.applied(&t)?;
            emit(a.output.as_deref(), &tissue_to_json(&t, &prov))
        }
    }
}
