//! Closed-form linear mechanics of the regular hexagonal vertex-model tiling.
//!
//! Everything here is analytic: no tiling is built and no solver is run. The
//! formulas are derived (and checked in this module's tests by independent
//! finite differences) for the energy
//!
//! ```text
//! E = sum_C K/2 (A_C - A0)^2 + Gamma/2 (P_C - P0)^2,    P0 = p0 sqrt(A0),
//! ```
//!
//! on the periodic *pointy-top* honeycomb built by the project (a vertex at
//! 90 degrees, vertical edges at the left and right sides, cells in
//! horizontal rows). Pre-deformations `F = diag(fx, fy)` map every vertex and
//! the box by `F`; the deformed cell has two vertical edges of length
//! `s fy` and four slanted edges of length `(s/2) sqrt(3 fx^2 + fy^2)`, where
//! `s = sqrt(2 A0 / (3 sqrt 3))` is the side of the regular hexagon of area
//! `A0`.
//!
//! # Units and conventions
//!
//! * `K` has units energy/length^4, `A0` length^2, `Gamma` energy/length^2
//!   (i.e. units of `K A0`), `p0` is dimensionless. With the project's units
//!   (`K = A0 = 1`) energies are in `K A0^2`, lengths in `sqrt(A0)`, moduli
//!   and stresses in `K A0`, and `Gamma` is the paper's `Gamma/(K A0)`.
//! * Stress is tension-positive, `sigma = (1/V) dE/d(strain)`: for simple
//!   shear `F = [[1, e], [0, 1]]` the conjugate stress is `sigma_xy`, for
//!   biaxial `F = (1+e) I` it is the mean normal stress
//!   `(sigma_xx + sigma_yy)/2 = (1/(2V)) dE/de` (at the current state).
//! * A modulus is the derivative of the conjugate (current-state) stress with
//!   respect to the strain at `e = 0`. For simple shear `V` is constant and
//!   the increments compose additively, so `G = (1/V) d^2E/de^2`. For
//!   biaxial strain `V(e) = V (1+e)^2` and the modulus is
//!   `B = (E'' - E') / (2V)`, which includes the residual-pressure term.
//! * "Affine" moduli (`*_affine`) are the response with all vertices following
//!   the deformation (the high-frequency limit); "relaxed" moduli allow the
//!   vertices to relax (the quasistatic limit).
//! * Vertex friction `gamma_f` (the paper's `gamma`, one coefficient per
//!   vertex, overdamped dynamics `gamma_f dr_i/dt = F_i` relative to the
//!   affinely moving substrate). Relaxation stiffnesses are in units of
//!   `Gamma` (i.e. `K A0`), rates are stiffness / `gamma_f`.
//!
//! The paper (Tong et al., *Linear viscoelastic properties of the vertex
//! model for epithelial tissues*) prints several of these formulas; where a
//! printed one disagrees with the derivation, `docs/paper-notes.md` records
//! it and the deciding test.

mod predeformed;
mod report;
mod sls;

#[cfg(test)]
mod tests;

pub use predeformed::{
    bulk_modulus_affine_predeformed, p_c_predeformed, predeformed_cell, predeformed_vertex_force,
    shear_modulus_affine_predeformed, DeformedHexagon,
};
pub use report::{theory_report, theory_report_with_line_tension, TheoryReport};
pub use sls::{
    hex_dynamic_shear_modulus, hex_shear_relaxation_rate, hex_shear_relaxation_stiffness,
    hex_shear_relaxation_stiffness_scaled, hex_shear_relaxed_modulus,
    hex_shear_relaxed_modulus_scaled, hex_sls_parameters, hex_sls_parameters_scaled, SlsParameters,
};

use thiserror::Error;

