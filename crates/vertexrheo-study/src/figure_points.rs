//! Figure points: the computations a few figures need beyond the moduli
//! and protocol points, done by a run (cached in `figure-points/`, checked,
//! resumed and sharded like every other point), so that a merge only reads
//! stored results and a figure can be redrawn without recomputing.
//!
//! | plot kind       | computed on the plot's picked tissue of each family          |
//! |-----------------|---------------------------------------------------------------|
//! | `stress-signal` | the time-domain protocol for `cycles` cycles, every sample    |
//! | `blocks`        | the protocol to steady state (at most [`BLOCKS_MAX_CYCLES`]), the block estimates, the first [`BLOCKS_SHOWN`] blocks' samples and the exact steady state of the discrete scheme |
//! | `overlay`       | the tissue strained by [`PROBE_STRAIN`] and relaxed at fixed box (no T1s) |
//! | `procedure`     | the RSA seed points and the periodic Voronoi tessellation of the first disordered family |
//! | `slow-modes`    | on **every** tissue of each family: the lowest [`SLOW_MODES_COUNT`] Hessian eigenvalues (shift-invert Lanczos, [`vertexrheo::rheology::lowest_modes`]) and the cumulative count of modes on [`slow_mode_grid`] (dense up to `DENSE_MAX_DOFS`, else the kernel polynomial method with [`slow_modes_kpm`]) |
//!
//! A plot picks, per family, the study tissue nearest its `p0` (then its
//! `seed`; the first in study order on ties). A figure point's definition
//! is the tissue's (with the family's dissipation), the plot's kind and the
//! fields of the plot that decide the computation (mode, `omega`, `cycles`,
//! the time-domain parameters with every default filled in); drawing-only
//! fields (captions, the strain an overlay shows) are not part of it.

use super::definition::{tissue_value, Definition, Stamp};
use super::figures::stem;
use super::points::{tissues, TissueKey};
use super::schema::{PlotKind, PlotSpec, Study, TilingKind, TissueFamily};
use crate::compute::{disordered_options, tissue_record};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::io::Provenance;
use vertexrheo::rheology::{
    kpm_counts, lowest_modes, oscillate_observed, sweep_linear, BlockEstimate, KpmOptions,
    LinearOptions, LowestModesOptions, Sample, TimeDomainParams, DENSE_MAX_DOFS,
};
use vertexrheo::solvers::{relax, RelaxParams};
use vertexrheo::tissue::Tissue;

/// Strain actually applied for an overlay (the figure scales the
/// displacement up to the strain it shows: linear response).
pub const PROBE_STRAIN: f64 = 1e-4;

/// Largest number of cycles a blocks figure simulates.
pub const BLOCKS_MAX_CYCLES: usize = 600;

/// Blocks of the signal a blocks figure shows (and stores).
pub const BLOCKS_SHOWN: usize = 4;

/// Cycles a stress-signal figure simulates by default.
pub const SIGNAL_CYCLES: usize = 6;

/// Lowest eigenvalues a slow-modes figure point computes (at most half the
/// non-trivial modes, the limit of [`lowest_modes`]).
pub const SLOW_MODES_COUNT: usize = 60;

/// The eigenvalues (`K A0`) at which a slow-modes figure point counts the
/// modes below: 57 log-spaced values from `1e-6` to `10` (8 per decade).
pub fn slow_mode_grid() -> Vec<f64> {
    (0..57).map(|i| 10f64.powf(-6.0 + i as f64 / 8.0)).collect()
}

/// The kernel polynomial parameters of a slow-modes figure point (2000
/// moments, 10 random vectors, seed 1).
pub fn slow_modes_kpm() -> KpmOptions {
    KpmOptions {
        moments: 2000,
        vectors: 10,
        ..KpmOptions::default()
    }
}

/// The slow modes of one tissue (a slow-modes figure point).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlowModes {
    /// Cells.
    pub cells: usize,
    /// Degrees of freedom (`2 Nv`).
    pub dofs: usize,
    /// The lowest non-trivial eigenvalues (`K A0`), ascending.
    pub lowest: Vec<f64>,
    /// Their relative residuals (shift-invert Lanczos).
    pub residuals: Vec<f64>,
    /// Where the cumulative count is evaluated (`K A0`).
    pub lambda: Vec<f64>,
    /// Non-trivial modes with eigenvalue `<= lambda`.
    pub count: Vec<f64>,
    /// Standard error of `count` (0 for the dense count).
    pub count_stderr: Vec<f64>,
    /// How `count` was computed: `dense` or `kpm`.
    pub counted_by: String,
    /// Wall time of the computation (s; not part of any result).
    pub seconds: f64,
}

