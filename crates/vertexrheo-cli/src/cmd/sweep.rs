//! `vertexrheo sweep tissue.json --mode shear --method linear|time
//! --omega-min W1 --omega-max W2 --points N -o moduli.csv`
//!
//! Frequency sweep of the storage and loss moduli (units `K A0`, frequency
//! `K A0/gamma`, `G'' >= 0`). `linear`: exact linear response from the
//! Hessian (continuous time, or with `--discrete` the exact steady state of
//! the time-stepping scheme); `time`: the paper's oscillatory protocol.
//! The input must be force-free (max force <= 1e-9 K A0^{3/2}).
//!
//! CSV columns: `omega,storage,loss` then diagnostics: `method`
//! (`linear-dense`, `linear-sparse`, `linear-krylov` or `time`), `dt` (time step used; empty
//! for continuous-time linear response), `cycles` (time domain only),
//! `converged` (time domain: two successive 3-cycle blocks agreed within
//! `--tol` and the last one started after the settling time, see
//! `vertexrheo::rheology::time_domain`; always `true` for linear),
//! `last_change` (relative change of `G*` between the last two blocks).
//! `--blocks` writes every block's estimate:
//! `omega,block,storage,loss,rel_change`. `--sample before|after`: when the
//! time-domain protocol samples the stress within a step (before the Euler
//! update as the paper's code, or after it, the default), and which
//! discrete response `--method linear --discrete` gives.

use crate::cmd::check_all_finite;
use crate::cmd::ensemble::{members, GenerateArgs};
use crate::output::{csv_string, emit, emit_csv};
use anyhow::Context;
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::PathBuf;
use vertexrheo::geometry::StrainMode;
use vertexrheo::resources;
use vertexrheo::rheology::{
    log_frequencies, oscillate, require_force_free, require_stable, sweep_linear,
    sweep_linear_discrete, LinearMethod, LinearOptions, RheologyError, SampleOrder, Spectrum,
    SpectrumOptions, StabilityOptions, TimeDomainParams, FORCE_TOLERANCE,
};
use vertexrheo_study::ensemble::mean_sem;

/// Strain mode on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Simple shear; conjugate stress sigma_xy.
    Shear,
    /// Biaxial strain; conjugate stress (sigma_xx + sigma_yy)/2.
    Bulk,
}

impl From<ModeArg> for StrainMode {
    fn from(m: ModeArg) -> Self {
        match m {
            ModeArg::Shear => StrainMode::Shear,
            ModeArg::Bulk => StrainMode::Bulk,
        }
    }
}

/// Evaluation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Exact linear response.
    Linear,
    /// Time-domain oscillatory protocol.
    Time,
}

/// Linear-response path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PathArg {
    /// The fastest by measured cost: Krylov with friction alone (sparse if
    /// it does not converge); with internal dissipation dense for small
    /// systems, sparse for large ones.
    Auto,
    /// Eigendecomposition and modal sums.
    Dense,
    /// Sparse complex LU per frequency.
    Sparse,
    /// One Lanczos recurrence for all frequencies.
    Krylov,
}

impl From<PathArg> for LinearMethod {
    fn from(p: PathArg) -> Self {
        match p {
            PathArg::Auto => LinearMethod::Auto,
            PathArg::Dense => LinearMethod::Dense,
            PathArg::Sparse => LinearMethod::Sparse,
            PathArg::Krylov => LinearMethod::Krylov,
        }
    }
}

/// Sampling order of the time-domain protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SampleArg {
    /// The strained state before the Euler update (the paper's code).
    Before,
    /// The state after the Euler update.
    After,
}

impl From<SampleArg> for SampleOrder {
    fn from(s: SampleArg) -> Self {
        match s {
            SampleArg::Before => SampleOrder::Before,
            SampleArg::After => SampleOrder::After,
        }
    }
}

impl From<SampleOrder> for SampleArg {
    fn from(s: SampleOrder) -> Self {
        match s {
            SampleOrder::Before => SampleArg::Before,
            SampleOrder::After => SampleArg::After,
        }
    }
}

fn default_sample() -> SampleArg {
    TimeDomainParams::default().sample.into()
}

fn default_max_cycles() -> usize {
    TimeDomainParams::default().max_cycles
}

