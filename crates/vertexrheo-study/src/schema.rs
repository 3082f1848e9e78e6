//! The study file (TOML): what to compute, and which figures to draw.
//!
//! ```toml
//! name = "quickstart"                  # results go to results/<name>/
//! description = "hexagonal solid and fluid"
//!
//! [frequencies]                        # log-spaced, K A0/gamma
//! min = 1e-5
//! max = 1e3
//! points = 40
//!
//! [[tissues]]                          # a family of tissues
//! name = "hex"
//! kind = "hex"                         # "hex" or "disordered"
//! nx = 15                              # hex: cells per row
//! p0 = [3.6, 3.8]
//! perturb = 1.5e-4                     # hex: Gaussian vertex perturbation (sqrt(A0))
//! seeds = [1, 2, 3]                    # perturbation / disordered seeds
//! predeform = ["uniaxial:0.95"]        # optional list of pre-deformations
//! stress_free = false                  # hex: rescale by alpha
//! relax = true                         # FIRE (with T1s for disordered) before probing
//! # gamma = 0.2887                     # perimeter modulus (K A0)
//! # line_tension = 0.0                 # junction line tension Lambda (K A0^{3/2})
//! # disordered: cells = 200, box = 15.0, exclusion = 0.53
//!
//! [analysis]
//! modes = ["shear", "bulk"]
//! method = "linear"                    # or "time" (the paper's protocol)
//!
//! [[plots]]
//! kind = "moduli"                      # see PlotKind
//! tissues = ["hex"]
//! mode = "shear"
//! ```
//! Unknown keys and bad values are rejected with line and column.

use serde::{Deserialize, Serialize};
use vertexrheo::fit::{FitChoice, Model, ModelSpec};
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::rheology::SampleOrder;

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Name; results are written to `results/<name>/`.
    pub name: String,
    /// Free text shown in the report.
    #[serde(default)]
    pub description: String,
    /// Frequency grid.
    #[serde(default)]
    pub frequencies: FrequencyGrid,
    /// Other study files to run, in order, each into its own
    /// `results/<its name>/` (paths relative to this file). A study with
    /// `include` is a collection: it has no tissues or plots of its own and
    /// its report indexes the included ones.
    #[serde(default)]
    pub include: Vec<String>,
    /// Tissue families.
    #[serde(default)]
    pub tissues: Vec<TissueFamily>,
    /// What to compute on each tissue.
    #[serde(default)]
    pub analysis: Analysis,
    /// Protocol points (`study::protocols`): nonlinear protocols run on
    /// the tissues.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub protocols: Vec<super::protocols::ProtocolSpec>,
    /// Figures.
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// Log-spaced angular frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrequencyGrid {
    /// Lowest frequency (`K A0/gamma`, default 1e-5).
    #[serde(deserialize_with = "positive")]
    pub min: f64,
    /// Highest frequency (default 1e3).
    #[serde(deserialize_with = "positive")]
    pub max: f64,
    /// Number of points (default 40, at least 1).
    #[serde(deserialize_with = "at_least_one")]
    pub points: usize,
}

impl Default for FrequencyGrid {
    fn default() -> Self {
        FrequencyGrid {
            min: 1e-5,
            max: 1e3,
            points: 40,
        }
    }
}

/// Kind of tiling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TilingKind {
    /// Regular hexagonal tiling.
    Hex,
    /// Random sequential addition + periodic Voronoi.
    Disordered,
}

fn default_seeds() -> Vec<u64> {
    vec![0]
}

/// Deserialize a list of finite, strictly positive numbers (so a bad value
/// is reported by the TOML parser with its line and column).
fn positive_list<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(serde::de::Error::custom(format!(
            "{} must be finite and > 0",
            vertexrheo::model::short_number(*x)
        )));
    }
    Ok(v)
}

/// Deserialize a finite, strictly positive number.
fn positive<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let x = f64::deserialize(d)?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(serde::de::Error::custom(format!(
            "{} must be finite and > 0",
            vertexrheo::model::short_number(x)
        )))
    }
}

