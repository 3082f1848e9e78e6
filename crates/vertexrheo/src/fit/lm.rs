//! Least-squares driver: the balanced objective, reparametrisation and
//! bounds, Levenberg–Marquardt from several starts, and the statistics of
//! the optimum.
//!
//! **Objective.** For every frequency `omega_i`, the residuals of the two
//! channels are measured on one scale, the magnitude of the data's complex
//! modulus `|G*_i| = sqrt(G'_i^2 + G''_i^2)`:
//! `r'_i = (G'_model - G'_i)/|G*_i|` and `r''_i = (G''_model - G''_i)/|G*_i|`,
//! so that `r'^2 + r''^2 = |G*_model - G*_i|^2/|G*_i|^2` is the squared
//! relative error of the complex modulus. Every frequency weighs the same,
//! and within a frequency the channel that carries the response weighs the
//! most. The former objective, `ln(G_model/G_data)` in each channel, weighed
//! a relative error of `G''` of a solid at low frequency (a few per mille
//! of `|G*|` there) as much as one of `G'`, so that on a disordered tiling,
//! whose `G''` no 3- or 4-parameter model follows over four decades, the
//! `G''` misfit decided the constants and the nearly flat `G'` was missed by
//! a factor 2–3 (see docs/paper-notes.md, "Viscoelastic fits"). Like the
//! log residuals, the relative error of `G*` is dimensionless and unchanged
//! by the unit of modulus; unlike them it gives a channel the weight of its
//! share of `|G*|`, so a channel at a few per mille of the other cannot
//! decide the fit.
//!
//! A data value is skipped (for that channel only) if it is `<=
//! TINY_RELATIVE` times the largest value of its channel (this drops zero,
//! negative and round-off values, e.g. `G''` of a purely elastic response).
//!
//! **Parameters and bounds.** Internally `ln p` for every positive
//! parameter, and `logit(alpha)` for the fractional exponent, so every
//! constant stays positive (and `0 < alpha < 1`). Every iterate is projected
//! into the data-derived box of [`super::bounds`] (springs within
//! `[1e-9, 1e2] max|G*|`, relaxation times within two decades beyond the
//! sampled frequencies, the parallel dashpot `eta_inf` of the Jeffreys
//! models within `[1e-9 max|G*|/omega_max, 1e2 max|G*|/omega_min]`). The
//! Jacobian is analytic.
//!
//! **Quality.** [`super::Quality`]: the rms of `r'` and of `r''` separately, i.e.
//! the rms relative residual of each channel on the scale `|G*|`; the log
//! residual `ln(G_model/G_data)` is kept as a diagnostic
//! (`rms_log_residual`), it is no longer minimised.
//!
//! **Statistics** at the optimum (`m` residuals, `n` parameters, `RSS` the
//! sum of squared residuals, `J` the Jacobian in the internal parameters):
//! covariance `C = s^2 (J^T J)^-1`, `s^2 = RSS/(m - n)`; standard errors
//! `stderr(p) = p sqrt(C_ii)` for log parameters and
//! `alpha (1 - alpha) sqrt(C_ii)` for `alpha` (first-order propagation).
//! Gaussian log-likelihood of the residuals with the maximum-likelihood
//! variance `v = max(RSS/m, RESIDUAL_FLOOR^2)`:
//! `ln L = -(m/2) (ln(2 pi v) + 1)`; with `k = n + 1` (the variance counts as
//! a parameter), `AIC = 2k - 2 ln L`, `BIC = k ln m - 2 ln L`. The floor
//! (`1e-9`, a relative precision no simulated or printed modulus exceeds)
//! keeps models that all fit to round-off from being ranked by how well they
//! fit the round-off: among such fits the one with fewer parameters wins.

use super::bounds::Bounds;
use super::csv::ModuliData;
use super::models::{Layout, Model};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, Complex, DMatrix, DVector, Dyn};

/// Data values at or below this fraction of their channel's maximum are
/// left out of the fit.
pub const TINY_RELATIVE: f64 = 1e-12;

/// Smallest rms relative residual the information criteria resolve (see
/// module docs).
pub const RESIDUAL_FLOOR: f64 = 1e-9;

/// Levenberg–Marquardt patience: at most `PATIENCE (n + 1)` evaluations per start.
const PATIENCE: usize = 100;

/// The points entering the fit: `(omega, is_loss, data, |G*| of the data)`.
#[derive(Debug, Clone)]
pub(crate) struct Points {
    pub omega: Vec<f64>,
    pub loss: Vec<bool>,
    /// The data value of the point's channel.
    pub data: Vec<f64>,
    /// `|G*| = sqrt(G'^2 + G''^2)` of the data at the point's frequency.
    pub scale: Vec<f64>,
}

