//! Protocol points of a study: the nonlinear protocols of
//! [`vertexrheo::rheology`] (step strain, creep, quasistatic strain, LAOS,
//! steady shear) run on the study's tissues, one point per tissue and
//! parameter value, stored in `protocols/` beside the moduli points and
//! checked, resumed and sharded like them.
//!
//! ```toml
//! [[protocols]]
//! name = "relax"                 # label (file names, figures)
//! kind = "step"                  # step | creep | quasistatic | laos | flow
//! tissues = ["hex"]              # families (default all)
//! mode = "shear"                 # default shear
//! values = [1e-7, 0.05, 0.2]     # step: strains E0; creep: stresses S0
//! linear = true                  # also store the exact linear prediction
//! [protocols.params]             # the protocol's parameter struct
//! t_max = 50.0
//! ```
//!
//! A point's definition is the tissue's, the mode, the protocol's kind and
//! its parameters with every default filled in (so a changed default is a
//! changed definition), the value and `linear`.

use super::definition::{tissue_value, Definition};
use super::points::TissueKey;
use super::schema::{Study, TissueFamily};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use vertexrheo::fit::{fit_flow_curve, FlowCurveData, FlowModel};
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::{
    analyse_quasistatic, creep, creep_compliance_discrete, flow, laos, onset_amplitude,
    quasistatic, relaxation_modulus, relaxation_modulus_discrete, step_strain, CreepEnd,
    CreepParams, FlowParams, FlowPoint, LaosParams, LaosRow, Phase, QuasistaticAnalysis,
    QuasistaticParams, QuasistaticStep, Retardation, Spectrum, SpectrumOptions, StepStrainParams,
    DENSE_MAX_DOFS,
};
use vertexrheo::tissue::Tissue;

/// Kinds of protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProtocolKind {
    /// Step strain: `G(t)` ([`vertexrheo::rheology::step_strain`]).
    Step,
    /// Creep under an imposed stress: `J(t)` ([`vertexrheo::rheology::creep`]).
    Creep,
    /// Quasistatic strain with T1s ([`vertexrheo::rheology::quasistatic`]).
    Quasistatic,
    /// Large-amplitude oscillatory shear ([`vertexrheo::rheology::laos`]; the
    /// amplitudes are in its parameters).
    Laos,
    /// Steady shear, the flow curve ([`vertexrheo::rheology::flow`]; the rates
    /// are in its parameters), with a Herschel–Bulkley fit.
    Flow,
}

impl ProtocolKind {
    /// What `values` sweep (`None`: the kind takes no values).
    pub fn value_name(self) -> Option<&'static str> {
        match self {
            ProtocolKind::Step => Some("strain"),
            ProtocolKind::Creep => Some("stress"),
            ProtocolKind::Quasistatic | ProtocolKind::Laos | ProtocolKind::Flow => None,
        }
    }
}

fn yes() -> bool {
    true
}

/// One protocol entry of a study file (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProtocolSpec {
    /// Label (letters, digits, `-`, `_`).
    pub name: String,
    /// Kind of protocol.
    pub kind: ProtocolKind,
    /// Families it runs on (default all).
    #[serde(default)]
    pub tissues: Vec<String>,
    /// Strain mode (default shear).
    #[serde(default)]
    pub mode: Option<StrainMode>,
    /// Step: the strains `E0`; creep: the stresses `S0` (one point each;
    /// default: the parameters' own value). Other kinds take none.
    #[serde(default)]
    pub values: Vec<f64>,
    /// Also compute the exact linear prediction from the dense spectrum
    /// (step: `G(t)`, creep: `J(t)`, quasistatic: `G_eq`), for systems up
    /// to the dense size (default true).
    #[serde(default = "yes")]
    pub linear: bool,
    /// The protocol's parameters (the fields of its parameter struct, e.g.
    /// `rheology::StepStrainParams`; unset fields take its defaults).
    #[serde(default)]
    pub params: toml::Table,
}

/// The typed parameters of a protocol entry.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ProtocolParams {
    /// Step strain.
    Step(StepStrainParams),
    /// Creep.
    Creep(CreepParams),
    /// Quasistatic strain.
    Quasistatic(QuasistaticParams),
    /// LAOS.
    Laos(LaosParams),
    /// Steady shear.
    Flow(FlowParams),
}

impl ProtocolSpec {
    /// The mode (default shear).
    pub fn mode(&self) -> StrainMode {
        self.mode.unwrap_or(StrainMode::Shear)
    }