/// Deserialize an optional finite, strictly positive number.
fn positive_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let v: Option<f64> = Option::deserialize(d)?;
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(serde::de::Error::custom(format!(
            "{} must be finite and > 0",
            vertexrheo::model::short_number(x)
        ))),
        _ => Ok(v),
    }
}

/// Deserialize an optional viscosity (finite, `>= 0`).
fn viscosity_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let v: Option<f64> = Option::deserialize(d)?;
    match v {
        Some(x) if !(x.is_finite() && x >= 0.0) => Err(serde::de::Error::custom(format!(
            "{} must be finite and >= 0",
            vertexrheo::model::short_number(x)
        ))),
        _ => Ok(v),
    }
}

/// Deserialize an optional line tension (finite, `|x| <= 1e6`).
fn line_tension_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let v: Option<f64> = Option::deserialize(d)?;
    match v {
        Some(x)
            if !x.is_finite() || x.abs() > vertexrheo::model::param_ranges::MAX_LINE_TENSION =>
        {
            Err(serde::de::Error::custom(format!(
                "line_tension = {} must be finite and in [-1e6, 1e6]",
                vertexrheo::model::short_number(x)
            )))
        }
        _ => Ok(v),
    }
}

/// Deserialize a count of at least one.
fn at_least_one<'de, D: serde::Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    let n = usize::deserialize(d)?;
    if n == 0 {
        return Err(serde::de::Error::custom("0 must be >= 1"));
    }
    Ok(n)
}

/// Deserialize an optional whole number of at least `min`.
fn min_opt<'de, D: serde::Deserializer<'de>>(
    d: D,
    min: usize,
    what: &str,
) -> Result<Option<usize>, D::Error> {
    let v: Option<usize> = Option::deserialize(d)?;
    match v {
        Some(n) if n < min => Err(serde::de::Error::custom(format!(
            "{n} is too small: {what} must be >= {min}"
        ))),
        _ => Ok(v),
    }
}

/// Hex cells per row: a periodic hexagonal tiling needs at least 2.
fn nx_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
    min_opt(d, 2, "nx")
}

/// Disordered cells: a periodic Voronoi tiling needs at least 3.
fn cells_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
    min_opt(d, 3, "cells")
}

/// Deserialize an optional finite number `>= 0`.
fn non_negative_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let v: Option<f64> = Option::deserialize(d)?;
    match v {
        Some(x) if !(x.is_finite() && x >= 0.0) => Err(serde::de::Error::custom(format!(
            "{} must be finite and >= 0",
            vertexrheo::model::short_number(x)
        ))),
        _ => Ok(v),
    }
}

/// Deserialize an optional finite number in `[lo, hi]`.
fn range_opt<'de, D: serde::Deserializer<'de>>(
    d: D,
    lo: f64,
    hi: f64,
    open_lo: bool,
) -> Result<Option<f64>, D::Error> {
    let v: Option<f64> = Option::deserialize(d)?;
    match v {
        Some(x) if !(x.is_finite() && x <= hi && (x > lo || (!open_lo && x == lo))) => {
            let left = if open_lo { '(' } else { '[' };
            Err(serde::de::Error::custom(format!(
                "{} must be finite and in {left}{lo}, {hi}]",
                vertexrheo::model::short_number(x)
            )))
        }
        _ => Ok(v),
    }
}

/// A T1 threshold: in (0, 1] `sqrt(A0)`.
fn t1_threshold_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    range_opt(d, 0.0, 1.0, true)
}

/// A new-junction length factor: in (1, 100].
fn t1_factor_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    range_opt(d, 1.0, 100.0, true)
}

/// The overlay's exaggerated strain: in (0, 2].
fn overlay_strain_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    range_opt(d, 0.0, 2.0, true)
}

/// A protocol figure's frequency: in [1e-4, 1e4] (a cycle of at most
/// about 7e6 time steps of the protocol).
fn signal_omega_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    range_opt(d, 1e-4, 1e4, false)
}