impl Points {
    pub fn new(d: &ModuliData) -> Points {
        let mut p = Points {
            omega: Vec::new(),
            loss: Vec::new(),
            data: Vec::new(),
            scale: Vec::new(),
        };
        let smax = d.storage.iter().fold(0.0f64, |a, &b| a.max(b));
        let lmax = d.loss.iter().fold(0.0f64, |a, &b| a.max(b));
        for i in 0..d.len() {
            let scale = d.storage[i].hypot(d.loss[i]);
            for (is_loss, v, vmax) in [(false, d.storage[i], smax), (true, d.loss[i], lmax)] {
                if v > 0.0 && v > TINY_RELATIVE * vmax {
                    p.omega.push(d.omega[i]);
                    p.loss.push(is_loss);
                    p.data.push(v);
                    p.scale.push(scale);
                }
            }
        }
        p
    }

    pub fn len(&self) -> usize {
        self.omega.len()
    }
}

/// Whether internal parameter `j` of `model` is a logit (else a log).
fn is_logit(model: &Model, j: usize) -> bool {
    *model == Model::Fractional && j == 3
}

fn logistic(s: f64) -> f64 {
    1.0 / (1.0 + (-s).exp())
}

/// Physical parameters to internal ones.
pub(crate) fn to_internal(model: &Model, p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .map(|(j, &v)| {
            if is_logit(model, j) {
                (v / (1.0 - v)).ln()
            } else {
                v.ln()
            }
        })
        .collect()
}

/// Internal parameters to physical ones.
pub(crate) fn to_physical(model: &Model, t: &[f64]) -> Vec<f64> {
    t.iter()
        .enumerate()
        .map(|(j, &v)| {
            if is_logit(model, j) {
                logistic(v)
            } else {
                v.exp()
            }
        })
        .collect()
}

/// `(G', G'')` and, if `dg` is given, their derivatives with respect to the
/// internal parameters.
fn value_and_grad(
    model: &Model,
    lay: Option<&Layout>,
    p: &[f64],
    w: f64,
    dg: Option<&mut [(f64, f64)]>,
) -> (f64, f64) {
    let g = model.modulus(p, w);
    let Some(dg) = dg else { return g };
    if let Some(lay) = lay {
        if let Some(i) = lay.spring {
            dg[i] = (p[i], 0.0);
        }
        for &(ie, ieta) in &lay.elements {
            let (e, eta) = (p[ie], p[ieta]);
            let (gp, gpp) = super::models::maxwell_element(e, eta, w);
            let x = w * eta / e;
            // c = 1/(1+x^2), evaluated without overflow.
            let c = if x <= 1.0 {
                1.0 / (1.0 + x * x)
            } else {
                let y = 1.0 / x;
                y * y / (1.0 + y * y)
            };
            dg[ieta] = (2.0 * gp * c, gpp * (2.0 * c - 1.0));
            dg[ie] = (gp - 2.0 * gp * c, 2.0 * gpp * (1.0 - c));
        }
        // the parallel dashpot adds i w eta_inf
        if let Some(i) = lay.dashpot {
            dg[i] = (0.0, w * p[i]);
        }
    } else {
        let (e1, e2, alpha) = (p[0], p[1], p[3]);
        let z = super::models::springpot_ratio(e1, p[2], alpha, w);
        let dz = z / ((z + 1.0) * (z + 1.0)) * e1; // dG*/d ln z
        let d_e1 = z * dz;
        let d_alpha =
            dz * Complex::new(w.ln(), std::f64::consts::FRAC_PI_2) * (alpha * (1.0 - alpha));
        dg[0] = (d_e1.re, d_e1.im);
        dg[1] = (e2, 0.0);
        dg[2] = (dz.re, dz.im);
        dg[3] = (d_alpha.re, d_alpha.im);
    }
    g
}

