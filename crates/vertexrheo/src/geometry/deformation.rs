//! Deformation gradients: simple shear, biaxial, uniaxial and pure shear.

use super::Vec2;
use serde::{Deserialize, Serialize};

/// A 2x2 matrix stored row-major: `m[row][col]`.
pub type Mat2 = [[f64; 2]; 2];

/// Identity matrix.
pub const IDENTITY: Mat2 = [[1.0, 0.0], [0.0, 1.0]];

/// `m v`.
#[inline(always)]
pub fn mat_vec(m: &Mat2, v: Vec2) -> Vec2 {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

/// `a b`.
pub fn mat_mul(a: &Mat2, b: &Mat2) -> Mat2 {
    let mut c = [[0.0; 2]; 2];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cij) in row.iter_mut().enumerate() {
            *cij = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

/// Determinant.
pub fn det(m: &Mat2) -> f64 {
    m[0][0] * m[1][1] - m[0][1] * m[1][0]
}

/// Inverse; `None` when singular.
pub fn inverse(m: &Mat2) -> Option<Mat2> {
    let d = det(m);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    Some([[m[1][1] / d, -m[0][1] / d], [-m[1][0] / d, m[0][0] / d]])
}

/// The strain modes used to probe the rheology.
///
/// * `Shear`: simple shear `F = [[1, e], [0, 1]]`; the conjugate stress is
///   `sigma_xy`, and `(1/V) dE/de = sigma_xy`.
/// * `Bulk`: biaxial strain `F = (1 + e) I`; the conjugate stress is the mean
///   normal stress `(sigma_xx + sigma_yy)/2`, and `(1/(2V)) dE/de` equals it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "lowercase")]
pub enum StrainMode {
    /// Simple shear `[[1, e], [0, 1]]`.
    Shear,
    /// Biaxial (isotropic) strain `(1 + e) I`.
    Bulk,
}

impl StrainMode {
    /// Deformation gradient at strain `e`.
    pub fn gradient(self, e: f64) -> Mat2 {
        match self {
            StrainMode::Shear => [[1.0, e], [0.0, 1.0]],
            StrainMode::Bulk => [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        }
    }

    /// Generator `G = dF/de` (constant for both modes).
    pub fn generator(self) -> Mat2 {
        match self {
            StrainMode::Shear => [[0.0, 1.0], [0.0, 0.0]],
            StrainMode::Bulk => IDENTITY,
        }
    }

    /// The stress conjugate to this mode, from a stress tensor
    /// `[[sxx, sxy], [sxy, syy]]`.
    pub fn conjugate_stress(self, s: &Mat2) -> f64 {
        match self {
            StrainMode::Shear => s[0][1],
            StrainMode::Bulk => 0.5 * (s[0][0] + s[1][1]),
        }
    }

    /// Factor `c` such that the conjugate stress is `(1/(c V)) dE/de`:
    /// 1 for shear, 2 for bulk (the trace is twice the mean normal stress).
    pub fn virial_factor(self) -> f64 {
        match self {
            StrainMode::Shear => 1.0,
            StrainMode::Bulk => 2.0,
        }
    }

    /// Name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            StrainMode::Shear => "shear",
            StrainMode::Bulk => "bulk",
        }
    }
}

/// A pre-deformation of a tiling by a factor `a > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "a", rename_all = "kebab-case")]
pub enum Predeformation {
    /// `F = diag(a, 1)`.
    Uniaxial(f64),
    /// `F = diag(a, a)`.
    Biaxial(f64),
    /// `F = diag(a, 1/a)`.
    PureShear(f64),
}

/// Smallest pre-deformation factor `a` accepted (a tenfold compression).
pub const PREDEFORM_MIN: f64 = 0.1;
/// Largest pre-deformation factor `a` accepted (a tenfold stretch).
pub const PREDEFORM_MAX: f64 = 10.0;

impl Predeformation {
    /// The factor `a`.
    pub fn factor(&self) -> f64 {
        match *self {
            Predeformation::Uniaxial(a)
            | Predeformation::Biaxial(a)
            | Predeformation::PureShear(a) => a,
        }
    }

    /// Deformation gradient.
    pub fn gradient(&self) -> Mat2 {
        match *self {
            Predeformation::Uniaxial(a) => [[a, 0.0], [0.0, 1.0]],
            Predeformation::Biaxial(a) => [[a, 0.0], [0.0, a]],
            Predeformation::PureShear(a) => [[a, 0.0], [0.0, 1.0 / a]],
        }
    }

    /// Parse `uniaxial:A`, `biaxial:A` or `pure-shear:A`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (kind, a) = s
            .split_once(':')
            .ok_or_else(|| format!("pre-deformation '{s}' is not of the form KIND:A"))?;
        let a: f64 = a
            .trim()
            .parse()
            .map_err(|_| format!("pre-deformation factor '{a}' is not a number"))?;
        if !(a.is_finite() && (PREDEFORM_MIN..=PREDEFORM_MAX).contains(&a)) {
            return Err(format!(
                "pre-deformation factor a = {} must be in [{PREDEFORM_MIN}, {PREDEFORM_MAX}] (1 is undeformed)",
                crate::model::short_number(a)
            ));
        }
        match kind.trim() {
            "uniaxial" => Ok(Predeformation::Uniaxial(a)),
            "biaxial" => Ok(Predeformation::Biaxial(a)),
            "pure-shear" | "pure_shear" | "pureshear" => Ok(Predeformation::PureShear(a)),
            other => Err(format!(
                "unknown pre-deformation kind '{other}' (expected uniaxial, biaxial or pure-shear)"
            )),
        }
    }

    /// `KIND:A` form, the inverse of [`Predeformation::parse`].
    pub fn label(&self) -> String {
        match *self {
            Predeformation::Uniaxial(a) => format!("uniaxial:{a}"),
            Predeformation::Biaxial(a) => format!("biaxial:{a}"),
            Predeformation::PureShear(a) => format!("pure-shear:{a}"),
        }
    }
}

