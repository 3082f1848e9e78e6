//! The stability check: dense spectrum and sparse Cholesky agree, on a
//! saddle (the honeycomb above p_c), a solid and a fluid local minimum.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::second_derivatives;
use vertexrheo::rheology::{
    log_frequencies, stability, sweep_linear, LinearMethod, LinearOptions, RheologyError,
    StabilityMethod, StabilityOptions,
};

#[test]
fn sweep_of_unstable_honeycomb_is_refused() {
    // the regular honeycomb at p0 = 4 > p_c = 3.722 is force-free but a saddle
    let t = hex(6, 4.0, 0.0, 0);
    let sd = second_derivatives(&t, StrainMode::Shear);
    let opts = StabilityOptions::default();
    let dense = stability(&sd, LinearMethod::Dense, &opts).unwrap();
    let sparse = stability(&sd, LinearMethod::Sparse, &opts).unwrap();
    assert_eq!(dense.method, StabilityMethod::Dense);
    assert_eq!(sparse.method, StabilityMethod::Cholesky);
    assert!(!dense.stable && !sparse.stable);
    let (ld, ls) = (dense.lambda_min.unwrap(), sparse.lambda_min.unwrap());
    assert!(ld < -0.1, "{ld}");
    assert!(
        (ls - ld).abs() <= 1e-9 * ld.abs(),
        "Lanczos {ls} vs dense {ld}"
    );
    let omegas = log_frequencies(1e-3, 1.0, 4).unwrap();
    for method in [
        LinearMethod::Auto,
        LinearMethod::Dense,
        LinearMethod::Sparse,
        LinearMethod::Krylov,
    ] {
        let o = LinearOptions {
            method,
            require_stable: true,
            ..LinearOptions::default()
        };
        match sweep_linear(&t, StrainMode::Shear, &omegas, &o) {
            Err(RheologyError::Unstable { lambda_min, .. }) => {
                assert!((lambda_min - ld).abs() <= 1e-9 * ld.abs(), "{method:?}")
            }
            other => panic!("{method:?}: {other:?}"),
        }
        // not asked for, the sweep runs (the studies classify it themselves)
        let o = LinearOptions {
            method,
            ..LinearOptions::default()
        };
        assert!(sweep_linear(&t, StrainMode::Shear, &omegas, &o).is_ok());
    }
}

#[test]
fn solid_and_fluid_minima_pass_both_checks() {
    // solid honeycomb, and a relaxed perturbed honeycomb above p_c (a fluid
    // local minimum with zero modes, which must not count as unstable)
    for t in [hex(6, 3.6, 0.0, 0), fluid(6, 3.9, 1.5e-4, 1)] {
        let sd = second_derivatives(&t, StrainMode::Shear);
        for m in [LinearMethod::Dense, LinearMethod::Krylov] {
            let s = stability(&sd, m, &StabilityOptions::default()).unwrap();
            assert!(s.stable, "{m:?}: {s:?}");
        }
    }
}
