//! Fits of a flow curve (steady shear stress against shear rate, from
//! `vertexrheo flow`): Herschel–Bulkley `sigma = sigma_y + k rate^n`
//! (`sigma_y >= 0` the yield stress in `K A0`, `k > 0` the consistency in
//! `K A0 (gamma0/(K A0))^n`, `0 < n <= FLOW_INDEX_MAX` the flow index), and
//! its special cases
//! power law (`sigma_y = 0`) and Newtonian (`sigma_y = 0`, `n = 1`, `k` the
//! viscosity `eta` in `gamma0`); [`FlowModel::Auto`] fits all three and
//! keeps the lowest BIC.
//!
//! **Objective.** Least squares with the `levenberg-marquardt` crate (as
//! [`super::lm`]) in the internal parameters `ln sigma_y, ln k, ln n`
//! (each constant positive; `sigma_y -> 0` is the power law, which the BIC
//! choice then prefers). Residuals `r_i = (sigma_model - sigma_i) / w_i`
//! with `w_i = max(sem_i, SEM_FLOOR |sigma_i|)` when every row has a
//! standard error (the block-mean errors of `vertexrheo flow`; the floor
//! keeps a deterministic, converged point with an error at round-off from
//! outweighing all others), else `w_i = sigma_i` (relative residuals).
//! Every stress must be positive (the starts and the quality are taken on
//! `ln sigma` and relative to `sigma`). Starts: a least-squares line through
//! `ln sigma` against `ln rate` of the upper half of the rates (`k`, `n`),
//! with `sigma_y` `0.9`, `0.5` and `0.1` of the lowest stress (the stress
//! of the power part subtracted from the line's `k`), each also perturbed
//! by `e^{+-0.5}`.
//!
//! **Statistics** as [`super::lm`]: covariance `C = s^2 (J^T J)^-1`,
//! `s^2 = RSS/(m - n)`, standard errors `p sqrt(C_jj)` (first-order
//! propagation from the log parameters; `None` where `J^T J` is singular),
//! AIC and BIC from the Gaussian likelihood with the variance counted as a
//! parameter (and the same floor). **Quality**: the rms relative residual
//! `sqrt(mean ((sigma_model - sigma_i)/sigma_i)^2)`; a fit is good when it
//! is at most [`super::QUALITY_THRESHOLD`] (5%, as the modulus fits).

use super::lm::information_criteria;
use super::result::Named;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// Smallest weight of a residual relative to its stress (module docs).
pub const SEM_FLOOR: f64 = 1e-3;

/// A flow curve: rates (`K A0/gamma0`), stresses (`K A0`) and, optionally,
/// their standard errors.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlowCurveData {
    /// Shear rates (`> 0`).
    pub rate: Vec<f64>,
    /// Steady shear stresses.
    pub stress: Vec<f64>,
    /// Standard errors of the stresses (`>= 0`), if known for every row.
    pub sem: Option<Vec<f64>>,
}

/// A flow-curve model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlowModel {
    /// `sigma_y + k rate^n`.
    HerschelBulkley,
    /// `k rate^n`.
    PowerLaw,
    /// `eta rate`.
    Newtonian,
    /// The lowest BIC of the three.
    Auto,
}

impl FlowModel {
    /// Parameter names, in order.
    pub fn param_names(self) -> &'static [&'static str] {
        match self {
            FlowModel::HerschelBulkley => &["sigma_y", "k", "n"],
            FlowModel::PowerLaw => &["k", "n"],
            FlowModel::Newtonian => &["eta"],
            FlowModel::Auto => &[],
        }
    }

    /// `(sigma_y, k, n)` from the parameters.
    fn full(self, p: &[f64]) -> (f64, f64, f64) {
        match self {
            FlowModel::HerschelBulkley => (p[0], p[1], p[2]),
            FlowModel::PowerLaw => (0.0, p[0], p[1]),
            _ => (0.0, p[0], 1.0),
        }
    }

    /// The model's stress at `rate` for parameters `p` (in the order of
    /// [`FlowModel::param_names`]).
    pub fn stress(self, p: &[f64], rate: f64) -> f64 {
        let (sy, k, n) = self.full(p);
        sy + k * rate.powf(n)
    }
}

impl fmt::Display for FlowModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FlowModel::HerschelBulkley => "herschel-bulkley",
            FlowModel::PowerLaw => "power-law",
            FlowModel::Newtonian => "newtonian",
            FlowModel::Auto => "flow-auto",
        })
    }
}

