//! Viscoelastic model fits of storage and loss moduli, scaling collapses and
//! local exponents (issue 5).
//!
//! Units: moduli and spring constants in `K A0`, angular frequency in
//! `(K A0)/gamma`, viscosities in `gamma`, relaxation times in
//! `gamma/(K A0)`. Sign convention: `G* = G' + i G''` with
//! `sigma(t) = Re[G* e0 exp(i omega t)]`, so `G'' >= 0` is dissipation.
//!
//! Typical use:
//! ```no_run
//! use vertexrheo::fit::{fit, read_moduli_csv, ModelSpec};
//! let data = read_moduli_csv("moduli.csv").unwrap();
//! let res = fit(&data, "sls".parse::<ModelSpec>().unwrap()).unwrap();
//! println!("{}", serde_json::to_string_pretty(&res).unwrap());
//! ```
//!
//! * [`csv`]: moduli CSV reader ([`read_moduli_csv`]).
//! * [`models`]: SLS, Burgers, generalised Maxwell and fractional models,
//!   and the Jeffreys models (SLS or Burgers with a parallel dashpot).
//! * [`guess`](self) / [`lm`]: data-derived starts and the least-squares fit
//!   (objective: relative error of the complex modulus, both channels on
//!   the scale `|G*|` of each frequency).
//! * [`bounds`]: the box that keeps every constant physical.
//! * [`quality`]: rms relative residual per channel, and the threshold
//!   ([`QUALITY_THRESHOLD`]) above which a fit is marked as poor.
//! * [`select`]: choice of model by BIC (`auto`, `maxwell:auto`).
//! * [`collapse`]: rescaled moduli of the paper's collapse figures.
//! * [`slopes`]: local exponents `d ln G / d ln omega`.
//! * [`flow_curve`]: Herschel–Bulkley, power-law and Newtonian fits of a
//!   flow curve (steady shear stress against rate).

pub mod bounds;
pub mod choice;
pub mod collapse;
pub mod csv;
pub mod flow_curve;
mod guess;
pub mod lm;
pub mod models;
pub mod power_law;
pub mod quality;
mod result;
pub mod select;
pub mod slopes;

pub use choice::{FitChoice, ParseFitChoiceError};
pub use collapse::{collapse, write_collapse_csv, CollapseElement, CollapseOptions, CollapsePoint};
pub use csv::{parse_moduli_csv, read_moduli_csv, CsvError, CsvProblem, ModuliData};
pub use flow_curve::{
    fit_flow_curve, FlowCandidate, FlowCurveData, FlowFit, FlowFitError, FlowModel,
    ParseFlowModelError,
};
pub use models::{
    burgers_pq_modulus, maxwell_element, sls_modulus, Layout, Model, ModelSpec, ParseModelError,
};
pub use power_law::{fit_power_law, PowerLaw, PowerLawError};
pub use quality::{Quality, QUALITY_THRESHOLD};
pub use result::{Candidate, FitResult, Named};
pub use select::fit;
pub use slopes::{local_slopes, write_slopes_csv, Slopes};

/// Errors of the fitting functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("{rows} data rows give {residuals} usable residuals, fewer than needed (more than {params}) for the {params} parameters of model {model}")]
    TooFewPoints {
        model: String,
        rows: usize,
        residuals: usize,
        params: usize,
    },
    #[error("model {0}: no start gave a finite residual")]
    NoFiniteStart(String),
    #[error("model {model} has no parameter `{name}`")]
    MissingParameter { model: String, name: String },
    #[error("model {model} takes {expected} parameters, got {found}")]
    ParameterCount {
        model: String,
        expected: usize,
        found: usize,
    },
    #[error("model {model}: {name} = {value} is not physical: {rule}")]
    InvalidParameter {
        model: String,
        name: String,
        value: f64,
        rule: &'static str,
    },
    #[error("model {0} has no parallel spring to subtract")]
    NoSpring(String),
    #[error("need at least 2 frequencies, got {0}")]
    TooFewFrequencies(usize),
    #[error("{channel} is <= 0 (or negligible) at every frequency: the fit needs positive moduli in both channels (fit a spring, or check the data)")]
    UnusableChannel { channel: &'static str },
    #[error("{channel} is <= 0 at omega = {omega:e} ({value:e}): the local exponent d ln G/d ln omega needs positive moduli")]
    NonPositive {
        channel: &'static str,
        omega: f64,
        value: f64,
    },
}

/// Fit one fixed model to the data.
pub fn fit_model(data: &ModuliData, model: Model) -> Result<FitResult, FitError> {
    let pts = lm::Points::new(data);
    // a channel without one usable value would be dropped silently
    for (is_loss, channel) in [(false, "G' (storage)"), (true, "G'' (loss)")] {
        if !pts.loss.contains(&is_loss) {
            return Err(FitError::UnusableChannel { channel });
        }
    }
    let n = model.n_params();
    if pts.len() <= n {
        return Err(FitError::TooFewPoints {
            model: model.to_string(),
            rows: data.len(),
            residuals: pts.len(),
            params: n,
        });
    }
    let guesses = guess::initial_guesses(&model, data);
    let bounds = bounds::Bounds::new(data);
    let opt = lm::minimize(&model, &pts, &bounds, &guesses)
        .ok_or_else(|| FitError::NoFiniteStart(model.to_string()))?;
    let quality = Quality::measure(&data.omega, &data.storage, &data.loss, |w| {
        model.modulus(&opt.params, w)
    });
    Ok(FitResult::from_optimum(model, data.len(), opt, quality))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_with_a_channel_that_is_never_positive_is_not_fitted() {
        // regression: all G' <= 0 gave a "converged" fit of G'' alone
        let omega: Vec<f64> = (0..10).map(|i| 10f64.powi(i - 5)).collect();
        let data = ModuliData {
            storage: omega.iter().map(|_| -1e-3).collect(),
            loss: omega.iter().map(|w| w / (1.0 + w * w)).collect(),
            omega,
        };
        for spec in [
            "sls",
            "jeffreys",
            "burgers-jeffreys",
            "auto",
            "maxwell:auto",
        ] {
            let e = fit(&data, spec.parse().unwrap()).unwrap_err();
            assert_eq!(
                e,
                FitError::UnusableChannel {
                    channel: "G' (storage)"
                },
                "{spec}"
            );
        }
    }

    #[test]
    fn a_jeffreys_model_needs_more_residuals_than_parameters() {
        // two frequencies: four residuals for the five constants
        let data = ModuliData {
            omega: vec![0.1, 1.0],
            storage: vec![0.2, 0.5],
            loss: vec![0.1, 0.3],
        };
        let e = fit_model(&data, Model::BurgersJeffreys).unwrap_err();
        assert_eq!(
            e,
            FitError::TooFewPoints {
                model: "burgers-jeffreys".into(),
                rows: 2,
                residuals: 4,
                params: 5,
            }
        );
    }
}
