//! `vertexrheo fit`: fit a viscoelastic model to a moduli CSV file.

use crate::output::write_with as write_atomic;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use vertexrheo::fit::{
    collapse, fit, read_moduli_csv, write_collapse_csv, CollapseElement, CollapseOptions, ModelSpec,
};

/// Reference element of the collapse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CollapseWhich {
    /// Slowest element (element 1): low-frequency collapse.
    Slow,
    /// Fastest element: high-frequency collapse (Burgers: eta2/E2, E2).
    Fast,
}

/// Fit sls, burgers, jeffreys, burgers-jeffreys, maxwell:N, maxwell-fluid:N,
/// maxwell:auto, fractional or auto to storage and loss moduli (CSV with
/// header starting `omega,storage,loss`); prints JSON, or writes it with `-o`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Moduli CSV file (`omega,storage,loss[,...]`, `#` comments allowed).
    pub input: PathBuf,
    /// Model: sls | burgers | jeffreys (sls + parallel dashpot eta_inf) |
    /// burgers-jeffreys (burgers + parallel dashpot eta_inf) | maxwell:N (N
    /// elements + parallel spring E0) | maxwell-fluid:N (no spring) |
    /// maxwell:auto | fractional | auto.
    #[arg(long, short = 'm', default_value = "auto", value_parser = |s: &str| s.parse::<ModelSpec>())]
    pub model: ModelSpec,
    /// Write the JSON result here (atomically) instead of standard output.
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
    /// Also write the rescaled moduli (`omega,x,storage_scaled,loss_scaled`).
    #[arg(long)]
    pub collapse: Option<PathBuf>,
    /// Element whose E and eta/E set the collapse scales.
    #[arg(long, value_enum, default_value = "slow")]
    pub collapse_element: CollapseWhich,
    /// Collapse (G' - E_spring)/E instead of G'/E (models with a parallel spring).
    #[arg(long)]
    pub collapse_subtract_spring: bool,
}

/// Run `vertexrheo fit`.
pub fn run(args: &FitArgs) -> Result<()> {
    let spec = args.model;
    let data = read_moduli_csv(&args.input)?;
    let res = fit(&data, spec).with_context(|| format!("{}: fit failed", args.input.display()))?;
    // Compute the collapse before writing anything, so that an error leaves no output.
    let points = match &args.collapse {
        Some(_) => {
            let opts = CollapseOptions {
                element: match args.collapse_element {
                    CollapseWhich::Slow => CollapseElement::Slow,
                    CollapseWhich::Fast => CollapseElement::Fast,
                },
                subtract_spring: args.collapse_subtract_spring,
            };
            Some(collapse(&res, &data, opts)?)
        }
        None => None,
    };
    let json = serde_json::to_string_pretty(&res)?;
    match &args.output {
        Some(path) => write_atomic(path, |w| writeln!(w, "{json}"))?,
        None => writeln!(std::io::stdout().lock(), "{json}")?,
    }
    if let (Some(path), Some(points)) = (&args.collapse, points) {
        write_atomic(path, |w| write_collapse_csv(&points, w))?;
    }
    Ok(())
}
