//! `vertexrheo quasistatic tissue.json --strain-max E --steps N [--mode
//! shear|bulk] [RELAX OPTIONS] -o aqs.csv`
//!
//! Quasistatic strain (`vertexrheo::rheology::quasistatic`): `N` affine
//! increments to `E`, each followed by a full relaxation (the options of
//! `vertexrheo relax`; `--t1 auto`: T1s on except for hexagonal tilings).
//! CSV `strain,stress,energy,pressure,topology_changed,t1_events,max_force`: the
//! conjugate stress and the pressure in `K A0`, the energy per cell in
//! `K A0^2`, `topology_changed` 1 when T1 transitions changed the topology
//! in that step, `t1_events` the net T1 transitions of the step (half the
//! junctions that differ before and after it), the largest force after the relaxation in `K A0^{3/2}`.
//! The first row is the unstrained input. The initial slope is the
//! equilibrium modulus of the linear response (tested). `--summary`: the
//! stress drops (strain, size, energy change, T1) and the yield point (the
//! stress maximum along the loading; none if the stress still rises).

use crate::cmd::relax::RelaxOptions;
use crate::cmd::sweep::ModeArg;
use crate::output::{emit, emit_csv, json};
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{analyse_quasistatic, quasistatic, QuasistaticParams};

/// Options of `quasistatic` (defaults from `QuasistaticParams`).
#[derive(Debug, Args)]
pub struct QuasistaticArgs {
    /// Input tissue file.
    pub input: PathBuf,
    /// Largest strain E (non-zero, |E| <= 2).
    #[arg(long, default_value_t = QuasistaticParams::default().strain_max, allow_hyphen_values = true, value_parser = crate::args::number)]
    pub strain_max: f64,
    /// Number of strain increments.
    #[arg(long, default_value_t = QuasistaticParams::default().steps, value_parser = crate::args::count)]
    pub steps: usize,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Relaxation after each increment.
    #[command(flatten)]
    pub relax: RelaxOptions,
    /// Also write the analysis here (JSON: stress drops with their sizes,
    /// yield strain and stress, steps with T1s).
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run `quasistatic`.
pub fn run(a: &QuasistaticArgs) -> anyhow::Result<()> {
    if a.relax.verbose {
        anyhow::bail!("-v logs a single relaxation (relax, tissue --relax), not the relaxations of quasistatic");
    }
    let (t, prov) = read_tissue(&a.input)?;
    let p = QuasistaticParams {
        strain_max: a.strain_max,
        steps: a.steps,
        relax: a.relax.params(prov.tiling_class())?,
    };
    p.validate()?;
    crate::budget().check(&vertexrheo::resources::tissue(
        t.n_cells() as u64,
        "the quasistatic protocol",
    ))?;
    let rows = quasistatic(&t, a.mode.into(), &p)?;
    for r in &rows {
        for (name, v) in [
            ("stress", r.stress),
            ("energy", r.energy),
            ("pressure", r.pressure),
            ("max force", r.max_force),
        ] {
            crate::cmd::check_finite("quasistatic", v, || {
                format!("{name} at strain {:e}", r.strain)
            })?;
        }
    }
    let out: Vec<Row> = rows
        .iter()
        .map(|r| Row {
            strain: r.strain,
            stress: r.stress,
            energy: r.energy,
            pressure: r.pressure,
            topology_changed: u8::from(r.t1),
            t1_events: r.t1_events,
            max_force: r.max_force,
        })
        .collect();
    emit_csv(a.output.as_deref(), &out)?;
    if let Some(path) = &a.summary {
        emit(Some(path), &json(&analyse_quasistatic(&rows))?)?;
    }
    Ok(())
}

/// One row of the CSV.
#[derive(serde::Serialize)]
struct Row {
    strain: f64,
    stress: f64,
    energy: f64,
    pressure: f64,
    topology_changed: u8,
    t1_events: usize,
    max_force: f64,
}
