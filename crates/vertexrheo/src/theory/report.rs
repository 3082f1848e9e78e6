//! A serializable summary of the closed forms at one parameter point.

use super::{
    bulk_modulus_affine, bulk_modulus_affine_predeformed, bulk_modulus_affine_scaled,
    check_positive, e2_quasistatic_murisic, hex_shear_relaxation_stiffness_scaled,
    hex_shear_relaxed_modulus_scaled, hex_sls_parameters_scaled, p_c, p_c_predeformed,
    predeformed_vertex_force, rescaling_factor_alpha, shear_modulus_affine,
    shear_modulus_affine_predeformed, shear_modulus_affine_scaled, HexParams, SlsParameters,
    TheoryError,
};
use crate::geometry::Predeformation;
use serde::Serialize;

/// Closed-form predictions for the hexagonal tiling (see [`theory_report`]).
///
/// Units: moduli in the units of `K A0` (as `Gamma`), `relaxation_rate` in
/// `K A0 / gamma_f` with vertex friction `gamma_f = 1` (the project's time
/// unit `gamma_f/(K A0)`), forces in energy/length.
///
/// Without a pre-deformation every field refers to the regular tiling with
/// `A_C = A0` (the state the paper simulates), except the `*_stress_free`
/// fields, which refer to the tiling rescaled by `alpha`.
///
/// With a pre-deformation `F`:
/// * `p_c`, `shear_modulus_affine`, `bulk_modulus`: those of the affinely
///   pre-deformed tiling (`bulk_modulus` = `2 K A + Gamma P0 P/(2A)` with the
///   deformed area and perimeter);
/// * `alpha`, `e2_quasistatic` and the `*_stress_free` fields: still those
///   of the **un-deformed** tiling (they define its stress-free rescaling;
///   no deformed analogue is meant);
/// * `shear_modulus_relaxed`, `relaxation_rate`, `sls`: for biaxial `a` the
///   tiling is the regular one rescaled by `a`, and these are its exact
///   values; for uniaxial and pure shear the affine state is not
///   force-balanced (`vertex_force != 0`), so no linear response about it
///   exists and they are `None`.
///
/// With a junction line tension `Lambda` ([`theory_report_with_line_tension`])
/// every closed form is evaluated at the effective shape index
/// `p0_effective = p0 - Lambda/(2 Gamma sqrt(A0))`, which is exact for a
/// uniform `Lambda` (`docs/paper-notes.md`, "Line tension"); `p_c` is still
/// the shape index of the regular hexagon, and `p0_critical` the target
/// shape index at which the tiling loses rigidity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TheoryReport {
    /// Target shape index.
    pub p0: f64,
    /// Junction line tension `Lambda` (`K A0^{3/2}`).
    pub line_tension: f64,
    /// Effective shape index `p0 - Lambda/(2 Gamma sqrt(A0))` the closed
    /// forms are evaluated at (`p0` without line tension).
    pub p0_effective: f64,
    /// Target shape index at which the affine shear modulus vanishes,
    /// `p_c + Lambda/(2 Gamma sqrt(A0))`.
    pub p0_critical: f64,
    /// Perimeter modulus `Gamma`.
    pub gamma: f64,
    /// Area modulus `K`.
    pub k: f64,
    /// Preferred area `A0`.
    pub a0: f64,
    /// The pre-deformation, if any.
    pub predeformation: Option<Predeformation>,
    /// Transition shape index (of the pre-deformed tiling if any).
    pub p_c: f64,
    /// Affine (high-frequency) shear modulus `G'(inf) = E1 + E2`.
    pub shear_modulus_affine: f64,
    /// Stress-free rescaling factor of the un-deformed tiling.
    pub alpha: f64,
    /// The paper's Eq. Gquasi, `1/2 K A0 (1 - alpha^2)` (un-deformed; equals
    /// `shear_modulus_relaxed_stress_free`).
    pub e2_quasistatic: f64,
    /// Affine bulk modulus (frequency independent in the solid).
    pub bulk_modulus: f64,
    /// Exact relaxed shear modulus `G'(0)`.
    pub shear_modulus_relaxed: Option<f64>,
    /// Relaxation rate `1/tau = lambda/gamma_f` of the shear response.
    pub relaxation_rate: Option<f64>,
    /// SLS parameters of the shear response (`gamma_f = 1`).
    pub sls: Option<SlsParameters>,
    /// Affine shear modulus of the stress-free (rescaled by `alpha`)
    /// un-deformed tiling.
    pub shear_modulus_affine_stress_free: f64,
    /// Relaxed shear modulus of the stress-free un-deformed tiling.
    pub shear_modulus_relaxed_stress_free: f64,
    /// Bulk modulus of the stress-free un-deformed tiling.
    pub bulk_modulus_stress_free: f64,
    /// y-force on a top-sublattice vertex of the pre-deformed state
    /// (`None` without pre-deformation, where it is zero).
    pub vertex_force: Option<f64>,
}

