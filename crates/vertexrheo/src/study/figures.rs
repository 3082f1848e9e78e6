//! The figures of a study, drawn from the merged data.

use super::compute::PointResult;
use super::ensemble::phase_name;
use super::merge::{EnsembleFit, PhaseRow};
use super::schema::{PlotKind, PlotSpec, Study, TilingKind};
use crate::geometry::StrainMode;
use crate::plot::{
    moduli_panel_for, write_figure, xy_panel, Figure, Marker, ModuliCurve, Scale, Series,
    SeriesStyle,
};
use crate::theory::{self, HexParams};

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

fn selected(p: &PlotSpec, family: &str) -> bool {
    p.tissues.is_empty() || p.tissues.iter().any(|t| t == family)
}

fn symbol(mode: StrainMode) -> &'static str {
    match mode {
        StrainMode::Shear => "G",
        StrainMode::Bulk => "B",
    }
}

fn fine_grid(omega: &[f64]) -> Vec<f64> {
    let (a, b) = (omega[0].ln(), omega[omega.len() - 1].ln());
    (0..120)
        .map(|i| (a + (b - a) * i as f64 / 119.0).exp())
        .collect()
}

/// Build the figure of one plot spec (`None` if it has no data).
pub fn figure(
    study: &Study,
    spec: &PlotSpec,
    fits: &[EnsembleFit],
    points: &[PointResult],
    phases: &[PhaseRow],
) -> Option<Figure> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let sym = symbol(mode);
    let sel: Vec<&EnsembleFit> = fits
        .iter()
        .filter(|f| f.ensemble.mode == mode && selected(spec, &f.ensemble.family))
        .collect();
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
                    ModuliCurve {
                        label: format!("{} {}", e.family, e.label()),
                        omega: e.omega().to_vec(),
                        storage: f.storage.clone(),
                        loss: f.loss.clone(),
                        storage_err: err.then(|| f.storage_sem.clone()),
                        loss_err: err.then(|| f.loss_sem.clone()),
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
            let mut series = Vec::new();
            for (i, f) in sel.iter().enumerate() {
                let Some(ft) = &f.fit else { continue };
                let (Some(e1), Some(tau)) = (ft.parameters.get("E1"), ft.timescales.get("tau1"))
                else {
                    continue;
                };
                let x: Vec<f64> = f.ensemble.omega().iter().map(|w| w * tau).collect();
                let s: Vec<f64> = f.storage.iter().map(|g| g / e1).collect();
                let l: Vec<f64> = f.loss.iter().map(|g| g / e1).collect();
                let lab = f.ensemble.label();
                series.push(Series::new(
                    format!("{sym}'/E1 {lab}"),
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
            xy_panel(
                &title,
                "omega eta1/E1",
                &format!("{sym}'/E1 (filled), {sym}''/E1 (open)"),
                Scale::Log,
                Scale::Log,
                series,
            )
        }
        PlotKind::Springs | PlotKind::Dashpots | PlotKind::Timescales => {
            let names: &[&str] = match spec.kind {
                PlotKind::Springs => &["E", "E1", "E2"],
                PlotKind::Dashpots => &["eta1", "eta2"],
                _ => &["tau1", "tau2"],
            };
            let mut series = Vec::new();
            let mut colour = 0;
            let families: Vec<&str> = study
                .tissues
                .iter()
                .map(|t| t.name.as_str())
                .filter(|n| selected(spec, n))
                .collect();
            for fam in &families {
                for name in names {
                    let mut x = Vec::new();
                    let mut y = Vec::new();
                    let mut err = Vec::new();
                    for f in sel.iter().filter(|f| f.ensemble.family == *fam) {
                        let Some(ft) = &f.fit else { continue };
                        let v = ft.parameters.get(*name).or(ft.timescales.get(*name));
                        if let Some(v) = v {
                            x.push(f.ensemble.p0);
                            y.push(*v);
                            err.push(ft.stderr.get(*name).copied().flatten().unwrap_or(0.0));
                        }
                    }
                    if !x.is_empty() {
                        series.push(
                            Series::new(
                                format!("{name} {fam}"),
                                x,
                                y,
                                SeriesStyle::line_markers(colour, Marker::Circle),
                            )
                            .with_err(err),
                        );
                        colour += 1;
                    }
                }
            }
            if spec.kind == PlotKind::Springs {
                series.extend(closed_form_springs(study, spec, mode, colour));
            }
            if series.is_empty() {
                return None;
            }
            let (ylabel, yscale) = match spec.kind {
                PlotKind::Springs => ("spring constant [K A0]", Scale::Linear),
                PlotKind::Dashpots => ("dashpot constant [gamma]", Scale::Log),
                _ => ("timescale [gamma/(K A0)]", Scale::Log),
            };
            xy_panel(&title, "p0", ylabel, Scale::Linear, yscale, series)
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
        PlotKind::Dos => {
            let mut series = Vec::new();
            for (i, p) in points
                .iter()
                .filter(|p| p.key.mode == StrainMode::Shear && selected(spec, &p.key.tissue.family))
                .enumerate()
            {
                let Some((w, n)) = &p.dos else { continue };
                let phase = p.phase.map(phase_name).unwrap_or("?");
                let style = if p.phase == Some(crate::rheology::Phase::Fluid) {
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

fn closed_form_springs(
    study: &Study,
    spec: &PlotSpec,
    mode: StrainMode,
    colour0: usize,
) -> Vec<Series> {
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
    let gamma = fam.gamma.unwrap_or(crate::model::DEFAULT_GAMMA);
    let pc = theory::p_c();
    let lo = hexes
        .iter()
        .flat_map(|t| t.p0.iter())
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let p0s: Vec<f64> = (0..50).map(|i| lo + (pc - lo) * i as f64 / 49.0).collect();
    let hp = |p0: f64| HexParams::new(1.0, 1.0, gamma, p0).expect("valid closed-form parameters");
    let curve = |name: &str, f: &dyn Fn(&HexParams) -> f64, c: usize| {
        Series::new(
            name.to_string(),
            p0s.clone(),
            p0s.iter().map(|&p| f(&hp(p))).collect(),
            SeriesStyle::dashed(c),
        )
    };
    match mode {
        StrainMode::Shear => vec![
            curve(
                "E1 + E2 = G_affine (closed form)",
                &theory::shear_modulus_affine,
                colour0,
            ),
            curve(
                "E2 = G'(0) exact (closed form)",
                &theory::hex_shear_relaxed_modulus,
                colour0 + 1,
            ),
            curve(
                "E2 Murisic, paper Eq. Gquasi",
                &|h| theory::e2_quasistatic_murisic(h).unwrap_or(f64::NAN),
                colour0 + 2,
            ),
        ],
        StrainMode::Bulk => vec![curve(
            "B_theory = 2KA0 + 12^(1/4) Gamma p0",
            &theory::bulk_modulus_affine,
            colour0,
        )],
    }
}

/// Draw every figure of the study into `dir`; returns the stems written.
pub fn draw_all(
    study: &Study,
    dir: &std::path::Path,
    fits: &[EnsembleFit],
    points: &[PointResult],
    phases: &[PhaseRow],
) -> Result<Vec<(usize, String)>, String> {
    let mut out = Vec::new();
    for (i, spec) in study.plots.iter().enumerate() {
        let s = stem(spec, i + 1);
        if let Some(fig) = figure(study, spec, fits, points, phases) {
            write_figure(&fig, &dir.join(&s)).map_err(|e| format!("figure {s}: {e}"))?;
            out.push((i, s));
        }
    }
    Ok(out)
}
