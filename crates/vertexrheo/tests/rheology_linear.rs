//! Exact linear response and normal modes: dense against sparse, the
//! relaxation spectrum, limits and sign of the moduli, zero modes of the
//! fluid, and the static modulus against quasi-static FIRE relaxation.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{average_stress, DEFAULT_GAMMA};
use vertexrheo::rheology::*;
use vertexrheo::solvers::{fire, FireParams};

fn spectrum(t: &vertexrheo::tissue::Tissue, mode: StrainMode) -> Spectrum {
    Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap()
}

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn solid_spectrum_has_only_translations_as_zero_modes() {
    let t = hex(4, 3.6, 0.0, 0);
    let s = spectrum(&t, StrainMode::Shear);
    assert_eq!(s.phase, Phase::Solid);
    assert_eq!(s.translation_modes, 2);
    assert_eq!(s.zero_modes, 0);
    assert_eq!(s.eigenvalues.len(), 2 * t.n_vertices());
    assert!(s.translation_residual < 1e-13);
    assert!(s.lambda_min_nontrivial.unwrap() > 1e-3);
    // the reduced spectrum plus two zeros is the spectrum of the full Hessian
    let full = vertexrheo::model::hessian(&t)
        .to_dense()
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .unwrap();
    for (a, b) in s.eigenvalues.iter().zip(&full) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    let (omega, cum) = s.dos();
    assert_eq!(omega[0], 0.0);
    assert!((cum[0] - 2.0 / s.eigenvalues.len() as f64).abs() < 1e-15);
    assert!((cum.last().unwrap() - 1.0).abs() < 1e-15);
    assert!(omega.windows(2).all(|w| w[0] <= w[1]));
}

/// In the fluid minimum (E = 0) every cell's Hessian is `K a a^T + Gamma p
/// p^T` with `a, p` the area and perimeter gradients; the area gradients sum
/// to zero (the box area is fixed), so the rank is `2 Nc - 1` and there are
/// `4 Nc - (2 Nc - 1) - 2 = 2 Nc - 1` non-trivial zero modes. `Xi` is a
/// combination of the same gradients, so none of them couples to the strain.
#[test]
fn fluid_zero_modes_do_not_couple_to_strain() {
    let t = fluid(4, 3.8, 1e-2, 3);
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let s = spectrum(&t, mode);
        assert_eq!(s.phase, Phase::Fluid);
        assert_eq!(s.zero_modes, 2 * t.n_cells() - 1);
        assert!(
            s.zero_mode_coupling < 1e-20,
            "coupling {:e}",
            s.zero_mode_coupling
        );
        assert!(!s.zero_modes_coupled);
        // a clear gap between the zero modes and the softest real mode
        let zmax = s
            .modes
            .iter()
            .filter(|m| m.zero)
            .map(|m| m.lambda.abs())
            .fold(0.0, f64::max);
        assert!(zmax < 1e-3 * s.zero_mode_tolerance);
        assert!(s.lambda_min_nontrivial.unwrap() > 1e3 * s.zero_mode_tolerance);
        // the fluid has no static shear modulus; its static bulk modulus is
        // that of the area term alone, 2 K A0 (perimeters relax fully)
        let g0 = s.equilibrium_modulus();
        let expected = if mode == StrainMode::Shear { 0.0 } else { 2.0 };
        assert!(
            (g0 - expected).abs() < 1e-10 * s.affine_modulus.abs(),
            "G(0) = {g0:e}, A = {}",
            s.affine_modulus
        );
    }
    // a hexagon above p_c is a saddle
    let saddle = spectrum(&hex(4, 3.8, 0.0, 0), StrainMode::Shear);
    assert_eq!(saddle.phase, Phase::Unstable);
}

#[test]
fn fluid_moduli_scale_as_omega_squared_and_omega() {
    let t = fluid(4, 3.8, 1e-2, 3);
    let s = spectrum(&t, StrainMode::Shear);
    let ws = [1e-4, 2e-4, 2e-4, 4e-4];
    let g: Vec<C64> = ws.iter().map(|&w| s.modulus(w)).collect();
    for k in [0, 2] {
        let d = (ws[k + 1] / ws[k]).ln();
        let slope_storage = (g[k + 1].re / g[k].re).ln() / d;
        let slope_loss = (g[k + 1].im / g[k].im).ln() / d;
        assert!(
            (slope_storage - 2.0).abs() < 1e-3,
            "G' slope {slope_storage}"
        );
        assert!((slope_loss - 1.0).abs() < 1e-3, "G'' slope {slope_loss}");
    }
}

#[test]
fn dense_and_sparse_paths_agree() {
    let cases = [
        (hex(4, 3.6, 0.0, 0), StrainMode::Shear),
        (hex(5, 3.5, 0.0, 0), StrainMode::Bulk),
        (fluid(4, 3.8, 1e-2, 3), StrainMode::Shear),
        (fluid(4, 3.8, 1e-2, 3), StrainMode::Bulk),
    ];
    let ws = [1e-4, 0.03, 1.0, 30.0, 1e3];
    for (t, mode) in &cases {
        for dt in [None, Some(0.00866)] {
            let opts = |method| LinearOptions {
                method,
                dt,
                ..LinearOptions::default()
            };
            let d = sweep_linear(t, *mode, &ws, &opts(LinearMethod::Dense)).unwrap();
            let s = sweep_linear(t, *mode, &ws, &opts(LinearMethod::Sparse)).unwrap();
            assert_eq!(d.method, LinearMethod::Dense);
            assert_eq!(s.method, LinearMethod::Sparse);
            for (a, b) in d.points.iter().zip(&s.points) {
                let (ga, gb) = (C64::new(a.storage, a.loss), C64::new(b.storage, b.loss));
                assert!(rel(gb, ga) < 1e-10, "{mode:?} w={} {ga} vs {gb}", a.omega);
            }
        }
    }
}

