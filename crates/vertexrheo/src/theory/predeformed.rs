//! Affinely pre-deformed hexagonal tilings, `F = diag(fx, fy)`.
//!
//! Pre-deformation maps the regular pointy-top tiling (cells of area `A0`)
//! and the box by `F`. Every cell deforms identically, so per-cell
//! quantities give the tiling's: `A = fx fy A0`, two vertical edges of
//! length `l_v = s fy` and four slanted edges of length
//! `l_d = (s/2) sqrt(3 fx^2 + fy^2)`, `s` = [`hex_side`]`(A0)`.
//!
//! Simple shear `[[1, e], [0, 1]]` maps an edge `(l_x, l_y)` to
//! `(l_x + e l_y, l_y)`, so `d|l|/de = l_x l_y/|l|` and
//! `d^2|l|/de^2 = l_y^4/|l|^3` at `e = 0`. The mirror `x -> -x` of the
//! deformed cell makes `dP/de = 0`, and the area is exactly invariant, so
//!
//! `G_affine = Gamma (P - P0) P'' / A`,  `P'' = 2 l_v + (s fy)^4 / (4 l_d^3)`,
//!
//! and `G_affine` vanishes exactly where `P = P0`:
//! `p_c(F) = P(F)/sqrt(A0)` (the *undeformed* preferred area sets the unit,
//! as in the paper). The area term (with `A = a^2 A0` for biaxial) does not
//! enter the shear modulus at all, only the volume `V = A` it is divided by.
//!
//! **Force balance.** For uniaxial and pure-shear pre-deformation the affine
//! state is *not* a mechanical equilibrium unless `P = P0`: the two vertex
//! sublattices feel opposite vertical forces
//! `F_y = -2 Gamma (P - P0) (s fy / l_d - 1)` ([`predeformed_vertex_force`]);
//! only then are the junction angles 120 degrees. Biaxial pre-deformation
//! keeps the regular shape and is balanced. The affine moduli here are the
//! instantaneous moduli of the affinely pre-deformed state, as in the paper.

use super::{bulk_modulus_of_cell, check_positive, hex_side, HexParams, TheoryError};
use crate::geometry::Predeformation;

/// Geometry of the pre-deformed cell (all cells are identical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeformedHexagon {
    /// `fx`, `fy` of `F = diag(fx, fy)`.
    pub stretch: [f64; 2],
    /// Cell area `fx fy A0`.
    pub area: f64,
    /// Length of each of the two vertical edges, `s fy`.
    pub vertical_edge: f64,
    /// Length of each of the four slanted edges, `(s/2) sqrt(3 fx^2 + fy^2)`.
    pub slanted_edge: f64,
    /// Perimeter `2 l_v + 4 l_d`.
    pub perimeter: f64,
    /// `d^2 P / de^2` under simple shear `[[1, e], [0, 1]]` at `e = 0`.
    pub perimeter_shear_curvature: f64,
}

fn stretches(pre: &Predeformation) -> Result<[f64; 2], TheoryError> {
    let a = check_positive("a", pre.factor())?;
    Ok(match pre {
        Predeformation::Uniaxial(_) => [a, 1.0],
        Predeformation::Biaxial(_) => [a, a],
        Predeformation::PureShear(_) => [a, 1.0 / a],
    })
}

/// The pre-deformed cell of the tiling with preferred area `a0`.
pub fn predeformed_cell(a0: f64, pre: &Predeformation) -> Result<DeformedHexagon, TheoryError> {
    let a0 = check_positive("a0", a0)?;
    let [fx, fy] = stretches(pre)?;
    let s = hex_side(a0);
    let lv = s * fy;
    let ld = 0.5 * s * (3.0 * fx * fx + fy * fy).sqrt();
    let ly_d = 0.5 * s * fy;
    Ok(DeformedHexagon {
        stretch: [fx, fy],
        area: fx * fy * a0,
        vertical_edge: lv,
        slanted_edge: ld,
        perimeter: 2.0 * lv + 4.0 * ld,
        perimeter_shear_curvature: 2.0 * lv + 4.0 * ly_d.powi(4) / ld.powi(3),
    })
}