/// Options of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Input tissue file(s) (force-free). With several files (or
    /// `--seeds`), the output is the ensemble mean and standard error of the
    /// mean per frequency.
    pub inputs: Vec<PathBuf>,
    /// Generate the members instead of reading files.
    #[command(flatten)]
    pub generate: GenerateArgs,
    /// Dissipation (each option overrides the tissue's).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Ensembles: average solid and fluid members (by non-trivial zero
    /// modes of the Hessian) separately.
    #[arg(long)]
    pub split_phase: bool,
    /// Ensembles: also write every member's moduli to this CSV.
    #[arg(long)]
    pub members: Option<PathBuf>,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Method.
    #[arg(long, value_enum, default_value_t = MethodArg::Linear)]
    pub method: MethodArg,
    /// Lowest frequency (K A0 / gamma).
    #[arg(long, value_parser = crate::args::positive)]
    pub omega_min: f64,
    /// Highest frequency (K A0 / gamma).
    #[arg(long, value_parser = crate::args::positive)]
    pub omega_max: f64,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 25, value_parser = crate::args::count)]
    pub points: usize,
    /// Strain amplitude e0 of the time-domain protocol.
    #[arg(long, default_value_t = 1e-7, value_parser = crate::args::positive)]
    pub amplitude: f64,
    /// Largest time step (gamma/(K A0)); default the paper's 0.00866, or
    /// 0.000866 above omega = 29.02. Rounded down per frequency so that a
    /// period is a multiple of 25 steps.
    #[arg(long, value_parser = crate::args::positive)]
    pub dt: Option<f64>,
    /// Linear method: the exact steady state of the discrete time-stepping
    /// scheme (with the time-domain protocol's step) instead of continuous time.
    #[arg(long)]
    pub discrete: bool,
    /// Linear-response path.
    #[arg(long, value_enum, default_value_t = PathArg::Auto)]
    pub path: PathArg,
    /// When the stress is sampled within a time step: before the Euler
    /// update (the paper's code) or after it. Time-domain protocol, and
    /// the discrete response of `--method linear --discrete`.
    #[arg(long, value_enum, default_value_t = default_sample())]
    pub sample: SampleArg,
    /// Steady-state tolerance of the time-domain protocol (relative change
    /// of G* between successive 3-cycle blocks; the settling time, after
    /// which the last block must start, bounds the transient to this
    /// relative size).
    #[arg(long, default_value_t = 1e-6, value_parser = crate::args::positive)]
    pub tol: f64,
    /// Largest number of cycles per frequency of the time-domain protocol.
    #[arg(long, default_value_t = default_max_cycles(), value_parser = crate::args::count)]
    pub max_cycles: usize,
    /// Write every block estimate of the time-domain protocol to this CSV.
    #[arg(long)]
    pub blocks: Option<PathBuf>,
    /// Compute the moduli of an unstable state (a negative Hessian
    /// eigenvalue: a saddle point) instead of refusing it.
    #[arg(long)]
    pub allow_unstable: bool,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run a sweep: one tissue, or an ensemble.
pub fn run(a: &SweepArgs) -> anyhow::Result<()> {
    let method = match a.method {
        MethodArg::Linear => a.path.into(),
        // the engine holds a few arrays per vertex, as the Krylov path
        MethodArg::Time => LinearMethod::Krylov,
    };
    let threads = rayon::current_num_threads() as u64;
    let members = members(&a.inputs, &a.generate, |dofs, n| {
        let mut e = resources::linear_sweep(
            method,
            dofs,
            a.dissipation.internal(),
            a.points as u64,
            n,
            threads,
        );
        // the phase of each member from the dense spectrum (`phase_of`), one
        // per thread at a time, up to the dense size
        if dofs <= vertexrheo::rheology::DENSE_MAX_DOFS as u64 {
            let dense = resources::dense_spectrum(dofs).bytes;
            e.bytes = e
                .bytes
                .saturating_add(dense.saturating_mul(n.min(threads).max(1)));
        }
        e
    })?;
    if members.len() == 1 && a.generate.seeds.is_none() {
        let (csv, blocks, _) = sweep_one(&members[0].1, a)?;
        if let (Some(p), Some(b)) = (&a.blocks, blocks) {
            emit(Some(p), &b)?;
        }
        return emit(a.output.as_deref(), &csv);
    }
    if a.blocks.is_some() {
        anyhow::bail!("--blocks applies to a single tissue");
    }
    let mut per_member = Vec::new();
    let mut member_rows = Vec::new();
    for (label, t) in &members {
        let (_, _, (omega, storage, loss)) = sweep_one(t, a).with_context(|| label.clone())?;
        let phase = phase_of(t, a.mode.into())?;
        for i in 0..omega.len() {
            member_rows.push(MemberRow {
                member: label.clone(),
                phase,
                omega: omega[i],
                storage: storage[i],
                loss: loss[i],
            });
        }
        per_member.push((phase, omega, storage, loss));
    }
    let groups: Vec<&str> = if a.split_phase {
        let mut g: Vec<&str> = per_member.iter().map(|m| m.0).collect();
        g.sort_unstable();
        g.dedup();
        g
    } else {
        vec!["all"]
    };
    let mut rows = Vec::new();
    for g in groups {
        let sel: Vec<_> = per_member
            .iter()
            .filter(|m| g == "all" || m.0 == g)
            .collect();
        let st = mean_sem(&sel.iter().map(|m| m.2.as_slice()).collect::<Vec<_>>());
        let lo = mean_sem(&sel.iter().map(|m| m.3.as_slice()).collect::<Vec<_>>());
        let w = &sel[0].1;
        for (name, v) in [
            ("mean storage modulus", &st.mean),
            ("mean loss modulus", &lo.mean),
            ("storage modulus SEM", &st.sem),
            ("loss modulus SEM", &lo.sem),
        ] {
            check_all_finite("sweep", v, |i| format!("{name} at omega = {:e}", w[i]))?;
        }
        for i in 0..sel[0].1.len() {
            rows.push(EnsembleRow {
                omega: sel[0].1[i],
                storage: st.mean[i],
                loss: lo.mean[i],
                storage_sem: st.sem[i],
                loss_sem: lo.sem[i],
                members: sel.len(),
                phase: g,
            });
        }
    }
    if let Some(p) = &a.members {
        emit_csv(Some(p), &member_rows)?;
    }
    emit_csv(a.output.as_deref(), &rows)
}

