//! Bounds that keep every fitted constant physical.
//!
//! Positivity is built into the parametrisation (`ln p`, `logit alpha`, see
//! [`super::lm`]); the bounds keep the constants within what the data can
//! determine. With `G_max` the largest `|G*| = sqrt(G'^2 + G''^2)` of the
//! data and `[omega_min, omega_max]` the sampled frequencies:
//! * every spring constant (`E`, `E0`, `E1`, ...) lies in
//!   `[SPRING_LOW G_max, SPRING_HIGH G_max]` (`1e-9` and `1e2`: below, an
//!   element adds nothing the data resolve; above, more than any
//!   instantaneous modulus the data show);
//! * every relaxation time (`eta/E`, and `tau1 = (V1/E1)^(1/alpha)` of the
//!   fractional model) lies in `[1/(TIME_MARGIN omega_max),
//!   TIME_MARGIN/omega_min]`, two decades beyond the sampled range
//!   (`TIME_MARGIN = 1e2`): an element relaxing outside it acts on the data
//!   only as a spring or a dashpot and its constants are not determined;
//! * the parallel dashpot `eta_inf` of the Jeffreys models lies in
//!   `[SPRING_LOW G_max/omega_max, SPRING_HIGH G_max/omega_min]`: its loss
//!   `omega eta_inf` is bounded as a spring is, at the top of the window from
//!   below (the lower bound is `eta_inf = 0` to the data's resolution: it
//!   adds at most `1e-9 G_max` to `G''`) and at the bottom from above;
//! * the fractional exponent lies in `(0, 1)` by its parametrisation.
//!
//! The Levenberg–Marquardt iterates are projected into the box (each
//! internal parameter clamped, times after springs).

use super::csv::ModuliData;
use super::models::Model;

/// Lower bound of a spring constant, relative to the largest `|G*|`.
pub const SPRING_LOW: f64 = 1e-9;
/// Upper bound of a spring constant, relative to the largest `|G*|`.
pub const SPRING_HIGH: f64 = 1e2;
/// Relaxation times reach this factor beyond `1/omega_max` and `1/omega_min`.
pub const TIME_MARGIN: f64 = 1e2;
/// Bound on internal parameters without a physical bound (the logit of
/// `alpha`).
const THETA_MAX: f64 = 200.0;

/// The box of the internal (log) parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    /// `ln` of the spring bounds.
    pub ln_e: (f64, f64),
    /// `ln` of the relaxation-time bounds.
    pub ln_tau: (f64, f64),
    /// `ln` of the bounds of a parallel dashpot `eta_inf`.
    pub ln_eta_inf: (f64, f64),
}

impl Bounds {
    /// The bounds of a data set (finite for any data with a positive modulus
    /// and frequency; `omega` is increasing).
    pub fn new(d: &ModuliData) -> Bounds {
        let gmax = (0..d.len())
            .map(|i| d.storage[i].hypot(d.loss[i]))
            .fold(f64::MIN_POSITIVE, f64::max);
        let (w_min, w_max) = (d.omega[0], d.omega[d.len() - 1]);
        Bounds {
            ln_e: ((SPRING_LOW * gmax).ln(), (SPRING_HIGH * gmax).ln()),
            ln_tau: (
                (1.0 / (TIME_MARGIN * w_max)).ln(),
                (TIME_MARGIN / w_min).ln(),
            ),
            ln_eta_inf: (
                (SPRING_LOW * gmax / w_max).ln(),
                (SPRING_HIGH * gmax / w_min).ln(),
            ),
        }
    }

    /// Project internal parameters `theta` of `model` into the box.
    pub fn project(&self, model: &Model, theta: &mut [f64]) {
        let clamp = |v: f64, (lo, hi): (f64, f64)| if v.is_nan() { v } else { v.clamp(lo, hi) };
        match model.layout() {
            Some(lay) => {
                if let Some(i) = lay.spring {
                    theta[i] = clamp(theta[i], self.ln_e);
                }
                for &(ie, ieta) in &lay.elements {
                    theta[ie] = clamp(theta[ie], self.ln_e);
                    let (lo, hi) = self.ln_tau;
                    theta[ieta] = clamp(theta[ieta], (theta[ie] + lo, theta[ie] + hi));
                }
                if let Some(i) = lay.dashpot {
                    theta[i] = clamp(theta[i], self.ln_eta_inf);
                }
            }
            None => {
                // E1, E2, V1, logit(alpha); ln V1 = ln E1 + alpha ln tau1
                theta[0] = clamp(theta[0], self.ln_e);
                theta[1] = clamp(theta[1], self.ln_e);
                theta[3] = clamp(theta[3], (-THETA_MAX, THETA_MAX));
                let alpha = 1.0 / (1.0 + (-theta[3]).exp());
                let (lo, hi) = self.ln_tau;
                theta[2] = clamp(theta[2], (theta[0] + alpha * lo, theta[0] + alpha * hi));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_keeps_springs_and_times_in_the_box() {
        let d = ModuliData {
            omega: vec![1e-3, 1.0, 1e3],
            storage: vec![0.3, 0.4, 0.5],
            loss: vec![0.1, 0.2, 0.0],
        };
        let b = Bounds::new(&d);
        let gmax = 0.5f64;
        // spring far too large, an element far too weak and far too slow
        let mut t = vec![(1e6f64).ln(), (1e-30f64).ln(), (1e30f64).ln()];
        b.project(&Model::Sls, &mut t);
        let e1 = t[0].exp();
        let e2 = t[1].exp();
        let tau = (t[2] - t[0]).exp();
        assert!((e1 / (SPRING_HIGH * gmax) - 1.0).abs() < 1e-12, "{e1}");
        assert!((e2 / (SPRING_LOW * gmax) - 1.0).abs() < 1e-12, "{e2}");
        assert!((tau / (TIME_MARGIN / 1e-3) - 1.0).abs() < 1e-9, "{tau}");
        // inside the box nothing moves
        let inside = vec![0.1f64.ln(), 0.2f64.ln(), 0.3f64.ln()];
        let mut t = inside.clone();
        b.project(&Model::Sls, &mut t);
        assert_eq!(t, inside);
        // fractional: tau1 = (V1/E1)^(1/alpha) is bounded below
        let mut t = vec![0.1f64.ln(), 0.2f64.ln(), (1e-40f64).ln(), 0.0];
        b.project(&Model::Fractional, &mut t);
        let tau1 = ((t[2] - t[0]) / 0.5).exp();
        assert!((tau1 * TIME_MARGIN * 1e3 - 1.0).abs() < 1e-9, "{tau1}");
        // Jeffreys: the parallel dashpot is bounded like a spring at the
        // ends of the window, eta_inf in [1e-9 G_max/w_max, 1e2 G_max/w_min]
        for (eta, bound) in [
            (1e-40, SPRING_LOW * gmax / 1e3),
            (1e40, SPRING_HIGH * gmax / 1e-3),
        ] {
            let mut t = vec![0.1f64.ln(), 0.2f64.ln(), 0.3f64.ln(), f64::ln(eta)];
            b.project(&Model::Jeffreys, &mut t);
            assert_eq!(t[..3], [0.1f64.ln(), 0.2f64.ln(), 0.3f64.ln()]);
            let got = t[3].exp();
            assert!((got / bound - 1.0).abs() < 1e-9, "{got} vs {bound}");
        }
    }
}
