//! The figures of a study, drawn from the merged data.
//!
//! Drawing is a function of stored results only: nothing here relaxes a
//! tissue or runs a protocol. Moduli, collapses, constants, fluid fractions
//! and densities of states come from the points; snapshots and phase
//! diagrams ([`snapshots`], [`phase`]) read the stored tissues; overlays,
//! the making of a disordered tiling ([`snapshots`]), the time-domain
//! signal and its blocks ([`protocol`]) read the figure points a run
//! computed ([`crate::figure_points`]); the nonlinear protocols' figures
//! read the protocol points. Model comparisons ([`models`]) fit the stored
//! ensemble means. Figures write the data they plot to
//! `data/<figure>.csv`.

mod flow;
mod laos;
mod models;
mod nonlinear;
mod phase;
mod protocol;
mod slopes;
mod slow_modes;
mod snapshots;
pub mod system_size;

use super::compute::{ModeElements, PointResult};
use super::ensemble::phase_name;
use super::figure_points::{FigureData, FigurePoint};
use super::merge::{EnsembleFit, PhaseRow};
use super::points::TissueKey;
use super::schema::{PlotKind, PlotSpec, Study, TilingKind};
use super::store::Store;
use crate::plot::{
    moduli_panel_for, round_off_to_zero, schematic_panel, write_figure, xy_panel, Element, Figure,
    Inset, Marker, ModuliCurve, Panel, Scale, Series, SeriesStyle,
};
use vertexrheo::geometry::StrainMode;
use vertexrheo::theory::{self, HexParams};

/// File stem of a plot.
pub fn stem(p: &PlotSpec, index: usize) -> String {
    if let Some(n) = &p.name {
        return n.clone();
    }
    let kind = serde_json::to_value(p.kind)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    let fams = if p.tissues.is_empty() {
        "all".into()
    } else {
        p.tissues.join("+")
    };
    format!(
        "{index:02}-{kind}-{fams}-{}",
        p.mode.unwrap_or(StrainMode::Shear).name()
    )
}

pub(super) fn selected(p: &PlotSpec, family: &str) -> bool {
    p.tissues.is_empty() || p.tissues.iter().any(|t| t == family)
}

/// The shift `Lambda/(2 Gamma sqrt(A0))` of the shape index by the line
/// tension of a family (`A0 = 1` in study tilings): the closed forms of the
/// hexagonal tiling hold at `p0 - shift`, and its transition is at
/// `p_c + shift` (`docs/paper-notes.md`, "Line tension").
pub(super) fn line_tension_shift(fam: &super::schema::TissueFamily) -> f64 {
    let gamma = fam.gamma.unwrap_or(vertexrheo::model::DEFAULT_GAMMA);
    fam.line_tension.unwrap_or(0.0) / (2.0 * gamma)
}

fn symbol(mode: StrainMode) -> &'static str {
    match mode {
        StrainMode::Shear => "G",
        StrainMode::Bulk => "B",
    }
}

pub(super) fn fine_grid(omega: &[f64]) -> Vec<f64> {
    let (a, b) = (omega[0].ln(), omega[omega.len() - 1].ln());
    (0..120)
        .map(|i| (a + (b - a) * i as f64 / 119.0).exp())
        .collect()
}

/// Everything a figure is drawn from.
pub struct FigureInput<'a> {
    /// The study.
    pub study: &'a Study,
    /// Its results (stored tissues; figure data are written to `data/`).
    pub store: &'a Store,
    /// Fitted ensemble means.
    pub fits: &'a [EnsembleFit<'a>],
    /// Every point.
    pub points: &'a [PointResult],
    /// Solid/fluid table.
    pub phases: &'a [PhaseRow],
    /// Every protocol point.
    pub protocols: &'a [crate::protocols::ProtocolPoint],
    /// Every figure point ([`crate::figure_points`]).
    pub figure_points: &'a [FigurePoint],
}

/// The figure points of plot `stem` with their family, in study order;
/// failed ones are a note each.
pub(super) fn figure_points_of<'a>(
    input: &FigureInput<'a>,
    stem: &str,
) -> (
    Vec<(&'a super::TissueFamily, &'a FigurePoint, &'a FigureData)>,
    Vec<String>,
) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for p in input.figure_points.iter().filter(|p| p.key.plot == stem) {
        let fam = input
            .study
            .tissues
            .iter()
            .find(|f| f.name == p.key.tissue.family)
            .expect("figure points are made from the study's families");
        match (&p.data, &p.failure) {
            (Some(d), None) => out.push((fam, p, d)),
            (_, f) => notes.push(format!(
                "`{}` p0 = {}: not drawn, its computation failed: {}",
                fam.name,
                p.key.tissue.p0,
                f.as_deref().unwrap_or("no data")
            )),
        }
    }
    (out, notes)
}

