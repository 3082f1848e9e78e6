//! Ensembles on the command line: several tissue files, or a generator
//! (`--seeds 1..10` with tiling options), shared by `sweep` and `spectrum`.

use anyhow::Context;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::resources;
use vertexrheo::tissue::Tissue;
use vertexrheo_study::compute::build_tissue;
use vertexrheo_study::{TilingKind, TissueFamily, TissueKey};

/// Tiling of a generated ensemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TilingArg {
    /// Hexagonal, perturbed by `--perturb` (then relaxed).
    Hex,
    /// Random sequential addition + periodic Voronoi (relaxed with T1s).
    Disordered,
}

/// Generator options: `--seeds A..B` builds one relaxed tissue per seed.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Seeds `A..B` (inclusive) or `A,B,C`: generate the members instead of
    /// reading files.
    #[arg(long)]
    pub seeds: Option<String>,
    /// Tiling of generated members.
    #[arg(long, value_enum, default_value_t = TilingArg::Disordered)]
    pub tiling: TilingArg,
    /// Target shape index of generated members.
    #[arg(long, default_value_t = 3.8, value_parser = crate::args::positive)]
    pub p0: f64,
    /// Hex: cells per row.
    #[arg(long, default_value_t = 15, value_parser = crate::args::count)]
    pub nx: usize,
    /// Hex: perturbation sigma (sqrt(A0)).
    #[arg(long, default_value_t = 1.5e-4, value_parser = crate::args::non_negative)]
    pub perturb: f64,
    /// Disordered: number of cells.
    #[arg(long, default_value_t = 200, value_parser = crate::args::count)]
    pub cells: usize,
    /// Disordered: box side L (input units; A0 = L^2/N).
    #[arg(long = "box", default_value_t = 15.0, value_parser = crate::args::positive)]
    pub side: f64,
    /// Junction line tension Lambda of generated members (K A0^(3/2); may
    /// be negative, |Lambda| <= 1e6).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = crate::args::line_tension)]
    pub line_tension: f64,
}

/// Most members of a generated ensemble (each is built, relaxed and probed
/// in turn; the memory of their results is checked against the budget too).
pub const MAX_SEEDS: u64 = 1_000_000;

/// Parse `A..B` or `A,B,C`.
pub fn parse_seeds(s: &str) -> anyhow::Result<Vec<u64>> {
    if let Some((a, b)) = s.split_once("..") {
        let a: u64 = a
            .trim()
            .parse()
            .with_context(|| format!("seed range '{s}': bad start"))?;
        let b: u64 = b
            .trim()
            .parse()
            .with_context(|| format!("seed range '{s}': bad end"))?;
        anyhow::ensure!(a <= b, "seed range '{s}' is empty");
        let n = (b - a).saturating_add(1);
        anyhow::ensure!(
            n <= MAX_SEEDS,
            "seed range '{s}' has {n} seeds, more than the {MAX_SEEDS} an ensemble takes"
        );
        return Ok((a..=b).collect());
    }
    s.split(',')
        .map(|x| {
            x.trim()
                .parse::<u64>()
                .with_context(|| format!("seed '{x}' is not a whole number"))
        })
        .collect()
}

impl GenerateArgs {
    /// Cells of one generated member.
    pub fn cells(&self) -> u64 {
        match self.tiling {
            TilingArg::Hex => resources::hex_cells(self.nx),
            TilingArg::Disordered => self.cells as u64,
        }
    }
}

/// The members: `(label, tissue)`. What they need in memory is checked
/// against the budget first: `per_member(dofs, members)` estimates the
/// analysis of members with `dofs` degrees of freedom. Generated members
/// are checked before they are built, files once they are read.
pub fn members(
    inputs: &[PathBuf],
    g: &GenerateArgs,
    per_member: impl Fn(u64, u64) -> resources::Estimate,
) -> anyhow::Result<Vec<(String, Tissue)>> {
    match &g.seeds {
        Some(s) => {
            anyhow::ensure!(inputs.is_empty(), "give tissue files or --seeds, not both");
            let seeds = parse_seeds(s)?;
            let what = match g.tiling {
                TilingArg::Hex => "a hexagonal tiling",
                TilingArg::Disordered => "a disordered tiling",
            };
            crate::budget().check(&resources::tissue(g.cells(), what))?;
            let dofs = resources::dofs_of_cells(g.cells());
            crate::budget().check(&per_member(dofs, seeds.len() as u64))?;
            let fam = TissueFamily {
                name: "cli".into(),
                kind: match g.tiling {
                    TilingArg::Hex => TilingKind::Hex,
                    TilingArg::Disordered => TilingKind::Disordered,
                },
                p0: vec![g.p0],
                seeds: Vec::new(),
                predeform: Vec::new(),
                nx: (g.tiling == TilingArg::Hex).then_some(g.nx),
                perturb: (g.tiling == TilingArg::Hex).then_some(g.perturb),
                stress_free: false,
                cells: (g.tiling == TilingArg::Disordered).then_some(g.cells),
                side: (g.tiling == TilingArg::Disordered).then_some(g.side),
                exclusion: None,
                relax: Some(true),
                gamma: None,
                t1: None,
                t1_threshold: None,
                t1_new_length_factor: None,
                t1_rule: None,
                line_tension: (g.line_tension != 0.0).then_some(g.line_tension),
                // the dissipation of generated members is the command's
                // (`sweep`, `spectrum`), applied to each member
                friction: None,
                junction_viscosity: None,
                perimeter_viscosity: None,
                area_viscosity: None,
                cell_friction: None,
                dissipation_rates: None,
            };
            seeds
                .into_iter()
                .map(|seed| {
                    let key = TissueKey {
                        family: "cli".into(),
                        p0: g.p0,
                        seed,
                        predeform: None,
                    };
                    let (t, _) = build_tissue(&key, &fam)
                        .map_err(|e| anyhow::anyhow!("seed {seed}: {e}"))?;
                    Ok((format!("seed {seed}"), t))
                })
                .collect()
        }
        None => {
            anyhow::ensure!(!inputs.is_empty(), "no tissue file given (or use --seeds)");
            let members = inputs
                .iter()
                .map(|p| Ok((p.display().to_string(), read_tissue(p)?.0)))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let dofs = members.iter().map(|(_, t)| 2 * t.n_vertices() as u64).max();
            crate::budget().check(&per_member(dofs.unwrap_or(0), members.len() as u64))?;
            Ok(members)
        }
    }
}
