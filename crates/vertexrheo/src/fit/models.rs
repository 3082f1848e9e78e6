//! Linear viscoelastic models and their complex modulus.
//!
//! Conventions (same as the rest of the crate): moduli and spring constants
//! `E` in `K A0`, angular frequency `omega` in `(K A0)/gamma`, dashpot
//! viscosities `eta` in `gamma`, relaxation times `tau = eta/E` in
//! `gamma/(K A0)`. The complex modulus is `G*(omega) = G' + i G''` with the
//! stress `sigma(t) = Re[G* e0 exp(i omega t)]` for a strain
//! `e0 exp(i omega t)`, so that dissipation means `G'' >= 0`.
//!
//! Every model is a parallel combination of an optional spring, elements
//! and an optional dashpot: a Maxwell element (spring `E` in series with
//! dashpot `eta`) has `G* = E i w tau / (1 + i w tau)`; the fractional
//! element replaces the dashpot by a springpot `V (i w)^alpha` (see
//! [`Model::Fractional`]); a dashpot `eta_inf` in parallel (the Jeffreys
//! models, internal dissipation) adds `i w eta_inf`, so that
//! `G''/w -> eta_inf` at high frequency instead of falling to zero.

use super::FitError;
use nalgebra::Complex;
use std::fmt;
use std::str::FromStr;

/// A viscoelastic model that can be fitted.
///
/// Parameter order (the order of the `params` slices below, and of
/// [`Model::param_names`]):
/// * `Sls`: `E1, E2, eta1` — spring `E2` in parallel with a Maxwell element
///   `(E1, eta1)`, Eq. (G_SLS) of the paper.
/// * `Burgers`: `E1, E2, eta1, eta2` — two Maxwell elements in parallel, in
///   the paper's `p1, p2, q1, q2` form, Eq. (G_Burg). Element 1 is the slow one
///   after a fit (`eta1/E1 >= eta2/E2`).
/// * `Maxwell { n, spring: true }`: `E0, E1..En, eta1..etan` — `n` Maxwell
///   elements in parallel with a spring `E0` (text form `maxwell:n`; the SLS is
///   `maxwell:1` with `E0 = E2`). `spring: false` drops `E0` (text form
///   `maxwell-fluid:n`; Burgers is `maxwell-fluid:2`). Elements are ordered by
///   decreasing relaxation time after a fit (element 1 is the slowest).
/// * `Fractional`: `E1, E2, V1, alpha` — spring `E2` in parallel with a
///   fractional Maxwell element: spring `E1` in series with a springpot of
///   modulus `V1 (i w)^alpha`, `0 < alpha < 1`;
///   `G* = E2 + E1 (i w tau1)^alpha / (1 + (i w tau1)^alpha)` with
///   `tau1 = (V1/E1)^(1/alpha)`. `V1` is in `K A0 (gamma/(K A0))^alpha`.
///   Its loss modulus grows as `w^alpha` below the peak and decays as
///   `w^-alpha` above it; `alpha = 1` is the SLS with `eta1 = V1`.
/// * `Jeffreys`: `E1, E2, eta1, eta_inf` — the SLS with a dashpot `eta_inf`
///   in parallel (text form `jeffreys`):
///   `G* = E2 + E1 i w tau1/(1 + i w tau1) + i w eta_inf`, `tau1 = eta1/E1`;
///   `G''/w -> eta_inf` at high frequency. `E2 -> 0` is the Jeffreys fluid
///   (a Maxwell element with a parallel dashpot).
/// * `BurgersJeffreys`: `E1, E2, eta1, eta2, eta_inf` — the Burgers model
///   (two Maxwell elements in parallel) with a dashpot `eta_inf` in parallel
///   (text form `burgers-jeffreys`):
///   `G* = sum_k E_k i w tau_k/(1 + i w tau_k) + i w eta_inf`. Element 1 is
///   the slow one after a fit, as for `Burgers`.
///
/// `eta_inf` is a viscosity in `gamma`, like `eta1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    Sls,
    Burgers,
    Maxwell { n: usize, spring: bool },
    Fractional,
    Jeffreys,
    BurgersJeffreys,
}

