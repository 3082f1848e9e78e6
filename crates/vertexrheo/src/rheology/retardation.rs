//! The exact linear creep compliance `J(t)` from the relaxation spectrum:
//! the retardation spectrum.
//!
//! # Derivation
//!
//! With the relaxation modulus `G(t) = G_eq + sum_n g_n e^{-t/tau_n}` and
//! the parallel dashpot `eta_inf` ([`super::Spectrum::elements`]), the
//! Laplace image of the stress response is `sigma~(s) = Q(s) e~(s)` with
//! `Q(s) = G_eq + s eta_inf + sum_n g_n s tau_n / (1 + s tau_n)`. A stress
//! step `S0` at `t = 0` has `sigma~ = S0/s`, so the compliance
//! `J = e/S0` has `J~(s) = 1/(s Q(s))`, and `J(t)` is the sum of the
//! residues of `e^{st}/(s Q(s))`.
//!
//! For `g_n > 0` the zeros of `Q` are real and negative and interlace its
//! poles `-1/tau_n`: `Q` runs from `-inf` to `+inf` between two
//! consecutive poles (one zero in each), from `-inf` to `Q(0) = G_eq`
//! between the slowest pole and 0 (one zero if `G_eq > 0`), and from
//! `+inf` to `-inf` below the fastest pole if `eta_inf > 0` (one more zero;
//! without it `Q -> G_eq + sum g_n = G(0+) > 0` and there is none). Each is
//! found by bisection to round-off. Writing `s_k = -1/lambda_k`
//! (retardation times `lambda_k`):
//!
//! * **solid** (`G_eq > 0`): `J(t) = 1/G_eq + sum_k e^{s_k t}/(s_k Q'(s_k))`
//!   with `Q'(s) = eta_inf + sum_n g_n tau_n/(1 + s tau_n)^2 > 0`;
//! * **fluid** (`G_eq = 0`): `Q(s) = s R(s)`, `R(s) = eta_inf + sum_n g_n
//!   tau_n/(1 + s tau_n)`, a double pole at 0 gives the flow term, and
//!   `J(t) = t/eta_0 + sum_n g_n tau_n^2/eta_0^2 + sum_k e^{s_k t}/(s_k^2
//!   R'(s_k))` over the zeros of `R`, with the zero-shear viscosity
//!   `eta_0 = R(0) = eta_inf + sum_n g_n tau_n`.
//!
//! Both are `J(t) = J_e + t/eta_0 - sum_k j_k e^{-t/lambda_k}` with
//! `j_k > 0`. Checks: `J(0) = 1/G(0+)` without `eta_inf` (and `J(0) = 0`
//! with it), `J(inf) = 1/G_eq` for a solid; for a single SLS
//! (`G = E2 + E1 e^{-t/tau}`) `J(0) = 1/(E1 + E2)`, `J(inf) = 1/E2` and
//! `lambda = tau (E1 + E2)/E2` (`tests/creep.rs`).

use super::spectrum::Spectrum;
use super::RheologyError;
use serde::Serialize;

/// A tissue is taken as a fluid when `G_eq <= FLUID_FRACTION G(0+)`.
pub const FLUID_FRACTION: f64 = 1e-9;

/// Relaxation weights below this fraction of the total (also negative
/// ones) are round-off: taken as 0.
const ROUND_OFF: f64 = 1e-12;

/// Relative spacing below which two relaxation times are one pole.
const SAME_POLE: f64 = 1e-12;

/// `J(t) = J_e + t/eta_0 - sum_k j_k e^{-t/lambda_k}` (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Retardation {
    /// `J_e` (`1/(K A0)`): `1/G_eq` for a solid, the steady-state
    /// compliance `sum g tau^2/eta_0^2` of a fluid.
    pub equilibrium: f64,
    /// Zero-shear viscosity `eta_0` (`gamma0`) of a fluid, `None` for a
    /// solid.
    pub viscosity: Option<f64>,
    /// Retardation times `lambda_k` (`gamma0/(K A0)`) and weights `j_k`
    /// (`1/(K A0)`), slowest first.
    pub modes: Vec<(f64, f64)>,
}