    /// Whether the entry runs on family `name`.
    pub fn selects(&self, name: &str) -> bool {
        self.tissues.is_empty() || self.tissues.iter().any(|t| t == name)
    }

    /// The parameters of value number `index` (checked).
    pub fn params_of(&self, index: usize) -> Result<ProtocolParams, String> {
        let table = toml::Value::Table(self.params.clone());
        let value = self.values.get(index).copied();
        let bad = |e: toml::de::Error| {
            format!(
                "protocols '{}': params: {}",
                self.name,
                e.to_string().trim().replace('\n', " ")
            )
        };
        let p = match self.kind {
            ProtocolKind::Step => {
                let mut p: StepStrainParams = table.try_into().map_err(bad)?;
                if let Some(v) = value {
                    p.strain = v;
                }
                p.validate().map_err(|e| e.to_string())?;
                ProtocolParams::Step(p)
            }
            ProtocolKind::Creep => {
                let mut p: CreepParams = table.try_into().map_err(bad)?;
                if let Some(v) = value {
                    p.stress = v;
                }
                p.validate().map_err(|e| e.to_string())?;
                ProtocolParams::Creep(p)
            }
            ProtocolKind::Quasistatic => {
                let p: QuasistaticParams = table.try_into().map_err(bad)?;
                p.validate().map_err(|e| e.to_string())?;
                ProtocolParams::Quasistatic(p)
            }
            ProtocolKind::Laos => {
                let p: LaosParams = table.try_into().map_err(bad)?;
                p.validate().map_err(|e| e.to_string())?;
                ProtocolParams::Laos(p)
            }
            ProtocolKind::Flow => {
                if self.mode() != StrainMode::Shear {
                    return Err("a flow protocol needs mode = \"shear\"".into());
                }
                let p: FlowParams = table.try_into().map_err(bad)?;
                p.validate().map_err(|e| e.to_string())?;
                ProtocolParams::Flow(p)
            }
        };
        Ok(p)
    }

    /// Number of points per tissue.
    pub fn count(&self) -> usize {
        self.values.len().max(1)
    }

    /// Check the entry against the study's families.
    pub fn validate(&self, families: &[TissueFamily]) -> Result<(), String> {
        let ok = !self.name.is_empty()
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if !ok {
            return Err(format!(
                "protocol name '{}' must be letters, digits, '-' or '_'",
                self.name
            ));
        }
        if let Some(bad) = self
            .tissues
            .iter()
            .find(|n| !families.iter().any(|f| &f.name == *n))
        {
            return Err(format!(
                "protocols '{}': unknown tissue family '{bad}'",
                self.name
            ));
        }
        if self.kind.value_name().is_none() && !self.values.is_empty() {
            return Err(format!(
                "protocols '{}': a {:?} protocol takes no values (set its parameters in [protocols.params])",
                self.name, self.kind
            ));
        }
        for k in 0..self.count() {
            self.params_of(k)
                .map_err(|e| format!("protocols '{}': {e}", self.name))?;
        }
        Ok(())
    }
}

/// One protocol point: a tissue, a protocol entry and a value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProtocolKey {
    /// The tissue.
    pub tissue: TissueKey,
    /// The protocol entry's name.
    pub protocol: String,
    /// Index into its values (0 without values).
    pub index: usize,
}

impl ProtocolKey {
    /// File-name id, e.g. `hex_p3.6000_s1_relax_0`.
    pub fn id(&self) -> String {
        format!("{}_{}_{}", self.tissue.id(), self.protocol, self.index)
    }
}

/// The protocol points of a tissue of a study, in order.
pub fn protocol_keys(study: &Study, tissue: &TissueKey) -> Vec<ProtocolKey> {
    study
        .protocols
        .iter()
        .filter(|p| p.selects(&tissue.family))
        .flat_map(|p| {
            (0..p.count()).map(|index| ProtocolKey {
                tissue: tissue.clone(),
                protocol: p.name.clone(),
                index,
            })
        })
        .collect()
}

/// The entry of a key.
pub fn spec_of<'a>(study: &'a Study, key: &ProtocolKey) -> &'a ProtocolSpec {
    study
        .protocols
        .iter()
        .find(|p| p.name == key.protocol)
        .expect("keys are made from the study's entries")
}

