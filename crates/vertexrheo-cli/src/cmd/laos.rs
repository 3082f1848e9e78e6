//! `vertexrheo laos tissue.json --omega W --amplitudes A1..A2 --points N
//! [--mode shear|bulk] [--lissajous A,B,C --lissajous-output l.csv]
//! [--summary s.json] -o laos.csv`
//!
//! Large-amplitude oscillatory shear (`vertexrheo::rheology::laos`): the
//! time-domain oscillatory protocol at `N` log-spaced amplitudes, each run
//! from the input state to the steady state (T1s allowed unless `--no-t1`).
//! CSV, one row per amplitude: `amplitude,storage1,loss1,i3_i1,i5_i1,
//! e3_e1,v3_v1,t1_per_cycle,cycles,converged,linear_storage,linear_loss,
//! storage3,loss3,storage5,loss5,e1,e3,e5,v1,v3,v5,t1_total,last_change,
//! linear_storage_continuous,linear_loss_continuous`: first-harmonic moduli
//! `G'_1, G''_1` and harmonics 3, 5 in `K A0` (`sigma = e0 sum_n [G'_n
//! sin(n w t) + G''_n cos(n w t)]`), intensity ratios `I_n/I_1`, Chebyshev
//! coefficients `e_n` (`K A0`) and `v_n` (`gamma0`) of Ewoldt, Hosoi and
//! McKinley, T1s per cycle of the analysed block, and the linear reference
//! (the exact discrete response of the same time step, and the continuous
//! `G*`). `--lissajous A,B,C --lissajous-output l.csv`: the last cycle of
//! the swept amplitude nearest (in `ln e0`) to each one asked, CSV
//! `amplitude,time,strain,strain_rate,stress` (`--lissajous-output` alone:
//! every amplitude). `--summary s.json`: the onset amplitude at which
//! `storage1` departs by `--onset-threshold` (1%) from the linear `G'_dt`,
//! and the linear moduli. The input must be force-free.

use crate::cmd::sweep::{ModeArg, SampleArg};
use crate::output::{emit, emit_csv, json};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{
    laos, onset_amplitude, require_force_free, LaosParams, LaosResult, LaosRow, LinearMethod,
    FORCE_TOLERANCE,
};
use vertexrheo::t1::T1Params;

