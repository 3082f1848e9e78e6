//! The closed forms of `theory` against numerics on the actual tiling
//! (the tiling's analytic second derivatives, themselves tested against
//! finite differences in `model_derivatives.rs`).

mod common;
use common::*;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::model::{affine_modulus, ModelParams};
use vertexrheo::theory::{self, HexParams};
use vertexrheo::tiling::{hexagonal, stress_free_scale, HexOptions};

const P0S: [f64; 4] = [3.4, 3.5, 3.6, 3.7];

fn tiling(
    p0: f64,
    predeform: Option<Predeformation>,
    stress_free: bool,
) -> vertexrheo::tissue::Tissue {
    hexagonal(&HexOptions {
        nx: 5,
        model: ModelParams::default().with_p0(p0),
        predeform,
        stress_free,
        ..HexOptions::default()
    })
    .unwrap()
}

#[test]
fn affine_moduli_of_the_regular_tiling_match_closed_forms() {
    for p0 in P0S {
        let t = tiling(p0, None, false);
        let hp = HexParams::paper_default(p0).unwrap();
        let g = affine_modulus(&t, StrainMode::Shear);
        let b = affine_modulus(&t, StrainMode::Bulk);
        assert!(
            rel_err(g, theory::shear_modulus_affine(&hp), 1e-12) < 1e-6,
            "p0 {p0}: G {g}"
        );
        assert!(
            rel_err(b, theory::bulk_modulus_affine(&hp), 1e-12) < 1e-6,
            "p0 {p0}: B {b}"
        );
    }
}

#[test]
fn affine_moduli_of_predeformed_tilings_match_closed_forms() {
    for p0 in P0S {
        let hp = HexParams::paper_default(p0).unwrap();
        for a in [0.9, 0.95, 1.05, 1.1] {
            for pre in [
                Predeformation::Uniaxial(a),
                Predeformation::Biaxial(a),
                Predeformation::PureShear(a),
            ] {
                let t = tiling(p0, Some(pre), false);
                let g = affine_modulus(&t, StrainMode::Shear);
                let b = affine_modulus(&t, StrainMode::Bulk);
                let g_th = theory::shear_modulus_affine_predeformed(&hp, &pre).unwrap();
                let b_th = theory::bulk_modulus_affine_predeformed(&hp, &pre).unwrap();
                assert!(
                    rel_err(g, g_th, 1e-9) < 1e-6,
                    "{pre:?} p0 {p0}: G {g} vs {g_th}"
                );
                assert!(
                    rel_err(b, b_th, 1e-9) < 1e-6,
                    "{pre:?} p0 {p0}: B {b} vs {b_th}"
                );
            }
        }
    }
}

#[test]
fn stress_free_rescaling_matches_alpha() {
    for p0 in P0S {
        let t = tiling(p0, None, false);
        let alpha = theory::rescaling_factor_alpha(&HexParams::paper_default(p0).unwrap()).unwrap();
        let numeric = stress_free_scale(&t).unwrap();
        assert!(
            (numeric - alpha).abs() < 1e-12,
            "p0 {p0}: {numeric} vs {alpha}"
        );
        let free = tiling(p0, None, true);
        let s = vertexrheo::model::average_stress(&free);
        assert!((s[0][0] + s[1][1]).abs() < 1e-12);
        assert!(s[0][1].abs() < 1e-14);
    }
}

#[test]
fn biaxial_transition_matches_hessian_stability() {
    for a in [0.95, 1.05] {
        let pre = Predeformation::Biaxial(a);
        let pc = theory::p_c_predeformed(&pre).unwrap();
        assert!(lowest_nontrivial_eigenvalue(&tiling(pc - 0.02, Some(pre), false)) > 1e-6);
        assert!(lowest_nontrivial_eigenvalue(&tiling(pc + 0.02, Some(pre), false)) < -1e-6);
    }
}

#[test]
fn affine_shear_modulus_vanishes_at_predeformed_pc() {
    for a in [0.95, 1.05] {
        for pre in [
            Predeformation::Uniaxial(a),
            Predeformation::Biaxial(a),
            Predeformation::PureShear(a),
        ] {
            let pc = theory::p_c_predeformed(&pre).unwrap();
            let g = affine_modulus(&tiling(pc, Some(pre), false), StrainMode::Shear);
            assert!(g.abs() < 1e-12, "{pre:?}: G_affine(p_c) = {g}");
        }
    }
}