/// Residual vector and, if `want_jac`, the Jacobian in internal parameters.
fn evaluate(
    model: &Model,
    pts: &Points,
    theta: &[f64],
    want_jac: bool,
) -> (DVector<f64>, Option<DMatrix<f64>>) {
    let lay = model.layout();
    let p = to_physical(model, theta);
    let n = p.len();
    let mut r = DVector::zeros(pts.len());
    let mut jac = want_jac.then(|| DMatrix::zeros(pts.len(), n));
    let mut dg = vec![(0.0, 0.0); n];
    for i in 0..pts.len() {
        let grad = jac.is_some().then_some(dg.as_mut_slice());
        let (gp, gpp) = value_and_grad(model, lay.as_ref(), &p, pts.omega[i], grad);
        let g = if pts.loss[i] { gpp } else { gp };
        let scale = pts.scale[i];
        r[i] = (g - pts.data[i]) / scale;
        if let Some(jac) = jac.as_mut() {
            for j in 0..n {
                jac[(i, j)] = if pts.loss[i] { dg[j].1 } else { dg[j].0 } / scale;
            }
        }
    }
    (r, jac)
}

/// Residual vector and Jacobian in internal parameters.
pub(crate) fn residuals_and_jacobian(
    model: &Model,
    pts: &Points,
    theta: &[f64],
) -> (DVector<f64>, DMatrix<f64>) {
    let (r, j) = evaluate(model, pts, theta, true);
    (r, j.expect("jacobian requested"))
}

struct Problem<'a> {
    model: Model,
    pts: &'a Points,
    bounds: Bounds,
    theta: DVector<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
        // runaway directions (an element whose E -> 0 or tau -> inf) end
        // at the bounds
        self.bounds.project(&self.model, self.theta.as_mut_slice());
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let (r, _) = evaluate(&self.model, self.pts, self.theta.as_slice(), false);
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (_, j) = residuals_and_jacobian(&self.model, self.pts, self.theta.as_slice());
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Result of the minimisation, before naming.
#[derive(Debug, Clone)]
pub(crate) struct Optimum {
    /// Physical parameters, canonical element order.
    pub params: Vec<f64>,
    pub stderr: Vec<Option<f64>>,
    pub rss: f64,
    pub m: usize,
    /// Rms of `ln(G_model/G_data)` over the points (a diagnostic).
    pub rms_log: f64,
    pub converged: bool,
    pub termination: String,
}

/// Sort the Maxwell elements by decreasing relaxation time (element 1 slowest).
fn canonicalize(model: &Model, theta: &mut [f64]) {
    let Some(lay) = model.layout() else { return };
    let mut pairs: Vec<(f64, f64)> = lay
        .elements
        .iter()
        .map(|&(ie, ieta)| (theta[ie], theta[ieta]))
        .collect();
    // ln tau = ln eta - ln E
    pairs.sort_by(|a, b| (b.1 - b.0).total_cmp(&(a.1 - a.0)));
    for (&(ie, ieta), (le, leta)) in lay.elements.iter().zip(pairs) {
        theta[ie] = le;
        theta[ieta] = leta;
    }
}

/// Deterministic multiplicative perturbations of a start: factors
/// `exp(+-0.5)` with alternating signs across parameters.
fn perturbed(theta: &[f64]) -> Vec<Vec<f64>> {
    let sign = |j: usize| [1.0, -1.0][j % 2];
    vec![
        theta.to_vec(),
        theta
            .iter()
            .enumerate()
            .map(|(j, v)| v + 0.5 * sign(j))
            .collect(),
        theta
            .iter()
            .enumerate()
            .map(|(j, v)| v - 0.5 * sign(j))
            .collect(),
    ]
}

/// Minimise from every guess and its perturbations (each projected into
/// the bounds); keep the lowest RSS.
pub(crate) fn minimize(
    model: &Model,
    pts: &Points,
    bounds: &Bounds,
    guesses: &[Vec<f64>],
) -> Option<Optimum> {
    let n = model.n_params();
    let lm = LevenbergMarquardt::new().with_patience(PATIENCE);
    let mut best: Option<(f64, Vec<f64>, String, bool)> = None;
    for g in guesses {
        for mut start in perturbed(&to_internal(model, g)) {
            if start.iter().any(|v| !v.is_finite()) {
                continue;
            }
            bounds.project(model, &mut start);
            let prob = Problem {
                model: *model,
                pts,
                bounds: *bounds,
                theta: DVector::from_vec(start),
            };
            let (prob, report) = lm.minimize(prob);
            let theta: Vec<f64> = prob.theta.iter().copied().collect();
            let (r, _) = residuals_and_jacobian(model, pts, &theta);
            let rss = r.norm_squared();
            if !rss.is_finite() || theta.iter().any(|v| !v.is_finite()) {
                continue;
            }
            if !matches!(&best, Some(b) if rss >= b.0) {
                let ok = report.termination.was_successful();
                best = Some((rss, theta, format!("{:?}", report.termination), ok));
            }
        }
    }
    let (rss, mut theta, termination, converged) = best?;
    canonicalize(model, &mut theta);
    let (_, jac) = residuals_and_jacobian(model, pts, &theta);
    let m = pts.len();
    let s2 = rss / (m - n) as f64;
    let cov = (jac.transpose() * &jac)
        .cholesky()
        .map(|c| c.inverse() * s2);
    let params = to_physical(model, &theta);
    let stderr = (0..n)
        .map(|j| {
            let c = cov.as_ref()?[(j, j)];
            let sd = c.sqrt();
            let f = if is_logit(model, j) {
                params[j] * (1.0 - params[j])
            } else {
                params[j]
            };
            (sd.is_finite()).then_some(f * sd)
        })
        .collect();
    let rms_log = rms_log_residual(model, pts, &params);
    Some(Optimum {
        params,
        stderr,
        rss,
        m,
        rms_log,
        converged,
        termination,
    })
}