impl Retardation {
    /// The retardation spectrum of a relaxation spectrum `(tau_n, g_n)`,
    /// equilibrium modulus `g_eq` and parallel dashpot `eta_inf`.
    pub fn new(relaxation: &[(f64, f64)], g_eq: f64, eta_inf: f64) -> Result<Self, RheologyError> {
        let bad = |m: String| Err(RheologyError::BadParameter(m));
        // weights negative at round-off (`ROUND_OFF` of the total) are zero
        let total: f64 = relaxation.iter().map(|p| p.1.abs()).sum::<f64>() + g_eq.abs();
        if let Some(&(tau, g)) = relaxation.iter().find(|&&(tau, g)| {
            !(tau > 0.0 && tau.is_finite() && g.is_finite() && g >= -ROUND_OFF * total)
        }) {
            return bad(format!("the linear creep compliance needs relaxation weights g_n >= 0 and times tau_n > 0 (a passive dissipation); found g = {g:e} K A0 at tau = {tau:e}"));
        }
        if !(g_eq.is_finite() && eta_inf.is_finite() && eta_inf >= 0.0) {
            return bad(format!(
                "the linear creep compliance needs a finite G_eq and eta_inf >= 0 (got {g_eq:e}, {eta_inf:e})"
            ));
        }
        // poles, slowest first, equal times merged
        // a weight below `ROUND_OFF` of the total puts its zero closer to
        // its pole than the resolution of `1 + s tau`, and its share of `J`
        // is below `ROUND_OFF`: such modes are left out
        let mut poles: Vec<(f64, f64)> = relaxation
            .iter()
            .copied()
            .filter(|p| p.1 > ROUND_OFF * total)
            .collect();
        poles.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(poles.len());
        for (tau, g) in poles {
            match merged.last_mut() {
                Some(last) if (last.0 - tau) <= SAME_POLE * last.0 => last.1 += g,
                _ => merged.push((tau, g)),
            }
        }
        let g0 = g_eq + merged.iter().map(|p| p.1).sum::<f64>();
        if g_eq < -FLUID_FRACTION * g0.abs() {
            return bad(format!(
                "the equilibrium modulus {g_eq:e} K A0 is negative: an unstable state has no creep compliance"
            ));
        }
        let fluid = g_eq <= FLUID_FRACTION * g0;
        if fluid && merged.is_empty() && eta_inf == 0.0 {
            return bad("no modulus and no viscosity: the compliance is infinite".into());
        }
        // f(s): Q (solid, increasing between poles) or R (fluid, decreasing);
        // its derivative; the zeros interlace the poles
        let f = |s: f64| -> f64 {
            let sum: f64 = merged
                .iter()
                .map(|&(tau, g)| {
                    if fluid {
                        g * tau / (1.0 + s * tau)
                    } else {
                        g * s * tau / (1.0 + s * tau)
                    }
                })
                .sum();
            if fluid {
                eta_inf + sum
            } else {
                g_eq + s * eta_inf + sum
            }
        };
        let df = |s: f64| -> f64 {
            let sum: f64 = merged
                .iter()
                .map(|&(tau, g)| {
                    let d = 1.0 + s * tau;
                    if fluid {
                        -g * tau * tau / (d * d)
                    } else {
                        g * tau / (d * d)
                    }
                })
                .sum();
            if fluid {
                sum
            } else {
                eta_inf + sum
            }
        };
        let p: Vec<f64> = merged.iter().map(|&(tau, _)| -1.0 / tau).collect();
        let mut brackets: Vec<(f64, f64)> = Vec::new();
        if !fluid && !p.is_empty() {
            brackets.push((p[0], 0.0));
        }
        for w in p.windows(2) {
            brackets.push((w[1], w[0]));
        }
        if eta_inf > 0.0 && !(fluid && p.is_empty()) {
            // below the fastest pole (or anywhere below 0 without poles)
            let hi = p.last().copied().unwrap_or(0.0);
            let mut lo = if hi < 0.0 { 2.0 * hi } else { -1.0 };
            let sign_hi = if fluid { -1.0 } else { 1.0 };
            while f(lo) * sign_hi > 0.0 {
                lo *= 2.0;
                if !lo.is_finite() {
                    return bad("no retardation root below the fastest relaxation".into());
                }
            }
            brackets.push((lo, hi));
        }
        let mut modes = Vec::with_capacity(brackets.len());
        for (lo, hi) in brackets {
            let s = bisect(&f, lo, hi, !fluid);
            let d = df(s);
            let weight = if fluid {
                -1.0 / (s * s * d)
            } else {
                -1.0 / (s * d)
            };
            if weight.is_finite() && s < 0.0 {
                modes.push((-1.0 / s, weight));
            }
        }
        let (equilibrium, viscosity) = if fluid {
            let eta0 = f(0.0);
            let m2: f64 = merged.iter().map(|&(tau, g)| g * tau * tau).sum();
            (m2 / (eta0 * eta0), Some(eta0))
        } else {
            (1.0 / g_eq, None)
        };
        Ok(Retardation {
            equilibrium,
            viscosity,
            modes,
        })
    }

