//! `vertexrheo step tissue.json --strain E0 [--mode shear|bulk] --t-max T
//! --points N [--method time|linear] [--discrete] -o relax.csv`
//!
//! Step strain (stress relaxation, `vertexrheo::rheology::step_strain`): an
//! affine step to `E0` at `t = 0`, then relaxation at fixed box. CSV
//! `time,relaxation_modulus,method,t1_events`: `G(t) = (sigma(t) -
//! sigma_0)/E0` in `K A0`, time in `gamma0/(K A0)`, and the number of T1
//! transitions performed up to `t` (time method). `--method linear`: the
//! exact linear `G(t) = G_eq + sum_n g_n e^{-t/tau_n}` from the relaxation
//! spectrum, or with `--discrete` the exact response of the time-stepping
//! scheme at the same steps. The input must be force-free.

use crate::cmd::check_all_finite;
use crate::cmd::sweep::ModeArg;
use crate::output::emit_csv;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{
    relaxation_modulus, relaxation_modulus_discrete, require_force_free, step_strain, Spectrum,
    SpectrumOptions, StepStrainParams, FORCE_TOLERANCE,
};
use vertexrheo::t1::T1Params;

/// Evaluation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StepMethod {
    /// The time-domain protocol.
    Time,
    /// The exact linear response from the relaxation spectrum.
    Linear,
}

/// Options of `step` (defaults from `StepStrainParams`).
#[derive(Debug, Args)]
pub struct StepArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Dissipation (each option overrides the tissue's).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Strain step E0 (non-zero, |E0| <= 1).
    #[arg(long, default_value_t = StepStrainParams::default().strain, allow_hyphen_values = true, value_parser = crate::args::number)]
    pub strain: f64,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Last sample time (gamma0/(K A0)).
    #[arg(long, default_value_t = StepStrainParams::default().t_max, value_parser = crate::args::positive)]
    pub t_max: f64,
    /// Number of samples, log-spaced from dt to t-max.
    #[arg(long, default_value_t = StepStrainParams::default().points, value_parser = crate::args::count)]
    pub points: usize,
    /// Time step (gamma0/(K A0)).
    #[arg(long, default_value_t = StepStrainParams::default().dt, value_parser = crate::args::positive)]
    pub dt: f64,
    /// Method.
    #[arg(long, value_enum, default_value_t = StepMethod::Time)]
    pub method: StepMethod,
    /// With --method linear: the exact response of the time-stepping scheme.
    #[arg(long)]
    pub discrete: bool,
    /// Keep the topology fixed (no T1 transitions).
    #[arg(long)]
    pub no_t1: bool,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run `step`.
pub fn run(a: &StepArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    let t = a.dissipation.applied(&t)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let p = StepStrainParams {
        strain: a.strain,
        t_max: a.t_max,
        points: a.points,
        dt: a.dt,
        t1: (!a.no_t1).then(T1Params::default),
    };
    p.validate()?;
    if a.discrete && a.method != StepMethod::Linear {
        anyhow::bail!("--discrete applies to --method linear only");
    }
    let mode = a.mode.into();
    let mut rows = Vec::new();
    match a.method {
        StepMethod::Time => {
            crate::budget().check(&vertexrheo::resources::tissue(
                t.n_cells() as u64,
                "the step-strain protocol",
            ))?;
            let r = step_strain(&t, mode, &p)?;
            check_all_finite("step", &r.relaxation_modulus, |i| {
                format!("relaxation modulus at t = {:e}", r.time[i])
            })?;
            for (k, (&time, &g)) in r.time.iter().zip(&r.relaxation_modulus).enumerate() {
                let t1 = r
                    .t1_events
                    .iter()
                    .filter(|e| e.changed_topology() && e.time <= r.steps[k] as f64 * r.dt)
                    .count();
                rows.push(StepRow {
                    time,
                    relaxation_modulus: g,
                    method: "time",
                    t1_events: Some(t1),
                });
            }
        }
        StepMethod::Linear => {
            crate::budget().check(&vertexrheo::resources::dense_spectrum(
                2 * t.n_vertices() as u64,
            ))?;
            let s = Spectrum::compute(&t, mode, &SpectrumOptions::default())?;
            let steps = p.sample_steps();
            let times: Vec<f64> = steps.iter().map(|&n| n as f64 * p.dt).collect();
            let (g, name) = if a.discrete {
                (
                    relaxation_modulus_discrete(&s, p.dt, &steps),
                    "linear-discrete",
                )
            } else {
                (relaxation_modulus(&s, &times), "linear")
            };
            check_all_finite("step", &g, |i| {
                format!("relaxation modulus at t = {:e}", times[i])
            })?;
            for (time, g) in times.iter().zip(&g) {
                rows.push(StepRow {
                    time: *time,
                    relaxation_modulus: *g,
                    method: name,
                    t1_events: None,
                });
            }
        }
    }
    emit_csv(a.output.as_deref(), &rows)
}

/// One row of the step-strain CSV: time (`gamma/(K A0)`), `G(t)` (`K A0`),
/// how it was computed, and the T1 transitions so far (time method only).
#[derive(serde::Serialize)]
struct StepRow {
    time: f64,
    relaxation_modulus: f64,
    method: &'static str,
    t1_events: Option<usize>,
}
