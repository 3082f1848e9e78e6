//! Collapse scales follow the paper's figures.

mod fit_common;
use fit_common::*;
use vertexrheo::fit::{
    collapse, fit_model, write_collapse_csv, CollapseElement, CollapseOptions, Model,
};

#[test]
fn burgers_slow_and_fast_collapses() {
    let d = synthetic(Model::Burgers, &BURGERS);
    let r = fit_model(&d, Model::Burgers).unwrap();
    let (e1, e2, eta1, eta2) = (BURGERS[0], BURGERS[1], BURGERS[2], BURGERS[3]);
    let slow = collapse(&r, &d, CollapseOptions::default()).unwrap();
    let fast = collapse(
        &r,
        &d,
        CollapseOptions {
            element: CollapseElement::Fast,
            subtract_spring: false,
        },
    )
    .unwrap();
    for i in 0..d.len() {
        let w = d.omega[i];
        assert!((slow[i].x / (w * eta1 / e1) - 1.0).abs() < 1e-6);
        assert!((slow[i].storage_scaled / (d.storage[i] / e1) - 1.0).abs() < 1e-6);
        assert!((slow[i].loss_scaled / (d.loss[i] / e1) - 1.0).abs() < 1e-6);
        assert!((fast[i].x / (w * eta2 / e2) - 1.0).abs() < 1e-6);
        assert!((fast[i].loss_scaled / (d.loss[i] / e2) - 1.0).abs() < 1e-6);
    }
    let bad = CollapseOptions {
        element: CollapseElement::Slow,
        subtract_spring: true,
    };
    assert!(collapse(&r, &d, bad).is_err());
}

#[test]
fn sls_spring_subtracted_collapse_is_the_maxwell_master_curve() {
    let d = synthetic(Model::Sls, &SLS);
    let r = fit_model(&d, Model::Sls).unwrap();
    let opts = CollapseOptions {
        element: CollapseElement::Slow,
        subtract_spring: true,
    };
    let pts = collapse(&r, &d, opts).unwrap();
    for p in &pts {
        let x = p.x;
        assert!((p.storage_scaled - x * x / (1.0 + x * x)).abs() < 1e-6);
        assert!((p.loss_scaled - x / (1.0 + x * x)).abs() < 1e-6);
    }
    let mut buf = Vec::new();
    write_collapse_csv(&pts, &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(text.starts_with("omega,x,storage_scaled,loss_scaled\n"));
    assert_eq!(text.lines().count(), d.len() + 1);
}

#[test]
fn maxwell_collapse_uses_slowest_element() {
    let model = Model::Maxwell { n: 3, spring: true };
    let d = synthetic(model, &MAXWELL3);
    let r = fit_model(&d, model).unwrap();
    // Element 1 is the slowest after the fit (tau = 100).
    let tau = r.timescales.get("tau1").unwrap();
    assert!((tau / 100.0 - 1.0).abs() < 1e-6, "tau1 = {tau}");
    let pts = collapse(&r, &d, CollapseOptions::default()).unwrap();
    assert!((pts[0].x / (d.omega[0] * 100.0) - 1.0).abs() < 1e-6);
}