/// Index layout of a spring–dashpot model in its parameter vector.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Index of the parallel spring, if any.
    pub spring: Option<usize>,
    /// `(index of E_k, index of eta_k)` for each Maxwell element, in label order.
    pub elements: Vec<(usize, usize)>,
    /// Index of the parallel dashpot `eta_inf`, if any.
    pub dashpot: Option<usize>,
}

impl Model {
    /// Number of parameters.
    pub fn n_params(&self) -> usize {
        match *self {
            Model::Sls => 3,
            Model::Burgers | Model::Fractional | Model::Jeffreys => 4,
            Model::BurgersJeffreys => 5,
            Model::Maxwell { n, spring } => 2 * n + usize::from(spring),
        }
    }

    /// Parameter names as in the paper (`E1, E2, eta1, ...`).
    pub fn param_names(&self) -> Vec<String> {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
        match *self {
            Model::Sls => s(&["E1", "E2", "eta1"]),
            Model::Burgers => s(&["E1", "E2", "eta1", "eta2"]),
            Model::Fractional => s(&["E1", "E2", "V1", "alpha"]),
            Model::Jeffreys => s(&["E1", "E2", "eta1", "eta_inf"]),
            Model::BurgersJeffreys => s(&["E1", "E2", "eta1", "eta2", "eta_inf"]),
            Model::Maxwell { n, spring } => {
                let mut v = Vec::with_capacity(self.n_params());
                if spring {
                    v.push("E0".to_string());
                }
                v.extend((1..=n).map(|k| format!("E{k}")));
                v.extend((1..=n).map(|k| format!("eta{k}")));
                v
            }
        }
    }

    /// Layout of the spring–dashpot models; `None` for `Fractional`.
    pub fn layout(&self) -> Option<Layout> {
        let dashpot = self.base().is_some().then(|| self.n_params() - 1);
        match *self {
            Model::Sls | Model::Jeffreys => Some(Layout {
                spring: Some(1),
                elements: vec![(0, 2)],
                dashpot,
            }),
            Model::Burgers | Model::BurgersJeffreys => Some(Layout {
                spring: None,
                elements: vec![(0, 2), (1, 3)],
                dashpot,
            }),
            Model::Maxwell { n, spring } => {
                let o = usize::from(spring);
                Some(Layout {
                    spring: spring.then_some(0),
                    elements: (0..n).map(|k| (o + k, o + n + k)).collect(),
                    dashpot,
                })
            }
            Model::Fractional => None,
        }
    }

    /// The model without its parallel dashpot, for the Jeffreys models
    /// (whose parameters are the base model's followed by `eta_inf`);
    /// `None` for models without one.
    pub fn base(&self) -> Option<Model> {
        match *self {
            Model::Jeffreys => Some(Model::Sls),
            Model::BurgersJeffreys => Some(Model::Burgers),
            _ => None,
        }
    }

    /// Whether the model has a spring in parallel (finite `G'(0)`).
    pub fn has_parallel_spring(&self) -> bool {
        !matches!(
            self,
            Model::Burgers | Model::BurgersJeffreys | Model::Maxwell { spring: false, .. }
        )
    }