/// One figure point: a plot (by its file stem) and one of its tissues.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureKey {
    /// The tissue.
    pub tissue: TissueKey,
    /// The plot's file stem (`figures/<plot>.svg`).
    pub plot: String,
}

impl FigureKey {
    /// File-name id, e.g. `S2-signal_hex_p3.6000_s1`.
    pub fn id(&self) -> String {
        format!("{}_{}", self.plot, self.tissue.id())
    }
}

/// The time-domain protocol of a stress-signal or blocks figure point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Oscillation {
    /// Strain mode.
    pub mode: StrainMode,
    /// Frequency (`K A0/gamma`).
    pub omega: f64,
    /// Strain amplitude.
    pub amplitude: f64,
    /// Time step used (`gamma/(K A0)`).
    pub dt: f64,
    /// Cycles simulated.
    pub cycles: usize,
    /// Samples per block.
    pub samples_per_block: usize,
    /// Cycles per block.
    pub cycles_per_block: usize,
    /// Whether the block estimates reached steady state.
    pub converged: bool,
    /// The final `G'` and `G''` (`K A0`).
    pub modulus: [f64; 2],
    /// Every block's estimate.
    pub blocks: Vec<BlockEstimate>,
    /// The stored samples (all, or the first [`BLOCKS_SHOWN`] blocks).
    pub samples: Vec<Sample>,
    /// The exact steady state of the discrete scheme (same `dt` and
    /// sampling order), if asked for (blocks figures).
    pub exact: Option<[f64; 2]>,
}

/// What a figure point computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum FigureData {
    /// The time-domain protocol (stress-signal and blocks figures).
    Oscillation(Oscillation),
    /// The tissue strained by `strain` and relaxed at fixed box.
    Probe {
        /// Strain mode.
        mode: StrainMode,
        /// Strain applied.
        strain: f64,
        /// The deformed, relaxed tissue (tissue-file record).
        deformed: Value,
    },
    /// The making of a disordered tiling.
    Procedure {
        /// RSA seed points (fractions of the box side).
        seeds: Vec<[f64; 2]>,
        /// Exclusion distance used (`sqrt(A0)`).
        exclusion_distance: f64,
        /// Box side (`sqrt(A0)`).
        side: f64,
        /// The periodic Voronoi tessellation before relaxation, pre-deformed
        /// as the study builds it (tissue-file record).
        voronoi: Value,
    },
    /// The slow modes of a tissue.
    SlowModes(SlowModes),
}

/// A stored figure point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigurePoint {
    /// Which point.
    pub key: FigureKey,
    /// The data (`None` when the point failed).
    pub data: Option<FigureData>,
    /// Why the point could not be computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// What the point was computed from.
    #[serde(flatten)]
    pub stamp: Stamp,
}

impl FigurePoint {
    /// The record of a point that failed.
    pub fn failed(key: &FigureKey, message: String) -> Self {
        FigurePoint {
            key: key.clone(),
            data: None,
            failure: Some(message),
            stamp: Stamp::default(),
        }
    }
}

/// Whether plots of this kind need figure points.
pub fn computes(kind: PlotKind) -> bool {
    matches!(
        kind,
        PlotKind::StressSignal
            | PlotKind::Blocks
            | PlotKind::Overlay
            | PlotKind::Procedure
            | PlotKind::SlowModes
    )
}

/// The study tissue of `family` nearest the spec's `p0` and `seed` (the
/// first in study order on ties). Chosen before the run, so a tissue whose
/// building fails gives a failed figure point (a note), where a figure of
/// finished points would take the next nearest.
fn pick<'a>(
    spec: &PlotSpec,
    all: &'a [(TissueKey, &TissueFamily)],
    family: &str,
) -> Option<&'a TissueKey> {
    super::figures::nearest(
        spec,
        all.iter()
            .filter(|(k, _)| k.family == family)
            .map(|(k, _)| k),
    )
}

