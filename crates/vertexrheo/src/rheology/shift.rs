//! The factors of one frequency of the linear response, shared by every
//! back end ([`mod@super::backend`]), and the sampling order of the discrete
//! protocol they encode.

use super::C64;
use serde::{Deserialize, Serialize};

/// When the stress is sampled within a time step (see [`super::time_domain`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SampleOrder {
    /// The strained state before the Euler update (the paper's code).
    Before,
    /// The state after the Euler update (default).
    #[default]
    After,
}

impl SampleOrder {
    /// `before` or `after`.
    pub fn name(self) -> &'static str {
        match self {
            SampleOrder::Before => "before",
            SampleOrder::After => "after",
        }
    }
}

/// The factors of one frequency in the response of every back end,
/// `G = A + eta_a s + (p dsigma/dr + zeta d)^T (H + zeta D)^{-1} (Xi - s beta)`
/// (module docs, "Dissipation"): `zeta` multiplies the dissipation matrix,
/// `s` the strain-rate couplings, `p` the elastic stress of the non-affine
/// displacement. Continuous time: `zeta = s = i omega`, `p = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Factor of `D` (`K A0 / gamma0`).
    pub zeta: C64,
    /// Factor of the strain rate (`K A0 / gamma0`).
    pub rate: C64,
    /// Prefactor of the elastic non-affine stress.
    pub prefactor: C64,
}

impl Shift {
    /// Continuous time at frequency `omega`.
    pub fn continuous(omega: f64) -> Self {
        let iw = C64::new(0.0, omega);
        Shift {
            zeta: iw,
            rate: iw,
            prefactor: C64::new(1.0, 0.0),
        }
    }

    /// The discrete Euler protocol with step `dt` and sampling order
    /// `order`: `zeta = (e^{i omega dt} - 1)/dt`, `s = (1 - e^{-i omega
    /// dt})/dt` (the strain rate of a step is its strain increment over
    /// `dt`), `p = e^{i omega dt}` (`after`) or 1 (`before`).
    pub fn discrete(omega: f64, dt: f64, order: SampleOrder) -> Self {
        let (sn, c) = (omega * dt).sin_cos();
        // e^{i x} - 1 = (cos x - 1) + i sin x, with cos x - 1 = -2 sin^2(x/2)
        let h = (0.5 * omega * dt).sin();
        let zeta = C64::new(-2.0 * h * h, sn) / dt;
        let z = C64::new(c, sn);
        Shift {
            zeta,
            rate: zeta / z,
            prefactor: match order {
                SampleOrder::After => z,
                SampleOrder::Before => C64::new(1.0, 0.0),
            },
        }
    }

    /// The shift of frequency `omega`: discrete with `dt` when given.
    pub fn of(omega: f64, dt: Option<f64>, order: SampleOrder) -> Self {
        match dt {
            Some(dt) => Shift::discrete(omega, dt, order),
            None => Shift::continuous(omega),
        }
    }
}
