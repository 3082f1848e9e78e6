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
//! (`linear-dense`, `linear-sparse` or `time`), `dt` (time step used; empty
//! for continuous-time linear response), `cycles` (time domain only),
//! `converged` (time domain: two successive 3-cycle blocks agreed within
//! `--tol`; always `true` for linear), `last_change` (relative change of
//! `G*` between the last two blocks). `--blocks` writes every block's
//! estimate: `omega,block,storage,loss,rel_change`.

use crate::output::emit;
use anyhow::Context;
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use vertexrheo::geometry::StrainMode;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{
    log_frequencies, oscillate, require_force_free, sweep_linear, sweep_linear_discrete,
    LinearMethod, LinearOptions, TimeDomainParams, FORCE_TOLERANCE,
};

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
    /// Dense for small systems, Krylov for large ones (sparse if Krylov
    /// does not converge).
    Auto,
    /// Eigendecomposition and modal sums.
    Dense,
    /// Sparse complex LU per frequency.
    Sparse,
    /// One Lanczos recurrence for all frequencies.
    Krylov,
}

/// Options of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Method.
    #[arg(long, value_enum, default_value_t = MethodArg::Linear)]
    pub method: MethodArg,
    /// Lowest frequency (K A0 / gamma).
    #[arg(long)]
    pub omega_min: f64,
    /// Highest frequency (K A0 / gamma).
    #[arg(long)]
    pub omega_max: f64,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 25)]
    pub points: usize,
    /// Strain amplitude e0 of the time-domain protocol.
    #[arg(long, default_value_t = 1e-7)]
    pub amplitude: f64,
    /// Largest time step (gamma/(K A0)); default the paper's 0.00866, or
    /// 0.000866 above omega = 29.02. Rounded down per frequency so that a
    /// period is a multiple of 25 steps.
    #[arg(long)]
    pub dt: Option<f64>,
    /// Linear method: the exact steady state of the discrete time-stepping
    /// scheme (with the time-domain protocol's step) instead of continuous time.
    #[arg(long)]
    pub discrete: bool,
    /// Linear-response path.
    #[arg(long, value_enum, default_value_t = PathArg::Auto)]
    pub path: PathArg,
    /// Steady-state tolerance of the time-domain protocol (relative change
    /// of G* between successive 3-cycle blocks).
    #[arg(long, default_value_t = 1e-6)]
    pub tol: f64,
    /// Largest number of cycles per frequency of the time-domain protocol.
    #[arg(long, default_value_t = 3000)]
    pub max_cycles: usize,
    /// Write every block estimate of the time-domain protocol to this CSV.
    #[arg(long)]
    pub blocks: Option<PathBuf>,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:e}")).unwrap_or_default()
}

/// Run a sweep.
pub fn run(a: &SweepArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let mode: StrainMode = a.mode.into();
    let omegas = log_frequencies(a.omega_min, a.omega_max, a.points)?;
    let mut csv = String::from("omega,storage,loss,method,dt,cycles,converged,last_change\n");
    match a.method {
        MethodArg::Linear => {
            if a.blocks.is_some() {
                anyhow::bail!("--blocks applies to --method time only");
            }
            let opts = LinearOptions {
                method: match a.path {
                    PathArg::Auto => LinearMethod::Auto,
                    PathArg::Dense => LinearMethod::Dense,
                    PathArg::Sparse => LinearMethod::Sparse,
                    PathArg::Krylov => LinearMethod::Krylov,
                },
                dt: None,
                ..LinearOptions::default()
            };
            let sweep = if a.discrete {
                sweep_linear_discrete(&t, mode, &omegas, a.dt, &opts)?
            } else {
                if a.dt.is_some() {
                    anyhow::bail!("--dt with --method linear needs --discrete");
                }
                sweep_linear(&t, mode, &omegas, &opts)?
            };
            let name = match sweep.method {
                LinearMethod::Sparse => "linear-sparse",
                LinearMethod::Krylov => "linear-krylov",
                _ => "linear-dense",
            };
            for p in &sweep.points {
                let dt = if a.discrete {
                    Some(vertexrheo::rheology::schedule(p.omega, a.dt, 25)?.dt)
                } else {
                    None
                };
                writeln!(
                    csv,
                    "{:e},{:e},{:e},{name},{},,true,",
                    p.omega,
                    p.storage,
                    p.loss,
                    opt(dt)
                )?;
            }
        }
        MethodArg::Time => {
            let params = TimeDomainParams {
                amplitude: a.amplitude,
                dt: a.dt,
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
            let mut blocks = String::from("omega,block,storage,loss,rel_change\n");
            for r in &results {
                writeln!(
                    csv,
                    "{:e},{:e},{:e},time,{:e},{},{},{}",
                    r.omega,
                    r.storage,
                    r.loss,
                    r.schedule.dt,
                    r.cycles,
                    r.converged,
                    opt(r.last_change)
                )?;
                for b in &r.blocks {
                    writeln!(
                        blocks,
                        "{:e},{},{:e},{:e},{}",
                        r.omega,
                        b.block,
                        b.storage,
                        b.loss,
                        opt(b.rel_change)
                    )?;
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
            if let Some(p) = &a.blocks {
                emit(Some(p), &blocks)?;
            }
        }
    }
    emit(a.output.as_deref(), &csv)
}