/// Error parsing a flow model name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown flow model `{0}`: expected herschel-bulkley, power-law, newtonian or flow-auto")]
pub struct ParseFlowModelError(pub String);

impl FromStr for FlowModel {
    type Err = ParseFlowModelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "herschel-bulkley" | "hb" => Ok(FlowModel::HerschelBulkley),
            "power-law" => Ok(FlowModel::PowerLaw),
            "newtonian" => Ok(FlowModel::Newtonian),
            "flow-auto" => Ok(FlowModel::Auto),
            _ => Err(ParseFlowModelError(s.to_string())),
        }
    }
}

/// Errors of the flow-curve fits.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowFitError {
    /// Too few rows for the parameters.
    #[error("{points} flow-curve points are too few for the {params} parameters of model {model} (more than {params} are needed)")]
    TooFewPoints {
        model: String,
        points: usize,
        params: usize,
    },
    /// Rows of different lengths.
    #[error("the flow curve has {rates} rates, {stresses} stresses and {sems} standard errors")]
    Inconsistent {
        rates: usize,
        stresses: usize,
        sems: usize,
    },
    /// A value out of range.
    #[error("row {row}: {what} = {value:e} {rule}")]
    BadValue {
        row: usize,
        what: &'static str,
        value: f64,
        rule: &'static str,
    },
    /// No start gave a finite residual.
    #[error("model {0}: no start gave a finite residual")]
    NoFiniteStart(String),
}

/// One candidate of [`FlowModel::Auto`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowCandidate {
    pub model: String,
    pub rms_relative_residual: f64,
    pub aic: f64,
    pub bic: f64,
    pub converged: bool,
}

/// A fitted flow curve. `parameters` and `stderr` use the names of
/// [`FlowModel::param_names`] (`sigma_y`, `k`, `n`; `eta`), `stderr` is
/// `null` where `J^T J` is singular; `weighting` is `sem` or `relative`
/// (module docs); `good` is `rms_relative_residual <=`
/// [`super::QUALITY_THRESHOLD`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowFit {
    pub model: String,
    pub parameters: Named<f64>,
    pub stderr: Named<Option<f64>>,
    pub rms_relative_residual: f64,
    pub good: bool,
    pub weighting: &'static str,
    pub aic: f64,
    pub bic: f64,
    pub n_points: usize,
    pub converged: bool,
    pub termination: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<FlowCandidate>,
    /// The fitted model.
    #[serde(skip)]
    pub fitted_model: FlowModel,
    /// Parameter values in the order of [`FlowModel::param_names`].
    #[serde(skip)]
    pub values: Vec<f64>,
}

impl FlowFit {
    /// The fitted stress at `rate`.
    pub fn stress(&self, rate: f64) -> f64 {
        self.fitted_model.stress(&self.values, rate)
    }
}

/// Check the data: equal lengths, rates finite and `> 0`, stresses finite
/// and `> 0`, errors finite and `>= 0`.
fn check(d: &FlowCurveData) -> Result<(), FlowFitError> {
    let sems = d.sem.as_ref().map_or(d.rate.len(), Vec::len);
    if d.stress.len() != d.rate.len() || sems != d.rate.len() {
        return Err(FlowFitError::Inconsistent {
            rates: d.rate.len(),
            stresses: d.stress.len(),
            sems,
        });
    }
    for (i, (&r, &s)) in d.rate.iter().zip(&d.stress).enumerate() {
        let bad = |what, value, rule| FlowFitError::BadValue {
            row: i + 1,
            what,
            value,
            rule,
        };
        if !(r.is_finite() && r > 0.0) {
            return Err(bad("rate", r, "must be finite and > 0"));
        }
        if !(s.is_finite() && s > 0.0) {
            return Err(bad("stress", s, "must be finite and > 0"));
        }
        if let Some(e) = d.sem.as_ref().map(|v| v[i]) {
            if !(e.is_finite() && e >= 0.0) {
                return Err(bad("stress_sem", e, "must be finite and >= 0"));
            }
        }
    }
    Ok(())
}

