//! Fits on real linear-response moduli (issue 5), and Newton polishing.

mod common;
use common::*;
use vertexrheo::fit::{fit, ModelSpec, ModuliData};
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::{log_frequencies, Spectrum, SpectrumOptions};
use vertexrheo::solvers::{polish, relax, FireParams, NewtonParams, RelaxParams};

#[test]
fn sls_fit_of_the_hexagonal_solid_reproduces_its_limits() {
    let t = hex(4, 3.6, 0.0, 0);
    let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let omega = log_frequencies(1e-4, 1e3, 40).unwrap();
    let (storage, loss): (Vec<f64>, Vec<f64>) = omega
        .iter()
        .map(|&w| {
            let g = sp.modulus(w);
            (g.re, g.im)
        })
        .unzip();
    let r = fit(
        &ModuliData {
            omega,
            storage,
            loss,
        },
        "sls".parse::<ModelSpec>().unwrap(),
    )
    .unwrap();
    let (e1, e2) = (
        r.parameters.get("E1").unwrap(),
        r.parameters.get("E2").unwrap(),
    );
    let g0 = sp.equilibrium_modulus();
    let g_inf = sp.affine_modulus;
    assert!(((e2 - g0) / g0).abs() < 1e-6, "E2 {e2} vs G'(0) {g0}");
    assert!(
        ((e1 + e2 - g_inf) / g_inf).abs() < 1e-6,
        "E1+E2 {} vs G'(inf) {g_inf}",
        e1 + e2
    );
}

#[test]
fn newton_polish_finishes_what_fire_started() {
    let reference = vertexrheo::model::energy(&hex(4, 3.5, 0.0, 0));
    let mut t = hex(4, 3.5, 0.01, 3);
    let stalled = RelaxParams {
        fire: FireParams {
            max_iter: 300,
            ..FireParams::default()
        },
        polish_below: 1.0,
        ..RelaxParams::default()
    };
    let report = relax(&stalled, &mut t).unwrap();
    let newton = report
        .newton
        .expect("FIRE alone cannot converge in 300 iterations");
    assert!(newton.max_force <= 1e-12);
    assert!((newton.energy - reference).abs() < 1e-12 * reference);
    // too large a system is refused with a clear error
    let mut big = hex(4, 3.5, 0.01, 3);
    let err = polish(
        &NewtonParams {
            max_dofs: 10,
            ..NewtonParams::default()
        },
        &mut big,
    )
    .unwrap_err();
    assert!(err.to_string().contains("exceed the limit"));
}