/// The definition of a protocol point.
pub fn protocol_definition(study: &Study, key: &ProtocolKey, fam: &TissueFamily) -> Definition {
    let spec = spec_of(study, key);
    let mut m = tissue_value(&key.tissue, fam);
    m.insert("mode".into(), serde_json::json!(spec.mode()));
    let params = spec
        .params_of(key.index)
        .expect("checked when the study was read");
    m.insert(
        "protocol".into(),
        serde_json::json!({
            "params": params,
            "linear": spec.linear,
        }),
    );
    Definition::new(serde_json::Value::Object(m))
}

/// What a protocol point measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ProtocolData {
    /// Step strain.
    Step {
        /// Strain step.
        strain: f64,
        /// Sample times (`gamma0/(K A0)`).
        time: Vec<f64>,
        /// `G(t)` (`K A0`).
        modulus: Vec<f64>,
        /// The exact linear `G(t)` (continuous), if computed.
        linear: Option<Vec<f64>>,
        /// The exact discrete response of the scheme, if computed.
        discrete: Option<Vec<f64>>,
        /// T1 transitions that changed the topology.
        t1_events: usize,
    },
    /// Creep.
    Creep {
        /// Imposed stress.
        stress: f64,
        /// Sample times.
        time: Vec<f64>,
        /// `J(t)` (`1/(K A0)`).
        compliance: Vec<f64>,
        /// Strain rate of the sampled steps (`K A0/gamma0`).
        strain_rate: Vec<f64>,
        /// The exact linear `J(t)`, if computed (none without a retardation
        /// spectrum: negative relaxation weights, an unstable state).
        linear: Option<Vec<f64>>,
        /// The exact discrete response, if computed.
        discrete: Option<Vec<f64>>,
        /// Why the run ended.
        end: CreepEnd,
        /// T1 transitions that changed the topology.
        t1_events: usize,
        /// The linear zero-shear viscosity `eta_0` of a fluid (`gamma0`).
        linear_viscosity: Option<f64>,
        /// `S0 / late strain rate` (`gamma0`).
        apparent_viscosity: Option<f64>,
    },
    /// Quasistatic strain.
    Quasistatic {
        /// The relaxed steps.
        steps: Vec<QuasistaticStep>,
        /// Drops and yield point.
        analysis: QuasistaticAnalysis,
        /// The linear equilibrium modulus `G_eq` (initial slope), if computed.
        equilibrium_modulus: Option<f64>,
    },
    /// LAOS.
    Laos {
        /// Frequency (`K A0/gamma0`).
        omega: f64,
        /// Exact linear `G'_dt, G''_dt` of the same scheme (`K A0`).
        linear_discrete: [f64; 2],
        /// Continuous linear `G', G''` (`K A0`).
        linear_continuous: [f64; 2],
        /// One row per amplitude, with its last cycle.
        rows: Vec<LaosRow>,
        /// Amplitude where `G'_1` departs by 1% from `G'_dt`.
        onset: Option<f64>,
    },
    /// Steady shear.
    Flow {
        /// One point per rate.
        points: Vec<FlowPoint>,
        /// Herschel–Bulkley fit of the converged points.
        fit: Option<FlowFitSummary>,
        /// Why the fit failed.
        fit_error: Option<String>,
        /// The linear zero-rate viscosity `eta_0` of a fluid (`gamma0`).
        linear_viscosity: Option<f64>,
    },
}

/// A flow-curve fit as stored (`fit::FlowFit` without its candidates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlowFitSummary {
    /// Model (`herschel-bulkley`).
    pub model: String,
    /// `sigma_y` (`K A0`), `k` (`K A0 (gamma0/(K A0))^n`), `n`.
    pub parameters: BTreeMap<String, f64>,
    /// Standard errors.
    pub stderr: BTreeMap<String, Option<f64>>,
    /// Rms relative residual.
    pub rms_relative_residual: f64,
    /// Within the fit's quality threshold.
    pub good: bool,
}