/// An interval `[from, to]` of finite numbers with `from < to`.
fn interval_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    let v: Option<[f64; 2]> = Option::deserialize(d)?;
    match v {
        Some([a, b]) if !(a.is_finite() && b.is_finite() && a < b) => {
            Err(serde::de::Error::custom(format!(
                "inset = [{a}, {b}]: expected [from, to] with finite from < to"
            )))
        }
        _ => Ok(v),
    }
}

/// Deserialize an optional number of cycles (at least two blocks of 3).
fn cycles_opt<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
    let v: Option<usize> = Option::deserialize(d)?;
    match v {
        Some(c) if c < 6 => Err(serde::de::Error::custom(format!(
            "cycles = {c}: cycles must be >= 6 (two blocks of 3 cycles)"
        ))),
        _ => Ok(v),
    }
}

/// Deserialize fit model names, checking each one.
fn model_list<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<String>, D::Error> {
    let v: Vec<String> = Vec::deserialize(d)?;
    for m in &v {
        m.parse::<vertexrheo::fit::ModelSpec>()
            .map_err(|e| serde::de::Error::custom(format!("unknown model '{m}': {e}")))?;
    }
    Ok(v)
}

/// Deserialize pre-deformation labels, checking each one.
fn predeform_list<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<String>, D::Error> {
    let v: Vec<String> = Vec::deserialize(d)?;
    for s in &v {
        Predeformation::parse(s).map_err(serde::de::Error::custom)?;
    }
    Ok(v)
}

/// A family of tissues: the product of its `p0`, `seeds` and `predeform`
/// lists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TissueFamily {
    /// Label used in file names, plots and the report (letters, digits, `-`, `_`).
    pub name: String,
    /// Tiling kind.
    pub kind: TilingKind,
    /// Target shape indices.
    #[serde(deserialize_with = "positive_list")]
    pub p0: Vec<f64>,
    /// Seeds (hex perturbation or disordered seed points).
    #[serde(default = "default_seeds")]
    pub seeds: Vec<u64>,
    /// Pre-deformations (`uniaxial:A`, `biaxial:A`, `pure-shear:A`); none if empty.
    #[serde(default, deserialize_with = "predeform_list")]
    pub predeform: Vec<String>,
    /// Hex: cells per row (default 15, at least 2).
    #[serde(default, deserialize_with = "nx_opt")]
    pub nx: Option<usize>,
    /// Hex: standard deviation of the vertex perturbation (default 0).
    #[serde(default, deserialize_with = "non_negative_opt")]
    pub perturb: Option<f64>,
    /// Hex: rescale to zero residual pressure (default false).
    #[serde(default)]
    pub stress_free: bool,
    /// Disordered: number of cells (default 200, at least 3).
    #[serde(default, deserialize_with = "cells_opt")]
    pub cells: Option<usize>,
    /// Disordered: box side in input units (default 15).
    #[serde(default, rename = "box", deserialize_with = "positive_opt")]
    pub side: Option<f64>,
    /// Disordered: RSA exclusion distance (default 0.5 L/sqrt(N)).
    #[serde(default, deserialize_with = "non_negative_opt")]
    pub exclusion: Option<f64>,
    /// Relax with FIRE before probing (default: true for disordered and
    /// perturbed tilings, false for exact hexagonal ones).
    #[serde(default)]
    pub relax: Option<bool>,
    /// Perimeter modulus `Gamma` (default 1/(2 sqrt 3)).
    #[serde(default, deserialize_with = "positive_opt")]
    pub gamma: Option<f64>,
    /// Relaxation: T1 transitions on or off (default the tiling's rule:
    /// on for disordered tilings, off for hexagonal ones; see
    /// `solvers::relax`). Unset keys of this and the two T1 fields below
    /// are left out of result definitions, so studies written before they
    /// existed keep their results.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t1: Option<bool>,
    /// Relaxation: a junction shorter than this flips (`sqrt(A0)`, in
    /// (0, 1], default 0.01).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "t1_threshold_opt"
    )]
    pub t1_threshold: Option<f64>,
    /// Relaxation: length of a new junction in units of `t1_threshold` (in
    /// (1, 100], default 3).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "t1_factor_opt"
    )]
    pub t1_new_length_factor: Option<f64>,
    /// Relaxation: the T1 rule, `"flip"` (default) or `"two-stage"` (the
    /// paper's code's: a four-fold vertex, split later by a force test).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t1_rule: Option<vertexrheo::t1::T1Rule>,
    /// Junction line tension `Lambda` in `K A0^{3/2}` (default 0; may be
    /// negative, `|Lambda| <= 1e6`). Left out of the tissue definition when
    /// unset, so studies without it keep their digests.
    #[serde(
        default,
        deserialize_with = "line_tension_opt",
        skip_serializing_if = "Option::is_none"
    )]
    pub line_tension: Option<f64>,
    /// Dissipation of the points (`model::dissipation`): substrate
    /// friction `gamma` (default 1, `> 0`). The dissipation fields are part
    /// of the points' definitions, not of the tissues' (they do not change
    /// the minimum), and left out when unset.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "positive_opt"
    )]
    pub friction: Option<f64>,
    /// Junction viscosity `gJ` (default 0, `>= 0`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "viscosity_opt"
    )]
    pub junction_viscosity: Option<f64>,
    /// Perimeter viscosity `gP` (default 0, `>= 0`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "viscosity_opt"
    )]
    pub perimeter_viscosity: Option<f64>,
    /// Area viscosity `gA` (default 0, `>= 0`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "viscosity_opt"
    )]
    pub area_viscosity: Option<f64>,
    /// Friction between neighbouring cell centres `zeta` (default 0,
    /// `>= 0`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "viscosity_opt"
    )]
    pub cell_friction: Option<f64>,
    /// `"total"` (default) or `"nonaffine"` rates of the internal terms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dissipation_rates: Option<vertexrheo::model::RateReading>,
}