/// A general affine deformation `r -> F r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deformation {
    /// Deformation gradient `F`.
    pub f: Mat2,
}

impl Deformation {
    /// Incremental deformation `F(e_new) F(e_old)^-1` of a strain mode,
    /// computed in closed form (no matrix inversion round-off):
    /// shear: `[[1, e_new - e_old], [0, 1]]`; bulk: `(1+e_new)/(1+e_old) I`.
    pub fn increment(mode: StrainMode, e_old: f64, e_new: f64) -> Self {
        let f = match mode {
            StrainMode::Shear => [[1.0, e_new - e_old], [0.0, 1.0]],
            StrainMode::Bulk => {
                let r = (1.0 + e_new) / (1.0 + e_old);
                [[r, 0.0], [0.0, r]]
            }
        };
        Deformation { f }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_round_trip() {
        for s in ["uniaxial:0.95", "biaxial:1.05", "pure-shear:1.1"] {
            let p = Predeformation::parse(s).unwrap();
            assert_eq!(p.label(), s);
        }
        assert!(Predeformation::parse("uniaxial:0").is_err());
        assert!(Predeformation::parse("uniaxial:-1").is_err());
        assert!(Predeformation::parse("twist:1").is_err());
        assert!(Predeformation::parse("uniaxial").is_err());
    }

    #[test]
    fn increment_composes() {
        for mode in [StrainMode::Shear, StrainMode::Bulk] {
            let (e0, e1) = (0.013, -0.021);
            let inc = Deformation::increment(mode, e0, e1).f;
            let composed = mat_mul(&inc, &mode.gradient(e0));
            let direct = mode.gradient(e1);
            for i in 0..2 {
                for j in 0..2 {
                    assert!((composed[i][j] - direct[i][j]).abs() < 1e-15);
                }
            }
        }
    }

    #[test]
    fn inverse_is_inverse() {
        let m = [[1.3, 0.2], [-0.4, 0.9]];
        let inv = inverse(&m).unwrap();
        let p = mat_mul(&m, &inv);
        assert!((p[0][0] - 1.0).abs() < 1e-15 && p[0][1].abs() < 1e-15);
        assert!(inverse(&[[1.0, 2.0], [2.0, 4.0]]).is_none());
    }
}
