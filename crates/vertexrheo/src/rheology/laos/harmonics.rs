//! Harmonic analysis of a periodic stress signal under the strain
//! `e(t) = e0 sin(omega t)`.
//!
//! # Fourier coefficients
//!
//! Over whole cycles of `M` samples per cycle at the phases
//! `theta_j = 2 pi j / M` (`j = 1, 2, ...`, the sample of step `j` of the
//! time-domain protocol), the stress is written
//! `sigma(t) = sigma_dc + e0 sum_n [G'_n sin(n theta) + G''_n cos(n theta)]`
//! and
//! `G'_n = (2 / (N e0)) sum_j sigma_j sin(n theta_j)`,
//! `G''_n = (2 / (N e0)) sum_j sigma_j cos(n theta_j)` (`N` samples). For
//! `n = 1` this is the block transform of [`crate::rheology::blocks`]
//! (`G*_1 = G'_1 + i G''_1`, `G''_1 >= 0` dissipative). The discrete sums
//! are exact for a signal whose harmonics stop below `M/2`; a harmonic
//! `m` aliases onto `n` when `m = k M +- n`, so the 5th harmonic is
//! contaminated by the 95th and 105th at `M = 100` (by the 20th and 30th
//! at the paper's `M = 25`). A constant offset drops out exactly.
//!
//! Intensities `I_n = |G*_n| = sqrt(G'_n^2 + G''_n^2)` (`K A0`): the
//! ratios `I_3/I_1`, `I_5/I_1` are the odd-harmonic intensity ratios of
//! FT rheology.
//!
//! # Chebyshev coefficients (Ewoldt, Hosoi, McKinley, J. Rheol. 52, 1427 (2008))
//!
//! With `x = e/e0 = sin(theta)` and `y = (de/dt)/(e0 omega) = cos(theta)`,
//! the elastic and viscous stresses (the parts odd in `x` and in `y`) are
//! `sigma' = e0 sum_n e_n T_n(x)`, `sigma'' = e0 omega sum_n v_n T_n(y)`
//! (`T_n` Chebyshev polynomials of the first kind, `n` odd), with
//! `e_n = G'_n (-1)^((n-1)/2)` (`K A0`) and `v_n = G''_n / omega`
//! (`gamma0`, a viscosity). The sign follows from `sin(n theta) =
//! (-1)^((n-1)/2) T_n(sin theta)` and `cos(n theta) = T_n(cos theta)` for
//! odd `n`; EHM use the same strain `e0 sin(omega t)` and the same
//! expansion `sum G'_n sin + G''_n cos`, so the formulas are theirs
//! unchanged. `e_3 > 0` is intra-cycle strain stiffening, `e_3 < 0`
//! softening; `v_3 > 0` shear thickening, `v_3 < 0` thinning.

use crate::rheology::RheologyError;
use serde::{Deserialize, Serialize};

/// Coefficients of harmonic `n` (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Harmonic number.
    pub n: usize,
    /// `G'_n`: coefficient of `e0 sin(n omega t)` (`K A0`).
    pub storage: f64,
    /// `G''_n`: coefficient of `e0 cos(n omega t)` (`K A0`).
    pub loss: f64,
}

impl Harmonic {
    /// `I_n = |G*_n|` (`K A0`).
    pub fn intensity(&self) -> f64 {
        self.storage.hypot(self.loss)
    }

    /// The elastic Chebyshev coefficient `e_n = G'_n (-1)^((n-1)/2)`
    /// (`K A0`; odd `n`).
    pub fn elastic_chebyshev(&self) -> f64 {
        if (self.n / 2).is_multiple_of(2) {
            self.storage
        } else {
            -self.storage
        }
    }

    /// The viscous Chebyshev coefficient `v_n = G''_n / omega` (`gamma0`;
    /// odd `n`), at frequency `omega` (`K A0 / gamma0`).
    pub fn viscous_chebyshev(&self, omega: f64) -> f64 {
        self.loss / omega
    }
}

