//! `vertexrheo`: command-line interface of the vertexrheo library.
//!
//! Every command prints JSON (or CSV) to stdout or writes it atomically to
//! `-o FILE`. Errors are one line on stderr with a non-zero exit status.

mod cmd;
mod output;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Mechanics and linear rheology of epithelial tissues in the 2D vertex model.
///
/// Units: lengths sqrt(A0), stresses and moduli K A0, time gamma/(K A0).
#[derive(Debug, Parser)]
#[command(name = "vertexrheo", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Commands,
}

#[derive(Debug, Subcommand)]
enum Commands {
    /// Run a study file (TOML), or the built-in quick-start study, into
    /// results/<study>/ (data, figures, report.md); resumable, shardable.
    Run(cmd::run::RunArgs),
    /// Merge the shards of a study into data, figures and report.md.
    Merge(cmd::run::MergeArgs),
    /// Build a tiling and write it as a tissue file.
    #[command(subcommand)]
    Tissue(cmd::tissue::TissueCommand),
    /// Relax a tissue to a force-free state with FIRE.
    Relax(cmd::relax::RelaxArgs),
    /// Print measurements of a tissue as JSON.
    Measure(cmd::measure::MeasureArgs),
    /// Closed-form predictions for the hexagonal tiling (p_c, affine and
    /// relaxed moduli, alpha, bulk modulus), optionally pre-deformed.
    Theory(cmd::theory::TheoryArgs),
    /// Fit viscoelastic models (SLS, Burgers, generalised Maxwell,
    /// fractional) to a moduli CSV.
    Fit(cmd::fit::FitArgs),
    /// Local exponents d ln G'/d ln w and d ln G''/d ln w of a moduli CSV.
    Slopes(cmd::slopes::SlopesArgs),
    /// Render a tissue as SVG, PNG or VTK PolyData (by output extension).
    Render(cmd::render::RenderArgs),
    /// Frequency sweep of the storage and loss moduli (CSV).
    Sweep(cmd::sweep::SweepArgs),
    /// Normal modes, density of states and relaxation spectrum (JSON).
    Spectrum(cmd::spectrum::SpectrumArgs),
    /// Benchmark the time-domain engine and a linear sweep (JSON).
    Bench(cmd::bench::BenchArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            eprintln!("{first}");
            return ExitCode::from(2);
        }
    };
    let result = match &cli.command {
        Commands::Run(a) => cmd::run::run(a),
        Commands::Merge(a) => cmd::run::merge(a),
        Commands::Tissue(c) => cmd::tissue::run(c),
        Commands::Relax(a) => cmd::relax::run(a),
        Commands::Measure(a) => cmd::measure::run(a),
        Commands::Theory(a) => cmd::theory::run(a),
        Commands::Fit(a) => cmd::fit::run(a),
        Commands::Slopes(a) => cmd::slopes::run(a),
        Commands::Render(a) => cmd::render::run(a),
        Commands::Sweep(a) => cmd::sweep::run(a),
        Commands::Spectrum(a) => cmd::spectrum::run(a),
        Commands::Bench(a) => cmd::bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
