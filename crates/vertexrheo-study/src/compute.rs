//! Computing the tissues and points of a study.

use super::points::{PointKey, TissueKey};
use super::schema::{Analysis, Method, Study, TilingKind, TissueFamily};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vertexrheo::fit::{fit, FitChoice, FitResult, ModuliData, Quality};
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::io::{tissue_from_json, tissue_to_json, Provenance};
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{
    hessian_phase, log_frequencies, oscillate, require_force_free, settling_time, sweep_linear,
    HessianPhase, LinearOptions, Phase, Spectrum, SpectrumOptions, TimeDomainParams,
};
use vertexrheo::solvers::{relax, RelaxParams, TilingClass};
use vertexrheo::t1::T1Params;
use vertexrheo::tiling::{disordered, hexagonal, DisorderedOptions, HexOptions};
use vertexrheo::tissue::Tissue;

/// Largest force (relative to `K A0^{3/2}`) accepted for probing.
pub const FORCE_FREE_TOLERANCE: f64 = 1e-9;

/// A fit, in a form that round-trips through the point files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSummary {
    /// Model name (`sls`, `burgers`, ..., or `spring`).
    pub model: String,
    /// Parameters (paper names: `E1`, `E2`, `eta1`, ...; `E` for `spring`).
    pub parameters: BTreeMap<String, f64>,
    /// Standard errors.
    pub stderr: BTreeMap<String, Option<f64>>,
    /// `tau_k = eta_k / E_k`.
    pub timescales: BTreeMap<String, f64>,
    /// RMS of the log residuals `ln(G_fit/G_data)` (a diagnostic; for
    /// `spring`, `max G'' / E`).
    pub rms_log_residual: f64,
    /// Rms relative residual per channel on the scale `|G*|`, the relative
    /// error of the loss peak, and whether all three are within
    /// [`vertexrheo::fit::QUALITY_THRESHOLD`] (see [`vertexrheo::fit::quality`]).
    pub quality: Quality,
}

/// The relaxation spectrum of a point as springs and dashpots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeElements {
    /// Relaxation time of each mode (`gamma0/(K A0)`).
    pub tau: Vec<f64>,
    /// Its spring `g_n` (`K A0`), in series with a dashpot `g_n tau_n`.
    pub spring: Vec<f64>,
    /// Equilibrium modulus `G_eq` (`K A0`).
    pub equilibrium: f64,
    /// The parallel dashpot `eta_inf` (`gamma0`).
    pub eta_inf: f64,
}

impl ModeElements {
    /// The elements of a spectrum.
    pub fn of(s: &Spectrum) -> Self {
        let (tau, spring) = s.relaxation_spectrum().into_iter().unzip();
        ModeElements {
            tau,
            spring,
            equilibrium: s.equilibrium_modulus(),
            eta_inf: s.high_frequency_viscosity(),
        }
    }
}

impl FitSummary {
    fn from_result(r: &FitResult) -> Self {
        FitSummary {
            model: r.model.clone(),
            parameters: r.parameters.0.iter().cloned().collect(),
            stderr: r.stderr.0.iter().cloned().collect(),
            timescales: r.timescales.0.iter().cloned().collect(),
            rms_log_residual: r.rms_log_residual,
            quality: r.quality,
        }
    }
}

/// Fit `model` to moduli (`None` for [`FitChoice::None`]).
pub fn fit_moduli(
    model: &FitChoice,
    omega: &[f64],
    storage: &[f64],
    loss: &[f64],
) -> Result<Option<FitSummary>, String> {
    match *model {
        FitChoice::None => Ok(None),
        FitChoice::Spring => {
            let n = storage.len().max(1) as f64;
            let mean = storage.iter().sum::<f64>() / n;
            let sd = (storage.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n).sqrt();
            Ok(Some(FitSummary {
                model: "spring".into(),
                parameters: BTreeMap::from([("E".to_string(), mean)]),
                stderr: BTreeMap::from([("E".to_string(), Some(sd / n.sqrt()))]),
                timescales: BTreeMap::new(),
                rms_log_residual: (loss.iter().cloned().fold(0.0, f64::max)
                    / mean.abs().max(f64::MIN_POSITIVE)),
                quality: Quality::measure(omega, storage, loss, |_| (mean, 0.0)),
            }))
        }
        FitChoice::Model(spec) => {
            let data = ModuliData {
                omega: omega.to_vec(),
                storage: storage.to_vec(),
                loss: loss.to_vec(),
            };
            let r = fit(&data, spec).map_err(|e| e.to_string())?;
            Ok(Some(FitSummary::from_result(&r)))
        }
    }
}

