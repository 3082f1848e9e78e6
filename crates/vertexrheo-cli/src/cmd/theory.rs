//! `vertexrheo theory --p0 P [--predeform KIND:A] [--line-tension L]`: closed forms.

use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use vertexrheo::geometry::Predeformation;
use vertexrheo::model::ModelParams;
use vertexrheo::theory::theory_report_with_line_tension;

/// Options of `theory`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct TheoryArgs {
    /// Target shape index p0.
    #[arg(long, value_parser = crate::args::positive)]
    pub p0: f64,
    /// Pre-deformation uniaxial:A, biaxial:A or pure-shear:A; p_c and the
    /// affine shear modulus are then those of the pre-deformed tiling.
    #[arg(long, value_parser = Predeformation::parse)]
    pub predeform: Option<Predeformation>,
    /// Perimeter modulus Gamma in K A0 (default 1/(2 sqrt 3)).
    #[arg(long, value_parser = crate::args::positive)]
    pub gamma: Option<f64>,
    /// Junction line tension Lambda in K A0^(3/2) (may be negative,
    /// |Lambda| <= 1e6): the closed forms at p0 - Lambda/(2 Gamma sqrt(A0)).
    #[arg(long, default_value_t = 0.0, value_parser = crate::args::line_tension)]
    pub line_tension: f64,
    /// Area modulus K (default 1).
    #[arg(long, default_value_t = 1.0, value_parser = crate::args::positive)]
    pub k: f64,
    /// Preferred area A0 (default 1).
    #[arg(long, default_value_t = 1.0, value_parser = crate::args::positive)]
    pub a0: f64,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Print the closed forms.
pub fn run(a: &TheoryArgs) -> anyhow::Result<()> {
    let gamma = a.gamma.unwrap_or(ModelParams::default().gamma);
    let report =
        theory_report_with_line_tension(a.p0, gamma, a.k, a.a0, a.line_tension, a.predeform)?;
    emit(a.output.as_deref(), &json(&report)?)
}
