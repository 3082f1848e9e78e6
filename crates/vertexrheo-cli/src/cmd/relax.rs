//! `vertexrheo relax tissue.json -o relaxed.json`

use crate::output::{command_line, emit};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::{read_tissue, tissue_to_json};
use vertexrheo::solvers::{fire, FireParams};

/// Options of `relax`.
#[derive(Debug, Args)]
pub struct RelaxArgs {
    /// Input tissue file.
    pub input: PathBuf,
    /// Force tolerance relative to K A0^{3/2}.
    #[arg(long, default_value_t = 1e-12)]
    pub ftol: f64,
    /// Iteration limit.
    #[arg(long, default_value_t = 2_000_000)]
    pub max_iter: usize,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Relax a tissue.
pub fn run(a: &RelaxArgs) -> anyhow::Result<()> {
    let (mut t, mut prov) = read_tissue(&a.input)?;
    let params = FireParams {
        ftol: a.ftol,
        max_iter: a.max_iter,
        ..FireParams::default()
    };
    let report = fire::minimize(&params, &mut t, &mut ()).context("relaxation failed")?;
    let history = serde_json::json!({
        "relax": report,
        "command": command_line(),
        "input_generator": prov.generator,
    });
    match &mut prov.options {
        serde_json::Value::Object(m) => {
            m.insert("relax".into(), history);
        }
        v => *v = serde_json::json!({ "relax": history }),
    }
    emit(a.output.as_deref(), &tissue_to_json(&t, &prov))
}
