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
    emit(a.output.as_deref(), &json(&Measurements::of(&t))?)
}