/// Fit `model` to the flow curve (module docs).
pub fn fit_flow_curve(d: &FlowCurveData, model: FlowModel) -> Result<FlowFit, FlowFitError> {
    check(d)?;
    if model == FlowModel::Auto {
        let fits: Vec<FlowFit> = [
            FlowModel::HerschelBulkley,
            FlowModel::PowerLaw,
            FlowModel::Newtonian,
        ]
        .into_iter()
        .filter(|m| d.rate.len() > m.param_names().len())
        .map(|m| fit_one(d, m))
        .collect::<Result<_, _>>()?;
        let candidates = fits
            .iter()
            .map(|f| FlowCandidate {
                model: f.model.clone(),
                rms_relative_residual: f.rms_relative_residual,
                aic: f.aic,
                bic: f.bic,
                converged: f.converged,
            })
            .collect();
        let mut best = fits
            .into_iter()
            .min_by(|a, b| a.bic.total_cmp(&b.bic))
            .ok_or(FlowFitError::TooFewPoints {
                model: model.to_string(),
                points: d.rate.len(),
                params: 1,
            })?;
        best.candidates = candidates;
        return Ok(best);
    }
    fit_one(d, model)
}

/// The residual weights (module docs) and the weighting's name.
fn weights(d: &FlowCurveData) -> (Vec<f64>, &'static str) {
    match &d.sem {
        Some(sem) => (
            sem.iter()
                .zip(&d.stress)
                .map(|(&e, &s)| e.max(SEM_FLOOR * s.abs()))
                .collect(),
            "sem",
        ),
        None => (d.stress.clone(), "relative"),
    }
}

struct Problem<'a> {
    model: FlowModel,
    rate: &'a [f64],
    stress: &'a [f64],
    w: &'a [f64],
    theta: DVector<f64>,
}

/// Internal parameters are logs, kept within `[-LOG_BOUND, LOG_BOUND]`.
const LOG_BOUND: f64 = 60.0;

/// Largest flow index `n`: beyond it a flow curve is a step, which no
/// power law describes (a fit that wants it is a poor fit, not a
/// constant; regression: a curve flat over four rates with a jump at the
/// fifth gave `n = 18.7`, `k = 1.3e17`).
pub const FLOW_INDEX_MAX: f64 = 3.0;

impl Problem<'_> {
    fn evaluate(&self, want_jac: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        let p: Vec<f64> = self.theta.iter().map(|v| v.exp()).collect();
        let (sy, k, n) = self.model.full(&p);
        let m = self.rate.len();
        let mut r = DVector::zeros(m);
        let mut jac = want_jac.then(|| DMatrix::zeros(m, p.len()));
        for i in 0..m {
            let x = self.rate[i];
            let power = k * x.powf(n);
            r[i] = (sy + power - self.stress[i]) / self.w[i];
            if let Some(j) = jac.as_mut() {
                // derivatives with respect to ln sigma_y, ln k, ln n
                let d_lnk = power / self.w[i];
                let d_lnn = power * x.ln() * n / self.w[i];
                match self.model {
                    FlowModel::HerschelBulkley => {
                        j[(i, 0)] = sy / self.w[i];
                        j[(i, 1)] = d_lnk;
                        j[(i, 2)] = d_lnn;
                    }
                    FlowModel::PowerLaw => {
                        j[(i, 0)] = d_lnk;
                        j[(i, 1)] = d_lnn;
                    }
                    _ => j[(i, 0)] = d_lnk,
                }
            }
        }
        (r, jac)
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta = x.map(|v| v.clamp(-LOG_BOUND, LOG_BOUND));
        let n_index = match self.model {
            FlowModel::HerschelBulkley => Some(2),
            FlowModel::PowerLaw => Some(1),
            _ => None,
        };
        if let Some(i) = n_index {
            self.theta[i] = self.theta[i].min(FLOW_INDEX_MAX.ln());
        }
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let (r, _) = self.evaluate(false);
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (_, j) = self.evaluate(true);
        j.filter(|j| j.iter().all(|v| v.is_finite()))
    }
}

/// Least-squares line `y = a + b x`.
fn line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx) * (v - mx)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 1.0 };
    (my - b * mx, b)
}

