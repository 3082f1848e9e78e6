//! The JSON-serialisable result of a fit.

use super::lm::{information_criteria, Optimum};
use super::models::Model;
use super::quality::Quality;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// Values keyed by name, serialised as a JSON object in the stored order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T: Copy> Named<T> {
    /// Value of `name`, if present.
    pub fn get(&self, name: &str) -> Option<T> {
        self.0.iter().find(|(k, _)| k == name).map(|(_, v)| *v)
    }
}

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// Summary of one candidate of an automatic model choice.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    pub model: String,
    pub rms_log_residual: f64,
    pub quality: Quality,
    pub aic: f64,
    pub bic: f64,
    pub converged: bool,
}

/// Fitted model, parameters and goodness of fit.
///
/// Parameters use the paper's names (`E1, E2, eta1, ...`; `E0` is the
/// parallel spring of `maxwell:N`; `V1, alpha` the springpot of
/// `fractional`; `eta_inf` the parallel dashpot of `jeffreys` and
/// `burgers-jeffreys`) and units (`E` in `K A0`, `eta` and `eta_inf` in
/// `gamma`); `timescales` are `tauK = etaK/EK` in `gamma/(K A0)` of the
/// Maxwell elements (for `fractional`, `tau1 = (V1/E1)^(1/alpha)`). `stderr` is `null` where `J^T J` is singular.
/// `n_points` counts frequencies, `n_residuals` the residuals used.
/// `quality`: rms relative residual per channel, the relative error of the
/// loss peak height, and whether the fit is good (all three at most
/// [`super::QUALITY_THRESHOLD`]; see [`super::quality`]);
/// `rms_log_residual`: rms of `ln(G_model/G_data)`, a diagnostic (the fit
/// minimises the relative error of `G*`, see [`super::lm`]).
/// `aic`/`bic`: see [`super::lm`]. `candidates` lists the models compared by
/// an automatic choice (absent otherwise).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FitResult {
    pub model: String,
    pub parameters: Named<f64>,
    pub stderr: Named<Option<f64>>,
    pub quality: Quality,
    pub rms_log_residual: f64,
    pub aic: f64,
    pub bic: f64,
    pub timescales: Named<f64>,
    pub n_points: usize,
    pub n_residuals: usize,
    pub converged: bool,
    pub termination: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<Candidate>,
    /// The fitted model.
    #[serde(skip)]
    pub fitted_model: Model,
    /// Parameter values in the order of [`Model::param_names`].
    #[serde(skip)]
    pub values: Vec<f64>,
}

impl FitResult {
    pub(crate) fn from_optimum(
        model: Model,
        n_points: usize,
        o: Optimum,
        quality: Quality,
    ) -> FitResult {
        let names = model.param_names();
        let n = names.len();
        let (_, aic, bic) = information_criteria(o.rss, o.m, n);
        let timescales = match model.layout() {
            Some(lay) => lay
                .elements
                .iter()
                .enumerate()
                .map(|(k, &(ie, ieta))| (format!("tau{}", k + 1), o.params[ieta] / o.params[ie]))
                .collect(),
            None => vec![(
                "tau1".to_string(),
                (o.params[2] / o.params[0]).powf(1.0 / o.params[3]),
            )],
        };
        FitResult {
            model: model.to_string(),
            parameters: Named(
                names
                    .iter()
                    .cloned()
                    .zip(o.params.iter().copied())
                    .collect(),
            ),
            stderr: Named(names.into_iter().zip(o.stderr.iter().copied()).collect()),
            quality,
            rms_log_residual: o.rms_log,
            aic,
            bic,
            timescales: Named(timescales),
            n_points,
            n_residuals: o.m,
            converged: o.converged,
            termination: o.termination,
            candidates: Vec::new(),
            fitted_model: model,
            values: o.params,
        }
    }

    /// `(G', G'')` of the fitted model at `omega`.
    pub fn modulus(&self, omega: f64) -> (f64, f64) {
        self.fitted_model.modulus(&self.values, omega)
    }
}
