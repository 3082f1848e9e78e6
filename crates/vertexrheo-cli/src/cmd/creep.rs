//! `vertexrheo creep tissue.json --stress S0 [--mode shear|bulk] --t-max T
//! --points N [--method time|linear] [--discrete] [--summary s.json] -o
//! creep.csv`
//!
//! Creep under an imposed stress (`vertexrheo::rheology::creep`): the box
//! strain is chosen at every step so that the stress stays `S0` above the
//! reference state's. CSV `time,compliance,strain,strain_rate,held_stress,
//! method,t1_events`: `J(t) = e(t)/S0` in `1/(K A0)`, time in
//! `gamma0/(K A0)`, the strain rate of the sampled step in `K A0/gamma0`,
//! the stress held in `K A0`, and the number of T1 transitions performed up
//! to `t`. `--method linear`: the exact linear `J(t)` of the retardation
//! spectrum, or with `--discrete` the exact response of the time-stepping
//! scheme. `--summary`: JSON with the late strain rate, the apparent
//! viscosity `S0/rate`, and the linear `J(0)`, `J_e` and `eta_0` (fluid;
//! `linear` is null when the response has no retardation spectrum:
//! negative relaxation weights, as with the non-affine rates).
//! The input must be force-free.

use crate::cmd::check_all_finite;
use crate::cmd::sweep::ModeArg;
use crate::output::{emit, emit_csv, json};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{
    creep, creep_compliance_discrete, require_force_free, CreepEnd, CreepParams, Retardation,
    Spectrum, SpectrumOptions, FORCE_TOLERANCE,
};
use vertexrheo::t1::T1Params;

/// Evaluation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CreepMethod {
    /// The time-domain protocol with stress control.
    Time,
    /// The exact linear response from the retardation spectrum.
    Linear,
}

