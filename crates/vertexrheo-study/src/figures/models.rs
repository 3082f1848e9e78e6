//! Ensemble means fitted by several models (paper Fig. S11: SLS, then SLS
//! with one and two more Maxwell elements in parallel; Fig. S12: the
//! fractional SLS, whose springpot exponent is the anomalous slope of G'').

use super::{families, Built, FigureInput};
use crate::compute::fit_moduli;
use crate::plot::{moduli_panel_for, ModuliCurve};
use crate::schema::PlotSpec;
use vertexrheo::geometry::StrainMode;

/// Default models: the SLS (`maxwell:1`) and one and two extra elements.
const DEFAULT_MODELS: [&str; 3] = ["sls", "maxwell:2", "maxwell:3"];

/// One row per selected family (its ensemble nearest the spec's `p0`), one
/// panel per model.
pub(super) fn fits(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let models: Vec<String> = if spec.models.is_empty() {
        DEFAULT_MODELS.iter().map(|s| s.to_string()).collect()
    } else {
        spec.models.clone()
    };
    let sym = if mode == StrainMode::Shear { "G" } else { "B" };
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for fam in families(input.study, spec) {
        let mut best = None;
        for f in input
            .fits
            .iter()
            .filter(|f| f.ensemble.mode == mode && f.ensemble.family == fam.name)
            .filter(|f| spec.phase.is_none() || f.ensemble.phase == spec.phase)
        {
            let d = spec.p0.map_or(0.0, |p| (f.ensemble.p0 - p).abs());
            if best.as_ref().is_none_or(|(_, b)| d < *b) {
                best = Some((f, d));
            }
        }
        let Some((ens, _)) = best else { continue };
        let omega = ens.ensemble.omega().to_vec();
        for m in &models {
            // a model that cannot be fitted (e.g. too few frequencies for
            // its parameters) is a note, not the end of the merge
            let choice: vertexrheo::fit::FitChoice = m.parse().map_err(|e| format!("{e}"))?;
            let fit = match fit_moduli(&choice, &omega, &ens.storage, &ens.loss) {
                Ok(Some(f)) => f,
                Ok(None) => continue,
                Err(e) => {
                    notes.push(format!(
                        "`{}` p0 = {}, {m}: fit failed: {e}",
                        ens.ensemble.family, ens.ensemble.p0
                    ));
                    continue;
                }
            };
            let grid = super::fine_grid(&omega);
            let curve: Option<(Vec<f64>, Vec<f64>)> = grid
                .iter()
                .map(|&w| fit.modulus(w))
                .collect::<Option<Vec<_>>>()
                .map(|v| v.into_iter().unzip());
            let params = fit
                .parameters
                .iter()
                .map(|(k, v)| format!("{k} = {v:.4e}"))
                .collect::<Vec<_>>()
                .join(", ");
            let q = &fit.quality;
            notes.push(format!(
                "`{}` p0 = {} ({} members), {m}: rms log residual {:.4}; quality {} (rms relative residual G' {:.4}, G'' {:.4}, loss peak error {:.4}); {params}",
                ens.ensemble.family,
                ens.ensemble.p0,
                ens.ensemble.members.len(),
                fit.rms_log_residual,
                if q.good { "good" } else { "poor" },
                q.storage,
                q.loss,
                q.peak
            ));
            let many = ens.ensemble.members.len() > 1;
            let c = ModuliCurve {
                label: format!("{} p0 = {}", ens.ensemble.family, ens.ensemble.p0),
                omega: omega.clone(),
                storage: ens.storage.clone(),
                loss: ens.loss.clone(),
                storage_err: many.then(|| ens.storage_bars(spec.error_bars).to_vec()),
                loss_err: many.then(|| ens.loss_bars(spec.error_bars).to_vec()),
                fit: curve.map(|(s, l)| (grid.clone(), s, l)),
            };
            let panel = moduli_panel_for(
                &format!(
                    "{} {m} (rms log residual {:.3}{})",
                    fam.name,
                    fit.rms_log_residual,
                    if fit.quality.good { "" } else { ", poor fit" }
                ),
                &[c],
                sym,
            );
            // the paper's insets: the model's spring-dashpot network
            panels.push(match super::model_schematic(&fit.model) {
                Some(e) => panel.with_inset(super::schematic_inset(&e)),
                None => panel,
            });
        }
    }
    Ok(super::grid(panels, models.len().max(1)).map(|f| (f, notes)))
}