/// The result of one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Which point.
    pub key: PointKey,
    /// Phase from the Hessian spectrum (`None` above [`PHASE_MAX_DOFS`]).
    pub phase: Option<Phase>,
    /// Non-trivial zero modes.
    pub zero_modes: Option<usize>,
    /// Smallest non-trivial eigenvalue (`K A0`).
    pub lambda_min_nontrivial: Option<f64>,
    /// Method used.
    pub method: Method,
    /// Frequencies (`K A0/gamma`).
    pub omega: Vec<f64>,
    /// Storage modulus (`K A0`).
    pub storage: Vec<f64>,
    /// Loss modulus (`K A0`, `>= 0` dissipative).
    pub loss: Vec<f64>,
    /// Time method: whether every frequency reached the steady state.
    pub converged: bool,
    /// Fit of the phase's model.
    pub fit: Option<FitSummary>,
    /// Why the fit failed, if it did.
    pub fit_error: Option<String>,
    /// Cumulative density of states `(omega, N)` (shear points only).
    pub dos: Option<(Vec<f64>, Vec<f64>)>,
    /// The mode elements of the exact response (dense points):
    /// `G* = G_eq + i omega eta_inf + sum_n g_n i omega tau_n/(1 + i omega
    /// tau_n)` (`rheology::Spectrum::elements`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<ModeElements>,
    /// Why the point could not be computed (then the data are empty). A
    /// failed point is a finished point: reruns do not retry it, the merge
    /// leaves it out of the ensembles and lists it in the report.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// What the point was computed from (see [`super::definition`]);
    /// absent in files written before definitions were stored.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub definition: Option<serde_json::Value>,
    /// The digest of `definition`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl PointResult {
    /// The record of a point that failed.
    pub fn failed(key: &PointKey, message: String, method: Method) -> Self {
        PointResult {
            key: key.clone(),
            phase: None,
            zero_modes: None,
            lambda_min_nontrivial: None,
            method,
            omega: Vec::new(),
            storage: Vec::new(),
            loss: Vec::new(),
            converged: false,
            fit: None,
            fit_error: None,
            dos: None,
            elements: None,
            failure: Some(message),
            definition: None,
            digest: None,
        }
    }

    /// The stored definition and digest.
    pub fn stamp(&self) -> super::definition::Stamp {
        super::definition::Stamp {
            definition: self.definition.clone(),
            digest: self.digest.clone(),
        }
    }

    /// Record the definition the point was computed from.
    pub fn set_stamp(&mut self, def: &super::definition::Definition) {
        self.definition = Some(def.value.clone());
        self.digest = Some(def.digest.clone());
    }
}

fn model_params(fam: &TissueFamily, p0: f64) -> ModelParams {
    let mut m = ModelParams::default().with_p0(p0);
    if let Some(g) = fam.gamma {
        m.gamma = g;
    }
    if let Some(l) = fam.line_tension {
        m.line_tension = l;
    }
    m
}

/// The tiling options of a hexagonal tissue of a study (without its
/// pre-deformation, which is applied by the tiling when given).
pub fn hex_options(key: &TissueKey, fam: &TissueFamily) -> HexOptions {
    let d = HexOptions::default();
    HexOptions {
        nx: fam.nx.unwrap_or(d.nx),
        model: model_params(fam, key.p0),
        perturb: fam.perturb.unwrap_or(d.perturb),
        seed: key.seed,
        predeform: None,
        stress_free: fam.stress_free,
    }
}

/// Check the tiling options of every tissue of `fam` (all its `p0`, with
/// its first seed), so that a value no tiling accepts is an error when the
/// study is read, not a failed point.
pub fn validate_family(fam: &TissueFamily) -> Result<(), vertexrheo::tiling::TilingError> {
    for &p0 in &fam.p0 {
        let key = TissueKey {
            family: fam.name.clone(),
            p0,
            seed: fam.seeds.first().copied().unwrap_or(0),
            predeform: None,
        };
        match fam.kind {
            TilingKind::Hex => hex_options(&key, fam).validate()?,
            TilingKind::Disordered => disordered_options(&key, fam).validate()?,
        }
    }
    Ok(())
}

/// The tiling options of a disordered tissue of a study.
pub fn disordered_options(key: &TissueKey, fam: &TissueFamily) -> DisorderedOptions {
    let mut opts = DisorderedOptions {
        seed: key.seed,
        model: model_params(fam, key.p0),
        ..DisorderedOptions::default()
    };
    if let Some(n) = fam.cells {
        opts.cells = n;
    }
    if let Some(l) = fam.side {
        opts.side = l;
    }
    opts.exclusion = fam.exclusion;
    opts
}

