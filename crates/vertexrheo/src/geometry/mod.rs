//! Periodic box and affine deformations.
//!
//! Conventions: a box is a 2x2 matrix whose *columns* are the box vectors
//! `a1`, `a2`; a point `r` has fractional coordinates `s = B^-1 r`. An affine
//! deformation with gradient `F` maps `r -> F r` and `B -> F B`.

mod deformation;
mod periodic_box;

pub use deformation::{
    det, inverse, mat_mul, mat_vec, Deformation, Mat2, Predeformation, StrainMode, IDENTITY,
};
pub use periodic_box::PeriodicBox;

/// A 2D vector `[x, y]`.
pub type Vec2 = [f64; 2];

/// `a - b`.
#[inline(always)]
pub fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// `a + b`.
#[inline(always)]
pub fn add(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] + b[0], a[1] + b[1]]
}

/// z-component of `a x b`.
#[inline(always)]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// `a . b`.
#[inline(always)]
pub fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Euclidean norm.
#[inline(always)]
pub fn norm(a: Vec2) -> f64 {
    dot(a, a).sqrt()
}