/// Starts in physical parameters (module docs).
fn starts(d: &FlowCurveData, model: FlowModel) -> Vec<Vec<f64>> {
    let mut idx: Vec<usize> = (0..d.rate.len()).collect();
    idx.sort_by(|&a, &b| d.rate[a].total_cmp(&d.rate[b]));
    let upper = &idx[idx.len() / 2..];
    let upper = if upper.len() >= 2 { upper } else { &idx[..] };
    let lx: Vec<f64> = upper.iter().map(|&i| d.rate[i].ln()).collect();
    let ly: Vec<f64> = upper.iter().map(|&i| d.stress[i].ln()).collect();
    let (a, b) = line(&lx, &ly);
    let n0 = if b.is_finite() {
        b.clamp(0.05, FLOW_INDEX_MAX)
    } else {
        1.0
    };
    let k0 = a.exp();
    let s_low = d.stress[idx[0]];
    let r_low = d.rate[idx[0]];
    let eta0 = d
        .stress
        .iter()
        .zip(&d.rate)
        .map(|(s, r)| s / r)
        .sum::<f64>()
        / d.rate.len() as f64;
    match model {
        FlowModel::HerschelBulkley => [0.9, 0.5, 0.1]
            .iter()
            .map(|f| {
                let sy = f * s_low;
                // the power part carries the rest of the lowest stress
                let k = ((s_low - sy) / r_low.powf(n0)).max(1e-3 * k0).min(k0);
                vec![sy, k, n0]
            })
            .chain(std::iter::once(vec![1e-3 * s_low, k0, n0]))
            .collect(),
        FlowModel::PowerLaw => vec![vec![k0, n0]],
        _ => vec![vec![eta0]],
    }
}