/// A stored protocol point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProtocolPoint {
    /// Which point.
    pub key: ProtocolKey,
    /// Strain mode.
    pub mode: StrainMode,
    /// Phase from the dense spectrum (with `linear`, up to the dense size).
    pub phase: Option<Phase>,
    /// The data (`None` when the point failed).
    pub data: Option<ProtocolData>,
    /// Why the point could not be computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// What the point was computed from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub definition: Option<serde_json::Value>,
    /// The digest of `definition`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl ProtocolPoint {
    /// The record of a point that failed.
    pub fn failed(key: &ProtocolKey, mode: StrainMode, message: String) -> Self {
        ProtocolPoint {
            key: key.clone(),
            mode,
            phase: None,
            data: None,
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

    /// Record the definition.
    pub fn set_stamp(&mut self, def: &Definition) {
        self.definition = Some(def.value.clone());
        self.digest = Some(def.digest.clone());
    }
}

/// Compute one protocol point on a (force-free) tissue.
pub fn compute_protocol(
    study: &Study,
    key: &ProtocolKey,
    t: &Tissue,
) -> Result<ProtocolPoint, String> {
    let spec = spec_of(study, key);
    let mode = spec.mode();
    let params = spec.params_of(key.index)?;
    vertexrheo::rheology::require_force_free(t, super::compute::FORCE_FREE_TOLERANCE)
        .map_err(|e| e.to_string())?;
    let spectrum = if spec.linear && 2 * t.n_vertices() <= DENSE_MAX_DOFS {
        Some(Spectrum::compute(t, mode, &SpectrumOptions::default()).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let s = spectrum.as_ref();
    let e = |e: vertexrheo::rheology::RheologyError| e.to_string();
    let data = match params {
        ProtocolParams::Step(p) => {
            let r = step_strain(t, mode, &p).map_err(e)?;
            ProtocolData::Step {
                strain: p.strain,
                linear: s.map(|s| relaxation_modulus(s, &r.time)),
                discrete: s.map(|s| relaxation_modulus_discrete(s, p.dt, &r.steps)),
                t1_events: r.t1_events.iter().filter(|e| e.changed_topology()).count(),
                time: r.time,
                modulus: r.relaxation_modulus,
            }
        }
        ProtocolParams::Creep(p) => {
            let r = creep(t, mode, &p).map_err(e)?;
            // no retardation spectrum (negative relaxation weights: the
            // non-affine rates; an unstable state): no linear prediction,
            // the measured creep is kept
            let ret = s.and_then(|s| Retardation::of(s).ok());
            ProtocolData::Creep {
                stress: p.stress,
                linear: ret
                    .as_ref()
                    .map(|ret| r.time.iter().map(|&t| ret.compliance(t)).collect()),
                discrete: s.map(|s| creep_compliance_discrete(s, p.dt, &r.steps)),
                linear_viscosity: ret.as_ref().and_then(|r| r.viscosity),
                apparent_viscosity: r.apparent_viscosity(),
                end: r.end,
                t1_events: r.t1_events.iter().filter(|e| e.changed_topology()).count(),
                time: r.time,
                compliance: r.compliance,
                strain_rate: r.strain_rate,
            }
        }
        ProtocolParams::Quasistatic(p) => {
            let steps = quasistatic(t, mode, &p).map_err(e)?;
            ProtocolData::Quasistatic {
                analysis: analyse_quasistatic(&steps),
                steps,
                equilibrium_modulus: s.map(|s| s.equilibrium_modulus()),
            }
        }
        ProtocolParams::Laos(p) => {
            let r = laos(t, mode, &p, &|| false, None).map_err(e)?;
            ProtocolData::Laos {
                omega: r.omega,
                onset: onset_amplitude(&r.rows, r.linear_discrete[0], 0.01),
                linear_discrete: r.linear_discrete,
                linear_continuous: r.linear_continuous,
                rows: r.rows,
            }
        }
        ProtocolParams::Flow(p) => {
            let points = flow(t, mode, &p, &|| false).map_err(e)?;
            let ok: Vec<&FlowPoint> = points.iter().filter(|q| q.converged).collect();
            let data = FlowCurveData {
                rate: ok.iter().map(|q| q.rate).collect(),
                stress: ok.iter().map(|q| q.stress).collect(),
                sem: Some(ok.iter().map(|q| q.stress_sem).collect()),
            };
            let (fit, fit_error) = match fit_flow_curve(&data, FlowModel::HerschelBulkley) {
                Ok(f) => (
                    Some(FlowFitSummary {
                        model: f.model.clone(),
                        parameters: f.parameters.0.iter().cloned().collect(),
                        stderr: f.stderr.0.iter().cloned().collect(),
                        rms_relative_residual: f.rms_relative_residual,
                        good: f.good,
                    }),
                    None,
                ),
                Err(err) => (None, Some(err.to_string())),
            };
            ProtocolData::Flow {
                points,
                fit,
                fit_error,
                // the fluid test and eta_0 of the creep's linear response
                linear_viscosity: s
                    .and_then(|s| Retardation::of(s).ok())
                    .and_then(|r| r.viscosity),
            }
        }
    };
    Ok(ProtocolPoint {
        key: key.clone(),
        mode,
        phase: s.map(|s| s.phase),
        data: Some(data),
        failure: None,
        definition: None,
        digest: None,
    })
}
