//! Fits on real linear-response moduli (issue 5), and Newton polishing.

mod common;
use common::*;
use vertexrheo::fit::{fit, FitResult, ModelSpec, ModuliData};
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::{log_frequencies, Spectrum, SpectrumOptions};
use vertexrheo::solvers::{relax, FireParams, RelaxParams};
use vertexrheo::tissue::Tissue;

#[test]
fn sls_fit_of_the_hexagonal_solid_reproduces_its_limits() {
    let t = hex(4, 3.6, 0.0, 0);
    let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let r = fit(
        &shear_moduli(&t, 1e-4, 1e3, 40),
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

/// Exact shear moduli of `t` on `n` log-spaced frequencies over `[a, b]`.
fn shear_moduli(t: &Tissue, a: f64, b: f64, n: usize) -> ModuliData {
    let sp = Spectrum::compute(t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let omega = log_frequencies(a, b, n).unwrap();
    let (storage, loss) = omega
        .iter()
        .map(|&w| {
            let g = sp.modulus(w);
            (g.re, g.im)
        })
        .unzip();
    ModuliData {
        omega,
        storage,
        loss,
    }
}

fn bic_of(r: &FitResult, model: &str) -> f64 {
    r.candidates.iter().find(|c| c.model == model).unwrap().bic
}

/// The vertex model without internal dissipation has `G''/omega -> 0`. On
/// the studies' window (`1e-5..1e3`, 36 points) the Jeffreys candidates of
/// `auto` lose to their plain models, and the choice is a model without a
/// parallel dashpot: `sls` for the hexagonal solid (p0 = 3.6, exact SLS),
/// `maxwell:4` for a perturbed fluid minimum (p0 = 3.9). On a window that
/// ends below the fluid's fast relaxations (`1e-5..1e-2`, 10 points) the
/// dashpot stands in for them and `burgers-jeffreys` wins (the choice
/// without the Jeffreys models was `maxwell:3`): data without internal
/// dissipation can change the choice of `auto`.
#[test]
fn auto_and_the_jeffreys_models_on_moduli_without_internal_dissipation() {
    let solid = hex(4, 3.6, 0.0, 0);
    let fluid = fluid(4, 3.9, 1.5e-4, 1);
    for (t, expect) in [(&solid, "sls"), (&fluid, "maxwell:4")] {
        let r = fit(&shear_moduli(t, 1e-5, 1e3, 36), ModelSpec::Auto).unwrap();
        assert_eq!(r.model, expect, "candidates: {:?}", r.candidates);
        for (plain, jeffreys) in [("sls", "jeffreys"), ("burgers", "burgers-jeffreys")] {
            assert!(
                bic_of(&r, jeffreys) > bic_of(&r, plain),
                "{expect}: {jeffreys} beats {plain}: {:?}",
                r.candidates
            );
        }
    }
    let r = fit(&shear_moduli(&fluid, 1e-5, 1e-2, 10), ModelSpec::Auto).unwrap();
    assert_eq!(
        r.model, "burgers-jeffreys",
        "candidates: {:?}",
        r.candidates
    );
    assert!(r.quality.good, "{:?}", r.quality);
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
}
