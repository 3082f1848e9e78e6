//! `vertexrheo render tissue.json -o tissue.svg|tissue.png|tissue.vtp`, or
//! `vertexrheo render f0.json f1.json ... -o series.pvd` (one `.vtp` per
//! frame next to the `.pvd`, ParaView's time series).

use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo_study::render::{write_pvd, write_snapshot, write_vtp, RenderOptions};

/// Options of `render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Input tissue file(s); several need a `.pvd` output.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output; the format follows the extension (.svg, .png, .vtp, or .pvd
    /// for a series: frames `<stem>_0000.vtp`, ... with time = frame index).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels per sqrt(A0) (SVG and PNG).
    #[arg(long, default_value_t = 40.0, value_parser = crate::args::positive)]
    pub scale: f64,
    /// Junction line width in sqrt(A0) (SVG and PNG).
    #[arg(long, default_value_t = 0.04, value_parser = crate::args::positive)]
    pub line_width: f64,
}

/// Render a tissue snapshot: cells coloured by number of neighbours (paper
/// Fig. 1), black junctions, box outline.
pub fn run(a: &RenderArgs) -> anyhow::Result<()> {
    let opts = RenderOptions {
        scale: a.scale,
        line_width: a.line_width,
    };
    let is_pvd = a
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pvd"));
    if !is_pvd {
        if a.inputs.len() > 1 {
            anyhow::bail!(
                "{} input files need a .pvd output (a series), not {}",
                a.inputs.len(),
                a.output.display()
            );
        }
        let (t, _) = read_tissue(&a.inputs[0])?;
        return write_snapshot(&t, &a.output, &opts)
            .with_context(|| format!("cannot render {}", a.output.display()));
    }
    // read every frame first: a bad input leaves no output behind
    let tissues = a
        .inputs
        .iter()
        .map(|p| read_tissue(p).map(|(t, _)| t))
        .collect::<Result<Vec<_>, _>>()?;
    let dir = a
        .output
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    let stem = a
        .output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "series".into());
    let mut frames = Vec::new();
    for (i, t) in tissues.iter().enumerate() {
        let name = format!("{stem}_{i:04}.vtp");
        write_vtp(t, &dir.join(&name)).with_context(|| format!("cannot write {name}"))?;
        frames.push((i as f64, name));
    }
    write_pvd(&a.output, &frames).with_context(|| format!("cannot write {}", a.output.display()))
}
