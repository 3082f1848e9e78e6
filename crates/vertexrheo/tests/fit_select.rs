//! Automatic model choice by BIC.

mod fit_common;
use fit_common::*;
use vertexrheo::fit::{fit, Model, ModelSpec};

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