    /// The rule a physical value of parameter `j` obeys, if `value` breaks it.
    fn broken_rule(&self, j: usize, value: f64) -> Option<&'static str> {
        let (rule, holds) = match self.layout() {
            // fractional: E1, E2, V1, alpha
            None => match j {
                0 => ("the spring of an element must be > 0", value > 0.0),
                1 => ("a spring constant must be >= 0", value >= 0.0),
                2 => ("the springpot modulus must be > 0", value > 0.0),
                _ => (
                    "the exponent must lie in (0, 1]",
                    value > 0.0 && value <= 1.0,
                ),
            },
            Some(lay) if lay.elements.iter().any(|&(ie, _)| ie == j) => {
                ("the spring of an element must be > 0", value > 0.0)
            }
            Some(lay) if lay.spring == Some(j) => ("a spring constant must be >= 0", value >= 0.0),
            Some(_) => ("a viscosity must be >= 0", value >= 0.0),
        };
        (!(holds && value.is_finite())).then_some(rule)
    }

    /// Check that `params` are physical parameters of the model: as many as
    /// [`Model::param_names`], finite, spring constants and viscosities
    /// (`eta_inf` too) `>= 0`, the spring of each element (which sets its
    /// time `eta/E`) and the springpot modulus `> 0`, `0 < alpha <= 1`.
    pub fn check_params(&self, params: &[f64]) -> Result<(), FitError> {
        let names = self.param_names();
        if params.len() != names.len() {
            return Err(FitError::ParameterCount {
                model: self.to_string(),
                expected: names.len(),
                found: params.len(),
            });
        }
        for (j, (name, &value)) in names.into_iter().zip(params).enumerate() {
            if let Some(rule) = self.broken_rule(j, value) {
                return Err(FitError::InvalidParameter {
                    model: self.to_string(),
                    name,
                    value,
                    rule,
                });
            }
        }
        Ok(())
    }

    /// [`Model::modulus`] for parameters given from outside, checked by
    /// [`Model::check_params`] first.
    pub fn try_modulus(&self, params: &[f64], omega: f64) -> Result<(f64, f64), FitError> {
        self.check_params(params)?;
        Ok(self.modulus(params, omega))
    }

    /// `(G', G'')` at angular frequency `omega` for physical parameters
    /// `params` (in the order of [`Model::param_names`]).
    ///
    /// SLS and Burgers use the paper's printed expressions
    /// ([`sls_modulus`], [`burgers_pq_modulus`]); the Jeffreys models add
    /// `omega eta_inf` to the `G''` of their base model.
    pub fn modulus(&self, params: &[f64], omega: f64) -> (f64, f64) {
        assert_eq!(params.len(), self.n_params(), "wrong parameter count");
        match *self {
            Model::Sls => sls_modulus(params[0], params[1], params[2], omega),
            Model::Burgers => burgers_pq_modulus(params[0], params[1], params[2], params[3], omega),
            Model::Jeffreys => {
                let (gp, gpp) = sls_modulus(params[0], params[1], params[2], omega);
                (gp, gpp + omega * params[3])
            }
            Model::BurgersJeffreys => {
                let (gp, gpp) =
                    burgers_pq_modulus(params[0], params[1], params[2], params[3], omega);
                (gp, gpp + omega * params[4])
            }
            Model::Maxwell { n, spring } => {
                let o = usize::from(spring);
                let mut g = (if spring { params[0] } else { 0.0 }, 0.0);
                for k in 0..n {
                    let (a, b) = maxwell_element(params[o + k], params[o + n + k], omega);
                    g.0 += a;
                    g.1 += b;
                }
                g
            }
            Model::Fractional => {
                let (e1, e2, v1, alpha) = (params[0], params[1], params[2], params[3]);
                let z = springpot_ratio(e1, v1, alpha, omega);
                let g = z / (z + 1.0) * e1;
                (e2 + g.re, g.im)
            }
        }
    }
}

/// `z = V (i w)^alpha / E = (w tau)^alpha exp(i pi alpha / 2)`.
pub(crate) fn springpot_ratio(e: f64, v: f64, alpha: f64, omega: f64) -> Complex<f64> {
    let ln_mod = alpha * omega.ln() + v.ln() - e.ln();
    Complex::from_polar(ln_mod.exp(), alpha * std::f64::consts::FRAC_PI_2)
}

/// One Maxwell element `(E, eta)`: `G' = E x^2/(1+x^2)`, `G'' = E x/(1+x^2)`,
/// `x = omega eta / E`, written to stay finite for very small or large `x`.
pub fn maxwell_element(e: f64, eta: f64, omega: f64) -> (f64, f64) {
    let x = omega * eta / e;
    if x <= 1.0 {
        let d = 1.0 + x * x;
        (e * x * x / d, e * x / d)
    } else {
        let y = 1.0 / x;
        let d = 1.0 + y * y;
        (e / d, e * y / d)
    }
}