/// Every figure point of the study, in plot order, with the plot spec.
pub fn figure_keys(study: &Study) -> Vec<(FigureKey, &PlotSpec)> {
    let all = tissues(study);
    let mut out = Vec::new();
    for (i, spec) in study.plots.iter().enumerate() {
        if !computes(spec.kind) {
            continue;
        }
        let plot = stem(spec, i + 1);
        let fams = study
            .tissues
            .iter()
            .filter(|f| super::figures::selected(spec, &f.name))
            .filter(|f| spec.kind != PlotKind::Procedure || f.kind == TilingKind::Disordered);
        for fam in fams {
            if spec.kind == PlotKind::SlowModes {
                // every tissue of the family
                for (k, _) in all.iter().filter(|(k, _)| k.family == fam.name) {
                    out.push((
                        FigureKey {
                            tissue: k.clone(),
                            plot: plot.clone(),
                        },
                        spec,
                    ));
                }
                continue;
            }
            if let Some(k) = pick(spec, &all, &fam.name) {
                out.push((
                    FigureKey {
                        tissue: k.clone(),
                        plot: plot.clone(),
                    },
                    spec,
                ));
            }
            if spec.kind == PlotKind::Procedure {
                // the first disordered family only
                break;
            }
        }
    }
    out
}

/// The time-domain parameters of an oscillation plot (`None` for the
/// other kinds).
fn oscillation_params(study: &Study, spec: &PlotSpec) -> Option<TimeDomainParams> {
    let base = TimeDomainParams {
        sample: study.analysis.sample,
        ..TimeDomainParams::default()
    };
    match spec.kind {
        PlotKind::StressSignal => Some(TimeDomainParams {
            max_cycles: spec.cycles.unwrap_or(SIGNAL_CYCLES),
            // never "converged": exactly `cycles` cycles are simulated
            rel_tol: f64::MIN_POSITIVE,
            ..base
        }),
        PlotKind::Blocks => Some(TimeDomainParams {
            max_cycles: BLOCKS_MAX_CYCLES,
            ..base
        }),
        _ => None,
    }
}

/// The definition of a figure point (module docs).
pub fn figure_definition(study: &Study, key: &FigureKey, spec: &PlotSpec) -> Definition {
    let fam = study
        .tissues
        .iter()
        .find(|f| f.name == key.tissue.family)
        .expect("keys are made from the study's families");
    let mut m = tissue_value(&key.tissue, fam);
    let mut figure = serde_json::json!({ "kind": spec.kind });
    match spec.kind {
        PlotKind::StressSignal | PlotKind::Blocks => {
            figure["mode"] = serde_json::json!(mode_of(spec));
            figure["omega"] = serde_json::json!(spec.omega.unwrap_or(1.0));
            figure["time_domain"] = serde_json::to_value(oscillation_params(study, spec))
                .expect("parameters serialise");
        }
        PlotKind::Overlay => {
            figure["mode"] = serde_json::json!(mode_of(spec));
            figure["strain"] = serde_json::json!(PROBE_STRAIN);
            figure["relax"] = serde_json::to_value(RelaxParams::default()).expect("serialises");
        }
        PlotKind::SlowModes => {
            figure["count"] = serde_json::json!(SLOW_MODES_COUNT);
            figure["lanczos"] =
                serde_json::to_value(LowestModesOptions::default()).expect("serialises");
            figure["kpm"] = serde_json::to_value(slow_modes_kpm()).expect("serialises");
            figure["grid"] = serde_json::json!(slow_mode_grid());
            figure["dense_max_dofs"] = serde_json::json!(DENSE_MAX_DOFS);
        }
        _ => {}
    }
    m.insert("figure".into(), figure);
    Definition::new(Value::Object(m))
}

fn mode_of(spec: &PlotSpec) -> StrainMode {
    spec.mode.unwrap_or(StrainMode::Shear)
}

