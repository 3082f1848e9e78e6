//! The quality of a fit: rms relative residual per channel.
//!
//! For data `G'_i, G''_i` at frequencies `omega_i` and a fitted model,
//! `storage = sqrt(mean_i ((G'_model - G'_i)/|G*_i|)^2)` and
//! `loss = sqrt(mean_i ((G''_model - G''_i)/|G*_i|)^2)`, with
//! `|G*_i| = sqrt(G'_i^2 + G''_i^2)` and the mean over every frequency with
//! `|G*_i| > 0`: the two channels of the objective of [`super::lm`], each
//! on the scale of the modulus at that frequency. A fit is **good** when
//! both are at most [`QUALITY_THRESHOLD`]; the study figures draw the
//! constants of other fits with open markers and the report lists them.
//!
//! The threshold, `0.05`: a fitted curve that misses the data by 5% of
//! `|G*|` in rms is visibly off on a log-log plot of the moduli and its
//! limits `G'(0)`, `G'(inf)` or loss peak are off by about as much (the
//! checks in `tests/fit_disordered.rs`); the exact SLS of the hexagonal
//! solid has `1e-10`, a generalised Maxwell fit of a disordered ensemble
//! below `0.01`, and the SLS or Burgers fit of a disordered ensemble
//! `0.02`–`0.1`, the upper end where a single relaxation time cannot follow
//! a broad spectrum (docs/paper-notes.md, "Viscoelastic fits").

use serde::{Deserialize, Serialize};

/// Largest rms relative residual (either channel) of a good fit.
pub const QUALITY_THRESHOLD: f64 = 0.05;

/// Rms relative residuals of a fit, per channel (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quality {
    /// Rms of `(G'_model - G'_data)/|G*_data|`.
    pub storage: f64,
    /// Rms of `(G''_model - G''_data)/|G*_data|`.
    pub loss: f64,
    /// Both at most [`QUALITY_THRESHOLD`].
    pub good: bool,
}

impl Quality {
    /// The quality of `model` (frequency to `(G', G'')`) on the data.
    pub fn measure(
        omega: &[f64],
        storage: &[f64],
        loss: &[f64],
        model: impl Fn(f64) -> (f64, f64),
    ) -> Quality {
        let (mut s, mut l, mut n) = (0.0, 0.0, 0usize);
        for i in 0..omega.len() {
            let scale = storage[i].hypot(loss[i]);
            if !(scale > 0.0 && scale.is_finite()) {
                continue;
            }
            let (gp, gpp) = model(omega[i]);
            s += ((gp - storage[i]) / scale).powi(2);
            l += ((gpp - loss[i]) / scale).powi(2);
            n += 1;
        }
        let n = n.max(1) as f64;
        Quality::new((s / n).sqrt(), (l / n).sqrt())
    }

    /// From the two rms values.
    pub fn new(storage: f64, loss: f64) -> Quality {
        Quality {
            storage,
            loss,
            good: storage <= QUALITY_THRESHOLD && loss <= QUALITY_THRESHOLD,
        }
    }

    /// The larger of the two channels.
    pub fn worst(&self) -> f64 {
        self.storage.max(self.loss)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_are_measured_on_the_scale_of_the_modulus() {
        // |G*| = 5 at both frequencies; G' off by 0.5 at one, G'' exact
        let q = Quality::measure(&[1.0, 2.0], &[3.0, 4.0], &[4.0, 3.0], |w| {
            if w == 1.0 {
                (3.5, 4.0)
            } else {
                (4.0, 3.0)
            }
        });
        assert!((q.storage - (0.01f64 / 2.0).sqrt()).abs() < 1e-15);
        assert_eq!(q.loss, 0.0);
        assert!(!q.good);
        assert!(Quality::new(0.05, 0.01).good);
        assert!(!Quality::new(0.01, 0.0500001).good);
        // a NaN never counts as good
        assert!(!Quality::new(f64::NAN, 0.0).good);
    }
}