/// Options of `laos` (defaults from `LaosParams`).
#[derive(Debug, Args)]
pub struct LaosArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Dissipation (each option overrides the tissue's).
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Strain mode.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Frequency (K A0 / gamma0).
    #[arg(long, default_value_t = LaosParams::default().omega, value_parser = crate::args::positive)]
    pub omega: f64,
    /// Strain amplitudes A1..A2 (log-spaced, 0 < A1 <= A2 < 1), or one
    /// amplitude A; default 0.01..0.5.
    #[arg(long, value_parser = crate::args::positive_range)]
    pub amplitudes: Option<crate::args::NumberRange>,
    /// Number of amplitudes (1 for a single amplitude).
    #[arg(long, default_value_t = LaosParams::default().points, value_parser = crate::args::count)]
    pub points: usize,
    /// Stress samples per cycle (>= 11).
    #[arg(long, default_value_t = LaosParams::default().samples_per_cycle, value_parser = crate::args::count)]
    pub samples_per_cycle: usize,
    /// Cycles per Fourier block (and of the analysed signal).
    #[arg(long, default_value_t = LaosParams::default().cycles_per_block, value_parser = crate::args::count)]
    pub cycles_per_block: usize,
    /// Steady-state tolerance: relative change of G*_1 between successive
    /// blocks (and the transient left after the settling time).
    #[arg(long, default_value_t = LaosParams::default().rel_tol, value_parser = crate::args::positive)]
    pub tol: f64,
    /// Largest number of cycles per amplitude.
    #[arg(long, default_value_t = LaosParams::default().max_cycles, value_parser = crate::args::count)]
    pub max_cycles: usize,
    /// Largest time step (gamma0/(K A0)); default the paper's.
    #[arg(long, value_parser = crate::args::positive)]
    pub dt: Option<f64>,
    /// When the stress is sampled within a time step.
    #[arg(long, value_enum, default_value_t = LaosParams::default().sample.into())]
    pub sample: SampleArg,
    /// Keep the topology fixed (no T1 transitions).
    #[arg(long)]
    pub no_t1: bool,
    /// Amplitudes whose last cycle goes to --lissajous-output (the nearest
    /// swept amplitude to each).
    #[arg(long, value_delimiter = ',', value_parser = crate::args::positive)]
    pub lissajous: Vec<f64>,
    /// CSV of the last cycles: amplitude,time,strain,strain_rate,stress.
    #[arg(long)]
    pub lissajous_output: Option<PathBuf>,
    /// JSON summary: onset amplitude and linear moduli.
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Relative departure of storage1 from the linear G' that defines the
    /// onset amplitude of the summary.
    #[arg(long, default_value_t = 0.01, value_parser = crate::args::positive)]
    pub onset_threshold: f64,
    /// Output CSV (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Run `laos`.
pub fn run(a: &LaosArgs) -> anyhow::Result<()> {
    if !a.lissajous.is_empty() && a.lissajous_output.is_none() {
        anyhow::bail!("--lissajous needs --lissajous-output FILE.csv");
    }
    let (t, _) = read_tissue(&a.input)?;
    let t = a.dissipation.applied(&t)?;
    let d = LaosParams::default();
    let range = a.amplitudes.unwrap_or(crate::args::NumberRange {
        lo: d.amplitude_min,
        hi: d.amplitude_max,
    });
    let p = LaosParams {
        omega: a.omega,
        amplitude_min: range.lo,
        amplitude_max: range.hi,
        points: a.points,
        samples_per_cycle: a.samples_per_cycle,
        cycles_per_block: a.cycles_per_block,
        rel_tol: a.tol,
        settle_time: None,
        max_cycles: a.max_cycles,
        dt: a.dt,
        sample: a.sample.into(),
        t1: (!a.no_t1).then(T1Params::default),
    };
    p.validate()?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let dofs = 2 * t.n_vertices() as u64;
    crate::budget().check(
        &vertexrheo::resources::tissue(t.n_cells() as u64, "the LAOS protocol").max(
            vertexrheo::resources::linear_sweep(
                LinearMethod::Auto,
                dofs,
                a.dissipation.internal() || !t.dissipation.is_substrate_only(),
                1,
                1,
                1,
            ),
        ),
    )?;
    let r = laos(&t, a.mode.into(), &p, &|| false, None)?;
    let rows: Vec<Row> = r.rows.iter().map(|x| Row::of(x, &r)).collect();
    for row in &rows {
        row.check()?;
    }
    if let Some(path) = &a.lissajous_output {
        emit_csv(Some(path), &lissajous_rows(&r.rows, &a.lissajous))?;
    }
    if let Some(path) = &a.summary {
        emit(Some(path), &json(&Summary::of(&r, a.onset_threshold))?)?;
    }
    emit_csv(a.output.as_deref(), &rows)
}

/// One row of the main CSV.
#[derive(Serialize)]
struct Row {
    amplitude: f64,
    storage1: f64,
    loss1: f64,
    i3_i1: f64,
    i5_i1: f64,
    e3_e1: f64,
    v3_v1: f64,
    t1_per_cycle: f64,
    cycles: usize,
    converged: bool,
    linear_storage: f64,
    linear_loss: f64,
    storage3: f64,
    loss3: f64,
    storage5: f64,
    loss5: f64,
    e1: f64,
    e3: f64,
    e5: f64,
    v1: f64,
    v3: f64,
    v5: f64,
    t1_total: usize,
    last_change: Option<f64>,
    linear_storage_continuous: f64,
    linear_loss_continuous: f64,
}

impl Row {
    fn of(x: &LaosRow, r: &LaosResult) -> Self {
        let h = &x.harmonics;
        Row {
            amplitude: x.amplitude,
            storage1: x.storage1(),
            loss1: x.loss1(),
            i3_i1: x.i3_i1,
            i5_i1: x.i5_i1,
            e3_e1: x.e3_e1(),
            v3_v1: x.v3_v1(),
            t1_per_cycle: x.t1_per_cycle,
            cycles: x.cycles,
            converged: x.converged,
            linear_storage: r.linear_discrete[0],
            linear_loss: r.linear_discrete[1],
            storage3: h[1].storage,
            loss3: h[1].loss,
            storage5: h[2].storage,
            loss5: h[2].loss,
            e1: x.elastic[0],
            e3: x.elastic[1],
            e5: x.elastic[2],
            v1: x.viscous[0],
            v3: x.viscous[1],
            v5: x.viscous[2],
            t1_total: x.t1_total,
            last_change: x.last_change,
            linear_storage_continuous: r.linear_continuous[0],
            linear_loss_continuous: r.linear_continuous[1],
        }
    }

    /// No non-finite number is written.
    fn check(&self) -> anyhow::Result<()> {
        for (name, v) in [
            ("storage1", self.storage1),
            ("loss1", self.loss1),
            ("i3_i1", self.i3_i1),
            ("i5_i1", self.i5_i1),
            ("e3_e1", self.e3_e1),
            ("v3_v1", self.v3_v1),
            ("storage3", self.storage3),
            ("loss3", self.loss3),
            ("storage5", self.storage5),
            ("loss5", self.loss5),
            ("linear_storage", self.linear_storage),
            ("linear_loss", self.linear_loss),
            ("linear_storage_continuous", self.linear_storage_continuous),
            ("linear_loss_continuous", self.linear_loss_continuous),
        ] {
            crate::cmd::check_finite("laos", v, || {
                format!("{name} at amplitude {:e}", self.amplitude)
            })?;
        }
        Ok(())
    }
}

/// One sample of the Lissajous CSV.
#[derive(Serialize)]
struct LissajousRow {
    amplitude: f64,
    time: f64,
    strain: f64,
    strain_rate: f64,
    stress: f64,
}

/// The last cycles of the swept amplitudes nearest (in `ln e0`) to those
/// asked (each swept amplitude once, ascending); every amplitude when none
/// is asked.
fn lissajous_rows(rows: &[LaosRow], asked: &[f64]) -> Vec<LissajousRow> {
    let mut chosen: Vec<usize> = if asked.is_empty() {
        (0..rows.len()).collect()
    } else {
        asked
            .iter()
            .filter_map(|&a| {
                (0..rows.len()).min_by(|&i, &j| {
                    let d = |k: usize| (rows[k].amplitude.ln() - a.ln()).abs();
                    d(i).total_cmp(&d(j))
                })
            })
            .collect()
    };
    chosen.sort_unstable();
    chosen.dedup();
    chosen
        .into_iter()
        .flat_map(|k| {
            let row = &rows[k];
            row.last_cycle.iter().map(|s| LissajousRow {
                amplitude: row.amplitude,
                time: s.time,
                strain: s.strain,
                strain_rate: s.strain_rate,
                stress: s.stress,
            })
        })
        .collect()
}

/// The JSON summary.
#[derive(Serialize)]
struct Summary {
    mode: vertexrheo::geometry::StrainMode,
    omega: f64,
    dt: f64,
    steps_per_cycle: usize,
    samples_per_cycle: usize,
    /// Exact discrete linear G', G'' (K A0).
    linear_storage: f64,
    linear_loss: f64,
    /// Continuous linear G', G'' (K A0).
    linear_storage_continuous: f64,
    linear_loss_continuous: f64,
    linear_method: LinearMethod,
    onset_threshold: f64,
    /// `None` (null) when storage1 never departs by the threshold, or
    /// already departs at the smallest amplitude.
    onset_amplitude: Option<f64>,
    /// Relative departure of storage1 from the linear G' at the smallest
    /// and the largest amplitude.
    departure_at_smallest: f64,
    departure_at_largest: f64,
    amplitudes: usize,
    all_converged: bool,
}

impl Summary {
    fn of(r: &LaosResult, threshold: f64) -> Self {
        let g = r.linear_discrete[0];
        let dep = |x: Option<&LaosRow>| x.map_or(0.0, |x| (x.storage1() / g - 1.0).abs());
        Summary {
            mode: r.mode,
            omega: r.omega,
            dt: r.schedule.dt,
            steps_per_cycle: r.schedule.steps_per_cycle,
            samples_per_cycle: r.schedule.steps_per_cycle / r.schedule.steps_per_sample,
            linear_storage: g,
            linear_loss: r.linear_discrete[1],
            linear_storage_continuous: r.linear_continuous[0],
            linear_loss_continuous: r.linear_continuous[1],
            linear_method: r.linear_method,
            onset_threshold: threshold,
            onset_amplitude: onset_amplitude(&r.rows, g, threshold),
            departure_at_smallest: dep(r.rows.first()),
            departure_at_largest: dep(r.rows.last()),
            amplitudes: r.rows.len(),
            all_converged: r.rows.iter().all(|x| x.converged),
        }
    }
}