/// A figure that was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// Index of its plot spec.
    pub index: usize,
    /// File stem under `figures/`.
    pub stem: String,
    /// Key numbers for the report (one line each).
    pub notes: Vec<String>,
}

/// A figure and its key numbers.
type Built = (Figure, Vec<String>);

/// The tissue of `family` nearest the spec's `p0` and `seed` (first
/// finished point in study order on ties).
pub(super) fn pick_tissue<'a>(
    spec: &PlotSpec,
    points: &'a [PointResult],
    family: &str,
) -> Option<&'a TissueKey> {
    nearest(
        spec,
        points
            .iter()
            .filter(|p| p.failure.is_none() && p.key.tissue.family == family)
            .map(|p| &p.key.tissue),
    )
}

/// The tissue nearest the spec's `p0`, then its `seed` (the first on ties):
/// the one rule by which plots pick tissues, over finished points
/// ([`pick_tissue`]) or, before a run, over the study's tissues (figure
/// points, [`crate::figure_points`]).
pub(crate) fn nearest<'a>(
    spec: &PlotSpec,
    keys: impl Iterator<Item = &'a TissueKey>,
) -> Option<&'a TissueKey> {
    let mut best: Option<(&TissueKey, (f64, u64))> = None;
    for k in keys {
        let d = spec.p0.map_or(0.0, |x| (k.p0 - x).abs());
        let s = spec.seed.map_or(0, |s| u64::from(s != k.seed));
        if best.is_none_or(|(_, b)| (d, s) < b) {
            best = Some((k, (d, s)));
        }
    }
    best.map(|(k, _)| k)
}

/// Load a stored tissue.
pub(super) fn load_tissue(
    store: &Store,
    key: &TissueKey,
) -> Result<vertexrheo::tissue::Tissue, String> {
    let id = key.id();
    let v = store
        .load::<serde_json::Value>("tissues", &id)
        .map_err(|e| e.to_string())?
        .ok_or_else(|| format!("tissue {id} is not stored"))?;
    super::compute::tissue_from_record(&v, &id)
}

/// The picked tissue of each selected family that has one, loaded.
pub(super) fn picked_tissues<'a>(
    input: &FigureInput<'a>,
    spec: &PlotSpec,
) -> Result<
    Vec<(
        &'a super::TissueFamily,
        &'a TissueKey,
        vertexrheo::tissue::Tissue,
    )>,
    String,
> {
    let mut out = Vec::new();
    for fam in families(input.study, spec) {
        if let Some(key) = pick_tissue(spec, input.points, &fam.name) {
            out.push((fam, key, load_tissue(input.store, key)?));
        }
    }
    Ok(out)
}

/// Panels on a grid of at most `max_columns` columns (`None` if empty).
pub(super) fn grid(panels: Vec<Panel>, max_columns: usize) -> Option<Figure> {
    if panels.is_empty() {
        return None;
    }
    let columns = panels.len().min(max_columns);
    Some(Figure {
        title: String::new(),
        panels,
        columns,
    })
}

/// Families a spec selects, in study order.
pub(super) fn families<'a>(study: &'a Study, spec: &PlotSpec) -> Vec<&'a super::TissueFamily> {
    study
        .tissues
        .iter()
        .filter(|t| selected(spec, &t.name))
        .collect()
}

/// Build the figure of one plot spec (`None` if it has no data).
pub fn figure(input: &FigureInput, spec: &PlotSpec, stem: &str) -> Result<Option<Built>, String> {
    match spec.kind {
        PlotKind::Snapshot => return snapshots::snapshot(input, spec),
        PlotKind::Overlay => return snapshots::overlay(input, spec, stem),
        PlotKind::Procedure => return snapshots::procedure(input, spec, stem),
        PlotKind::PhaseDiagram => return phase::phase_diagram(input, spec, stem),
        PlotKind::StressSignal => return protocol::stress_signal(input, spec, stem),
        PlotKind::Blocks => return protocol::blocks(input, spec, stem),
        PlotKind::Fits => return models::fits(input, spec),
        PlotKind::Slopes => return slopes::slopes(input, spec),
        PlotKind::SystemSize => return system_size::figure(input, spec, stem),
        PlotKind::SlowModes => return slow_modes::figure(input, spec, stem),
        PlotKind::Laos | PlotKind::Lissajous | PlotKind::LaosOnset => {
            return laos::figure(input, spec)
        }
        PlotKind::FlowCurve => return flow::figure(input, spec),
        _ if spec.kind.protocol().is_some() => return nonlinear::figure(input, spec),
        _ => {}
    }
    let mut notes = match spec.kind {
        PlotKind::Springs | PlotKind::Dashpots | PlotKind::Timescales | PlotKind::Moduli => {
            poor_fit_notes(input, spec)
        }
        _ => Vec::new(),
    };
    if spec.kind == PlotKind::Springs {
        notes.extend(drawn_as_zero_notes(input, spec));
    }
    Ok(point_figure(input, spec).map(|f| (f, notes)))
}