/// The relaxation of a family's tissues: the tiling class's defaults
/// ([`RelaxParams::for_tiling`]) with the family's T1 settings.
pub fn relax_params(fam: &TissueFamily, class: TilingClass) -> RelaxParams {
    let mut p = RelaxParams::for_tiling(class);
    let on = fam.t1.unwrap_or(p.fire.t1.is_some());
    p.fire.t1 = on.then(|| {
        let d = T1Params::default();
        T1Params {
            threshold: fam.t1_threshold.unwrap_or(d.threshold),
            new_length_factor: fam.t1_new_length_factor.unwrap_or(d.new_length_factor),
            rule: fam.t1_rule.unwrap_or(d.rule),
            ..d
        }
    });
    p
}

/// Build (and relax, if asked) one tissue.
pub fn build_tissue(key: &TissueKey, fam: &TissueFamily) -> Result<(Tissue, Provenance), String> {
    let predeform = key
        .predeform
        .as_deref()
        .map(Predeformation::parse)
        .transpose()?;
    let model = model_params(fam, key.p0);
    let (mut t, relax_default, class, options) = match fam.kind {
        TilingKind::Hex => {
            let opts = HexOptions {
                model,
                predeform,
                ..hex_options(key, fam)
            };
            let t = hexagonal(&opts).map_err(|e| e.to_string())?;
            let v = serde_json::to_value(&opts).expect("options serialise");
            (t, opts.perturb > 0.0, TilingClass::Hexagonal, v)
        }
        TilingKind::Disordered => {
            let opts = disordered_options(key, fam);
            let mut t = disordered(&opts).map_err(|e| e.to_string())?;
            if let Some(pd) = predeform {
                t.deform(&pd.gradient()).map_err(|e| e.to_string())?;
            }
            let mut v = serde_json::to_value(&opts).expect("options serialise");
            // the distance actually used (the options hold `None` for the default)
            v["exclusion_distance"] = serde_json::json!(opts.exclusion_distance());
            (t, true, TilingClass::Disordered, v)
        }
    };
    let mut options = serde_json::json!({ "tiling": options });
    if fam.relax.unwrap_or(relax_default) {
        let params = relax_params(fam, class);
        let report = relax(&params, &mut t).map_err(|e| format!("relaxation: {e}"))?;
        options["relax"] = params.record(&report, &t);
    }
    let prov = Provenance {
        generator: format!("study:{}", key.family),
        command: String::new(),
        seed: Some(key.seed),
        version: env!("CARGO_PKG_VERSION").into(),
        options,
        ..Provenance::default()
    };
    Ok((t, prov))
}

/// Serialise a tissue for the store.
pub fn tissue_record(t: &Tissue, prov: &Provenance) -> serde_json::Value {
    serde_json::from_str(&tissue_to_json(t, prov)).expect("tissue JSON parses")
}

/// Restore a stored tissue.
pub fn tissue_from_record(v: &serde_json::Value, id: &str) -> Result<Tissue, String> {
    tissue_from_json(&v.to_string(), id)
        .map(|(t, _)| t)
        .map_err(|e| e.to_string())
}

/// Largest system (degrees of freedom, two per vertex) whose phase a point
/// decides from the dense Hessian spectrum (non-trivial zero modes: fluid;
/// a negative eigenvalue: unstable) when its moduli come from the Krylov
/// or sparse back end (above [`vertexrheo::rheology::DENSE_MAX_DOFS`]): 6400, a disordered
/// tiling of 1600 cells (its eigendecomposition takes about 40 s and 1.5 GB
/// on one core); larger systems have no phase (`None`).
pub const PHASE_MAX_DOFS: usize = 6400;