/// Solid-fluid transition of the pre-deformed hexagonal tiling,
/// `p_c(a) = P(F)/sqrt(A0)` (dimensionless, independent of `A0`):
///
/// * uniaxial `diag(a, 1)`: `sqrt(8 sqrt 3) (1 + sqrt(1 + 3a^2)) / 3`
///   (paper Eq. phaseBoundary, agrees),
/// * biaxial `diag(a, a)`: `a sqrt(8 sqrt 3)` (paper Eq. S, agrees),
/// * pure shear `diag(a, 1/a)`: `sqrt(8 sqrt 3) (1 + sqrt(1 + 3a^4)) / (3a)`
///   (paper, agrees).
pub fn p_c_predeformed(pre: &Predeformation) -> Result<f64, TheoryError> {
    Ok(predeformed_cell(1.0, pre)?.perimeter)
}

/// Affine shear modulus (simple shear `[[1, e], [0, 1]]` applied on top of
/// the pre-deformation) `G = (1/V) d^2E/de^2 = Gamma (P - P0) P''/A`, units of
/// `Gamma`. Closed forms (units `K = A0 = 1`, `q = 1 + 3a^2` resp.
/// `1 + 3a^4`, `p_c(a)` from [`p_c_predeformed`]):
///
/// * uniaxial: `2 sqrt2 3^(1/4) Gamma (p_c(a) - p0) (1 + q^(-3/2)) / (3a)`
///   = the paper's printed formula,
/// * biaxial: `3 sqrt(3) Gamma (1 - p0/(a p_c))` = the paper's,
/// * pure shear: `2 sqrt2 3^(1/4) Gamma (p_c(a) - p0) (1 + q^(-3/2)) / (3a)`
///   (same form as uniaxial with `q = 1 + 3a^4` and its own `p_c(a)`), i.e.
///   the paper's printed formula divided by `a`: written in the paper's
///   variables, its denominator `3^(7/4) a (1+3a^4)^(3/2)` should read
///   `3^(7/4) a^2 (1+3a^4)^(3/2)`.
pub fn shear_modulus_affine_predeformed(
    params: &HexParams,
    pre: &Predeformation,
) -> Result<f64, TheoryError> {
    params.validate()?;
    let c = predeformed_cell(params.a0, pre)?;
    Ok(
        params.gamma * (c.perimeter - params.preferred_perimeter()) * c.perimeter_shear_curvature
            / c.area,
    )
}

/// Affine bulk modulus of the pre-deformed tiling under `F = (1+e) I`
/// applied on top of the pre-deformation:
/// `B = 2 K A + Gamma P0 P/(2A)` with the deformed `A`, `P` (units `K A0`).
/// For biaxial pre-deformation this is also the relaxed bulk modulus; for
/// uniaxial/pure shear the state is not force-balanced (see
/// [`predeformed_vertex_force`]) and the internal mode couples to bulk
/// strain, so only the affine value is given.
pub fn bulk_modulus_affine_predeformed(
    params: &HexParams,
    pre: &Predeformation,
) -> Result<f64, TheoryError> {
    params.validate()?;
    let c = predeformed_cell(params.a0, pre)?;
    Ok(bulk_modulus_of_cell(params, c.area, c.perimeter))
}

/// The y-component of the force `-dE/dr` on a vertex of the "top" sublattice
/// (the 90-degree vertex of a cell) in the affinely pre-deformed tiling,
/// `F_y = -2 Gamma (P - P0) (s fy / l_d - 1)` (energy/length); the other
/// sublattice feels `-F_y`, x-components vanish. Zero for biaxial
/// pre-deformation, at `a = 1`, and where `P = P0`.
pub fn predeformed_vertex_force(
    params: &HexParams,
    pre: &Predeformation,
) -> Result<f64, TheoryError> {
    params.validate()?;
    let c = predeformed_cell(params.a0, pre)?;
    let s = hex_side(params.a0);
    Ok(-2.0
        * params.gamma
        * (c.perimeter - params.preferred_perimeter())
        * (s * c.stretch[1] / c.slanted_edge - 1.0))
}
