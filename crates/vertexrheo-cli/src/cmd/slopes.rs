//! `vertexrheo slopes`: local exponents of storage and loss moduli.

use crate::output::write_with as write_atomic;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::fit::{local_slopes, read_moduli_csv, write_slopes_csv};

/// Local exponents d ln G'/d ln omega and d ln G''/d ln omega
/// (CSV `omega,slope_storage,slope_loss`; every modulus must be > 0).
#[derive(Debug, Args)]
pub struct SlopesArgs {
    /// Moduli CSV file (`omega,storage,loss[,...]`, `#` comments allowed).
    pub input: PathBuf,
    /// Write the CSV here (atomically) instead of standard output.
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
}

/// Run `vertexrheo slopes`.
pub fn run(args: &SlopesArgs) -> Result<()> {
    let data = read_moduli_csv(&args.input)?;
    let s = local_slopes(&data)?;
    match &args.output {
        Some(path) => write_atomic(path, |w| write_slopes_csv(&s, w))?,
        None => write_slopes_csv(&s, std::io::stdout().lock())?,
    }
    Ok(())
}