/// Compute one point on a (force-free) tissue.
pub fn compute_point(study: &Study, key: &PointKey, t: &Tissue) -> Result<PointResult, String> {
    let a: &Analysis = &study.analysis;
    let f = &study.frequencies;
    let omegas = log_frequencies(f.min, f.max, f.points).map_err(|e| e.to_string())?;
    require_force_free(t, FORCE_FREE_TOLERANCE).map_err(|e| e.to_string())?;
    let dofs = 2 * t.n_vertices();
    // the full spectrum where it is affordable: phase, density of states
    // and mode elements (the fits' constants), the moduli as a modal sum
    let dense = dofs <= vertexrheo::rheology::DENSE_MAX_DOFS;
    // the phase (and density of states) from the Hessian spectrum up to
    // PHASE_MAX_DOFS; the moduli of a system above DENSE_MAX_DOFS still
    // come from the Krylov (or, with internal dissipation, sparse) back end
    let spectrum = if dense {
        Some(
            Spectrum::compute(t, key.mode, &SpectrumOptions::default())
                .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    // above the dense size, the phase from the Hessian's eigenvalues alone
    let phase_only = if spectrum.is_none() && dofs <= PHASE_MAX_DOFS {
        Some(
            hessian_phase(
                &vertexrheo::model::hessian(t),
                SpectrumOptions::default().zero_tolerance,
            )
            .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    let summary = spectrum
        .as_ref()
        .map(|s| HessianPhase {
            phase: s.phase,
            zero_modes: s.zero_modes,
            lambda_min_nontrivial: s.lambda_min_nontrivial,
        })
        .or(phase_only);
    let (storage, loss, converged) = match a.method {
        Method::Linear => {
            let (s, l): (Vec<f64>, Vec<f64>) = match &spectrum {
                Some(sp) => omegas
                    .iter()
                    .map(|&w| {
                        let g = sp.modulus(w);
                        (g.re, g.im)
                    })
                    .unzip(),
                None => {
                    let sw = sweep_linear(t, key.mode, &omegas, &LinearOptions::default())
                        .map_err(|e| e.to_string())?;
                    sw.points.iter().map(|p| (p.storage, p.loss)).unzip()
                }
            };
            (s, l, true)
        }
        Method::Time => {
            let mut s = Vec::new();
            let mut l = Vec::new();
            let mut ok = true;
            for &w in &omegas {
                let mut params = TimeDomainParams {
                    sample: a.sample,
                    ..TimeDomainParams::default()
                };
                // the settling time from the exact spectrum when it is at
                // hand (else the protocol's Lanczos estimate)
                if let Some(sp) = &spectrum {
                    params.settle_time = Some(settling_time(
                        &sp.relaxation_spectrum(),
                        sp.affine_modulus,
                        w,
                        params.rel_tol,
                    ));
                }
                let r = oscillate(t, key.mode, w, &params).map_err(|e| e.to_string())?;
                s.push(r.storage);
                l.push(r.loss);
                ok &= r.converged;
            }
            (s, l, ok)
        }
    };
    let phase = summary.map(|s| s.phase);
    let model = match phase {
        Some(Phase::Fluid) => a.fit_fluid.get(key.mode),
        Some(Phase::Unstable) => &FitChoice::None,
        _ => a.fit_solid.get(key.mode),
    };
    let (fit, fit_error) = match fit_moduli(model, &omegas, &storage, &loss) {
        Ok(f) => (f, None),
        Err(e) => (None, Some(e)),
    };
    let dos = match (&spectrum, key.mode) {
        (Some(sp), StrainMode::Shear) => Some(sp.dos()),
        _ => None,
    };
    Ok(PointResult {
        key: key.clone(),
        phase,
        zero_modes: summary.map(|s| s.zero_modes),
        lambda_min_nontrivial: summary.and_then(|s| s.lambda_min_nontrivial),
        method: a.method,
        omega: omegas,
        storage,
        loss,
        converged,
        fit,
        fit_error,
        dos,
        elements: spectrum.as_ref().map(ModeElements::of),
        failure: None,
        definition: None,
        digest: None,
    })
}

impl FitSummary {
    /// `(G', G'')` of the fitted model at `omega`; `None` when the model is
    /// unknown or a stored constant is missing or not physical (e.g. a
    /// negative viscosity in a hand-edited file: [`vertexrheo::fit::Model::check_params`]).
    pub fn modulus(&self, omega: f64) -> Option<(f64, f64)> {
        if self.model == "spring" {
            return self.parameters.get("E").map(|e| (*e, 0.0));
        }
        let model: vertexrheo::fit::Model = self.model.parse().ok()?;
        let values: Option<Vec<f64>> = model
            .param_names()
            .iter()
            .map(|n| self.parameters.get(n).copied())
            .collect();
        model.try_modulus(&values?, omega).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vertexrheo::fit::Model;

    #[test]
    fn a_stored_fit_with_an_unphysical_constant_has_no_modulus() {
        let omega: Vec<f64> = (0..12).map(|k| 10f64.powf(-3.0 + 0.5 * k as f64)).collect();
        let truth = [0.8, 0.3, 2.0, 0.01];
        let (storage, loss): (Vec<f64>, Vec<f64>) = omega
            .iter()
            .map(|&w| Model::Jeffreys.modulus(&truth, w))
            .unzip();
        let jeffreys = "jeffreys".parse().unwrap();
        let mut s = fit_moduli(&jeffreys, &omega, &storage, &loss)
            .unwrap()
            .unwrap();
        assert_eq!(s.model, "jeffreys");
        let (gp, gpp) = s.modulus(10.0).unwrap();
        let (ep, epp) = Model::Jeffreys.modulus(&truth, 10.0);
        assert!((gp / ep - 1.0).abs() < 1e-6 && (gpp / epp - 1.0).abs() < 1e-6);
        s.parameters.insert("eta_inf".into(), -0.01);
        assert_eq!(s.modulus(10.0), None);
    }
}