impl TissueFamily {
    /// The dissipation of the family's points.
    pub fn dissipation(&self) -> vertexrheo::model::Dissipation {
        vertexrheo::model::DissipationOverrides {
            friction: self.friction,
            junction_viscosity: self.junction_viscosity,
            perimeter_viscosity: self.perimeter_viscosity,
            area_viscosity: self.area_viscosity,
            cell_friction: self.cell_friction,
            rates: self.dissipation_rates,
        }
        .apply(vertexrheo::model::Dissipation::default())
    }

    /// The family's dissipation fields (removed from tissue definitions).
    pub const DISSIPATION_FIELDS: [&'static str; 6] = [
        "friction",
        "junction_viscosity",
        "perimeter_viscosity",
        "area_viscosity",
        "cell_friction",
        "dissipation_rates",
    ];
}

/// Probing method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Exact frequency-domain linear response from the Hessian.
    Linear,
    /// The paper's time-domain oscillatory protocol.
    Time,
}

/// What to compute on each tissue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Analysis {
    /// Strain modes (default shear and bulk).
    pub modes: Vec<StrainMode>,
    /// Method (default linear).
    pub method: Method,
    /// Time method: when the protocol samples the stress within a step,
    /// `after` the Euler update (default) or `before` it as the paper's
    /// code (`rheology::time_domain`); ignored by the linear method.
    pub sample: SampleOrder,
    /// Model fitted in the solid phase, per mode name (default shear: sls,
    /// bulk: spring).
    pub fit_solid: ModeModels,
    /// Model fitted in the fluid phase (default shear: burgers, bulk: sls).
    pub fit_fluid: ModeModels,
}

impl Default for Analysis {
    fn default() -> Self {
        Analysis {
            modes: vec![StrainMode::Shear, StrainMode::Bulk],
            method: Method::Linear,
            sample: SampleOrder::After,
            fit_solid: ModeModels {
                shear: FitChoice::Model(ModelSpec::Fixed(Model::Sls)),
                bulk: FitChoice::Spring,
            },
            fit_fluid: ModeModels {
                shear: FitChoice::Model(ModelSpec::Fixed(Model::Burgers)),
                bulk: FitChoice::Model(ModelSpec::Fixed(Model::Sls)),
            },
        }
    }
}

/// A model per strain mode: any `fit --model` name, `spring` (a
/// frequency-independent modulus) or `none`, parsed when the file is read.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeModels {
    /// For shear.
    pub shear: FitChoice,
    /// For bulk.
    pub bulk: FitChoice,
}