/// Errors for non-physical input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TheoryError {
    /// A parameter is NaN or infinite.
    #[error("parameter {name} = {value} is not finite")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter that must be strictly positive is not.
    #[error("parameter {name} = {value} must be positive")]
    NonPositive {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter outside the model's admitted range
    /// ([`crate::model::param_ranges`]).
    #[error(transparent)]
    Range(#[from] crate::model::ParamError),
    /// The line tension moves the effective shape index
    /// `p0 - Lambda/(2 Gamma sqrt(A0))` out of `(0, 100]`.
    #[error("the effective shape index p0 - Lambda/(2 Gamma sqrt(A0)) = {} is not in (0, 100]", crate::model::short_number(*.0))]
    EffectiveShapeIndex(f64),
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, TheoryError> {
    if !value.is_finite() {
        return Err(TheoryError::NonFinite { name, value });
    }
    if value <= 0.0 {
        return Err(TheoryError::NonPositive { name, value });
    }
    Ok(value)
}

/// Model parameters of a uniform tissue.
///
/// * `k`: area modulus `K` (energy/length^4),
/// * `a0`: preferred area `A0` (length^2),
/// * `gamma`: perimeter modulus `Gamma` (energy/length^2, units of `K A0`);
///   not to be confused with the vertex friction, which is passed
///   separately as `friction`,
/// * `p0`: target shape index, `P0 = p0 sqrt(A0)`.
///
/// Construct with [`HexParams::new`] (validated) or
/// [`HexParams::paper_default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HexParams {
    /// Area modulus `K`.
    pub k: f64,
    /// Preferred area `A0`.
    pub a0: f64,
    /// Perimeter modulus `Gamma`.
    pub gamma: f64,
    /// Target shape index `p0`.
    pub p0: f64,
}

impl HexParams {
    /// Validated parameters: all four finite and positive, within the
    /// model's admitted ranges ([`crate::model::param_ranges`]).
    pub fn new(k: f64, a0: f64, gamma: f64, p0: f64) -> Result<Self, TheoryError> {
        let p = HexParams {
            k: check_positive("k", k)?,
            a0: check_positive("a0", a0)?,
            gamma: check_positive("gamma", gamma)?,
            p0: check_positive("p0", p0)?,
        };
        // the model's admitted ranges, so closed forms stay finite
        crate::model::ModelParams {
            k,
            a0,
            gamma,
            p0,
            ..crate::model::ModelParams::default()
        }
        .validate()?;
        Ok(p)
    }

    /// The paper's parameters: `K = A0 = 1`, `Gamma = 1/(2 sqrt 3)`
    /// (`Gamma/(K A0) = 0.2887`), given `p0`.
    pub fn paper_default(p0: f64) -> Result<Self, TheoryError> {
        Self::new(1.0, 1.0, default_gamma(), p0)
    }

    /// Re-validate (fields are public and may have been edited).
    pub fn validate(&self) -> Result<(), TheoryError> {
        Self::new(self.k, self.a0, self.gamma, self.p0).map(|_| ())
    }

    /// Reduced perimeter modulus `Gamma / (K A0)`.
    pub fn gamma_reduced(&self) -> f64 {
        self.gamma / (self.k * self.a0)
    }

    /// Preferred perimeter `P0 = p0 sqrt(A0)`.
    pub fn preferred_perimeter(&self) -> f64 {
        self.p0 * self.a0.sqrt()
    }
}

/// The default perimeter modulus `Gamma = 1/(2 sqrt 3) = 0.2887` in units of
/// `K A0` (the paper's `Gamma/(K A0) = 0.289`).
pub fn default_gamma() -> f64 {
    0.5 / 3f64.sqrt()
}

/// Shape index of the regular hexagon, `P/sqrt(A) = sqrt(8 sqrt 3) = 3.7224`:
/// the solid-fluid transition of the regular hexagonal tiling. It equals the
/// paper's `p_C = 192^(1/4)` of Eq. energy_rescale (`192 = 64 * 3`).
pub fn p_c() -> f64 {
    (8.0 * 3f64.sqrt()).sqrt()
}

/// Side length of the regular hexagon of area `a0`:
/// `s = sqrt(2 a0 / (3 sqrt 3))`.
pub fn hex_side(a0: f64) -> f64 {
    (2.0 * a0 / (3.0 * 3f64.sqrt())).sqrt()
}

/// Affine shear modulus of the regular hexagonal tiling with `A_C = A0`:
///
/// `G_affine = 3 sqrt(3) Gamma (1 - p0/p_c)`   (units of `Gamma`, i.e. `K A0`).
///
/// Derivation: simple shear keeps every cell area, so the area term does not
/// contribute; by mirror symmetry `dP/de = 0`, hence
/// `G = Gamma (P - P0) P''/A` with `P'' = sum_edges l_y^4/|l|^3 = (3/8) P`
/// for the regular hexagon and `P^2 = p_c^2 A`. Independent of `K` and of
/// `A0`: the paper's Eq. Gaffine is right, including the prefactor. Negative
/// for `p0 > p_c` (the tiling is then a saddle).
pub fn shear_modulus_affine(params: &HexParams) -> f64 {
    shear_modulus_affine_scaled(params, 1.0)
}

/// Affine shear modulus of the regular hexagonal tiling uniformly rescaled
/// by `scale` (cell area `scale^2 A0`, e.g. `scale = alpha` for the
/// stress-free tiling): `3 sqrt(3) Gamma (1 - p0/(scale p_c))`.
pub fn shear_modulus_affine_scaled(params: &HexParams, scale: f64) -> f64 {
    3.0 * 3f64.sqrt() * params.gamma * (1.0 - params.p0 / (scale * p_c()))
}

/// Affine bulk modulus of the regular hexagonal tiling with `A_C = A0`
/// (Staple et al., the paper's Eq. bulk_solid):
///
/// `B = 2 K A0 + 12^(1/4) Gamma p0`   (units of `K A0`).
///
/// It is the derivative of the mean normal (current-state) stress under
/// `F = (1+e) I`. In the solid the internal (sublattice) mode does not
/// couple to biaxial strain (3-fold site symmetry; see the `sls` module
/// docs and the test `bulk_strain_does_not_couple_to_internal_mode`), so
/// this is also the relaxed bulk modulus at every frequency: `B'' = 0`.
pub fn bulk_modulus_affine(params: &HexParams) -> f64 {
    bulk_modulus_affine_scaled(params, 1.0)
}

/// Affine (= relaxed) bulk modulus of the regular hexagonal tiling rescaled
/// by `scale` (cell area `A = scale^2 A0`, perimeter `P = scale p_c sqrt(A0)`):
///
/// `B = 2 K A + Gamma P0 P / (2A) = 2 K scale^2 A0 + 12^(1/4) Gamma p0 / scale`.
///
/// For the stress-free tiling (`scale = alpha`) this differs from
/// [`bulk_modulus_affine`]; it reduces to it at `scale = 1`.
pub fn bulk_modulus_affine_scaled(params: &HexParams, scale: f64) -> f64 {
    let area = scale * scale * params.a0;
    let perimeter = scale * p_c() * params.a0.sqrt();
    bulk_modulus_of_cell(params, area, perimeter)
}

/// `B = 2 K A + Gamma P0 P / (2 A)` for a cell of area `A` and perimeter `P`
/// under isotropic strain (valid for any cell shape: all lengths scale by
/// `1+e`).
pub(crate) fn bulk_modulus_of_cell(params: &HexParams, area: f64, perimeter: f64) -> f64 {
    2.0 * params.k * area + params.gamma * params.preferred_perimeter() * perimeter / (2.0 * area)
}

/// Residual-stress rescaling factor `alpha` (paper SI Eq. energy_rescale):
/// the positive root of `e_C'(alpha) = 0` with
///
/// `e_C(alpha) = 1/2 (alpha^2 - 1)^2 + G/2 (alpha p_C - p0)^2`,
/// `G = Gamma/(K A0)`, `p_C = p_c = sqrt(8 sqrt 3)`,
///
/// i.e. of the cubic `f(alpha) = 2 alpha^3 + (G p_c^2 - 2) alpha - G p_c p0`.
/// Rescaling the hexagonal tiling by `alpha` (cell area `alpha^2 A0`) makes
/// the mean normal stress vanish (`alpha e_C'(alpha)` is proportional to it).
///
/// Root selection: `f(0) = -G p_c p0 < 0`, and on `alpha > 0` `f` is either
/// increasing or first decreasing then increasing, so there is exactly one
/// positive root, and `f' >= 0` there (an energy minimum). It is found by
/// safeguarded Newton iteration on the bracket `[0, 1 + G p_c p0]`.
/// `alpha < 1` for `p0 < p_c`, `alpha = 1` at `p0 = p_c`, `alpha > 1` above.
pub fn rescaling_factor_alpha(params: &HexParams) -> Result<f64, TheoryError> {
    params.validate()?;
    let g = params.gamma_reduced();
    let pc = p_c();
    let lin = g * pc * pc - 2.0;
    let c = g * pc * params.p0;
    let f = |x: f64| (2.0 * x * x + lin) * x - c;
    let df = |x: f64| 6.0 * x * x + lin;
    let (mut lo, mut hi) = (0.0_f64, 1.0 + c);
    let mut x = 1.0_f64.min(0.5 * hi);
    for _ in 0..200 {
        let fx = f(x);
        if fx == 0.0 {
            return Ok(x);
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let d = df(x);
        let newton = x - fx / d;
        let next = if d > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs() || hi - lo <= f64::EPSILON * hi {
            return Ok(next);
        }
        x = next;
    }
    Ok(x)
}

/// The quasistatic shear modulus as printed in the paper (Eq. Gquasi,
/// attributed to Murisic et al.): `E2 = 1/2 K A0 (1 - alpha^2)`.
///
/// Derivation check (see `docs/paper-notes.md`): this is *exactly* the
/// relaxed shear modulus of the **stress-free** tiling (cell area
/// `alpha^2 A0`), i.e. `hex_shear_relaxed_modulus_scaled(params, alpha)`.
/// It is **not** the relaxed modulus of the tiling with `A_C = A0` that the
/// paper simulates, which is `(2/3) G_affine = 2 sqrt(3) Gamma (1 - p0/p_c)`
/// ([`hex_shear_relaxed_modulus`]); near `p_c` the two differ by the factor
/// `1 + 2 sqrt(3) Gamma/(K A0)` (= 2 for the paper's `Gamma`).
pub fn e2_quasistatic_murisic(params: &HexParams) -> Result<f64, TheoryError> {
    let alpha = rescaling_factor_alpha(params)?;
    Ok(0.5 * params.k * params.a0 * (1.0 - alpha * alpha))
}
