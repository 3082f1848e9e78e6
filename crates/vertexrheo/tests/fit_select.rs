//! Automatic model choice by BIC.

mod fit_common;
use fit_common::*;
use vertexrheo::fit::bounds::SPRING_LOW;
use vertexrheo::fit::{fit, fit_model, FitResult, Model, ModelSpec};

#[test]
fn maxwell_auto_picks_three_elements() {
    let d = noisy(Model::Maxwell { n: 3, spring: true }, &MAXWELL3, 21);
    let r = fit(&d, "maxwell:auto".parse::<ModelSpec>().unwrap()).unwrap();
    assert_eq!(r.model, "maxwell:3", "candidates: {:?}", r.candidates);
    assert_eq!(r.candidates.len(), 6);
}

#[test]
fn auto_picks_burgers_on_burgers_data() {
    let d = noisy(Model::Burgers, &BURGERS, 22);
    let r = fit(&d, ModelSpec::Auto).unwrap();
    assert_eq!(r.model, "burgers", "candidates: {:?}", r.candidates);
}

#[test]
fn auto_picks_sls_on_sls_data() {
    let d = noisy(Model::Sls, &SLS, 23);
    let r = fit(&d, ModelSpec::Auto).unwrap();
    assert_eq!(r.model, "sls", "candidates: {:?}", r.candidates);
}

/// On noise-free data every candidate that contains the truth fits to
/// round-off; the residual floor makes BIC pick the smallest such model.
#[test]
fn auto_picks_sls_on_exact_sls_data() {
    let d = synthetic(Model::Sls, &SLS);
    let r = fit(&d, ModelSpec::Auto).unwrap();
    assert_eq!(r.model, "sls", "candidates: {:?}", r.candidates);
}

/// The winner's AIC and BIC both lie below those of candidate `other`.
fn assert_beats(r: &FitResult, other: &str) {
    let c = r
        .candidates
        .iter()
        .find(|c| c.model == other)
        .unwrap_or_else(|| panic!("{other} not tried: {:?}", r.candidates));
    assert!(r.bic < c.bic, "BIC {} vs {other} {}", r.bic, c.bic);
    assert!(r.aic < c.aic, "AIC {} vs {other} {}", r.aic, c.aic);
}

#[test]
fn auto_picks_jeffreys_on_data_with_a_parallel_dashpot() {
    let d = noisy(Model::Jeffreys, &JEFFREYS, 24);
    let r = fit(&d, ModelSpec::Auto).unwrap();
    assert_eq!(r.model, "jeffreys", "candidates: {:?}", r.candidates);
    assert_beats(&r, "sls");
    assert_eq!(r.candidates.len(), 7);
}

#[test]
fn auto_picks_burgers_jeffreys_on_data_with_a_parallel_dashpot() {
    let d = noisy(Model::BurgersJeffreys, &BURGERS_JEFFREYS, 25);
    let r = fit(&d, ModelSpec::Auto).unwrap();
    assert_eq!(
        r.model, "burgers-jeffreys",
        "candidates: {:?}",
        r.candidates
    );
    assert_beats(&r, "burgers");
}

/// Without internal dissipation (`eta_inf = 0`) the plain model wins over
/// its Jeffreys variant by both criteria, and the fitted dashpot is
/// negligible: its loss at the highest frequency is below `1e-3 |G*|`.
#[test]
fn auto_picks_the_plain_model_when_eta_inf_is_zero() {
    for (model, truth, jeffreys, seed) in [
        (Model::Sls, &SLS[..], Model::Jeffreys, 26),
        (Model::Burgers, &BURGERS[..], Model::BurgersJeffreys, 27),
    ] {
        let d = noisy(model, truth, seed);
        let r = fit(&d, ModelSpec::Auto).unwrap();
        assert_eq!(r.model, model.to_string(), "candidates: {:?}", r.candidates);
        assert_beats(&r, &jeffreys.to_string());
        let j = fit_model(&d, jeffreys).unwrap();
        let w = d.omega[d.len() - 1];
        let (gp, gpp) = model.modulus(truth, w);
        let share = w * j.parameters.get("eta_inf").unwrap() / gp.hypot(gpp);
        assert!(share < 1e-3, "{jeffreys}: omega eta_inf/|G*| = {share}");
    }
}

/// On exact SLS data the Jeffreys fit returns `eta_inf` at its lower bound
/// (`1e-9 max|G*|/omega_max`, zero to the data's resolution) with the other
/// constants of the SLS, both fits reach the residual floor, and the extra
/// parameter costs exactly `2` in AIC and `ln m` in BIC.
#[test]
fn on_exact_data_without_a_dashpot_eta_inf_is_zero_and_costs_its_penalty() {
    let d = synthetic(Model::Sls, &SLS);
    let s = fit_model(&d, Model::Sls).unwrap();
    let j = fit_model(&d, Model::Jeffreys).unwrap();
    for (name, &t) in Model::Sls.param_names().iter().zip(&SLS) {
        let v = j.parameters.get(name).unwrap();
        assert!(((v - t) / t).abs() < 1e-6, "{name}: {v} vs {t}");
    }
    let gmax = (0..d.len())
        .map(|i| d.storage[i].hypot(d.loss[i]))
        .fold(0.0, f64::max);
    let floor = SPRING_LOW * gmax / d.omega[d.len() - 1];
    let eta_inf = j.parameters.get("eta_inf").unwrap();
    assert!((eta_inf / floor - 1.0).abs() < 1e-6, "{eta_inf} vs {floor}");
    let m = j.n_residuals as f64;
    assert_eq!(j.n_residuals, s.n_residuals);
    assert!((j.aic - s.aic - 2.0).abs() < 1e-9, "{} {}", j.aic, s.aic);
    assert!((j.bic - s.bic - m.ln()).abs() < 1e-9, "{} {}", j.bic, s.bic);
}
