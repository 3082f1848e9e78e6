//! A periodic simulation box given by a general 2x2 matrix.

use super::deformation::{det, inverse, mat_mul, mat_vec, Mat2};
use super::Vec2;
use serde::{Deserialize, Serialize};

/// Periodic box. `matrix[r][c]`: column `c` is box vector `a_c`, so
/// `a1 = (m[0][0], m[1][0])`, `a2 = (m[0][1], m[1][1])`. Area `det(B) > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeriodicBox {
    /// Row-major box matrix whose columns are the box vectors.
    pub matrix: Mat2,
    #[serde(skip)]
    inv: Option<Mat2>,
}

impl PeriodicBox {
    /// A box from its matrix; `None` unless the box vectors are finite and
    /// positively oriented (`det > 0`).
    pub fn new(matrix: Mat2) -> Option<Self> {
        let d = det(&matrix);
        if !(d.is_finite() && d > 0.0) {
            return None;
        }
        Some(PeriodicBox {
            matrix,
            inv: inverse(&matrix),
        })
    }

    /// Rectangular box `lx` by `ly`.
    pub fn rectangular(lx: f64, ly: f64) -> Option<Self> {
        Self::new([[lx, 0.0], [0.0, ly]])
    }

    /// Box area.
    pub fn area(&self) -> f64 {
        det(&self.matrix)
    }

    fn inv(&self) -> Mat2 {
        self.inv
            .unwrap_or_else(|| inverse(&self.matrix).expect("box matrix is invertible"))
    }

    /// Cartesian offset `B n` of the periodic image with integer shift `n`.
    #[inline(always)]
    pub fn image(&self, n: [i32; 2]) -> Vec2 {
        mat_vec(&self.matrix, [n[0] as f64, n[1] as f64])
    }

    /// Fractional coordinates `B^-1 r`.
    pub fn fractional(&self, r: Vec2) -> Vec2 {
        mat_vec(&self.inv(), r)
    }

    /// The integer shift `n` such that `r - B n` lies in the primary cell
    /// `[0,1)^2` in fractional coordinates.
    pub fn wrap_shift(&self, r: Vec2) -> [i32; 2] {
        let s = self.fractional(r);
        [s[0].floor() as i32, s[1].floor() as i32]
    }

    /// Minimum-image form of a separation vector `d`: `d - B n` with `n`
    /// the rounded fractional coordinates. Exact minimum image for boxes
    /// that are not strongly sheared (all junctions here are much shorter
    /// than the box), which is the regime of this crate.
    pub fn minimum_image(&self, d: Vec2) -> Vec2 {
        let s = self.fractional(d);
        let n = [s[0].round(), s[1].round()];
        let o = mat_vec(&self.matrix, n);
        [d[0] - o[0], d[1] - o[1]]
    }

    /// The box deformed affinely: `B -> F B`.
    pub fn deformed(&self, f: &Mat2) -> Option<Self> {
        Self::new(mat_mul(f, &self.matrix))
    }

    /// Box vectors `(a1, a2)`.
    pub fn vectors(&self) -> (Vec2, Vec2) {
        let m = &self.matrix;
        ([m[0][0], m[1][0]], [m[0][1], m[1][1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_image_of_wrapped_separation() {
        let b = PeriodicBox::new([[10.0, 1.0], [0.0, 8.0]]).unwrap();
        let d = [0.3, -0.2];
        for n in [[1, 0], [0, 1], [-1, 2], [3, -1]] {
            let o = b.image(n);
            let m = b.minimum_image([d[0] + o[0], d[1] + o[1]]);
            assert!((m[0] - d[0]).abs() < 1e-12 && (m[1] - d[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_degenerate_or_flipped_boxes() {
        assert!(PeriodicBox::new([[1.0, 2.0], [2.0, 4.0]]).is_none());
        assert!(PeriodicBox::new([[0.0, 1.0], [1.0, 0.0]]).is_none());
        assert!(PeriodicBox::new([[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
    }

    #[test]
    fn deformation_scales_area_by_det() {
        let b = PeriodicBox::rectangular(4.0, 3.0).unwrap();
        let d = b.deformed(&[[1.1, 0.3], [0.0, 0.9]]).unwrap();
        assert!((d.area() - 12.0 * 0.99).abs() < 1e-12);
    }

    #[test]
    fn serde_restores_inverse() {
        let b = PeriodicBox::new([[10.0, 1.0], [0.0, 8.0]]).unwrap();
        let s = serde_json::to_string(&b).unwrap();
        let c: PeriodicBox = serde_json::from_str(&s).unwrap();
        assert_eq!(b.fractional([1.0, 2.0]), c.fractional([1.0, 2.0]));
    }
}