/// `G'_n`, `G''_n` of `stress` (module docs): `stress[j]` is the sample at
/// phase `2 pi (j + 1) / samples_per_cycle`, over a whole number of cycles;
/// `amplitude` is `e0`.
pub fn harmonic(
    stress: &[f64],
    samples_per_cycle: usize,
    amplitude: f64,
    n: usize,
) -> Result<Harmonic, RheologyError> {
    let m = samples_per_cycle;
    if m == 0 || stress.is_empty() || !stress.len().is_multiple_of(m) {
        return Err(RheologyError::BadParameter(format!(
            "harmonic analysis needs whole cycles: {} samples at {m} a cycle",
            stress.len()
        )));
    }
    if 2 * n >= m {
        return Err(RheologyError::BadParameter(format!(
            "harmonic {n} needs more than {} samples a cycle (got {m})",
            2 * n
        )));
    }
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "strain amplitude {amplitude} must be finite and > 0"
        )));
    }
    let (mut s, mut c) = (0.0, 0.0);
    for (j, &x) in stress.iter().enumerate() {
        // the phase from the integer index, reduced to one cycle
        let k = ((j + 1) * n) % m;
        let (sn, cs) = (2.0 * std::f64::consts::PI * k as f64 / m as f64).sin_cos();
        s += x * sn;
        c += x * cs;
    }
    let scale = 2.0 / (stress.len() as f64 * amplitude);
    Ok(Harmonic {
        n,
        storage: s * scale,
        loss: c * scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chebyshev(n: usize, x: f64) -> f64 {
        // T_n by the recurrence T_{k+1} = 2 x T_k - T_{k-1}
        let (mut a, mut b) = (1.0, x);
        if n == 0 {
            return a;
        }
        for _ in 1..n {
            (a, b) = (b, 2.0 * x * b - a);
        }
        b
    }

    /// A stress built from known Chebyshev coefficients of the elastic
    /// and viscous parts (EHM 2008), plus an offset and a 2nd harmonic
    /// (even in time, neither elastic nor viscous): the analysis returns
    /// the coefficients, with `e_3 = -G'_3`, `e_5 = +G'_5`.
    #[test]
    fn recovers_known_chebyshev_coefficients_with_their_signs() {
        let (e0, omega, m, cycles) = (0.2, 2.5, 100, 3);
        let e = [(1, 0.8), (3, 0.05), (5, -0.01)];
        let v = [(1, 0.3), (3, -0.02), (5, 0.004)];
        let mut stress = Vec::new();
        for j in 1..=m * cycles {
            let th = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
            let (x, y) = (th.sin(), th.cos());
            let elastic: f64 = e.iter().map(|&(n, c)| c * chebyshev(n, x)).sum();
            let viscous: f64 = v.iter().map(|&(n, c)| c * chebyshev(n, y)).sum();
            stress.push(0.7 + e0 * elastic + e0 * omega * viscous + 0.01 * (2.0 * th).sin());
        }
        for k in 0..3 {
            let h = harmonic(&stress, m, e0, e[k].0).unwrap();
            assert!((h.elastic_chebyshev() - e[k].1).abs() < 1e-13, "{h:?}");
            assert!((h.viscous_chebyshev(omega) - v[k].1).abs() < 1e-13, "{h:?}");
        }
        let h3 = harmonic(&stress, m, e0, 3).unwrap();
        assert!((h3.storage + 0.05).abs() < 1e-13, "G'_3 = -e_3");
        assert!((h3.loss - omega * -0.02).abs() < 1e-13);
        let h5 = harmonic(&stress, m, e0, 5).unwrap();
        assert!((h5.storage + 0.01).abs() < 1e-13, "G'_5 = +e_5");
        let h1 = harmonic(&stress, m, e0, 1).unwrap();
        assert!((h1.intensity() - 0.8f64.hypot(omega * 0.3)).abs() < 1e-13);
        // the 2nd harmonic is found where it is and nowhere else
        let h2 = harmonic(&stress, m, e0, 2).unwrap();
        assert!((h2.storage - 0.01 / e0).abs() < 1e-13 && h2.loss.abs() < 1e-13);
    }

    #[test]
    fn partial_cycles_and_too_few_samples_are_refused() {
        assert!(harmonic(&[1.0; 150], 100, 0.1, 1).is_err());
        assert!(harmonic(&[1.0; 20], 10, 0.1, 5).is_err());
        assert!(harmonic(&[1.0; 20], 10, 0.0, 1).is_err());
        assert!(harmonic(&[1.0; 22], 11, 0.1, 5).is_ok());
    }
}
