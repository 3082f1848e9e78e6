//! Quasistatic strain against the exact linear response: the initial slope
//! of the relaxed stress is the equilibrium modulus `G'(omega -> 0)`.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::*;
use vertexrheo::solvers::{RelaxParams, TilingClass};

#[test]
fn initial_slope_is_the_equilibrium_modulus() {
    let t = hex(3, 3.6, 0.0, 0);
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
        let e = 1e-5;
        let p = QuasistaticParams {
            strain_max: e,
            steps: 2,
            relax: RelaxParams::for_tiling(TilingClass::Hexagonal),
        };
        let rows = quasistatic(&t, mode, &p).unwrap();
        assert_eq!(rows.len(), 3);
        // central slope of the two steps, second order in e
        let slope = (rows[2].stress - rows[0].stress) / e;
        let g0 = s.equilibrium_modulus();
        assert!(
            (slope - g0).abs() < 1e-4 * g0.abs().max(s.affine_modulus.abs()),
            "{mode:?}: slope {slope} vs G_eq {g0}"
        );
        assert!(rows.iter().all(|r| !r.t1 && r.max_force <= 1e-9));
    }
}

#[test]
fn large_shear_of_a_disordered_tiling_flows_with_t1s() {
    let t = relaxed_disordered(24, 3.7, 3);
    let p = QuasistaticParams {
        strain_max: 0.6,
        steps: 12,
        ..QuasistaticParams::default()
    };
    let rows = quasistatic(&t, StrainMode::Shear, &p).unwrap();
    assert_eq!(rows.len(), 13);
    assert!(rows.iter().any(|r| r.t1), "no T1 up to strain 0.6");
    assert!(rows
        .iter()
        .all(|r| r.max_force <= 1e-9 && r.stress.is_finite()));
}

#[test]
fn bad_quasistatic_parameters_are_refused() {
    let t = hex(2, 3.6, 0.0, 0);
    for (p, expect) in [
        (
            QuasistaticParams {
                strain_max: 0.0,
                ..Default::default()
            },
            "largest strain 0",
        ),
        (
            QuasistaticParams {
                steps: 0,
                ..Default::default()
            },
            "steps 0",
        ),
    ] {
        assert_bad_parameter(quasistatic(&t, StrainMode::Shear, &p), expect);
    }
}
