//! `vertexrheo render tissue.json -o tissue.svg|tissue.png|tissue.vtp`

use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::render::{write_snapshot, RenderOptions};

/// Options of `render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Input tissue file.
    pub input: PathBuf,
    /// Output image; the format follows the extension (.svg, .png, .vtp).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels per sqrt(A0) (SVG and PNG).
    #[arg(long, default_value_t = 40.0)]
    pub scale: f64,
    /// Junction line width in sqrt(A0) (SVG and PNG).
    #[arg(long, default_value_t = 0.04)]
    pub line_width: f64,
}

/// Render a tissue snapshot: cells coloured by number of neighbours (paper
/// Fig. 1), black junctions, box outline.
pub fn run(a: &RenderArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    let opts = RenderOptions {
        scale: a.scale,
        line_width: a.line_width,
    };
    write_snapshot(&t, &a.output, &opts)
        .with_context(|| format!("cannot render {}", a.output.display()))
}