/// One note per selected fit whose quality is above the threshold (drawn
/// with open markers by the constants figures, labelled in the legend of
/// the moduli figures).
fn poor_fit_notes(input: &FigureInput, spec: &PlotSpec) -> Vec<String> {
    selected_fits(input, spec)
        .into_iter()
        .filter_map(|f| {
            let ft = f.fit.as_ref()?;
            (!ft.quality.good).then(|| {
                format!(
                    "poor fit (constants: open markers): `{}` {}, {}: rms relative residual G' {:.3}, G'' {:.3}, loss peak error {:.3} (threshold {})",
                    f.ensemble.family,
                    f.ensemble.label(),
                    ft.model,
                    ft.quality.storage,
                    ft.quality.loss,
                    ft.quality.peak,
                    vertexrheo::fit::QUALITY_THRESHOLD
                )
            })
        })
        .collect()
}

/// Springs at most this fraction of a springs figure's largest are drawn on
/// its zero line (linear axis) and named in the report.
const INDISTINGUISHABLE: f64 = 1e-3;

/// The fits of a spec's selection (mode, families, phase).
fn selected_fits<'a>(input: &FigureInput<'a>, spec: &PlotSpec) -> Vec<&'a EnsembleFit<'a>> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    input
        .fits
        .iter()
        .filter(|f| f.ensemble.mode == mode && selected(spec, &f.ensemble.family))
        .filter(|f| spec.phase.is_none() || f.ensemble.phase == spec.phase)
        .collect()
}

