//! `report.md`: each figure with its key numbers.

use super::ensemble::phase_name;
use super::merge::{EnsembleFit, PhaseRow};
use super::schema::{PlotKind, Study};
use super::schema::{TilingKind, TissueFamily};
use super::transition::transition;
use std::fmt::Write;

fn fmt(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 && x.abs() < 1e4 {
        format!("{x:.5}")
    } else {
        format!("{x:.4e}")
    }
}

/// The settings that decide where a family's transition lies (the issue
/// 14 measurement: `p_c` moves by 0.06 with the RSA exclusion distance and
/// by 0.01 with the T1 threshold), for every sentence quoting it.
pub fn transition_settings(fam: &TissueFamily) -> String {
    let class = match fam.kind {
        TilingKind::Hex => vertexrheo::solvers::TilingClass::Hexagonal,
        TilingKind::Disordered => vertexrheo::solvers::TilingClass::Disordered,
    };
    let relax = super::compute::relax_params(fam, class);
    let t1 = match relax.fire.t1 {
        Some(t1) => format!(
            "T1 threshold {} sqrt(A0), new junction {} sqrt(A0), {} rule",
            t1.threshold,
            fmt(t1.threshold * t1.new_length_factor),
            match t1.rule {
                vertexrheo::t1::T1Rule::Flip => "flip",
                vertexrheo::t1::T1Rule::TwoStage => "two-stage",
            }
        ),
        None => "no T1 transitions".into(),
    };
    match fam.kind {
        TilingKind::Disordered => {
            let key = super::points::TissueKey {
                family: fam.name.clone(),
                p0: fam.p0[0],
                seed: 0,
                predeform: None,
            };
            let o = super::compute::disordered_options(&key, fam);
            let a0 = o.side * o.side / o.cells as f64;
            format!(
                "Settings: N = {} cells, RSA exclusion distance {} sqrt(A0) ({} in box units, box {}), {t1}, {} seeds per p0.",
                o.cells,
                fmt(o.exclusion_distance() / a0.sqrt()),
                fmt(o.exclusion_distance()),
                o.side,
                fam.seeds.len()
            )
        }
        TilingKind::Hex => format!(
            "Settings: hexagonal, perturbation {} sqrt(A0), {t1}, {} seeds per p0.",
            fam.perturb.unwrap_or(0.0),
            fam.seeds.len()
        ),
    }
}

