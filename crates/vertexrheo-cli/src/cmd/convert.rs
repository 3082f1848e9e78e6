//! `vertexrheo convert in.json -o out.json --from rheovm|vertexrheo --to
//! rheovm|vertexrheo`: tissue files to and from the configuration JSON of
//! RheoVM / ActiveJunctionModel (units and energy convention in
//! `vertexrheo::io::rheovm`).

use crate::output::{command_line, emit};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use vertexrheo::io::{read_tissue, tissue_from_rheovm, tissue_to_json, tissue_to_rheovm, IoError};

/// A configuration format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// The tissue file of vertexrheo.
    Vertexrheo,
    /// RheoVM / ActiveJunctionModel configuration JSON.
    Rheovm,
}

/// Options of `convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input file.
    pub input: PathBuf,
    /// Format of the input.
    #[arg(long = "from", value_enum)]
    pub from: Format,
    /// Format of the output.
    #[arg(long = "to", value_enum)]
    pub to: Format,
    /// Output file (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Convert a configuration.
pub fn run(a: &ConvertArgs) -> anyhow::Result<()> {
    let origin = a.input.display().to_string();
    let (t, mut prov) = match a.from {
        Format::Vertexrheo => read_tissue(&a.input)?,
        Format::Rheovm => {
            let text = std::fs::read_to_string(&a.input).map_err(|source| IoError::Io {
                path: origin.clone(),
                source,
            })?;
            let (t, p, _) = tissue_from_rheovm(&text, &origin)?;
            (t, p)
        }
    };
    let text = match a.to {
        Format::Vertexrheo => {
            if a.from == Format::Rheovm {
                prov.command = command_line();
            }
            tissue_to_json(&t, &prov)
        }
        Format::Rheovm => tissue_to_rheovm(&t),
    };
    emit(a.output.as_deref(), &text)
}
