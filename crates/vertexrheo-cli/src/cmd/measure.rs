//! `vertexrheo measure tissue.json`

use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::measure::Measurements;

/// Options of `measure`.
#[derive(Debug, Args)]
pub struct MeasureArgs {
    /// Input tissue file.
    pub input: PathBuf,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Measure a tissue.
pub fn run(a: &MeasureArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    let m = Measurements::of(&t);
    if let Some((quantity, value)) = m.first_non_finite() {
        anyhow::bail!("measure: {quantity} is {value}");
    }
    emit(a.output.as_deref(), &json(&m)?)
}