impl ModeModels {
    /// The model for `mode`.
    pub fn get(&self, mode: StrainMode) -> &FitChoice {
        match mode {
            StrainMode::Shear => &self.shear,
            StrainMode::Bulk => &self.bulk,
        }
    }
}

/// What the error bars of ensemble means show.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ErrorBars {
    /// The standard deviation across the members (seeds), as in the paper
    /// (default).
    #[default]
    Sd,
    /// The standard error of the mean (`sd / sqrt(members)`).
    Sem,
}

impl ErrorBars {
    /// The sentence the report gives under a figure with error bars.
    pub fn caption(self) -> &'static str {
        match self {
            ErrorBars::Sd => "Error bars: standard deviation across the members (seeds) of each ensemble.",
            ErrorBars::Sem => "Error bars: standard error of the mean across the members (seeds) of each ensemble.",
        }
    }
}

/// Kinds of figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlotKind {
    /// Ensemble-mean G', G'' against frequency, one curve per p0, fits dashed.
    Moduli,
    /// Every member's G', G'' (raw data).
    ModuliRaw,
    /// The collapse: `omega tau1` against `G/E1` from the fits.
    Collapse,
    /// Fitted spring constants against p0, closed forms dashed.
    Springs,
    /// Fitted dashpot constants against p0 (`eta1`, `eta2`, and the
    /// parallel dashpot `eta_inf` of the Jeffreys models where fitted).
    Dashpots,
    /// Timescales `eta/E` against p0.
    Timescales,
    /// Fraction of fluid members against p0.
    FluidFraction,
    /// Cumulative density of states.
    Dos,
    /// The mode elements of the exact response: each mode's spring `g_n`
    /// against its relaxation time `tau_n`, with the parallel dashpot
    /// `eta_inf` in the legend (dense points of the selected families).
    Elements,
    /// Tissue snapshots coloured by number of neighbours (paper Fig. 1),
    /// one panel per selected family (the tissue nearest `p0`/`seed`); each
    /// tissue also as VTK PolyData in `snapshots/<tissue>.vtp`.
    Snapshot,
    /// Reference (grey) and deformed (yellow) configurations overlaid, the
    /// quasi-static response to the strain `mode` exaggerated to `strain`;
    /// both states also in `snapshots/` (`.vtp` and a `.pvd` series).
    Overlay,
    /// How a disordered tiling is made: RSA seeds, periodic Voronoi
    /// tessellation, relaxed tiling (paper Fig. S1).
    Procedure,
    /// Hessian stability in the (p0, a) plane of pre-deformed hexagonal
    /// tilings, with the closed-form boundary `p_c(a)` (paper Fig. 8a, S7).
    PhaseDiagram,
    /// Strain and stress against time in the time-domain protocol at
    /// frequency `omega` (paper Fig. S2).
    StressSignal,
    /// Block Fourier steady-state analysis: the signal cut into blocks and
    /// each block's modulus against block number (paper Fig. S3).
    Blocks,
    /// Ensemble means fitted by each of `models`: one row per selected
    /// family (its ensemble nearest `p0`), one panel per model (paper Fig.
    /// S11; the fractional model's `alpha` for Fig. S12).
    Fits,
    /// The local exponent `d ln G''/d ln omega` of ensemble means against
    /// frequency, with its plateau and crossover in the report (paper Fig.
    /// S12).
    Slopes,
    /// The system-size question (issue 15): each family is one size `N`;
    /// the local exponent of `G''` (mean and standard error over seeds),
    /// each seed's plateau slope and crossover frequency, their means with
    /// standard errors against `N`, and the fit `w_c ~ N^-z`
    /// (`figures::system_size`).
    SystemSize,
    /// The slow modes of every tissue of the selected families (figure
    /// points): the lowest Hessian eigenvalues by shift-invert Lanczos and
    /// the cumulative count of modes per cell against `lambda` (dense up to
    /// `DENSE_MAX_DOFS`, kernel polynomial method above), with the lowest
    /// relaxation rate against `N` beside the crossover frequency
    /// (`figures::slow_modes`).
    SlowModes,
    /// Step strain: `G(t)` of each `p0` (mean over seeds) against time,
    /// the exact linear prediction dashed (protocol points).
    Relaxation,
    /// Creep: `J(t)` of each `p0` against time, the exact linear
    /// prediction dashed (protocol points).
    Creep,
    /// Quasistatic strain: stress against strain of each tissue, steps
    /// with T1s marked (protocol points).
    StressStrain,
    /// Quasistatic strain: yield strain and stress against `p0` (mean and
    /// spread over seeds; protocol points).
    Yield,
    /// Creep at several stresses: the late strain rate against `S0` per
    /// tissue, the stress above which it flows (the run reached the strain
    /// limit) bracketed in the notes (protocol points).
    CreepFlow,
    /// LAOS: first harmonic relative to the linear response and `I3/I1`
    /// against the amplitude (protocol points).
    Laos,
    /// LAOS: Lissajous–Bowditch cycles (stress against strain and against
    /// strain rate) of one tissue at `amplitudes` (protocol points).
    Lissajous,
    /// LAOS: the onset amplitude against `p0` (protocol points).
    LaosOnset,
    /// Steady shear: the flow curve with its Herschel–Bulkley fit
    /// (protocol points).
    FlowCurve,
}

