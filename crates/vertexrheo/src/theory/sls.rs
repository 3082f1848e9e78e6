//! Exact linear viscoelastic shear response of the regular hexagonal solid.
//!
//! # Derivation (periodic unit cell)
//!
//! The pointy-top honeycomb has lattice vectors `a1 = (sqrt3 s, 0)`,
//! `a2 = (sqrt3 s/2, 3s/2)` and two vertices per unit cell, `r_A` (the
//! 90-degree "top" vertex of a cell) and `r_B = r_A + (sqrt3 s/2, -s/2)`. The
//! cell's corners are `r_A, r_B, r_A + a1 - a2, r_B - a2, r_A - a2, r_B - a1`,
//! and the energy per unit cell is the energy of that one hexagon. Under a
//! uniform strain the forcing is uniform, so only the `q = 0` internal mode,
//! the relative displacement `u` of the two sublattices, responds; for the
//! periodic `Nx x (Nx+1)` tiling this is exact (the box is commensurate).
//!
//! The hexagon's area equals the unit-cell area `|a1 x a2|` whatever `u` is,
//! so `K` drops out of the internal problem. With `A`, `P` the cell area and
//! perimeter of the (possibly rescaled) regular tiling:
//!
//! * Hessian w.r.t. `(r_A, r_B)`: `H4 = [[h, -h], [-h, h]]`,
//!   `h = (3 sqrt3/4) Gamma P (P - P0)/A * I_2` (isotropic by the 3-fold site
//!   symmetry); two translation zero modes and a doubly degenerate internal
//!   eigenvalue `lambda = 2h = (3 sqrt3/2) Gamma P (P - P0)/A`,
//!   i.e. `lambda = 36 Gamma (1 - P0/P) = 4 sqrt(3) G_affine`.
//! * Strain coupling `d^2E/(du de) = (3/2) Gamma (P - P0) e_x` for simple
//!   shear (the shear pulls the sublattices apart along x); **zero for
//!   biaxial strain** (no vector is invariant under the 3-fold symmetry), so
//!   the bulk response of the solid is purely elastic (`B'' = 0`).
//! * `d^2E/de^2 / V = G_affine = 3 sqrt3 Gamma (1 - P0/P)`.
//!
//! Overdamped dynamics relative to the affinely moving substrate,
//! `gamma_f dw/dt = -H4 w - Xi e(t)`, give per internal mode `v`
//! `G*(w) = G_affine - (Xi.v)^2 / (V (lambda + i w gamma_f))`: exactly a
//! Standard Linear Solid (paper Eq. G_SLS) with
//!
//! * `E1 + E2 = G_affine`,
//! * `E1 = (Xi.v)^2/(V lambda) = G_affine / 3 = sqrt3 Gamma (1 - P0/P)`,
//! * `E2 = G'(0) = (2/3) G_affine = 2 sqrt3 Gamma (1 - P0/P)`,
//! * `tau = eta1/E1 = gamma_f / lambda`,
//!   `eta1 = E1 gamma_f / lambda = gamma_f / (12 sqrt 3)`, independent of
//!   `p0`, `Gamma`, `K`, `A0`.
//!
//! For the paper's tiling (`A = A0`) `P0/P = p0/p_c`. For the stress-free
//! tiling rescaled by `alpha` (`A = alpha^2 A0`), `E2` equals the paper's
//! Murisic formula `1/2 K A0 (1 - alpha^2)` exactly, by the cubic defining
//! `alpha`; for `A = A0` the paper's Eq. Gquasi does not hold (see
//! `docs/paper-notes.md`).

use super::{check_positive, p_c, shear_modulus_affine_scaled, HexParams, TheoryError};
use serde::Serialize;

/// Standard Linear Solid parameters (paper's representation: spring `E2` in
/// parallel with a Maxwell element of spring `E1` and dashpot `eta1`).
///
/// Units: `e1`, `e2` in `K A0` (units of `Gamma`); `eta1` in units of the
/// vertex friction `gamma_f` (stress x time); `tau = eta1/E1` in units of
/// `gamma_f / (K A0)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlsParameters {
    /// Maxwell-arm spring `E1 = G_affine - G'(0)`.
    pub e1: f64,
    /// Equilibrium spring `E2 = G'(0)`.
    pub e2: f64,
    /// Maxwell-arm dashpot `eta1 = E1 tau`.
    pub eta1: f64,
    /// Relaxation time `tau = gamma_f / lambda`.
    pub tau: f64,
}

impl SlsParameters {
    /// `G*(omega) = E2 + E1 i omega tau / (1 + i omega tau)` as
    /// `(G', G'')` (paper Eq. G_SLS).
    pub fn dynamic_modulus(&self, omega: f64) -> (f64, f64) {
        let wt = omega * self.tau;
        let d = 1.0 + wt * wt;
        (self.e2 + self.e1 * wt * wt / d, self.e1 * wt / d)
    }
}