/// One note per ensemble whose fitted springs are all at most
/// [`INDISTINGUISHABLE`] times the figure's largest: they sit on the zero
/// line of the linear axis, and the report gives their values.
fn drawn_as_zero_notes(input: &FigureInput, spec: &PlotSpec) -> Vec<String> {
    const SPRINGS: [&str; 3] = ["E", "E1", "E2"];
    let fits = selected_fits(input, spec);
    let springs = |f: &EnsembleFit| -> Vec<(&'static str, f64)> {
        f.fit.as_ref().map_or(Vec::new(), |ft| {
            SPRINGS
                .iter()
                .filter_map(|&n| ft.parameters.get(n).map(|&v| (n, v)))
                .filter(|(_, v)| v.is_finite())
                .collect()
        })
    };
    let largest = fits
        .iter()
        .flat_map(|f| springs(f))
        .fold(0.0f64, |m, (_, v)| m.max(v.abs()));
    if largest <= 0.0 {
        return Vec::new();
    }
    fits.iter()
        .filter_map(|f| {
            let s = springs(f);
            let tiny = !s.is_empty() && s.iter().all(|(_, v)| v.abs() <= INDISTINGUISHABLE * largest);
            tiny.then(|| {
                format!(
                    "drawn on the zero line: `{}` {}: {} (at most {INDISTINGUISHABLE} of the largest spring constant of the figure, {largest:.4})",
                    f.ensemble.family,
                    f.ensemble.label(),
                    s.iter()
                        .map(|(n, v)| format!("{n} = {v:.3e}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
        })
        .collect()
}

/// A fitted parameter's name as the paper writes it, with `_` before the
/// subscript of [`crate::plot::TextLabel`]: `E1` → `E_1`, `eta2` → `η_2`,
/// `eta_inf` → `η_∞`, and the single spring of a solid's bulk response
/// `E` → `E_solid`.
fn paper_symbol(name: &str) -> String {
    match name {
        "E" => return "E_solid".into(),
        "eta_inf" => return "η_∞".into(),
        _ => {}
    }
    let (head, index) = name.split_at(
        name.find(|c: char| c.is_ascii_digit())
            .unwrap_or(name.len()),
    );
    let head = if head == "eta" { "η" } else { head };
    if index.is_empty() {
        head.to_string()
    } else {
        format!("{head}_{index}")
    }
}

/// The spring–dashpot network of a fitted model (`"spring"`, `sls`,
/// `burgers`, `maxwell:n`, ...) labelled with the paper's symbols; `None`
/// for a model without one (the fractional SLS) or an unknown name.
pub(super) fn model_schematic(model: &str) -> Option<Element> {
    if model == "spring" {
        return Some(Element::Spring(paper_symbol("E")));
    }
    let m: vertexrheo::fit::Model = model.parse().ok()?;
    let layout = m.layout()?;
    let names = m.param_names();
    let sym = |i: usize| names.get(i).map(|n| paper_symbol(n));
    let mut branches = Vec::new();
    if let Some(s) = layout.spring {
        branches.push(Element::Spring(sym(s)?));
    }
    for (e, eta) in layout.elements {
        branches.push(Element::Series(vec![
            Element::Spring(sym(e)?),
            Element::Dashpot(sym(eta)?),
        ]));
    }
    if let Some(d) = layout.dashpot {
        branches.push(Element::Dashpot(sym(d)?));
    }
    match branches.len() {
        0 => None,
        1 => branches.pop(),
        _ => Some(Element::Parallel(branches)),
    }
}

/// Width of a schematic inset (fraction of the plotting area).
const SCHEMATIC_WIDTH: f64 = 0.38;

/// An inset of the schematic of `e`, [`SCHEMATIC_WIDTH`] wide and as high
/// as its network needs (a plotting area being about 1.4 times as wide as
/// high), between a quarter and 0.6 of the plotting area.
pub(super) fn schematic_inset(e: &Element) -> Inset {
    let panel = schematic_panel(e);
    let span = |r: Option<(f64, f64)>| r.map_or(1.0, |(a, b)| (b - a).abs().max(1e-9));
    let aspect = span(panel.y_range) / span(panel.x_range);
    let height = (SCHEMATIC_WIDTH * aspect * 1.4 + 0.05).clamp(0.25, 0.6);
    Inset::new(panel, (SCHEMATIC_WIDTH, height))
}

/// Size of a zoomed inset (fractions of the plotting area).
const ZOOM_SIZE: (f64, f64) = (0.45, 0.5);

/// The name of the summed spring `E1 + E2` in springs figures with
/// `total = true`.
const TOTAL: &str = "E1 + E2";

/// The figures drawn from points and fits alone.
fn point_figure(input: &FigureInput, spec: &PlotSpec) -> Option<Figure> {
    let FigureInput {
        study,
        points,
        phases,
        ..
    } = *input;
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let sym = symbol(mode);
    let sel: Vec<&EnsembleFit> = selected_fits(input, spec);
    let title = if spec.caption.is_empty() {
        format!("{:?}", spec.kind)
    } else {
        String::new()
    };
    let panel = match spec.kind {
        PlotKind::Moduli => {
            let curves: Vec<ModuliCurve> = sel
                .iter()
                .map(|f| {
                    let e = &f.ensemble;
                    let err = e.members.len() > 1;
                    let fit = f.fit.as_ref().and_then(|ft| {
                        let g = fine_grid(e.omega());
                        let v: Option<Vec<(f64, f64)>> = g.iter().map(|&w| ft.modulus(w)).collect();
                        v.map(|v| {
                            let (s, l): (Vec<f64>, Vec<f64>) = v.into_iter().unzip();
                            (g, s, l)
                        })
                    });
                    // a fit curve that misses the data says so in the legend
                    let poor = f.fit.as_ref().is_some_and(|ft| !ft.quality.good);
                    ModuliCurve {
                        label: format!(
                            "{} {}{}",
                            e.family,
                            e.label(),
                            if poor { " (poor fit)" } else { "" }
                        ),
                        omega: e.omega().to_vec(),
                        storage: f.storage.clone(),
                        loss: f.loss.clone(),
                        storage_err: err.then(|| f.storage_bars(spec.error_bars).to_vec()),
                        loss_err: err.then(|| f.loss_bars(spec.error_bars).to_vec()),
                        fit,
                    }
                })
                .collect();
            if curves.is_empty() {
                return None;
            }
            moduli_panel_for(&title, &curves, sym)
        }
        PlotKind::ModuliRaw => {
            let curves: Vec<ModuliCurve> = points
                .iter()
                .filter(|p| {
                    p.key.mode == mode
                        && p.failure.is_none()
                        && selected(spec, &p.key.tissue.family)
                })
                .map(|p| ModuliCurve {
                    label: format!("p0 = {:.3} seed {}", p.key.tissue.p0, p.key.tissue.seed),
                    omega: p.omega.clone(),
                    storage: p.storage.clone(),
                    loss: p.loss.clone(),
                    storage_err: None,
                    loss_err: None,
                    fit: None,
                })
                .collect();
            if curves.is_empty() {
                return None;
            }
            moduli_panel_for(&title, &curves, sym)
        }
        PlotKind::Collapse => {
            let spring = spec.spring.as_deref().unwrap_or("E1");
            let timescale = spec.timescale.as_deref().unwrap_or("tau1");
            let mut series = Vec::new();
            let mut models: Vec<&str> = Vec::new();
            for (i, f) in sel.iter().enumerate() {
                let Some(ft) = &f.fit else { continue };
                // `timescale = "none"`: frequency unscaled (a pure spring)
                let tau = if timescale == "none" {
                    Some(&1.0)
                } else {
                    ft.timescales.get(timescale)
                };
                let (Some(e1), Some(tau)) = (ft.parameters.get(spring), tau) else {
                    continue;
                };
                let x: Vec<f64> = f.ensemble.omega().iter().map(|w| w * tau).collect();
                // moduli zero to round-off (the B'' ~ 1e-30 of an elastic
                // solid) are not drawn on the log axis
                let largest = f
                    .storage
                    .iter()
                    .chain(&f.loss)
                    .filter(|v| v.is_finite())
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                let s: Vec<f64> = round_off_to_zero(&f.storage, largest)
                    .iter()
                    .map(|g| g / e1)
                    .collect();
                let l: Vec<f64> = round_off_to_zero(&f.loss, largest)
                    .iter()
                    .map(|g| g / e1)
                    .collect();
                // the family too when the figure draws several
                let several = sel
                    .iter()
                    .any(|g| g.ensemble.family != sel[0].ensemble.family);
                let lab = if several {
                    format!("{} {}", f.ensemble.family, f.ensemble.label())
                } else {
                    f.ensemble.label()
                };
                if !models.contains(&ft.model.as_str()) {
                    models.push(&ft.model);
                }
                series.push(Series::new(
                    format!("{sym}'/{spring} {lab}"),
                    x.clone(),
                    s,
                    SeriesStyle::markers(i, Marker::Circle),
                ));
                series.push(Series::new(
                    String::new(),
                    x,
                    l,
                    SeriesStyle::markers(i, Marker::OpenCircle),
                ));
            }
            if series.is_empty() {
                return None;
            }
            let panel = xy_panel(
                &title,
                &if timescale == "none" {
                    "omega [K A0/gamma]".to_string()
                } else {
                    format!("omega {timescale} [1]")
                },
                &format!("{sym}'/{spring} (filled), {sym}''/{spring} (open)"),
                Scale::Log,
                Scale::Log,
                series,
            );
            // the paper's inset: the model the moduli were collapsed with
            match models.as_slice() {
                [m] => match model_schematic(m) {
                    Some(e) => panel.with_inset(schematic_inset(&e)),
                    None => panel,
                },
                _ => panel,
            }
        }
        PlotKind::Springs | PlotKind::Dashpots | PlotKind::Timescales => {
            let names: &[&str] = match spec.kind {
                PlotKind::Springs if spec.total => &["E", "E1", "E2", TOTAL],
                PlotKind::Springs => &["E", "E1", "E2"],
                PlotKind::Dashpots => &["eta1", "eta2", "eta_inf"],
                _ => &["tau1", "tau2"],
            };
            let mut series = Vec::new();
            let mut colour = 0;
            let families = selected_families(study, spec);
            // one curve per family and phase (solid and fluid members of
            // mixed ensembles are fitted apart, with different models):
            // colour by (family, phase), marker by constant, open circles
            // for stress-free rescaled families
            use vertexrheo::rheology::Phase;
            for fam in &families {
                let stress_free = study
                    .tissues
                    .iter()
                    .any(|t| t.name == *fam && t.stress_free);
                let mine: Vec<&&EnsembleFit> =
                    sel.iter().filter(|f| f.ensemble.family == *fam).collect();
                let phases: Vec<Option<Phase>> = [
                    Some(Phase::Solid),
                    Some(Phase::Fluid),
                    Some(Phase::Unstable),
                    None,
                ]
                .into_iter()
                .filter(|ph| mine.iter().any(|f| f.ensemble.phase == *ph))
                .collect();
                for ph in &phases {
                    let group: Vec<&&&EnsembleFit> =
                        mine.iter().filter(|f| f.ensemble.phase == *ph).collect();
                    let suffix = if phases.len() > 1 {
                        format!(" ({})", ph.map(phase_name).unwrap_or("?"))
                    } else {
                        String::new()
                    };
                    let mut drawn = false;
                    for (ni, name) in names.iter().enumerate() {
                        let marker = match (ni, stress_free) {
                            (_, true) => Marker::OpenCircle,
                            (0, false) => Marker::Circle,
                            (1, false) => Marker::Square,
                            _ => Marker::Triangle,
                        };
                        // good fits joined by a line; poor ones (quality
                        // above the threshold) as open markers only
                        let mut good = (Vec::new(), Vec::new(), Vec::new());
                        let mut poor = (Vec::new(), Vec::new(), Vec::new());
                        for f in &group {
                            let Some(ft) = &f.fit else { continue };
                            let v = if *name == TOTAL {
                                // the instantaneous modulus E1 + E2, its
                                // error from the two independent ones
                                match (ft.parameters.get("E1"), ft.parameters.get("E2")) {
                                    (Some(a), Some(b)) => Some(a + b),
                                    _ => None,
                                }
                            } else {
                                ft.parameters
                                    .get(*name)
                                    .or(ft.timescales.get(*name))
                                    .copied()
                            };
                            if let Some(v) = v {
                                let to = if ft.quality.good {
                                    &mut good
                                } else {
                                    &mut poor
                                };
                                let err =
                                    |n: &str| ft.stderr.get(n).copied().flatten().unwrap_or(0.0);
                                to.0.push(f.ensemble.p0);
                                to.1.push(v);
                                to.2.push(if *name == TOTAL {
                                    err("E1").hypot(err("E2"))
                                } else {
                                    err(name)
                                });
                            }
                        }
                        if !good.0.is_empty() {
                            series.push(
                                Series::new(
                                    format!("{name} {fam}{suffix}"),
                                    good.0,
                                    good.1,
                                    if *name == TOTAL {
                                        SeriesStyle {
                                            line: crate::plot::Line::Dashed,
                                            ..SeriesStyle::line_markers(colour, Marker::Circle)
                                        }
                                    } else {
                                        SeriesStyle::line_markers(colour, marker)
                                    },
                                )
                                .with_err(good.2),
                            );
                            drawn = true;
                        }
                        if !poor.0.is_empty() {
                            series.push(
                                Series::new(
                                    format!("{name} {fam}{suffix}, poor fit"),
                                    poor.0,
                                    poor.1,
                                    SeriesStyle::markers(colour, marker.open()),
                                )
                                .with_err(poor.2),
                            );
                            drawn = true;
                        }
                    }
                    colour += usize::from(drawn);
                }
            }
            if spec.kind == PlotKind::Springs {
                series.extend(closed_form_springs(study, spec, mode));
            }
            if series.is_empty() {
                return None;
            }
            let (ylabel, yscale) = match spec.kind {
                PlotKind::Springs => ("spring constant [K A0]", Scale::Linear),
                PlotKind::Dashpots => ("dashpot constant [gamma]", Scale::Log),
                _ => ("timescale [gamma/(K A0)]", Scale::Log),
            };
            let mut panel = xy_panel(&title, "p0", ylabel, Scale::Linear, yscale, series);
            // the paper's shaded intermediate regime: p0 with mixed ensembles
            let mixed: Vec<f64> = phases
                .iter()
                .filter(|r| families.contains(&r.family.as_str()))
                .filter(|r| r.fluid > 0 && r.fluid < r.members)
                .map(|r| r.p0)
                .collect();
            if let (Some(lo), Some(hi)) = (
                mixed.iter().cloned().reduce(f64::min),
                mixed.iter().cloned().reduce(f64::max),
            ) {
                panel = panel.with_shaded(lo, hi);
            }
            if let Some([a, b]) = spec.inset {
                let zoom = panel.zoomed((a, b));
                panel = panel.with_inset(Inset::new(zoom, ZOOM_SIZE));
            }
            panel
        }
        PlotKind::FluidFraction => {
            let mut series = Vec::new();
            for (i, fam) in study
                .tissues
                .iter()
                .filter(|t| selected(spec, &t.name))
                .enumerate()
            {
                let rows: Vec<&PhaseRow> = phases.iter().filter(|r| r.family == fam.name).collect();
                if rows.is_empty() {
                    continue;
                }
                series.push(Series::new(
                    fam.name.clone(),
                    rows.iter().map(|r| r.p0).collect(),
                    rows.iter().map(|r| r.fluid_fraction()).collect(),
                    SeriesStyle::line_markers(i, Marker::Circle),
                ));
            }
            if series.is_empty() {
                return None;
            }
            xy_panel(
                &title,
                "p0",
                "fraction of fluid configurations",
                Scale::Linear,
                Scale::Linear,
                series,
            )
        }
        PlotKind::Snapshot
        | PlotKind::Overlay
        | PlotKind::Procedure
        | PlotKind::PhaseDiagram
        | PlotKind::StressSignal
        | PlotKind::Blocks
        | PlotKind::Fits
        | PlotKind::Slopes
        | PlotKind::SystemSize
        | PlotKind::SlowModes
        | PlotKind::Relaxation
        | PlotKind::Creep
        | PlotKind::StressStrain
        | PlotKind::Yield
        | PlotKind::CreepFlow
        | PlotKind::Laos
        | PlotKind::Lissajous
        | PlotKind::LaosOnset
        | PlotKind::FlowCurve => return None,
        PlotKind::Elements => {
            let mode = spec.mode.unwrap_or(StrainMode::Shear);
            let mut series = Vec::new();
            let families = selected_families(study, spec);
            for (i, fam) in families.iter().enumerate() {
                let members: Vec<(&PointResult, &ModeElements)> = points
                    .iter()
                    .filter(|p| p.key.mode == mode && p.key.tissue.family == *fam)
                    .filter_map(|p| p.elements.as_ref().map(|e| (p, e)))
                    .collect();
                let (mut t, mut g) = (Vec::new(), Vec::new());
                for (_, e) in &members {
                    for (tau, spring) in merged_elements(e) {
                        t.push(tau);
                        g.push(spring);
                    }
                }
                if t.is_empty() {
                    continue;
                }
                let eta =
                    members.iter().map(|(_, e)| e.eta_inf).sum::<f64>() / members.len() as f64;
                let p0s: Vec<f64> = members.iter().map(|(p, _)| p.key.tissue.p0).collect();
                series.push(Series::new(
                    format!(
                        "{fam} p0 = {:.3} ({} member{}), eta_inf = {:.3e}",
                        p0s[0],
                        members.len(),
                        if members.len() == 1 { "" } else { "s, mean" },
                        eta.max(0.0)
                    ),
                    t,
                    g,
                    // distinct shapes, so that coinciding elements stay visible
                    SeriesStyle::markers(
                        i,
                        [
                            Marker::Circle,
                            Marker::OpenSquare,
                            Marker::Triangle,
                            Marker::OpenCircle,
                        ][i % 4],
                    ),
                ));
            }
            if series.is_empty() {
                return None;
            }
            xy_panel(
                &title,
                "relaxation time tau_n [gamma/(K A0)]",
                "spring g_n [K A0]",
                Scale::Log,
                Scale::Log,
                series,
            )
        }
        PlotKind::Dos => {
            let mut series = Vec::new();
            for (i, p) in points
                .iter()
                .filter(|p| p.key.mode == StrainMode::Shear && selected(spec, &p.key.tissue.family))
                .enumerate()
            {
                let Some((w, n)) = &p.dos else { continue };
                let phase = p.phase.map(phase_name).unwrap_or("?");
                let style = if p.phase == Some(vertexrheo::rheology::Phase::Fluid) {
                    SeriesStyle::dashed(i)
                } else {
                    SeriesStyle::line(i)
                };
                series.push(Series::new(
                    format!(
                        "{} p0 = {:.3} ({phase})",
                        p.key.tissue.family, p.key.tissue.p0
                    ),
                    w.iter().map(|x| x.max(1e-4)).collect(),
                    n.clone(),
                    style,
                ));
            }
            if series.is_empty() {
                return None;
            }
            xy_panel(
                &title,
                "omega = sqrt(lambda) [sqrt(K A0)]",
                "N(omega)",
                Scale::Log,
                Scale::Linear,
                series,
            )
        }
    };
    Some(Figure {
        title: String::new(),
        panels: vec![panel],
        columns: 1,
    })
}

/// The closed forms of the springs figure, in reference styles (black and
/// grey, dashed, dotted, dash-dotted: never a data series' colour).
fn closed_form_springs(study: &Study, spec: &PlotSpec, mode: StrainMode) -> Vec<Series> {
    // closed forms of the regular, un-deformed hexagonal solid
    let hexes: Vec<_> = study
        .tissues
        .iter()
        .filter(|t| {
            t.kind == TilingKind::Hex
                && t.predeform.is_empty()
                && !t.stress_free
                && selected(spec, &t.name)
        })
        .collect();
    let Some(fam) = hexes.first() else {
        return Vec::new();
    };
    let gamma = fam.gamma.unwrap_or(vertexrheo::model::DEFAULT_GAMMA);
    // with a line tension, the closed forms at the effective shape index
    let shift = line_tension_shift(fam);
    let pc = theory::p_c() + shift;
    let lo = hexes
        .iter()
        .flat_map(|t| t.p0.iter())
        .cloned()
        .fold(f64::INFINITY, f64::min);
    if lo >= pc || lo - shift <= 0.0 {
        // no solid in the figure (or no admitted effective shape index):
        // the closed forms of the solid do not apply
        return Vec::new();
    }
    let p0s: Vec<f64> = (0..50).map(|i| lo + (pc - lo) * i as f64 / 49.0).collect();
    let hp = |p0: f64| {
        HexParams::new(1.0, 1.0, gamma, p0 - shift).expect("valid closed-form parameters")
    };
    let curve = |name: &str, f: &dyn Fn(&HexParams) -> f64, c: usize| {
        Series::new(
            name.to_string(),
            p0s.clone(),
            p0s.iter().map(|&p| f(&hp(p))).collect(),
            SeriesStyle::reference(c),
        )
    };
    match mode {
        StrainMode::Shear => vec![
            curve(
                "E1 + E2 = G_affine (closed form)",
                &theory::shear_modulus_affine,
                0,
            ),
            curve(
                "E2 = G'(0) exact (closed form)",
                &theory::hex_shear_relaxed_modulus,
                1,
            ),
            curve(
                "E2 Murisic, paper Eq. Gquasi",
                &|h| theory::e2_quasistatic_murisic(h).unwrap_or(f64::NAN),
                2,
            ),
        ],
        StrainMode::Bulk => vec![curve(
            "B_theory = 2KA0 + 12^(1/4) Gamma p0",
            &theory::bulk_modulus_affine,
            0,
        )],
    }
}

/// Draw every figure of the study into `dir`; returns what was written.
pub fn draw_all(input: &FigureInput, dir: &std::path::Path) -> Result<Vec<Drawn>, String> {
    let mut out = Vec::new();
    for (i, spec) in input.study.plots.iter().enumerate() {
        let s = stem(spec, i + 1);
        let built = figure(input, spec, &s).map_err(|e| format!("figure {s}: {e}"))?;
        // a figure without data is still drawn (an empty frame saying so),
        // and the report says why
        let (fig, notes) = built.unwrap_or_else(|| {
            (
                Figure::single(Panel::new("", "", "")),
                vec!["no data: no finished point or ensemble matches this figure's selection (families, mode, phase)".into()],
            )
        });
        write_figure(&fig, &dir.join(&s)).map_err(|e| format!("figure {s}: {e}"))?;
        out.push(Drawn {
            index: i,
            stem: s,
            notes,
        });
    }
    Ok(out)
}

/// The springs of one point's mode elements with modes of equal relaxation
/// time (relative `1e-9`: a degenerate eigenspace, whose split into modes
/// is arbitrary) summed, and springs at round-off (`<= 1e-10` of the
/// largest, uncoupled modes) left out of the log axis.
fn merged_elements(e: &ModeElements) -> Vec<(f64, f64)> {
    let mut pairs: Vec<(f64, f64)> = e
        .tau
        .iter()
        .zip(&e.spring)
        .filter(|(t, _)| **t > 0.0 && t.is_finite())
        .map(|(t, g)| (*t, *g))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (t, g) in pairs {
        match out.last_mut() {
            Some(last) if (t - last.0).abs() <= 1e-9 * t => last.1 += g,
            _ => out.push((t, g)),
        }
    }
    let gmax = out.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    out.retain(|p| p.1 > 1e-10 * gmax);
    out
}

/// The names of the study's families the figure selects, in study order.
fn selected_families<'a>(study: &'a Study, spec: &PlotSpec) -> Vec<&'a str> {
    study
        .tissues
        .iter()
        .map(|t| t.name.as_str())
        .filter(|n| selected(spec, n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(p0: &str) -> Study {
        let text = format!(
            "name = \"s\"\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\nnx = 5\np0 = {p0}\n[[plots]]\nkind = \"springs\"\n"
        );
        Study::from_toml(&text, "s.toml").unwrap()
    }

    #[test]
    fn schematics_of_the_fitted_models_use_the_papers_symbols() {
        assert_eq!(paper_symbol("E1"), "E_1");
        assert_eq!(paper_symbol("eta2"), "η_2");
        assert_eq!(paper_symbol("E"), "E_solid");
        assert_eq!(paper_symbol("E0"), "E_0");
        let spring = |s: &str| Element::Spring(s.into());
        let maxwell =
            |e: &str, eta: &str| Element::Series(vec![spring(e), Element::Dashpot(eta.into())]);
        // SLS: E2 in parallel with the Maxwell element (E1, eta1)
        assert_eq!(
            model_schematic("sls"),
            Some(Element::Parallel(vec![
                spring("E_2"),
                maxwell("E_1", "η_1")
            ]))
        );
        // Burgers: two Maxwell elements in parallel
        assert_eq!(
            model_schematic("burgers"),
            Some(Element::Parallel(vec![
                maxwell("E_1", "η_1"),
                maxwell("E_2", "η_2")
            ]))
        );
        assert_eq!(model_schematic("spring"), Some(spring("E_solid")));
        // Jeffreys: the SLS with a dashpot in parallel
        assert_eq!(
            model_schematic("jeffreys"),
            Some(Element::Parallel(vec![
                spring("E_2"),
                maxwell("E_1", "η_1"),
                Element::Dashpot("η_∞".into())
            ]))
        );
        assert_eq!(paper_symbol("eta_inf"), "η_∞");
        assert!(matches!(model_schematic("maxwell:3"), Some(Element::Parallel(b)) if b.len() == 4));
        assert_eq!(model_schematic("fractional"), None);
        assert_eq!(model_schematic("no such model"), None);
    }

    #[test]
    fn springs_closed_forms_are_not_drawn_above_p_c() {
        // regression: with only fluid p0 the dashed closed forms were drawn
        // from p0 down to p_c, i.e. negative
        let s = study("[3.8, 3.9]");
        assert!(closed_form_springs(&s, &s.plots[0], StrainMode::Shear).is_empty());
        let s = study("[3.5, 3.9]");
        let c = closed_form_springs(&s, &s.plots[0], StrainMode::Shear);
        assert_eq!(c.len(), 3);
        // reference styles: never a data colour, and distinct from each other
        assert!(c
            .iter()
            .all(|s| !crate::plot::PALETTE.contains(&s.style.colour)));
        assert!(c[0].style != c[1].style && c[1].style != c[2].style && c[0].style != c[2].style);
        assert!(c.iter().all(|s| s.y.iter().all(|&y| y >= -1e-12)));
    }
}