/// Options of `creep` (defaults from `CreepParams`).
#[derive(Debug, Args)]
pub struct CreepArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Dissipation (each option overrides the tissue's).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Imposed stress S0 above the reference state's (K A0; non-zero, |S0| <= 10).
    #[arg(long, default_value_t = CreepParams::default().stress, allow_hyphen_values = true, value_parser = crate::args::number)]
    pub stress: f64,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Last sample time (gamma0/(K A0)).
    #[arg(long, default_value_t = CreepParams::default().t_max, value_parser = crate::args::positive)]
    pub t_max: f64,
    /// Number of samples, log-spaced from dt to t-max.
    #[arg(long, default_value_t = CreepParams::default().points, value_parser = crate::args::count)]
    pub points: usize,
    /// Time step (gamma0/(K A0)).
    #[arg(long, default_value_t = CreepParams::default().dt, value_parser = crate::args::positive)]
    pub dt: f64,
    /// The run ends early when |strain| exceeds this.
    #[arg(long, default_value_t = CreepParams::default().strain_max, value_parser = crate::args::positive)]
    pub strain_max: f64,
    /// Method.
    #[arg(long, value_enum, default_value_t = CreepMethod::Time)]
    pub method: CreepMethod,
    /// With --method linear: the exact response of the time-stepping scheme.
    #[arg(long)]
    pub discrete: bool,
    /// Keep the topology fixed (no T1 transitions).
    #[arg(long)]
    pub no_t1: bool,
    /// Also write a JSON summary here (late rate, apparent viscosity, linear limits).
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// One row of the CSV.
#[derive(Serialize)]
struct Row {
    time: f64,
    compliance: f64,
    strain: f64,
    strain_rate: f64,
    held_stress: f64,
    method: &'static str,
    t1_events: usize,
}

/// The JSON summary.
#[derive(Serialize)]
struct Summary {
    stress: f64,
    method: &'static str,
    end: Option<CreepEnd>,
    last_time: f64,
    last_strain: f64,
    late_rate: Option<f64>,
    apparent_viscosity: Option<f64>,
    t1_events: usize,
    linear: Option<Linear>,
}

/// The linear limits.
#[derive(Serialize)]
struct Linear {
    glassy_compliance: f64,
    equilibrium_compliance: f64,
    zero_shear_viscosity: Option<f64>,
}

/// Run `creep`.
pub fn run(a: &CreepArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    let t = a.dissipation.applied(&t)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let p = CreepParams {
        stress: a.stress,
        t_max: a.t_max,
        points: a.points,
        dt: a.dt,
        strain_max: a.strain_max,
        t1: (!a.no_t1).then(T1Params::default),
        ..CreepParams::default()
    };
    p.validate()?;
    if a.discrete && a.method != CreepMethod::Linear {
        anyhow::bail!("--discrete applies to --method linear only");
    }
    let mode = a.mode.into();
    // the linear limits (dense spectrum) for the summary and the linear method
    let linear = if a.method == CreepMethod::Linear || a.summary.is_some() {
        crate::budget().check(&vertexrheo::resources::dense_spectrum(
            2 * t.n_vertices() as u64,
        ))?;
        let s = Spectrum::compute(&t, mode, &SpectrumOptions::default())?;
        match Retardation::of(&s) {
            Ok(r) => Some((s, r)),
            Err(e) if a.method == CreepMethod::Linear => return Err(e.into()),
            // the summary of a measured creep then has no linear limits
            Err(_) => None,
        }
    } else {
        None
    };
    let (rows, end, t1_total) = match (a.method, &linear) {
        (CreepMethod::Time, _) => {
            crate::budget().check(&vertexrheo::resources::tissue(
                t.n_cells() as u64,
                "the creep protocol",
            ))?;
            let r = creep(&t, mode, &p)?;
            check_all_finite("creep", &r.compliance, |i| {
                format!("compliance at t = {:e}", r.time[i])
            })?;
            let rows: Vec<Row> = (0..r.time.len())
                .map(|k| Row {
                    time: r.time[k],
                    compliance: r.compliance[k],
                    strain: r.strain[k],
                    strain_rate: r.strain_rate[k],
                    held_stress: r.held_stress[k],
                    method: "time",
                    t1_events: r
                        .t1_events
                        .iter()
                        .filter(|e| e.changed_topology() && e.time <= r.time[k])
                        .count(),
                })
                .collect();
            let total = r.t1_events.iter().filter(|e| e.changed_topology()).count();
            (rows, Some(r.end), total)
        }
        (CreepMethod::Linear, Some((s, ret))) => {
            let steps = p.sample_steps();
            let times: Vec<f64> = steps.iter().map(|&n| n as f64 * p.dt).collect();
            let (j, rate, name): (Vec<f64>, Vec<f64>, _) = if a.discrete {
                // the step before each sample too, for the strain rate
                let mut all: Vec<usize> = steps.iter().flat_map(|&n| [n - 1, n]).collect();
                all.dedup();
                let e = creep_compliance_discrete(s, p.dt, &all);
                let at = |n: usize| e[all.binary_search(&n).expect("listed")];
                (
                    steps.iter().map(|&n| at(n)).collect(),
                    steps
                        .iter()
                        .map(|&n| (at(n) - at(n - 1)) * p.stress / p.dt)
                        .collect(),
                    "linear-discrete",
                )
            } else {
                (
                    times.iter().map(|&t| ret.compliance(t)).collect(),
                    times.iter().map(|&t| ret.rate(t) * p.stress).collect(),
                    "linear",
                )
            };
            check_all_finite("creep", &j, |i| format!("compliance at t = {:e}", times[i]))?;
            let rows = (0..times.len())
                .map(|k| Row {
                    time: times[k],
                    compliance: j[k],
                    strain: j[k] * p.stress,
                    strain_rate: rate[k],
                    held_stress: p.stress,
                    method: name,
                    t1_events: 0,
                })
                .collect();
            (rows, None, 0)
        }
        (CreepMethod::Linear, None) => unreachable!("computed above for the linear method"),
    };
    let summary = a
        .summary
        .as_ref()
        .map(|_| {
            let last = rows.last().expect("at least one sample");
            let n = rows.len();
            let late_rate = (n >= 2).then(|| {
                (rows[n - 1].strain - rows[n - 2].strain) / (rows[n - 1].time - rows[n - 2].time)
            });
            Summary {
                stress: p.stress,
                method: last.method,
                end,
                last_time: last.time,
                last_strain: last.strain,
                late_rate,
                apparent_viscosity: late_rate
                    .map(|r| p.stress / r)
                    .filter(|v| v.is_finite() && *v > 0.0),
                t1_events: t1_total,
                linear: linear.as_ref().map(|(_, r)| Linear {
                    glassy_compliance: r.compliance(0.0),
                    equilibrium_compliance: r.equilibrium,
                    zero_shear_viscosity: r.viscosity,
                }),
            }
        })
        .map(|s| json(&s))
        .transpose()?;
    emit_csv(a.output.as_deref(), &rows)?;
    if let (Some(path), Some(text)) = (&a.summary, summary) {
        emit(Some(path), &text)?;
    }
    Ok(())
}