/// One row of `--members`: a member's moduli at one frequency.
#[derive(serde::Serialize)]
struct MemberRow {
    member: String,
    phase: &'static str,
    omega: f64,
    storage: f64,
    loss: f64,
}

/// One row of an ensemble sweep: the mean moduli and their standard errors
/// across the members of a phase group (`all` without `--split-phase`).
#[derive(serde::Serialize)]
struct EnsembleRow<'a> {
    omega: f64,
    storage: f64,
    loss: f64,
    storage_sem: f64,
    loss_sem: f64,
    members: usize,
    phase: &'a str,
}

/// One row of a single-tissue sweep (`dt`, `cycles`, `last_change` and the
/// dissipative parts empty where the method has none; the dissipative
/// parts are the share of `G*` from the dissipative stress of the internal
/// terms, 0 with substrate friction alone).
#[derive(serde::Serialize)]
struct SweepRow {
    omega: f64,
    storage: f64,
    loss: f64,
    method: &'static str,
    dt: Option<f64>,
    cycles: Option<usize>,
    converged: bool,
    last_change: Option<f64>,
    dissipative_storage: Option<f64>,
    dissipative_loss: Option<f64>,
}

/// One row of `--blocks`: a block's estimate at one frequency.
#[derive(serde::Serialize)]
struct BlockRow {
    omega: f64,
    block: usize,
    storage: f64,
    loss: f64,
    rel_change: Option<f64>,
}

/// `solid`, `fluid` or `unstable` from the Hessian spectrum (`unknown`
/// above the dense size limit).
pub fn phase_of(t: &vertexrheo::tissue::Tissue, mode: StrainMode) -> anyhow::Result<&'static str> {
    if 2 * t.n_vertices() > vertexrheo::rheology::linear::DENSE_MAX_DOFS {
        return Ok("unknown");
    }
    let s = Spectrum::compute(t, mode, &SpectrumOptions::default())?;
    Ok(vertexrheo_study::ensemble::phase_name(s.phase))
}