/// Fit one model (not `Auto`).
fn fit_one(d: &FlowCurveData, model: FlowModel) -> Result<FlowFit, FlowFitError> {
    let names = model.param_names();
    let np = names.len();
    let m = d.rate.len();
    if m <= np {
        return Err(FlowFitError::TooFewPoints {
            model: model.to_string(),
            points: m,
            params: np,
        });
    }
    let (w, weighting) = weights(d);
    let lm = LevenbergMarquardt::new().with_patience(200);
    let mut best: Option<(f64, DVector<f64>, String, bool)> = None;
    for s in starts(d, model) {
        let theta0: Vec<f64> = s.iter().map(|v| v.ln()).collect();
        let sign = |j: usize| [1.0, -1.0][j % 2];
        for delta in [0.0, 0.5, -0.5] {
            let start: Vec<f64> = theta0
                .iter()
                .enumerate()
                .map(|(j, v)| (v + delta * sign(j)).clamp(-LOG_BOUND, LOG_BOUND))
                .collect();
            if start.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let prob = Problem {
                model,
                rate: &d.rate,
                stress: &d.stress,
                w: &w,
                theta: DVector::from_vec(start),
            };
            let (prob, report) = lm.minimize(prob);
            let (r, _) = prob.evaluate(false);
            let rss = r.norm_squared();
            if !rss.is_finite() {
                continue;
            }
            if !matches!(&best, Some(b) if rss >= b.0) {
                best = Some((
                    rss,
                    prob.theta.clone(),
                    format!("{:?}", report.termination),
                    report.termination.was_successful(),
                ));
            }
        }
    }
    let (rss, theta, termination, converged) =
        best.ok_or_else(|| FlowFitError::NoFiniteStart(model.to_string()))?;
    let prob = Problem {
        model,
        rate: &d.rate,
        stress: &d.stress,
        w: &w,
        theta: theta.clone(),
    };
    let (_, jac) = prob.evaluate(true);
    let jac = jac.expect("jacobian requested");
    let s2 = rss / (m - np) as f64;
    let cov = (jac.transpose() * &jac)
        .cholesky()
        .map(|c| c.inverse() * s2);
    let values: Vec<f64> = theta.iter().map(|v| v.exp()).collect();
    let stderr = (0..np)
        .map(|j| {
            let sd = cov.as_ref()?[(j, j)].sqrt() * values[j];
            sd.is_finite().then_some(sd)
        })
        .collect::<Vec<_>>();
    let rel = (d
        .rate
        .iter()
        .zip(&d.stress)
        .map(|(&r, &s)| ((model.stress(&values, r) - s) / s).powi(2))
        .sum::<f64>()
        / m as f64)
        .sqrt();
    let (_, aic, bic) = information_criteria(rss, m, np);
    Ok(FlowFit {
        model: model.to_string(),
        parameters: Named(
            names
                .iter()
                .map(|s| s.to_string())
                .zip(values.iter().copied())
                .collect(),
        ),
        stderr: Named(names.iter().map(|s| s.to_string()).zip(stderr).collect()),
        rms_relative_residual: rel,
        good: rel <= super::QUALITY_THRESHOLD,
        weighting,
        aic,
        bic,
        n_points: m,
        converged,
        termination,
        candidates: Vec::new(),
        fitted_model: model,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(model: FlowModel, p: &[f64]) -> FlowCurveData {
        let rate: Vec<f64> = (0..12)
            .map(|k| 10f64.powf(-3.0 + 0.25 * k as f64))
            .collect();
        FlowCurveData {
            stress: rate.iter().map(|&r| model.stress(p, r)).collect(),
            rate,
            sem: None,
        }
    }

    #[test]
    fn exact_special_cases_are_recovered_and_chosen() {
        for (model, p) in [
            (FlowModel::Newtonian, vec![0.7]),
            (FlowModel::PowerLaw, vec![0.3, 0.6]),
            (FlowModel::HerschelBulkley, vec![0.02, 0.3, 0.5]),
        ] {
            let d = curve(model, &p);
            let f = fit_flow_curve(&d, model).unwrap();
            for (j, v) in p.iter().enumerate() {
                assert!(
                    (f.values[j] - v).abs() < 1e-6 * v,
                    "{model}: {:?}",
                    f.values
                );
            }
            assert!(f.rms_relative_residual < 1e-8 && f.good);
            assert_eq!(f.weighting, "relative");
            let auto = fit_flow_curve(&d, FlowModel::Auto).unwrap();
            assert_eq!(auto.model, model.to_string(), "{:?}", auto.candidates);
            assert_eq!(auto.candidates.len(), 3);
        }
    }

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let d = curve(FlowModel::HerschelBulkley, &[0.02, 0.3, 0.5]);
        let (w, _) = weights(&d);
        for model in [
            FlowModel::HerschelBulkley,
            FlowModel::PowerLaw,
            FlowModel::Newtonian,
        ] {
            let theta: Vec<f64> = [-3.0, -1.0, -0.4][..model.param_names().len()].to_vec();
            let mk = |t: Vec<f64>| Problem {
                model,
                rate: &d.rate,
                stress: &d.stress,
                w: &w,
                theta: DVector::from_vec(t),
            };
            let (_, j) = mk(theta.clone()).evaluate(true);
            let j = j.unwrap();
            for c in 0..theta.len() {
                let h = 1e-6;
                let mut tp = theta.clone();
                tp[c] += h;
                let mut tm = theta.clone();
                tm[c] -= h;
                let (rp, _) = mk(tp).evaluate(false);
                let (rm, _) = mk(tm).evaluate(false);
                for i in 0..d.rate.len() {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    assert!((fd - j[(i, c)]).abs() < 1e-6 * (1.0 + fd.abs()));
                }
            }
        }
    }

    #[test]
    fn bad_flow_curves_are_refused() {
        let mut d = curve(FlowModel::Newtonian, &[1.0]);
        d.stress[3] = -1.0;
        assert!(matches!(
            fit_flow_curve(&d, FlowModel::HerschelBulkley),
            Err(FlowFitError::BadValue { row: 4, .. })
        ));
        let d = FlowCurveData {
            rate: vec![0.1, 1.0, 2.0],
            stress: vec![1.0, 2.0, 3.0],
            sem: None,
        };
        assert_eq!(
            fit_flow_curve(&d, FlowModel::HerschelBulkley).unwrap_err(),
            FlowFitError::TooFewPoints {
                model: "herschel-bulkley".into(),
                points: 3,
                params: 3
            }
        );
        assert_eq!(
            "bingham".parse::<FlowModel>(),
            Err(ParseFlowModelError("bingham".into()))
        );
    }
}

#[cfg(test)]
mod bound_tests {
    use super::*;

    #[test]
    fn a_flow_index_stays_within_its_bound() {
        // regression: flat over four rates, a jump at the fifth
        let d = FlowCurveData {
            rate: vec![1e-3, 3.16e-3, 1e-2, 3.16e-2, 1e-1],
            stress: vec![0.0756, 0.0757, 0.0756, 0.0758, 0.2],
            sem: None,
        };
        let f = fit_flow_curve(&d, FlowModel::HerschelBulkley).unwrap();
        let n = f.parameters.get("n").unwrap();
        assert!(n <= FLOW_INDEX_MAX * (1.0 + 1e-12), "n = {n}");
        let k = f.parameters.get("k").unwrap();
        assert!(k.is_finite() && k < 1e4, "k = {k}");
    }
}