/// The report text.
pub fn report(
    study: &Study,
    fits: &[EnsembleFit],
    phases: &[PhaseRow],
    drawn: &[super::figures::Drawn],
    points: &[super::compute::PointResult],
    protocols: &[super::protocols::ProtocolPoint],
) -> String {
    let n_points = points.len();
    let mut s = String::new();
    let _ = writeln!(s, "# Study `{}`\n", study.name);
    if !study.description.is_empty() {
        let _ = writeln!(s, "{}\n", study.description);
    }
    let f = &study.frequencies;
    if !study.analysis.modes.is_empty() {
        let _ = writeln!(
        s,
        "{} points; {} frequencies from {} to {} K A0/gamma; method {:?}. Units: moduli and springs K A0, dashpots gamma, times gamma/(K A0). G'' >= 0 is dissipation.\n",
        n_points, f.points, f.min, f.max, study.analysis.method
    );
    }
    let failed: Vec<_> = points
        .iter()
        .filter_map(|p| p.failure.as_ref().map(|f| (p.key.id(), f)))
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(
            s,
            "## Failed points ({} of {n_points}; left out of ensembles and fits)\n",
            failed.len()
        );
        for (id, f) in failed {
            let _ = writeln!(s, "- `{id}`: {f}");
        }
        s.push('\n');
    }
    if !study.protocols.is_empty() {
        let _ = writeln!(
            s,
            "## Protocol points\n\n{} protocol points (`data/protocol-<name>.csv`; times gamma0/(K A0), G(t) and stresses K A0, J(t) 1/(K A0), viscosities gamma0).\n",
            protocols.len()
        );
        let _ = writeln!(
            s,
            "| protocol | kind | mode | points | failed |\n|---|---|---|---|---|"
        );
        for spec in &study.protocols {
            let mine: Vec<_> = protocols
                .iter()
                .filter(|p| p.key.protocol == spec.name)
                .collect();
            let _ = writeln!(
                s,
                "| {} | {:?} | {} | {} | {} |",
                spec.name,
                spec.kind,
                spec.mode().name(),
                mine.len(),
                mine.iter().filter(|p| p.failure.is_some()).count()
            );
        }
        s.push('\n');
        for p in protocols {
            if let Some(f) = &p.failure {
                let _ = writeln!(s, "- failed `{}`: {f}", p.key.id());
            }
        }
    }
    for d in drawn {
        let (i, name) = (&d.index, &d.stem);
        let spec = &study.plots[*i];
        let _ = writeln!(
            s,
            "## Figure {}: {}\n",
            i + 1,
            if spec.caption.is_empty() {
                name.as_str()
            } else {
                spec.caption.as_str()
            }
        );
        let _ = writeln!(
            s,
            "![{name}](figures/{name}.png)\n\n[SVG](figures/{name}.svg)\n"
        );
        for n in &d.notes {
            let _ = writeln!(s, "- {n}");
        }
        let bars = matches!(spec.kind, PlotKind::Moduli | PlotKind::Fits);
        if bars {
            let _ = writeln!(s, "- {}", spec.error_bars.caption());
        }
        if !d.notes.is_empty() || bars {
            s.push('\n');
        }
        match spec.kind {
            _ if spec.kind.reads_tissues() || spec.kind.protocol().is_some() => {}
            PlotKind::FluidFraction => {
                let _ = writeln!(s, "| family | p0 | pre-deformation | members | fluid | fraction |\n|---|---|---|---|---|---|");
                for r in phases
                    .iter()
                    .filter(|r| spec.tissues.is_empty() || spec.tissues.contains(&r.family))
                {
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {} | {} | {} |",
                        r.family,
                        r.p0,
                        r.predeform.as_deref().unwrap_or("none"),
                        r.members,
                        r.fluid,
                        fmt(r.fluid_fraction())
                    );
                }
                let mut fams: Vec<(&str, &Option<String>)> = phases
                    .iter()
                    .map(|r| (r.family.as_str(), &r.predeform))
                    .collect();
                fams.dedup();
                let _ = writeln!(
                    s,
                    "\nTransition (fluid fraction 1/2) of each family: `p_c` is interpolated only next to a mixed ensemble, with a bootstrap error over members ({} resamples); otherwise the sampled bracket or bound is given.\n\n| family | pre-deformation | p_c | bootstrap error | estimate | settings |\n|---|---|---|---|---|---|",
                    super::transition::BOOTSTRAP_RESAMPLES
                );
                for (fam, pd) in fams {
                    let settings = study
                        .tissues
                        .iter()
                        .find(|t| t.name == fam)
                        .map(transition_settings)
                        .unwrap_or_default();
                    if let Some(t) = transition(phases, fam, pd) {
                        let (value, error) = match &t {
                            super::transition::Transition::Interpolated { p_c, error, .. } => (
                                format!("{p_c:.3}"),
                                error.map(|e| format!("{e:.3}")).unwrap_or_default(),
                            ),
                            _ => (String::new(), String::new()),
                        };
                        let _ = writeln!(
                            s,
                            "| {fam} | {} | {value} | {error} | {} | {} |",
                            pd.as_deref().unwrap_or("none"),
                            t.describe(),
                            settings.trim_start_matches("Settings: ")
                        );
                    }
                }
                s.push('\n');
            }
            PlotKind::Dos
            | PlotKind::Slopes
            | PlotKind::SystemSize
            | PlotKind::SlowModes
            | PlotKind::Elements => {}
            _ => {
                let mode = spec.mode.unwrap_or(vertexrheo::geometry::StrainMode::Shear);
                let _ = writeln!(s, "| family | p0 | pre-deformation | phase | members | model | fit quality | parameters |\n|---|---|---|---|---|---|---|---|");
                let mut poor = 0;
                for e in fits.iter().filter(|e| {
                    e.ensemble.mode == mode
                        && (spec.tissues.is_empty() || spec.tissues.contains(&e.ensemble.family))
                        && (spec.phase.is_none() || e.ensemble.phase == spec.phase)
                }) {
                    let en = &e.ensemble;
                    let quality = match &e.fit {
                        Some(ft) => {
                            poor += usize::from(!ft.quality.good);
                            format!(
                                "{} (G' {}, G'' {}, peak {})",
                                if ft.quality.good { "good" } else { "**poor**" },
                                fmt(ft.quality.storage),
                                fmt(ft.quality.loss),
                                fmt(ft.quality.peak)
                            )
                        }
                        None => String::new(),
                    };
                    let (model, params) = match &e.fit {
                        Some(ft) => (
                            ft.model.clone(),
                            ft.parameters
                                .iter()
                                .chain(ft.timescales.iter())
                                .map(|(k, v)| format!("{k} = {}", fmt(*v)))
                                .collect::<Vec<_>>()
                                .join(", "),
                        ),
                        None => ("none".into(), e.fit_error.clone().unwrap_or_default()),
                    };
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {} | {} | {} | {} | {} |",
                        en.family,
                        en.p0,
                        en.predeform.as_deref().unwrap_or("none"),
                        en.phase.map(phase_name).unwrap_or("unknown"),
                        en.members.len(),
                        model,
                        quality,
                        params
                    );
                }
                let _ = writeln!(
                    s,
                    "\nFit quality: rms relative residual of G' and G'' on the scale |G*| of each frequency, and the relative error of the loss peak height; a fit is poor when one of them exceeds {} ({poor} here; drawn with open markers in the constants figures, its constants are not to be read as the data's).",
                    vertexrheo::fit::QUALITY_THRESHOLD
                );
                s.push('\n');
            }
        }
    }
    let _ = writeln!(
        s,
        "Data: `data/*.csv` (raw members, ensemble means with standard errors, fitted constants, phases); points: `points/*.json`; tissues: `tissues/*.json`; VTK snapshots of the drawn tissues (ParaView): `snapshots/`."
    );
    s
}