#[test]
fn relaxation_spectrum_reconstructs_the_modulus() {
    for t in [hex(4, 3.6, 0.0, 0), fluid(4, 3.8, 1e-2, 3)] {
        let s = spectrum(&t, StrainMode::Shear);
        let spec = s.relaxation_spectrum();
        assert!(spec.iter().all(|&(tau, g)| tau > 0.0 && g >= -1e-15));
        for w in log_frequencies(1e-5, 1e3, 17).unwrap() {
            assert!(rel(s.modulus_from_relaxation(w), s.modulus(w)) < 1e-10);
        }
    }
}

#[test]
fn loss_modulus_is_non_negative() {
    let ws = log_frequencies(1e-5, 1e3, 41).unwrap();
    for t in [
        hex(4, 3.6, 0.0, 0),
        hex(4, 3.7, 0.0, 0),
        fluid(4, 3.8, 1e-2, 3),
    ] {
        for mode in [StrainMode::Shear, StrainMode::Bulk] {
            let s = spectrum(&t, mode);
            for &w in &ws {
                let g = s.modulus(w);
                assert!(g.im >= -1e-14 * g.norm(), "{mode:?} w={w} G''={}", g.im);
                let gd = s.modulus_dt(w, 0.000866);
                assert!(gd.im >= -1e-14 * gd.norm());
            }
        }
    }
}

/// The regular hexagon under biaxial strain stays regular: the response is
/// affine, `B' = 2 K A0 + 12^{1/4} Gamma p0` and `B'' = 0`.
#[test]
fn bulk_modulus_of_the_hexagonal_solid() {
    for p0 in [3.5, 3.6, 3.7] {
        let t = hex(4, p0, 0.0, 0);
        let s = spectrum(&t, StrainMode::Bulk);
        let expected = 2.0 + 12f64.powf(0.25) * DEFAULT_GAMMA * p0;
        for w in [1e-5, 0.1, 1.0, 100.0] {
            let g = s.modulus(w);
            assert!(
                (g.re - expected).abs() < 1e-12 * expected,
                "{} vs {expected}",
                g.re
            );
            assert!(g.im.abs() < 1e-12 * expected, "B'' = {}", g.im);
        }
    }
}

#[test]
fn shear_modulus_limits_of_the_hexagonal_solid() {
    let p0 = 3.6;
    let t = hex(4, p0, 0.0, 0);
    let s = spectrum(&t, StrainMode::Shear);
    // high frequency: the affine modulus 3 sqrt3 Gamma (1 - p0/p_c)
    let p_c = (8.0 * 3f64.sqrt()).sqrt();
    let affine = 3.0 * 3f64.sqrt() * DEFAULT_GAMMA * (1.0 - p0 / p_c);
    let g_inf = s.modulus(1e7);
    assert!(
        (g_inf.re - affine).abs() < 1e-10 * affine,
        "{} vs {affine}",
        g_inf.re
    );
    // low frequency: quasi-static relaxation with FIRE at strains +-h,
    // central difference of the relaxed stresses (independent method)
    let h = 1e-4;
    let relaxed_stress = |e: f64| {
        let mut u = strained(&t, StrainMode::Shear, e);
        fire::minimize(&FireParams::default(), &mut u, &mut ()).unwrap();
        average_stress(&u)[0][1]
    };
    let g_static = (relaxed_stress(h) - relaxed_stress(-h)) / (2.0 * h);
    let g0 = s.equilibrium_modulus();
    assert!(rel_err(g0, g_static, 1e-12) < 1e-5, "{g0} vs {g_static}");
    assert!(rel(s.modulus(1e-9), C64::new(g0, 0.0)) < 1e-7);
    // the non-affine relaxation softens the static modulus
    assert!(g0 < 0.9 * affine);
}

#[test]
fn discrete_euler_response_tends_to_continuous() {
    let t = hex(4, 3.6, 0.0, 0);
    let s = spectrum(&t, StrainMode::Shear);
    let w = 2.0;
    let g = s.modulus(w);
    let e1 = rel(s.modulus_dt(w, 1e-3), g);
    let e2 = rel(s.modulus_dt(w, 5e-4), g);
    assert!(e1 < 1e-3);
    assert!((e1 / e2 - 2.0).abs() < 0.05, "first order: {e1} {e2}");
    let sh = Shift::discrete(w, 1e-9, SampleOrder::After);
    let iw = C64::new(0.0, w);
    assert!((sh.zeta - iw).norm() < 1e-8 && (sh.rate - iw).norm() < 1e-8);
    assert!((sh.prefactor - C64::new(1.0, 0.0)).norm() < 1e-8);
}

#[test]
fn refuses_a_tissue_that_is_not_force_free() {
    let t = hex(4, 3.6, 1e-3, 1);
    assert!(matches!(
        require_force_free(&t, FORCE_TOLERANCE),
        Err(RheologyError::NotForceFree { .. })
    ));
    assert!(require_force_free(&hex(4, 3.6, 0.0, 0), FORCE_TOLERANCE).is_ok());
}

#[test]
fn log_frequencies_are_log_spaced_and_inclusive() {
    let w = log_frequencies(1e-5, 1e3, 9).unwrap();
    assert_eq!(w.len(), 9);
    assert_eq!((w[0], w[8]), (1e-5, 1e3));
    assert!((w[1] / w[0] - 10.0).abs() < 1e-12);
    assert!(log_frequencies(0.0, 1.0, 3).is_err());
}