/// The paper's SLS, Eq. (G_SLS): spring `E2` parallel to a Maxwell element
/// `(E1, eta1)`.
/// `G' = (E2 + (eta1/E1)^2 w^2 (E1+E2)) / (1 + (eta1/E1)^2 w^2)`,
/// `G'' = w eta1 / (1 + (eta1/E1)^2 w^2)`.
pub fn sls_modulus(e1: f64, e2: f64, eta1: f64, omega: f64) -> (f64, f64) {
    let t2w2 = (eta1 / e1).powi(2) * omega * omega;
    let d = 1.0 + t2w2;
    ((e2 + t2w2 * (e1 + e2)) / d, omega * eta1 / d)
}

/// The paper's Burgers form, Eq. (G_Burg), with `p1 = eta1/E1 + eta2/E2`,
/// `p2 = eta1 eta2/(E1 E2)`, `q1 = eta1 + eta2`,
/// `q2 = eta1 eta2 (E1+E2)/(E1 E2)`:
/// `G' = (p1 q1 w^2 - q2 w^2 (1 - p2 w^2)) / D`,
/// `G'' = (p1 q2 w^3 + q1 w (1 - p2 w^2)) / D`,
/// `D = p1^2 w^2 + (1 - p2 w^2)^2`.
///
/// This is `G* = (i w q1 - q2 w^2)/(1 + i w p1 - p2 w^2)`, which equals two
/// Maxwell elements in parallel (checked in the tests). Evaluated as printed;
/// the terms of `G''` cancel at high frequency when the fast element is much
/// weaker than the slow one (see docs/paper-notes.md, "Viscoelastic fits").
pub fn burgers_pq_modulus(e1: f64, e2: f64, eta1: f64, eta2: f64, omega: f64) -> (f64, f64) {
    let p1 = eta1 / e1 + eta2 / e2;
    let p2 = eta1 * eta2 / (e1 * e2);
    let q1 = eta1 + eta2;
    let q2 = eta1 * eta2 * (e1 + e2) / (e1 * e2);
    let w = omega;
    let a = 1.0 - p2 * w * w;
    let d = p1 * p1 * w * w + a * a;
    (
        (p1 * q1 * w * w - q2 * w * w * a) / d,
        (p1 * q2 * w * w * w + q1 * w * a) / d,
    )
}

/// Text form of a model request: a fixed [`Model`] or an automatic choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSpec {
    /// One model.
    Fixed(Model),
    /// `maxwell:auto` (with spring) or `maxwell-fluid:auto`: `N = 1..=6` by BIC.
    MaxwellAuto { spring: bool },
    /// `auto`: BIC choice among `sls`, `burgers`, `jeffreys`,
    /// `burgers-jeffreys` and `maxwell:2..=4`.
    Auto,
}

/// Error parsing a model name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown model `{0}`: expected sls, burgers, jeffreys, burgers-jeffreys, maxwell:N, maxwell:auto, maxwell-fluid:N, maxwell-fluid:auto, fractional or auto (N >= 1)")]
pub struct ParseModelError(pub String);

impl FromStr for ModelSpec {
    type Err = ParseModelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        let err = || ParseModelError(s.to_string());
        let maxwell = |rest: &str, spring: bool| -> Result<ModelSpec, ParseModelError> {
            if rest == "auto" {
                return Ok(ModelSpec::MaxwellAuto { spring });
            }
            match rest.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(ModelSpec::Fixed(Model::Maxwell { n, spring })),
                _ => Err(err()),
            }
        };
        match t.as_str() {
            "sls" => Ok(ModelSpec::Fixed(Model::Sls)),
            "burgers" => Ok(ModelSpec::Fixed(Model::Burgers)),
            "jeffreys" => Ok(ModelSpec::Fixed(Model::Jeffreys)),
            "burgers-jeffreys" => Ok(ModelSpec::Fixed(Model::BurgersJeffreys)),
            "fractional" => Ok(ModelSpec::Fixed(Model::Fractional)),
            "auto" => Ok(ModelSpec::Auto),
            _ => {
                if let Some(rest) = t.strip_prefix("maxwell-fluid:") {
                    maxwell(rest, false)
                } else if let Some(rest) = t.strip_prefix("maxwell:") {
                    maxwell(rest, true)
                } else {
                    Err(err())
                }
            }
        }
    }
}

