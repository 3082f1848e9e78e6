//! Uniform rescaling of a tissue, and the factor that removes its residual
//! hydrostatic stress.

use super::TilingError;
use crate::model::average_stress;
use crate::tissue::Tissue;

/// Scale box and vertices by `alpha` (`F = alpha I`).
pub fn rescale(t: &mut Tissue, alpha: f64) -> Result<(), TilingError> {
    t.deform(&[[alpha, 0.0], [0.0, alpha]])?;
    Ok(())
}

fn mean_normal_stress(t: &Tissue, alpha: f64) -> f64 {
    let mut u = t.clone();
    u.deform(&[[alpha, 0.0], [0.0, alpha]])
        .expect("positive scale keeps the box valid");
    let s = average_stress(&u);
    0.5 * (s[0][0] + s[1][1])
}

/// The factor `alpha` such that the tissue scaled by `alpha` (box and
/// vertices, affinely) has zero mean normal stress, found numerically on the
/// actual configuration by bracketing and bisection. For the regular
/// hexagonal tiling this is the root of `e_C'(alpha) = 0` of the paper's
/// supporting information (checked in `theory` tests).
pub fn stress_free_scale(t: &Tissue) -> Result<f64, TilingError> {
    let f = |a: f64| mean_normal_stress(t, a);
    // the mean stress is negative (compressive) for very small alpha where
    // the area term dominates, and grows with alpha
    let (mut lo, mut hi) = (1.0, 1.0);
    let f1 = f(1.0);
    if f1 == 0.0 {
        return Ok(1.0);
    }
    if f1 > 0.0 {
        while f(lo) > 0.0 {
            lo *= 0.8;
            if lo < 1e-3 {
                return Err(TilingError::NoStressFreeScale(
                    "the mean stress stays tensile when shrinking".into(),
                ));
            }
        }
    } else {
        while f(hi) < 0.0 {
            hi *= 1.25;
            if hi > 1e3 {
                return Err(TilingError::NoStressFreeScale(
                    "the mean stress stays compressive when expanding".into(),
                ));
            }
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}