type Moduli = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The sweep of one tissue: its CSV, the blocks CSV (time method) and the
/// moduli.
fn sweep_one(
    t: &vertexrheo::tissue::Tissue,
    a: &SweepArgs,
) -> anyhow::Result<(String, Option<String>, Moduli)> {
    let t = a.dissipation.applied(t)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let mode: StrainMode = a.mode.into();
    let omegas = log_frequencies(a.omega_min, a.omega_max, a.points)?;
    // unstable states are refused: the linear paths check with their own
    // back end (`LinearOptions::require_stable`), the time domain with the
    // check of the automatic linear path
    let unstable = |e: RheologyError| match e {
        RheologyError::Unstable { .. } => {
            anyhow::anyhow!("sweep: {e}; pass --allow-unstable to compute its moduli anyway")
        }
        e => e.into(),
    };
    if a.method == MethodArg::Time && !a.allow_unstable {
        let sd = vertexrheo::model::second_derivatives(&t, mode);
        require_stable(&sd, LinearMethod::Auto, &StabilityOptions::default()).map_err(unstable)?;
    }
    let mut moduli: Moduli = (Vec::new(), Vec::new(), Vec::new());
    let mut blocks_out = None;
    // dissipative_storage, dissipative_loss: the part of G* from the
    // dissipative stress of the internal terms (time method; 0 with
    // substrate friction alone, which does not enter the tissue stress;
    // empty for the linear method)
    let mut rows = Vec::new();
    match a.method {
        MethodArg::Linear => {
            if a.blocks.is_some() {
                anyhow::bail!("--blocks applies to --method time only");
            }
            let opts = LinearOptions {
                method: a.path.into(),
                dt: None,
                sample: a.sample.into(),
                require_stable: !a.allow_unstable,
                ..LinearOptions::default()
            };
            let sweep = if a.discrete {
                sweep_linear_discrete(&t, mode, &omegas, a.dt, &opts).map_err(unstable)?
            } else {
                if a.dt.is_some() {
                    anyhow::bail!("--dt with --method linear needs --discrete");
                }
                sweep_linear(&t, mode, &omegas, &opts).map_err(unstable)?
            };
            let name = match sweep.method {
                LinearMethod::Sparse => "linear-sparse",
                LinearMethod::Krylov => "linear-krylov",
                _ => "linear-dense",
            };
            for p in &sweep.points {
                moduli.0.push(p.omega);
                moduli.1.push(p.storage);
                moduli.2.push(p.loss);
                let dt = if a.discrete {
                    Some(vertexrheo::rheology::schedule(p.omega, a.dt, 25)?.dt)
                } else {
                    None
                };
                rows.push(SweepRow {
                    omega: p.omega,
                    storage: p.storage,
                    loss: p.loss,
                    method: name,
                    dt,
                    cycles: None,
                    converged: true,
                    last_change: None,
                    dissipative_storage: None,
                    dissipative_loss: None,
                });
            }
        }
        MethodArg::Time => {
            let params = TimeDomainParams {
                amplitude: a.amplitude,
                dt: a.dt,
                sample: a.sample.into(),
                rel_tol: a.tol,
                max_cycles: a.max_cycles,
                ..TimeDomainParams::default()
            };
            let pb = if std::io::stderr().is_terminal() {
                let pb = ProgressBar::new(omegas.len() as u64);
                pb.set_style(
                    ProgressStyle::with_template("{bar:40} {pos}/{len} frequencies {elapsed}")
                        .context("progress bar template")?,
                );
                pb
            } else {
                ProgressBar::hidden()
            };
            let results = omegas
                .par_iter()
                .map(|&w| {
                    let r = oscillate(&t, mode, w, &params);
                    pb.inc(1);
                    r
                })
                .collect::<Result<Vec<_>, _>>()?;
            pb.finish_and_clear();
            let mut blocks = Vec::new();
            for r in &results {
                let at = |q: &str| format!("{q} at omega = {:e}", r.omega);
                crate::cmd::check_finite("sweep", r.storage, || at("storage modulus"))?;
                crate::cmd::check_finite("sweep", r.loss, || at("loss modulus"))?;
                crate::cmd::check_finite("sweep", r.schedule.dt, || at("time step"))?;
                crate::cmd::check_finite("sweep", r.dissipative_storage, || {
                    at("dissipative storage modulus")
                })?;
                crate::cmd::check_finite("sweep", r.dissipative_loss, || {
                    at("dissipative loss modulus")
                })?;
                if let Some(c) = r.last_change {
                    crate::cmd::check_finite("sweep", c, || at("last relative change"))?;
                }
                for b in &r.blocks {
                    crate::cmd::check_finite("sweep", b.storage, || at("block storage modulus"))?;
                    crate::cmd::check_finite("sweep", b.loss, || at("block loss modulus"))?;
                    if let Some(c) = b.rel_change {
                        crate::cmd::check_finite("sweep", c, || at("block relative change"))?;
                    }
                }
                moduli.0.push(r.omega);
                moduli.1.push(r.storage);
                moduli.2.push(r.loss);
                rows.push(SweepRow {
                    omega: r.omega,
                    storage: r.storage,
                    loss: r.loss,
                    method: "time",
                    dt: Some(r.schedule.dt),
                    cycles: Some(r.cycles),
                    converged: r.converged,
                    last_change: r.last_change,
                    dissipative_storage: Some(r.dissipative_storage),
                    dissipative_loss: Some(r.dissipative_loss),
                });
                for b in &r.blocks {
                    blocks.push(BlockRow {
                        omega: r.omega,
                        block: b.block,
                        storage: b.storage,
                        loss: b.loss,
                        rel_change: b.rel_change,
                    });
                }
            }
            let unconverged = results.iter().filter(|r| !r.converged).count();
            if unconverged > 0 {
                eprintln!(
                    "warning: {unconverged} of {} frequencies did not reach the steady state within {} cycles (see the converged column)",
                    results.len(),
                    a.max_cycles
                );
            }
            blocks_out = Some(csv_string(&blocks)?);
        }
    }
    check_all_finite("sweep", &moduli.1, |i| {
        format!("storage modulus at omega = {:e}", moduli.0[i])
    })?;
    check_all_finite("sweep", &moduli.2, |i| {
        format!("loss modulus at omega = {:e}", moduli.0[i])
    })?;
    Ok((csv_string(&rows)?, blocks_out, moduli))
}