/// `1 - P0/P` for the regular tiling rescaled by `scale`.
fn excess(params: &HexParams, scale: f64) -> f64 {
    1.0 - params.p0 / (scale * p_c())
}

/// Relaxed (`omega -> 0`) shear modulus of the regular hexagonal tiling with
/// `A_C = A0`: `G'(0) = 2 sqrt(3) Gamma (1 - p0/p_c) = (2/3) G_affine`
/// (units of `Gamma`, i.e. `K A0`; independent of `K`).
pub fn hex_shear_relaxed_modulus(params: &HexParams) -> f64 {
    hex_shear_relaxed_modulus_scaled(params, 1.0)
}

/// Relaxed shear modulus of the regular tiling rescaled by `scale` (cell
/// area `scale^2 A0`): `2 sqrt(3) Gamma (1 - p0/(scale p_c))`. At
/// `scale = alpha` this equals `1/2 K A0 (1 - alpha^2)`.
pub fn hex_shear_relaxed_modulus_scaled(params: &HexParams, scale: f64) -> f64 {
    2.0 * 3f64.sqrt() * params.gamma * excess(params, scale)
}

/// Stiffness `lambda` of the internal (sublattice) mode that relaxes the
/// shear stress, for `A_C = A0`: `lambda = 36 Gamma (1 - p0/p_c)`, units of
/// `Gamma` (i.e. `K A0`); it is the nonzero eigenvalue of the unit-cell
/// Hessian w.r.t. the two vertex positions. The relaxation rate is
/// `lambda / gamma_f`.
pub fn hex_shear_relaxation_stiffness(params: &HexParams) -> f64 {
    hex_shear_relaxation_stiffness_scaled(params, 1.0)
}

/// `lambda = 36 Gamma (1 - p0/(scale p_c))` for the tiling rescaled by
/// `scale`.
pub fn hex_shear_relaxation_stiffness_scaled(params: &HexParams, scale: f64) -> f64 {
    36.0 * params.gamma * excess(params, scale)
}

/// Relaxation rate `1/tau = lambda / gamma_f` of the shear response
/// (`A_C = A0`), in units of `K A0 / gamma_f` when `Gamma` is given in
/// units of `K A0`. `friction` is the vertex friction `gamma_f > 0`.
pub fn hex_shear_relaxation_rate(params: &HexParams, friction: f64) -> Result<f64, TheoryError> {
    let friction = check_positive("friction", friction)?;
    params.validate()?;
    Ok(hex_shear_relaxation_stiffness(params) / friction)
}

/// SLS parameters of the regular hexagonal solid (`A_C = A0`) under simple
/// shear; see the module documentation for the derivation.
pub fn hex_sls_parameters(params: &HexParams, friction: f64) -> Result<SlsParameters, TheoryError> {
    hex_sls_parameters_scaled(params, 1.0, friction)
}

/// SLS parameters of the regular tiling rescaled by `scale` (cell area
/// `scale^2 A0`; `scale = alpha` gives the stress-free tiling). Meaningful
/// in the solid, `p0 < scale p_c` (otherwise `lambda <= 0` and the moduli are
/// negative: the hexagonal state is unstable).
pub fn hex_sls_parameters_scaled(
    params: &HexParams,
    scale: f64,
    friction: f64,
) -> Result<SlsParameters, TheoryError> {
    params.validate()?;
    let scale = check_positive("scale", scale)?;
    let friction = check_positive("friction", friction)?;
    let g_aff = shear_modulus_affine_scaled(params, scale);
    let e2 = hex_shear_relaxed_modulus_scaled(params, scale);
    let e1 = g_aff - e2;
    let lambda = hex_shear_relaxation_stiffness_scaled(params, scale);
    let tau = friction / lambda;
    Ok(SlsParameters {
        e1,
        e2,
        eta1: e1 * tau,
        tau,
    })
}

/// Dynamic shear modulus `(G'(omega), G''(omega))` of the regular tiling
/// rescaled by `scale`, vertex friction `friction`, angular frequency
/// `omega` (units `K A0 / gamma_f`).
pub fn hex_dynamic_shear_modulus(
    params: &HexParams,
    scale: f64,
    friction: f64,
    omega: f64,
) -> Result<(f64, f64), TheoryError> {
    if !omega.is_finite() {
        return Err(TheoryError::NonFinite {
            name: "omega",
            value: omega,
        });
    }
    Ok(hex_sls_parameters_scaled(params, scale, friction)?.dynamic_modulus(omega))
}
