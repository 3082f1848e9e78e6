//! Model selection by the Bayesian information criterion.
//!
//! `maxwell:auto` fits `maxwell:N` for `N = 1..=6` (and `maxwell-fluid:auto`
//! the spring-less variant); `auto` fits `sls`, `burgers`, `jeffreys`,
//! `burgers-jeffreys` and `maxwell:N` for `N = 2..=4`. The candidate with the lowest BIC wins; a candidate with more
//! parameters must lower the BIC strictly to replace one with fewer.
//! Candidates with too few data points for their parameter count are skipped.
//! The winner's [`FitResult::candidates`] lists all candidates tried.

use super::{fit_model, Candidate, FitError, FitResult, Model, ModelSpec, ModuliData};

/// Largest `N` tried by `maxwell:auto`.
pub const MAXWELL_AUTO_MAX: usize = 6;

/// Candidate models of an automatic choice, by increasing parameter count.
pub fn candidates(spec: ModelSpec) -> Vec<Model> {
    let mut v = match spec {
        ModelSpec::Fixed(m) => vec![m],
        ModelSpec::MaxwellAuto { spring } => (1..=MAXWELL_AUTO_MAX)
            .map(|n| Model::Maxwell { n, spring })
            .collect(),
        ModelSpec::Auto => {
            let mut v = vec![
                Model::Sls,
                Model::Burgers,
                Model::Jeffreys,
                Model::BurgersJeffreys,
            ];
            v.extend((2..=4).map(|n| Model::Maxwell { n, spring: true }));
            v
        }
    };
    v.sort_by_key(|m| m.n_params());
    v
}

/// Fit the model (or choose among the candidates) requested by `spec`.
pub fn fit(data: &ModuliData, spec: ModelSpec) -> Result<FitResult, FitError> {
    if let ModelSpec::Fixed(m) = spec {
        return fit_model(data, m);
    }
    let mut best: Option<FitResult> = None;
    let mut tried = Vec::new();
    let mut first_err = None;
    for m in candidates(spec) {
        match fit_model(data, m) {
            Ok(r) => {
                tried.push(Candidate {
                    model: r.model.clone(),
                    rms_log_residual: r.rms_log_residual,
                    quality: r.quality,
                    aic: r.aic,
                    bic: r.bic,
                    converged: r.converged,
                });
                if !matches!(&best, Some(b) if r.bic >= b.bic) {
                    best = Some(r);
                }
            }
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    match best {
        Some(mut b) => {
            b.candidates = tried;
            Ok(b)
        }
        None => Err(first_err.expect("at least one candidate")),
    }
}