impl PlotKind {
    /// The protocol kind a protocol figure draws (`None`: a moduli figure).
    pub fn protocol(self) -> Option<super::protocols::ProtocolKind> {
        use super::protocols::ProtocolKind as K;
        match self {
            PlotKind::Relaxation => Some(K::Step),
            PlotKind::Creep | PlotKind::CreepFlow => Some(K::Creep),
            PlotKind::StressStrain | PlotKind::Yield => Some(K::Quasistatic),
            PlotKind::Laos | PlotKind::Lissajous | PlotKind::LaosOnset => Some(K::Laos),
            PlotKind::FlowCurve => Some(K::Flow),
            _ => None,
        }
    }

    /// The kind's name in study files.
    pub fn name(self) -> String {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    }
}

impl PlotKind {
    /// Whether the figure is drawn from the stored tissues (and has its
    /// key numbers as notes) rather than from the points' moduli alone.
    pub fn reads_tissues(self) -> bool {
        matches!(
            self,
            PlotKind::Snapshot
                | PlotKind::Overlay
                | PlotKind::Procedure
                | PlotKind::PhaseDiagram
                | PlotKind::StressSignal
                | PlotKind::Blocks
                | PlotKind::Fits
        )
    }
}

/// One figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// Kind of figure.
    pub kind: PlotKind,
    /// File stem (default `<kind>-<tissues>-<mode>`).
    #[serde(default)]
    pub name: Option<String>,
    /// Tissue families shown (default all).
    #[serde(default)]
    pub tissues: Vec<String>,
    /// Strain mode (default shear).
    #[serde(default)]
    pub mode: Option<StrainMode>,
    /// Caption for the report.
    #[serde(default)]
    pub caption: String,
    /// Snapshot, overlay, stress-signal, blocks, fits: the tissue (or
    /// ensemble) of each family whose `p0` is nearest this (default: the
    /// family's first).
    #[serde(default)]
    pub p0: Option<f64>,
    /// Snapshot, overlay, stress-signal, blocks: the seed (default: the
    /// family's first).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Overlay: the strain shown (exaggerated; default 0.2, in (0, 2]).
    #[serde(default, deserialize_with = "overlay_strain_opt")]
    pub strain: Option<f64>,
    /// Stress-signal, blocks: angular frequency (`K A0/gamma`, default 1,
    /// in [1e-4, 1e4]).
    #[serde(default, deserialize_with = "signal_omega_opt")]
    pub omega: Option<f64>,
    /// Stress-signal: cycles simulated and shown (default 6, at least 6).
    #[serde(default, deserialize_with = "cycles_opt")]
    pub cycles: Option<usize>,
    /// Fits: the models compared (any `fit --model` name; default `sls`,
    /// `maxwell:2`, `maxwell:3`).
    #[serde(default, deserialize_with = "model_list")]
    pub models: Vec<String>,
    /// Moduli, fits: what the error bars of ensemble means show, `"sd"`
    /// (standard deviation across seeds, as in the paper; default) or
    /// `"sem"` (standard error of the mean). The report says which.
    #[serde(default)]
    pub error_bars: ErrorBars,
    /// Springs: also draw `E1 + E2`, the instantaneous modulus of an SLS
    /// (dashed; paper Fig. 7a, where it shows the bulk modulus continuous
    /// at `p_c`). Default false.
    #[serde(default)]
    pub total: bool,
    /// Collapse: the fitted spring that scales the moduli (default `E1`;
    /// `E2` with `timescale = "tau2"` gives the high-frequency collapse of
    /// the fluid).
    #[serde(default)]
    pub spring: Option<String>,
    /// Collapse: the fitted timescale that scales the frequency (default
    /// `tau1`; `none` leaves the frequency unscaled, for pure springs).
    #[serde(default)]
    pub timescale: Option<String>,
    /// Moduli, collapse, constants: only ensembles of this phase (`solid`
    /// or `fluid`; default both), e.g. the solid and fluid members of mixed
    /// ensembles near the transition.
    #[serde(default)]
    pub phase: Option<vertexrheo::rheology::Phase>,
    /// Protocol figures: the protocol entry drawn (its `name`).
    #[serde(default)]
    pub protocol: Option<String>,
    /// Lissajous: the amplitudes drawn (the swept ones nearest these;
    /// default the smallest, middle and largest).
    #[serde(default, deserialize_with = "positive_list")]
    pub amplitudes: Vec<f64>,
    /// Springs, dashpots, timescales: an inset zooming on the `p0` interval
    /// `[from, to]`, ordinate fitted to the data inside it (paper Fig. 3a:
    /// the constants near `p_c`). Default none.
    #[serde(default, deserialize_with = "interval_opt")]
    pub inset: Option<[f64; 2]>,
}