/// Compute a figure point on its tissue `t` (relaxed, with the family's
/// dissipation).
pub fn compute_figure_point(
    study: &Study,
    key: &FigureKey,
    spec: &PlotSpec,
    t: &Tissue,
) -> Result<FigureData, String> {
    let fam = study
        .tissues
        .iter()
        .find(|f| f.name == key.tissue.family)
        .expect("keys are made from the study's families");
    let mode = mode_of(spec);
    match spec.kind {
        PlotKind::StressSignal | PlotKind::Blocks => {
            let params = oscillation_params(study, spec).expect("an oscillation plot");
            let omega = spec.omega.unwrap_or(1.0);
            let per_block = params.samples_per_cycle * params.cycles_per_block;
            let keep = match spec.kind {
                PlotKind::Blocks => BLOCKS_SHOWN * per_block,
                _ => usize::MAX,
            };
            let mut samples = Vec::new();
            let r = oscillate_observed(t, mode, omega, &params, &mut |s| {
                if samples.len() < keep {
                    samples.push(s)
                }
            })
            .map_err(|e| e.to_string())?;
            let exact = if spec.kind == PlotKind::Blocks {
                let opts = LinearOptions {
                    dt: Some(r.schedule.dt),
                    sample: params.sample,
                    ..LinearOptions::default()
                };
                // a failed or non-finite exact response is no exact line
                // (the figure says so), not a failed point
                sweep_linear(t, mode, &[omega], &opts)
                    .ok()
                    .and_then(|s| s.points.first().map(|p| [p.storage, p.loss]))
                    .filter(|e| e.iter().all(|x| x.is_finite()))
            } else {
                None
            };
            let g = r.modulus();
            if !(g.re.is_finite() && g.im.is_finite()) {
                return Err(format!(
                    "the time-domain protocol gave a non-finite modulus at omega = {omega}"
                ));
            }
            Ok(FigureData::Oscillation(Oscillation {
                mode,
                omega,
                amplitude: params.amplitude,
                dt: r.schedule.dt,
                cycles: r.cycles,
                samples_per_block: per_block,
                cycles_per_block: params.cycles_per_block,
                converged: r.converged,
                modulus: [g.re, g.im],
                blocks: r.blocks,
                samples,
                exact,
            }))
        }
        PlotKind::Overlay => {
            let mut d = t.clone();
            d.deform(&mode.gradient(PROBE_STRAIN))
                .map_err(|e| e.to_string())?;
            relax(&RelaxParams::default(), &mut d)
                .map_err(|e| format!("overlay relaxation: {e}"))?;
            Ok(FigureData::Probe {
                mode,
                strain: PROBE_STRAIN,
                deformed: tissue_record(&d, &Provenance::default()),
            })
        }
        PlotKind::Procedure => {
            let opts = disordered_options(&key.tissue, fam);
            let seeds = vertexrheo::tiling::rsa_points(&opts).map_err(|e| e.to_string())?;
            let mut voronoi = vertexrheo::tiling::disordered(&opts).map_err(|e| e.to_string())?;
            // as the study builds it: pre-deformed before relaxation
            if let Some(pd) = key.tissue.predeform.as_deref() {
                let pd = Predeformation::parse(pd)?;
                voronoi.deform(&pd.gradient()).map_err(|e| e.to_string())?;
            }
            Ok(FigureData::Procedure {
                seeds,
                exclusion_distance: opts.exclusion_distance(),
                side: opts.side,
                voronoi: tissue_record(&voronoi, &Provenance::default()),
            })
        }
        PlotKind::SlowModes => slow_modes(t).map(FigureData::SlowModes),
        other => Err(format!("plot kind {other:?} computes no figure point")),
    }
}

/// The slow modes of `t` (module docs): the Hessian's lowest eigenvalues
/// and the cumulative count of its modes.
fn slow_modes(t: &Tissue) -> Result<SlowModes, String> {
    let start = std::time::Instant::now();
    let h = vertexrheo::model::hessian(t);
    // at most half the non-trivial modes (rheology::lowest_modes)
    let count = SLOW_MODES_COUNT.min((h.n.saturating_sub(2) / 2).max(1));
    let low = lowest_modes(
        &h,
        &LowestModesOptions {
            count,
            ..LowestModesOptions::default()
        },
    )
    .map_err(|e| format!("lowest modes: {e}"))?;
    let lambda = slow_mode_grid();
    let (count, count_stderr, counted_by) = if h.n <= DENSE_MAX_DOFS {
        let mut ev = h
            .to_dense()
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .map_err(|e| format!("dense eigenvalues: {e:?}"))?;
        ev.sort_by(f64::total_cmp);
        // the two translations are the two eigenvalues nearest zero
        let mut by_mag: Vec<usize> = (0..ev.len()).collect();
        by_mag.sort_by(|&a, &b| ev[a].abs().total_cmp(&ev[b].abs()));
        let skip = [by_mag[0], by_mag[1]];
        let counts: Vec<f64> = lambda
            .iter()
            .map(|&l| {
                ev.iter()
                    .enumerate()
                    .filter(|(i, &x)| !skip.contains(i) && x <= l)
                    .count() as f64
            })
            .collect();
        (counts, vec![0.0; lambda.len()], "dense".to_string())
    } else {
        let k = kpm_counts(&h, &lambda, &slow_modes_kpm()).map_err(|e| format!("KPM: {e}"))?;
        (k.count, k.stderr, "kpm".to_string())
    };
    Ok(SlowModes {
        cells: t.n_cells(),
        dofs: h.n,
        lowest: low.eigenvalues,
        residuals: low.residuals,
        lambda,
        count,
        count_stderr,
        counted_by,
        seconds: start.elapsed().as_secs_f64(),
    })
}