impl fmt::Display for ModelSpec {
    /// The canonical name, which parses back to the same request.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ModelSpec::Fixed(m) => write!(f, "{m}"),
            ModelSpec::MaxwellAuto { spring: true } => write!(f, "maxwell:auto"),
            ModelSpec::MaxwellAuto { spring: false } => write!(f, "maxwell-fluid:auto"),
            ModelSpec::Auto => write!(f, "auto"),
        }
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Model::Sls => write!(f, "sls"),
            Model::Burgers => write!(f, "burgers"),
            Model::Fractional => write!(f, "fractional"),
            Model::Jeffreys => write!(f, "jeffreys"),
            Model::BurgersJeffreys => write!(f, "burgers-jeffreys"),
            Model::Maxwell { n, spring: true } => write!(f, "maxwell:{n}"),
            Model::Maxwell { n, spring: false } => write!(f, "maxwell-fluid:{n}"),
        }
    }
}

impl FromStr for Model {
    type Err = ParseModelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.parse::<ModelSpec>()? {
            ModelSpec::Fixed(m) => Ok(m),
            _ => Err(ParseModelError(s.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c_maxwell(e: f64, tau: f64, w: f64) -> Complex<f64> {
        let iwt = Complex::new(0.0, w * tau);
        iwt / (iwt + 1.0) * e
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn sls_equals_complex_spring_plus_maxwell() {
        let (e1, e2, eta1) = (0.7, 0.25, 3.0);
        for k in -40..=30 {
            let w = 10f64.powf(k as f64 / 10.0);
            let g = c_maxwell(e1, eta1 / e1, w) + e2;
            let (gp, gpp) = sls_modulus(e1, e2, eta1, w);
            assert!(rel(gp, g.re) < 1e-13, "w={w}");
            assert!(rel(gpp, g.im) < 1e-13, "w={w}");
            assert!(gpp > 0.0);
        }
    }

    #[test]
    fn burgers_pq_equals_two_parallel_maxwell() {
        for &(e1, e2, eta1, eta2) in &[
            (0.2, 1.0, 40.0, 0.5),
            (1.3, 0.4, 2.0, 0.9),
            (0.05, 0.3, 9.0, 0.01),
        ] {
            for k in -50..=40 {
                let w = 10f64.powf(k as f64 / 10.0);
                let g = c_maxwell(e1, eta1 / e1, w) + c_maxwell(e2, eta2 / e2, w);
                let (gp, gpp) = burgers_pq_modulus(e1, e2, eta1, eta2, w);
                assert!(rel(gp, g.re) < 1e-12, "G' w={w}: {gp} vs {}", g.re);
                assert!(rel(gpp, g.im) < 1e-12, "G'' w={w}: {gpp} vs {}", g.im);
            }
        }
    }

    #[test]
    fn jeffreys_models_equal_their_complex_moduli() {
        let (e1, e2, eta1, eta2, eta_inf) = (0.7, 0.25, 3.0, 0.4, 0.05);
        for k in -40..=30 {
            let w = 10f64.powf(k as f64 / 10.0);
            let dashpot = Complex::new(0.0, w * eta_inf);
            // SLS with a parallel dashpot: E2 + E1 i w tau/(1 + i w tau) + i w eta_inf
            let g = c_maxwell(e1, eta1 / e1, w) + e2 + dashpot;
            let (gp, gpp) = Model::Jeffreys.modulus(&[e1, e2, eta1, eta_inf], w);
            assert!(rel(gp, g.re) < 1e-13 && rel(gpp, g.im) < 1e-13, "w={w}");
            // Burgers with a parallel dashpot
            let g = c_maxwell(e1, eta1 / e1, w) + c_maxwell(e2, eta2 / e2, w) + dashpot;
            let (gp, gpp) = Model::BurgersJeffreys.modulus(&[e1, e2, eta1, eta2, eta_inf], w);
            assert!(rel(gp, g.re) < 1e-12 && rel(gpp, g.im) < 1e-12, "w={w}");
        }
        // G''/w -> eta_inf at high frequency
        let w = 1e8;
        let (_, gpp) = Model::Jeffreys.modulus(&[e1, e2, eta1, eta_inf], w);
        assert!(rel(gpp / w, eta_inf) < 1e-9);
        assert_eq!(Model::Jeffreys.base(), Some(Model::Sls));
        assert_eq!(Model::BurgersJeffreys.base(), Some(Model::Burgers));
        assert_eq!(Model::Sls.base(), None);
    }

    #[test]
    fn unphysical_parameters_are_an_error() {
        let m = Model::Jeffreys;
        assert_eq!(m.check_params(&[0.8, 0.3, 2.0, 0.0]), Ok(()));
        let e = m.try_modulus(&[0.8, 0.3, 2.0, -0.01], 1.0).unwrap_err();
        assert_eq!(
            e,
            FitError::InvalidParameter {
                model: "jeffreys".into(),
                name: "eta_inf".into(),
                value: -0.01,
                rule: "a viscosity must be >= 0",
            }
        );
        assert_eq!(
            e.to_string(),
            "model jeffreys: eta_inf = -0.01 is not physical: a viscosity must be >= 0"
        );
        let bad = |m: Model, p: &[f64]| match m.check_params(p) {
            Err(FitError::InvalidParameter { name, .. }) => name,
            other => panic!("{m} {p:?}: {other:?}"),
        };
        assert_eq!(
            bad(Model::BurgersJeffreys, &[0.2, 1.0, -40.0, 0.5, 0.0]),
            "eta1"
        );
        assert_eq!(
            bad(Model::BurgersJeffreys, &[0.2, 0.0, 40.0, 0.5, 0.0]),
            "E2"
        );
        assert_eq!(bad(Model::Jeffreys, &[0.8, -0.3, 2.0, 0.0]), "E2");
        assert_eq!(bad(Model::Jeffreys, &[0.8, 0.3, 2.0, f64::NAN]), "eta_inf");
        assert_eq!(bad(Model::Sls, &[0.8, 0.3, f64::INFINITY]), "eta1");
        assert_eq!(bad(Model::Fractional, &[0.8, 0.3, 2.0, 1.5]), "alpha");
        assert_eq!(
            bad(
                Model::Maxwell { n: 2, spring: true },
                &[0.1, 0.5, 0.3, 50.0, -1.0]
            ),
            "eta2"
        );
        assert_eq!(
            m.check_params(&[0.8, 0.3, 2.0]),
            Err(FitError::ParameterCount {
                model: "jeffreys".into(),
                expected: 4,
                found: 3,
            })
        );
    }

    #[test]
    fn maxwell_one_with_spring_is_sls() {
        let m = Model::Maxwell { n: 1, spring: true };
        for k in -20..=20 {
            let w = 10f64.powf(k as f64 / 5.0);
            let a = m.modulus(&[0.25, 0.7, 3.0], w);
            let b = Model::Sls.modulus(&[0.7, 0.25, 3.0], w);
            assert!(rel(a.0, b.0) < 1e-13 && rel(a.1, b.1) < 1e-13);
        }
    }

    #[test]
    fn fractional_at_alpha_one_is_sls() {
        for k in -20..=20 {
            let w = 10f64.powf(k as f64 / 5.0);
            let a = Model::Fractional.modulus(&[0.7, 0.25, 3.0, 1.0], w);
            let b = Model::Sls.modulus(&[0.7, 0.25, 3.0], w);
            assert!(rel(a.0, b.0) < 1e-12 && rel(a.1, b.1) < 1e-12, "w={w}");
        }
    }

    #[test]
    fn parse_and_display_round_trip() {
        for s in [
            "sls",
            "burgers",
            "jeffreys",
            "burgers-jeffreys",
            "fractional",
            "maxwell:3",
            "maxwell-fluid:2",
        ] {
            let m: Model = s.parse().unwrap();
            assert_eq!(m.to_string(), s);
        }
        assert_eq!(
            "maxwell:auto".parse(),
            Ok(ModelSpec::MaxwellAuto { spring: true })
        );
        assert_eq!("auto".parse(), Ok(ModelSpec::Auto));
        assert!("maxwell:0".parse::<ModelSpec>().is_err());
        assert!("kelvin".parse::<ModelSpec>().is_err());
        assert_eq!(
            Model::Maxwell { n: 2, spring: true }.param_names(),
            ["E0", "E1", "E2", "eta1", "eta2"]
        );
    }
}