/// Rms of `ln(G_model/G_data)` of `params` over the points.
fn rms_log_residual(model: &Model, pts: &Points, params: &[f64]) -> f64 {
    let sum: f64 = (0..pts.len())
        .map(|i| {
            let (gp, gpp) = model.modulus(params, pts.omega[i]);
            let g = if pts.loss[i] { gpp } else { gp };
            (g.max(f64::MIN_POSITIVE) / pts.data[i]).ln().powi(2)
        })
        .sum();
    (sum / pts.len().max(1) as f64).sqrt()
}

/// `(ln L, AIC, BIC)` of an optimum with `n` model parameters (see module docs).
pub(crate) fn information_criteria(rss: f64, m: usize, n: usize) -> (f64, f64, f64) {
    let mf = m as f64;
    let var = (rss / mf).max(RESIDUAL_FLOOR * RESIDUAL_FLOOR);
    let ln_l = -0.5 * mf * ((2.0 * std::f64::consts::PI * var).ln() + 1.0);
    let k = (n + 1) as f64;
    (ln_l, 2.0 * k - 2.0 * ln_l, k * mf.ln() - 2.0 * ln_l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic Jacobian agrees with central differences of the residuals.
    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let cases: [(Model, Vec<f64>); 6] = [
            (Model::Sls, vec![0.8, 0.3, 2.0]),
            (Model::Burgers, vec![0.2, 1.0, 40.0, 0.5]),
            (Model::Jeffreys, vec![0.8, 0.3, 2.0, 0.05]),
            (Model::BurgersJeffreys, vec![0.2, 1.0, 40.0, 0.5, 0.02]),
            (
                Model::Maxwell { n: 2, spring: true },
                vec![0.1, 0.5, 0.3, 50.0, 0.03],
            ),
            (Model::Fractional, vec![0.8, 0.3, 2.0, 0.7]),
        ];
        let omega: Vec<f64> = (0..30).map(|k| 10f64.powf(-3.0 + 0.2 * k as f64)).collect();
        let d = ModuliData {
            storage: omega.iter().map(|w| 1.0 + w).collect(),
            loss: omega.iter().map(|w| 0.5 + w).collect(),
            omega,
        };
        let pts = Points::new(&d);
        for (model, p) in cases {
            let t = to_internal(&model, &p);
            let (_, jac) = residuals_and_jacobian(&model, &pts, &t);
            for j in 0..t.len() {
                let h = 1e-6;
                let mut tp = t.clone();
                tp[j] += h;
                let mut tm = t.clone();
                tm[j] -= h;
                let (rp, _) = residuals_and_jacobian(&model, &pts, &tp);
                let (rm, _) = residuals_and_jacobian(&model, &pts, &tm);
                for i in 0..pts.len() {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[(i, j)]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{model} i={i} j={j}: {fd} vs {}",
                        jac[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn information_criteria_formula() {
        let (ln_l, aic, bic) = information_criteria(0.5, 50, 3);
        let expect = -25.0 * ((2.0 * std::f64::consts::PI * 0.01).ln() + 1.0);
        assert!((ln_l - expect).abs() < 1e-12);
        assert!((aic - (8.0 - 2.0 * expect)).abs() < 1e-12);
        assert!((bic - (4.0 * 50f64.ln() - 2.0 * expect)).abs() < 1e-12);
        // Below the floor, fits are indistinguishable and only k matters.
        let (_, _, b0) = information_criteria(0.0, 50, 3);
        let (_, _, b1) = information_criteria(1e-30, 50, 3);
        assert_eq!(b0, b1);
        assert!(information_criteria(0.0, 50, 4).2 > b0);
    }
}
