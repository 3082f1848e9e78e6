//! `vertexrheo` command-line interface.

use clap::{Parser, Subcommand};

mod cmd;

#[derive(Debug, Parser)]
#[command(
    name = "vertexrheo",
    version,
    about = "Rheology of the 2D vertex model"
)]
struct Cli {
    #[command(subcommand)]
    command: Commands,
}

#[derive(Debug, Subcommand)]
enum Commands {
    /// Fit a viscoelastic model to storage and loss moduli.
    Fit(cmd::fit::FitArgs),
    /// Local exponents of storage and loss moduli.
    Slopes(cmd::slopes::SlopesArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Commands::Fit(a) => cmd::fit::run(a),
        Commands::Slopes(a) => cmd::slopes::run(a),
    };
    if let Err(e) = result {
        let msg = format!("{e:#}").replace('\n', " ");
        eprintln!("error: {msg}");
        std::process::exit(1);
    }
}