/// Errors in a study file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// TOML syntax or schema error (the message has line and column).
    #[error("{path}: {message}")]
    Parse {
        /// File.
        path: String,
        /// Message.
        message: String,
    },
    /// A value that parses but is not allowed.
    #[error("{path}: {message}")]
    Invalid {
        /// File.
        path: String,
        /// Message.
        message: String,
    },
}

impl Study {
    /// Parse and validate a study from TOML text.
    pub fn from_toml(text: &str, path: &str) -> Result<Self, StudyError> {
        let study: Study = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.into(),
            message: e.to_string().trim().replace('\n', " "),
        })?;
        study.validate().map_err(|message| StudyError::Invalid {
            path: path.into(),
            message,
        })?;
        Ok(study)
    }

    fn validate(&self) -> Result<(), String> {
        let ok_name = |s: &str| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
        };
        if !ok_name(&self.name) {
            return Err(format!(
                "study name '{}' must be letters, digits, '-', '_' or '.'",
                self.name
            ));
        }
        let f = &self.frequencies;
        if !(f.min > 0.0 && f.max >= f.min && f.min.is_finite() && f.max.is_finite()) {
            return Err(format!(
                "frequencies: need 0 < min <= max, got min = {}, max = {}",
                f.min, f.max
            ));
        }
        if f.points == 0 {
            return Err("frequencies: points must be >= 1".into());
        }
        if !self.include.is_empty() {
            if !self.tissues.is_empty() || !self.plots.is_empty() || !self.protocols.is_empty() {
                return Err(
                    "a study with `include` is a collection: it cannot have [[tissues]], [[protocols]] or [[plots]]"
                        .into(),
                );
            }
            return Ok(());
        }
        if self.tissues.is_empty() {
            return Err("no [[tissues]] given".into());
        }
        let mut names = std::collections::HashSet::new();
        for t in &self.tissues {
            if !ok_name(&t.name) {
                return Err(format!(
                    "tissue name '{}' must be letters, digits, '-', '_' or '.'",
                    t.name
                ));
            }
            if !names.insert(&t.name) {
                return Err(format!("tissue name '{}' used twice", t.name));
            }
            if t.p0.is_empty() {
                return Err(format!("tissues '{}': p0 list is empty", t.name));
            }
            if let Some(p) = t.p0.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
                return Err(format!("tissues '{}': p0 = {p} must be > 0", t.name));
            }
            if t.seeds.is_empty() {
                return Err(format!("tissues '{}': seeds list is empty", t.name));
            }
            for pd in &t.predeform {
                Predeformation::parse(pd).map_err(|e| format!("tissues '{}': {e}", t.name))?;
            }
            super::compute::validate_family(t).map_err(|e| format!("tissues '{}': {e}", t.name))?;
            let t1_set =
                t.t1_threshold.is_some() || t.t1_new_length_factor.is_some() || t.t1_rule.is_some();
            if t.t1 == Some(false) && t1_set {
                return Err(format!(
                    "tissues '{}': t1_threshold/t1_new_length_factor/t1_rule set with t1 = false",
                    t.name
                ));
            }
            let relaxes = t.relax.unwrap_or(match t.kind {
                TilingKind::Hex => t.perturb.is_some_and(|s| s > 0.0),
                TilingKind::Disordered => true,
            });
            if !relaxes && (t.t1.is_some() || t1_set) {
                return Err(format!(
                    "tissues '{}': T1 settings are for the relaxation, which this family does not run (set relax = true)",
                    t.name
                ));
            }
            let hex_only = t.nx.is_some() || t.perturb.is_some() || t.stress_free;
            let dis_only = t.cells.is_some() || t.side.is_some() || t.exclusion.is_some();
            match t.kind {
                TilingKind::Hex if dis_only => {
                    return Err(format!(
                        "tissues '{}': cells/box/exclusion are for disordered tilings",
                        t.name
                    ))
                }
                TilingKind::Disordered if hex_only => {
                    return Err(format!(
                        "tissues '{}': nx/perturb/stress_free are for hexagonal tilings",
                        t.name
                    ))
                }
                _ => {}
            }
        }
        if self.analysis.modes.is_empty() && self.protocols.is_empty() {
            return Err("analysis: modes list is empty (and no [[protocols]])".into());
        }
        let mut protocol_names = std::collections::HashSet::new();
        for p in &self.protocols {
            p.validate(&self.tissues)?;
            if !protocol_names.insert(&p.name) {
                return Err(format!("protocol name '{}' used twice", p.name));
            }
        }
        // plot names are file stems (figures, data, figure points): safe
        // characters, and no two plots with one stem
        let mut stems = std::collections::HashSet::new();
        for (i, p) in self.plots.iter().enumerate() {
            if let Some(n) = &p.name {
                let ok = !n.is_empty()
                    && n.chars()
                        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
                    && !n.starts_with('.');
                if !ok {
                    return Err(format!(
                        "plot name '{n}' must be letters, digits, '-', '_' or '.' (not first)"
                    ));
                }
            }
            let stem = super::figures::stem(p, i + 1);
            if !stems.insert(stem.clone()) {
                return Err(format!("plot name '{stem}' used twice"));
            }
        }
        for p in &self.plots {
            if let Some(bad) = p.tissues.iter().find(|n| !names.contains(n)) {
                return Err(format!("plots: unknown tissue family '{bad}'"));
            }
            if p.kind.protocol().is_some() {
                let Some(name) = &p.protocol else {
                    return Err(format!(
                        "plots: a {} figure needs `protocol = \"<name>\"` (one of the [[protocols]])",
                        p.kind.name()
                    ));
                };
                match self.protocols.iter().find(|q| &q.name == name) {
                    None => return Err(format!("plots: unknown protocol '{name}'")),
                    Some(q) if Some(q.kind) != p.kind.protocol() => {
                        return Err(format!(
                            "plots: a {} figure cannot draw protocol '{name}', a {:?} protocol",
                            p.kind.name(),
                            q.kind
                        ))
                    }
                    _ => {}
                }
            } else if p.protocol.is_some() {
                return Err(format!(
                    "plots: `protocol` is for the protocol figures, not {}",
                    p.kind.name()
                ));
            }
        }
        Ok(())
    }
}