/// Evaluate the closed forms at `(p0, gamma, k, a0)` and an optional
/// pre-deformation; see [`TheoryReport`] for what each field means.
///
/// Errors for non-finite input and for `p0`, `gamma`, `k`, `a0` or the
/// pre-deformation factor `a` not strictly positive.
pub fn theory_report(
    p0: f64,
    gamma: f64,
    k: f64,
    a0: f64,
    predeform: Option<Predeformation>,
) -> Result<TheoryReport, TheoryError> {
    theory_report_with_line_tension(p0, gamma, k, a0, 0.0, predeform)
}

/// [`theory_report`] with a uniform junction line tension `Lambda`
/// (`K A0^{3/2}`, `|Lambda| <= 1e6`): the closed forms at
/// `p0_eff = p0 - Lambda/(2 Gamma sqrt(A0))`. Errors as [`theory_report`],
/// and when `p0_eff` is not in the admitted range `(0, 100]`.
pub fn theory_report_with_line_tension(
    p0: f64,
    gamma: f64,
    k: f64,
    a0: f64,
    line_tension: f64,
    predeform: Option<Predeformation>,
) -> Result<TheoryReport, TheoryError> {
    let given = HexParams::new(k, a0, gamma, p0)?;
    crate::model::ModelParams {
        k,
        a0,
        gamma,
        p0,
        line_tension,
    }
    .validate()?;
    let shift = line_tension / (2.0 * gamma * a0.sqrt());
    let p0_eff = given.p0 - shift;
    if !(p0_eff > 0.0 && p0_eff <= crate::model::param_ranges::MAX_P0) {
        return Err(TheoryError::EffectiveShapeIndex(p0_eff));
    }
    let params = HexParams::new(k, a0, gamma, p0_eff)?;
    let friction = 1.0;
    let alpha = rescaling_factor_alpha(&params)?;
    let e2_quasistatic = e2_quasistatic_murisic(&params)?;

    // Scale of a regular tiling, when the (pre-deformed) state is one.
    let (regular_scale, p_c_value, g_aff, bulk, vertex_force) = match predeform {
        None => (
            Some(1.0),
            p_c(),
            shear_modulus_affine(&params),
            bulk_modulus_affine(&params),
            None,
        ),
        Some(pre) => {
            let a = check_positive("a", pre.factor())?;
            let scale = match pre {
                Predeformation::Biaxial(_) => Some(a),
                Predeformation::Uniaxial(_) | Predeformation::PureShear(_) => None,
            };
            (
                scale,
                p_c_predeformed(&pre)?,
                shear_modulus_affine_predeformed(&params, &pre)?,
                bulk_modulus_affine_predeformed(&params, &pre)?,
                Some(predeformed_vertex_force(&params, &pre)?),
            )
        }
    };
    let (relaxed, rate, sls) = match regular_scale {
        Some(scale) => (
            Some(hex_shear_relaxed_modulus_scaled(&params, scale)),
            Some(hex_shear_relaxation_stiffness_scaled(&params, scale) / friction),
            Some(hex_sls_parameters_scaled(&params, scale, friction)?),
        ),
        None => (None, None, None),
    };
    Ok(TheoryReport {
        p0,
        line_tension,
        p0_effective: p0_eff,
        p0_critical: p_c_value + shift,
        gamma,
        k,
        a0,
        predeformation: predeform,
        p_c: p_c_value,
        shear_modulus_affine: g_aff,
        alpha,
        e2_quasistatic,
        bulk_modulus: bulk,
        shear_modulus_relaxed: relaxed,
        relaxation_rate: rate,
        sls,
        shear_modulus_affine_stress_free: shear_modulus_affine_scaled(&params, alpha),
        shear_modulus_relaxed_stress_free: hex_shear_relaxed_modulus_scaled(&params, alpha),
        bulk_modulus_stress_free: bulk_modulus_affine_scaled(&params, alpha),
        vertex_force,
    })
}
