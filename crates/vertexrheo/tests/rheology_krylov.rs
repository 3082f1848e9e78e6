//! Krylov (Lanczos multi-shift) path of the linear response against the
//! dense modal sums and the sparse LU path; discrete-Euler variant; the
//! iteration limit.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::second_derivatives;
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

/// 24 log-spaced frequencies over `1e-5..1e3`.
fn omegas() -> Vec<f64> {
    log_frequencies(1e-5, 1e3, 24).unwrap()
}

fn krylov(t: &Tissue, mode: StrainMode) -> KrylovResponse {
    KrylovResponse::new(&second_derivatives(t, mode), &KrylovOptions::default()).unwrap()
}

/// Largest `|a - b| / |b|` over the points.
fn worst(a: &[C64], b: &[C64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / y.norm())
        .fold(0.0, f64::max)
}

fn check_against_dense(t: &Tissue, label: &str) {
    let ws = omegas();
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let spec = Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap();
        let dense: Vec<C64> = ws.iter().map(|&w| spec.modulus(w)).collect();
        let k = krylov(t, mode).moduli(&ws).unwrap();
        let e = worst(&k, &dense);
        eprintln!("{label} {mode:?}: max rel diff {e:.3e}");
        assert!(e < 1e-10, "{label} {mode:?}: {e:e}");
    }
}

#[test]
fn krylov_matches_dense_hexagonal_solid() {
    for p0 in [3.6, 3.7] {
        check_against_dense(&hex(5, p0, 0.0, 0), &format!("hex p0 {p0}"));
    }
}

/// A perturbed (not force-free) hexagonal tissue: the coupling `Xi` fills a
/// large Krylov space and `dsigma/dr` is not parallel to `Xi`, so the full
/// bilinear form is tested.
#[test]
fn krylov_matches_dense_perturbed_solid() {
    check_against_dense(&hex(5, 3.6, 0.05, 7), "perturbed hex");
}

#[test]
fn krylov_matches_dense_fluid_minimum() {
    for (nx, seed) in [(4, 3), (5, 1), (6, 2)] {
        check_against_dense(&fluid(nx, 3.8, 1e-2, seed), &format!("fluid nx {nx}"));
    }
}

#[test]
fn krylov_matches_sparse_on_larger_system() {
    let t = fluid(10, 3.8, 1e-2, 5);
    let ws = log_frequencies(1e-5, 1e3, 20).unwrap();
    let opts = |method| LinearOptions {
        method,
        ..LinearOptions::default()
    };
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let k = sweep_linear(&t, mode, &ws, &opts(LinearMethod::Krylov)).unwrap();
        let s = sweep_linear(&t, mode, &ws, &opts(LinearMethod::Sparse)).unwrap();
        assert_eq!(k.method, LinearMethod::Krylov);
        assert_eq!(s.method, LinearMethod::Sparse);
        let c = |p: &LinearPoint| C64::new(p.storage, p.loss);
        let kv: Vec<C64> = k.points.iter().map(c).collect();
        let sv: Vec<C64> = s.points.iter().map(c).collect();
        let e = worst(&kv, &sv);
        eprintln!("nx 10 {mode:?}: krylov vs sparse {e:.3e}");
        assert!(e < 1e-10, "{mode:?}: {e:e}");
    }
}

#[test]
fn krylov_discrete_euler_matches_dense() {
    let ws = omegas();
    for t in [hex(5, 3.6, 0.05, 7), fluid(5, 3.8, 1e-2, 1)] {
        let spec = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        let points: Vec<(f64, f64)> = ws
            .iter()
            .map(|&w| (w, schedule(w, None, 25).unwrap().dt))
            .collect();
        let dense: Vec<C64> = points
            .iter()
            .map(|&(w, dt)| spec.modulus_dt(w, dt))
            .collect();
        let k = krylov(&t, StrainMode::Shear).moduli_dt(&points).unwrap();
        let e = worst(&k, &dense);
        eprintln!("discrete: max rel diff {e:.3e}");
        assert!(e < 1e-10, "discrete: {e:e}");
        // through the sweep entry point as well
        let opts = LinearOptions {
            method: LinearMethod::Krylov,
            ..LinearOptions::default()
        };
        let s = sweep_linear_discrete(&t, StrainMode::Shear, &ws, None, &opts).unwrap();
        for (p, d) in s.points.iter().zip(&dense) {
            assert!((C64::new(p.storage, p.loss) - d).norm() < 1e-10 * d.norm());
        }
    }
}

#[test]
fn krylov_iteration_limit_is_an_error() {
    let t = fluid(5, 3.8, 1e-2, 1);
    let sd = second_derivatives(&t, StrainMode::Shear);
    let opts = KrylovOptions {
        max_iterations: 3,
        ..KrylovOptions::default()
    };
    let err = KrylovResponse::new(&sd, &opts)
        .unwrap()
        .moduli(&omegas())
        .unwrap_err();
    assert!(
        matches!(err, RheologyError::NotConverged { iterations: 3, .. }),
        "{err:?}"
    );
    let sweep = sweep_linear(
        &t,
        StrainMode::Shear,
        &omegas(),
        &LinearOptions {
            method: LinearMethod::Krylov,
            krylov: opts,
            ..LinearOptions::default()
        },
    );
    assert!(matches!(sweep, Err(RheologyError::NotConverged { .. })));
}

/// `auto` by measured cost: Krylov with substrate friction at every size;
/// with internal dissipation dense up to its crossover, sparse above.
#[test]
fn auto_uses_krylov_with_substrate_friction_and_dense_or_sparse_with_internal_dissipation() {
    for dofs in [10, DENSE_MAX_DOFS, DENSE_MAX_DOFS + 2] {
        assert_eq!(
            resolve(LinearMethod::Auto, dofs, false),
            LinearMethod::Krylov
        );
    }
    // the Krylov path needs D = gamma I
    assert_eq!(
        resolve(LinearMethod::Auto, AUTO_DENSE_MAX_DOFS_INTERNAL, true),
        LinearMethod::Dense
    );
    assert_eq!(
        resolve(LinearMethod::Auto, AUTO_DENSE_MAX_DOFS_INTERNAL + 2, true),
        LinearMethod::Sparse
    );
    assert_eq!(
        resolve(LinearMethod::Sparse, 10, false),
        LinearMethod::Sparse
    );
    assert_eq!(
        resolve(LinearMethod::Krylov, 10, false),
        LinearMethod::Krylov
    );
}
