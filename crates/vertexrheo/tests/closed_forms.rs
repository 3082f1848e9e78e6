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

/// The exact linear response of the regular hexagonal solid (Hessian, Xi)
/// equals the SLS derived in closed form from the two-vertex unit cell
/// (`theory::hex_dynamic_shear_modulus`): G'(0) = 2/3 G_affine,
/// G'(inf) = G_affine, one relaxation rate.
#[test]
fn hexagonal_linear_response_is_the_closed_form_sls() {
    use vertexrheo::rheology::{log_frequencies, Spectrum, SpectrumOptions};
    for p0 in P0S {
        let t = tiling(p0, None, false);
        let hp = HexParams::paper_default(p0).unwrap();
        let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        let g0 = sp.equilibrium_modulus();
        let g0_th = theory::hex_shear_relaxed_modulus(&hp);
        assert!(
            rel_err(g0, g0_th, 1e-12) < 1e-9,
            "p0 {p0}: G'(0) {g0} vs {g0_th}"
        );
        assert!(rel_err(sp.affine_modulus, theory::shear_modulus_affine(&hp), 1e-12) < 1e-9);
        for w in log_frequencies(1e-4, 1e3, 15).unwrap() {
            let g = sp.modulus(w);
            let (s, l) = theory::hex_dynamic_shear_modulus(&hp, 1.0, 1.0, w).unwrap();
            assert!(
                rel_err(g.re, s, 1e-12) < 1e-9,
                "p0 {p0} w {w}: G' {} vs {s}",
                g.re
            );
            assert!(
                rel_err(g.im, l, 1e-12) < 1e-9,
                "p0 {p0} w {w}: G'' {} vs {l}",
                g.im
            );
        }
    }
}

/// Mean cell perimeter (`A0 = 1`).
fn mean_perimeter(t: &vertexrheo::tissue::Tissue) -> f64 {
    (0..t.n_cells())
        .map(|c| vertexrheo::model::cell::CellCorners::gather(t, c).perimeter())
        .sum::<f64>()
        / t.n_cells() as f64
}

/// Paper-notes check: for uniaxial and pure-shear pre-deformation the affine
/// honeycomb is not force-free; relaxed at fixed box it becomes a
/// tension-balanced honeycomb whose stability is lost where its own
/// perimeter equals P0 — not at the affine closed form p_c(a), which lies
/// above it (pure shear a = 0.7: closed form 4.0975, relaxed 3.9617).
#[test]
fn predeformed_relaxed_honeycomb_loses_stability_at_its_own_perimeter() {
    use vertexrheo::solvers::{relax, RelaxParams};
    for pre in [
        Predeformation::PureShear(0.7),
        Predeformation::Uniaxial(0.9),
    ] {
        let relaxed = |p0: f64| {
            let mut t = tiling(p0, Some(pre), false);
            relax(&RelaxParams::default(), &mut t).unwrap();
            t
        };
        let pr = mean_perimeter(&relaxed(3.4));
        let pc = theory::p_c_predeformed(&pre).unwrap();
        assert!(pr < pc - 1e-3, "{pre:?}: relaxed {pr} vs affine {pc}");
        assert!(
            lowest_nontrivial_eigenvalue(&relaxed(pr - 0.01)) > 1e-7,
            "{pre:?}"
        );
        assert!(
            lowest_nontrivial_eigenvalue(&relaxed(pr + 0.01)) < 1e-7,
            "{pre:?}"
        );
        // between the two boundaries the affine closed form says solid
        // but the relaxed tiling is not stable
        if pc - pr > 0.02 {
            assert!(lowest_nontrivial_eigenvalue(&relaxed(0.5 * (pr + pc))) < 1e-7);
        }
    }
}