    /// The retardation spectrum of the exact linear response of `s`.
    pub fn of(s: &Spectrum) -> Result<Self, RheologyError> {
        Self::new(
            &s.relaxation_spectrum(),
            s.equilibrium_modulus(),
            s.high_frequency_viscosity(),
        )
    }

    /// `dJ/dt` (`1/(K A0)` per `gamma0/(K A0)`) at `t >= 0`.
    pub fn rate(&self, t: f64) -> f64 {
        self.viscosity.map_or(0.0, |eta| 1.0 / eta)
            + self
                .modes
                .iter()
                .map(|&(lambda, j)| j / lambda * (-t / lambda).exp())
                .sum::<f64>()
    }

    /// `J(t)` (`1/(K A0)`) at `t >= 0`.
    pub fn compliance(&self, t: f64) -> f64 {
        let flow = self.viscosity.map_or(0.0, |eta| t / eta);
        self.equilibrium + flow
            - self
                .modes
                .iter()
                .map(|&(lambda, j)| j * (-t / lambda).exp())
                .sum::<f64>()
    }
}

/// The zero of `f` in the open interval `(lo, hi)`, to round-off: `f` is
/// continuous and monotonic inside (increasing if `increasing`), with
/// opposite signs (or infinities) at the ends.
fn bisect(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, increasing: bool) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..2100 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == increasing {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_sls_has_its_closed_form_compliance() {
        let (e1, e2, tau) = (0.7, 0.3, 2.0);
        let r = Retardation::new(&[(tau, e1)], e2, 0.0).unwrap();
        assert!(r.viscosity.is_none());
        assert_eq!(r.modes.len(), 1);
        let lambda = tau * (e1 + e2) / e2;
        assert!((r.modes[0].0 / lambda - 1.0).abs() < 1e-12);
        assert!((r.compliance(0.0) * (e1 + e2) - 1.0).abs() < 1e-12);
        for t in [0.5, 3.0, 40.0] {
            let exact = 1.0 / e2 - (1.0 / e2 - 1.0 / (e1 + e2)) * (-t / lambda).exp();
            assert!((r.compliance(t) / exact - 1.0).abs() < 1e-12, "t = {t}");
        }
    }

    #[test]
    fn a_maxwell_fluid_flows_with_its_viscosity() {
        // G = g e^{-t/tau}: J = 1/g + t/(g tau)
        let (g, tau) = (2.0, 0.5);
        let r = Retardation::new(&[(tau, g)], 0.0, 0.0).unwrap();
        assert!((r.viscosity.unwrap() - g * tau).abs() < 1e-14);
        for t in [0.0, 1.0, 10.0] {
            let exact = 1.0 / g + t / (g * tau);
            assert!((r.compliance(t) / exact - 1.0).abs() < 1e-12, "t = {t}");
        }
    }

    #[test]
    fn many_modes_start_at_the_glassy_compliance_and_end_at_the_equilibrium_one() {
        let modes: Vec<(f64, f64)> = (0..40)
            .map(|k| (10f64.powf(-2.0 + 0.1 * k as f64), 0.01 + 0.001 * k as f64))
            .collect();
        let g_eq = 0.05;
        let g0 = g_eq + modes.iter().map(|m| m.1).sum::<f64>();
        let r = Retardation::new(&modes, g_eq, 0.0).unwrap();
        assert_eq!(r.modes.len(), 40);
        assert!((r.compliance(0.0) * g0 - 1.0).abs() < 1e-10);
        assert!((r.compliance(1e6) * g_eq - 1.0).abs() < 1e-12);
        // with a parallel dashpot the compliance starts at 0
        let r = Retardation::new(&modes, g_eq, 0.3).unwrap();
        assert_eq!(r.modes.len(), 41);
        assert!(r.compliance(0.0).abs() < 1e-10);
        let r = Retardation::new(&modes, 0.0, 0.3).unwrap();
        assert!(r.compliance(0.0).abs() < 1e-10);
    }

    #[test]
    fn negative_weights_are_refused() {
        assert!(Retardation::new(&[(1.0, -0.1)], 1.0, 0.0).is_err());
        assert!(Retardation::new(&[(1.0, 0.1)], -1.0, 0.0).is_err());
    }
}
