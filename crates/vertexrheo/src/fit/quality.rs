//! The quality of a fit: rms relative residual per channel, and the error
//! of the loss peak.
//!
//! For data `G'_i, G''_i` at frequencies `omega_i` and a fitted model,
//! `storage = sqrt(mean_i ((G'_model - G'_i)/|G*_i|)^2)` and
//! `loss = sqrt(mean_i ((G''_model - G''_i)/|G*_i|)^2)`, with
//! `|G*_i| = sqrt(G'_i^2 + G''_i^2)` and the mean over every frequency with
//! `|G*_i| > 0`: the two channels of the objective of [`super::lm`], each
//! on the scale of the modulus at that frequency (so `storage` sees a
//! missed `G'(0)` or `G'(inf)` at the ends of the window). As `G''` is a
//! small part of `|G*|` wherever `G'` is large (disordered tilings in bulk:
//! `B''` at its peak is 3–25% of `|B*|`), a misfit of the loss peak hardly
//! shows in `loss`; hence
//! `peak = |max_i G''_model(omega_i) / max_i G''_i - 1|`, the relative error
//! of the loss peak height on the sampled frequencies (`0` when the data
//! have no loss above `1e-12 max |G*|`, e.g. an elastic response).
//!
//! A fit is **good** when all three are at most [`QUALITY_THRESHOLD`]; the
//! study figures draw the constants of other fits with open markers and the
//! report lists them.
//!
//! The threshold, `0.05`, is the tolerance of the checks the fits are held
//! to (`tests/fit_disordered.rs`): `G'(0)`, `G'(inf)` and the loss peak
//! height of the data within 5%. Measured: the exact SLS of the hexagonal
//! solid is at round-off (`2e-16`); a generalised Maxwell fit (`maxwell:auto`) of the
//! 30-cell disordered ensembles of that test below `1e-3` (of 200-cell
//! ensembles at p0 = 3.88–3.90 in shear, a peak error up to `0.1`); the SLS
//! or Burgers fit of a disordered ensemble `0.002`–`0.3` in the channels but
//! a loss peak `14`–`70%` off, since a single relaxation time cannot follow
//! the broad spectrum of a disordered tiling (an SLS through both plateaus
//! peaks at `(G'(inf) - G'(0))/2`; docs/paper-notes.md, "Viscoelastic
//! fits").

use serde::{Deserialize, Serialize};

/// Largest value of each of the three measures of a good fit.
pub const QUALITY_THRESHOLD: f64 = 0.05;

/// Rms relative residuals of a fit, per channel (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quality {
    /// Rms of `(G'_model - G'_data)/|G*_data|`.
    pub storage: f64,
    /// Rms of `(G''_model - G''_data)/|G*_data|`.
    pub loss: f64,
    /// Relative error of the loss peak height.
    pub peak: f64,
    /// All three at most [`QUALITY_THRESHOLD`].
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
        let (mut peak_data, mut peak_model, mut gmax) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..omega.len() {
            let scale = storage[i].hypot(loss[i]);
            if !(scale > 0.0 && scale.is_finite()) {
                continue;
            }
            let (gp, gpp) = model(omega[i]);
            peak_data = peak_data.max(loss[i]);
            peak_model = peak_model.max(gpp);
            gmax = gmax.max(scale);
            s += ((gp - storage[i]) / scale).powi(2);
            l += ((gpp - loss[i]) / scale).powi(2);
            n += 1;
        }
        let n = n.max(1) as f64;
        let peak = if peak_data > 1e-12 * gmax {
            (peak_model / peak_data - 1.0).abs()
        } else {
            0.0
        };
        Quality::new((s / n).sqrt(), (l / n).sqrt(), peak)
    }

    /// From the two rms values and the peak error.
    pub fn new(storage: f64, loss: f64, peak: f64) -> Quality {
        Quality {
            storage,
            loss,
            peak,
            good: [storage, loss, peak]
                .iter()
                .all(|&q| q <= QUALITY_THRESHOLD),
        }
    }

    /// The largest of the three.
    pub fn worst(&self) -> f64 {
        self.storage.max(self.loss).max(self.peak)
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
        assert_eq!(q.peak, 0.0);
        assert!(!q.good);
        assert!(Quality::new(0.05, 0.01, 0.0).good);
        assert!(!Quality::new(0.01, 0.0500001, 0.0).good);
        assert!(!Quality::new(0.01, 0.01, 0.06).good);
        // a NaN never counts as good
        assert!(!Quality::new(f64::NAN, 0.0, 0.0).good);
    }

    #[test]
    fn a_missed_loss_peak_is_seen_even_where_loss_is_small() {
        // G'' is 1% of |G*|: the fit's peak 20% high costs 0.002 in `loss`
        let q = Quality::measure(&[1.0, 2.0], &[1.0, 1.0], &[0.01, 0.005], |w| {
            (1.0, if w == 1.0 { 0.012 } else { 0.005 })
        });
        assert!(q.loss < 0.002, "{q:?}");
        assert!((q.peak - 0.2).abs() < 1e-12, "{q:?}");
        assert!(!q.good);
        // no loss in the data: no peak to miss
        let q = Quality::measure(&[1.0], &[1.0], &[0.0], |_| (1.0, 0.0));
        assert_eq!(q.peak, 0.0);
        assert!(q.good);
    }
}
