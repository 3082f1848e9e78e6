//! Parameter recovery from synthetic data, starting from the data-derived guesses.

mod fit_common;
use fit_common::*;
use vertexrheo::fit::{fit, fit_model, Model, ModelSpec};

fn assert_exact(model: Model, truth: &[f64]) {
    let d = synthetic(model, truth);
    let r = fit_model(&d, model).unwrap();
    assert!(r.converged, "{model}: {}", r.termination);
    for (name, &t) in model.param_names().iter().zip(truth) {
        let v = r.parameters.get(name).unwrap();
        assert!(
            ((v - t) / t).abs() < 1e-6,
            "{model} {name}: fitted {v}, true {t}"
        );
    }
    assert!(
        r.rms_log_residual < 1e-8,
        "{model}: rms {}",
        r.rms_log_residual
    );
    assert!(
        r.quality.good && r.quality.worst() < 1e-8,
        "{model}: {:?}",
        r.quality
    );
}

#[test]
fn sls_exact_recovery() {
    assert_exact(Model::Sls, &SLS);
}

#[test]
fn burgers_exact_recovery() {
    assert_exact(Model::Burgers, &BURGERS);
}

#[test]
fn maxwell3_exact_recovery() {
    assert_exact(Model::Maxwell { n: 3, spring: true }, &MAXWELL3);
}

#[test]
fn fractional_exact_recovery() {
    assert_exact(Model::Fractional, &[0.8, 0.3, 2.0, 0.73]);
}

fn assert_within_3_sigma(model: Model, truth: &[f64], seed: u64) {
    let d = noisy(model, truth, seed);
    let r = fit_model(&d, model).unwrap();
    assert!(r.converged, "{model}: {}", r.termination);
    for (name, &t) in model.param_names().iter().zip(truth) {
        let v = r.parameters.get(name).unwrap();
        let se = r.stderr.get(name).unwrap().expect("finite stderr");
        assert!(se > 0.0 && se < 0.5 * t, "{model} {name}: stderr {se}");
        assert!(
            (v - t).abs() < 3.0 * se,
            "{model} {name}: fitted {v} +- {se}, true {t}"
        );
    }
    // 1% noise in each channel: the relative error of G* (the minimised
    // residual, both channels together) is close to 0.01 in rms
    let q = r.quality;
    assert!(
        (q.storage.hypot(q.loss) - 0.01).abs() < 0.003,
        "quality {q:?}"
    );
    // and so is the rms log residual where no channel is negligible; the
    // fractional model's G'' falls to 1% of |G*| at the ends of the window,
    // where the balanced objective (rightly) gives its 1% noise no weight
    if model != Model::Fractional {
        assert!(
            (r.rms_log_residual - 0.01).abs() < 0.003,
            "rms {}",
            r.rms_log_residual
        );
    }
}

#[test]
fn sls_noisy_recovery_within_stderr() {
    assert_within_3_sigma(Model::Sls, &SLS, 11);
}

#[test]
fn burgers_noisy_recovery_within_stderr() {
    assert_within_3_sigma(Model::Burgers, &BURGERS, 12);
}

#[test]
fn maxwell3_noisy_recovery_within_stderr() {
    assert_within_3_sigma(Model::Maxwell { n: 3, spring: true }, &MAXWELL3, 13);
}

#[test]
fn fractional_noisy_recovery_within_stderr() {
    assert_within_3_sigma(Model::Fractional, &[0.8, 0.3, 2.0, 0.73], 14);
}

/// Stand-in for the hexagonal-solid test at p0 = 3.6 (needs the linear
/// response code): SLS-shaped moduli built from given plateaus
/// `G'(0) = E2` and `G'(inf) = E1 + E2`; the fit must reproduce both.
#[test]
fn sls_fit_reproduces_plateaus() {
    let (g0, ginf, tau) = (0.137, 0.912, 3.3);
    let truth = [ginf - g0, g0, (ginf - g0) * tau];
    let d = synthetic(Model::Sls, &truth);
    let r = fit(&d, "sls".parse::<ModelSpec>().unwrap()).unwrap();
    let e1 = r.parameters.get("E1").unwrap();
    let e2 = r.parameters.get("E2").unwrap();
    assert!(((e2 - g0) / g0).abs() < 1e-6, "G'(0): {e2} vs {g0}");
    assert!(
        ((e1 + e2 - ginf) / ginf).abs() < 1e-6,
        "G'(inf): {} vs {ginf}",
        e1 + e2
    );
    assert!(((r.timescales.get("tau1").unwrap() - tau) / tau).abs() < 1e-6);
}

#[test]
fn jeffreys_models_exact_recovery() {
    assert_exact(Model::Jeffreys, &JEFFREYS);
    assert_exact(Model::BurgersJeffreys, &BURGERS_JEFFREYS);
}

/// With 1% noise the constants of the Jeffreys models, `eta_inf` among
/// them, are within 3 standard errors and within 2% of the truth (over 40
/// seeds the largest error was 1.4%).
#[test]
fn jeffreys_models_noisy_recovery_within_stderr_and_two_percent() {
    for (model, truth, seed) in [
        (Model::Jeffreys, &JEFFREYS[..], 15),
        (Model::BurgersJeffreys, &BURGERS_JEFFREYS[..], 16),
    ] {
        assert_within_3_sigma(model, truth, seed);
        let r = fit_model(&noisy(model, truth, seed), model).unwrap();
        for (name, &t) in model.param_names().iter().zip(truth) {
            let v = r.parameters.get(name).unwrap();
            assert!(
                ((v - t) / t).abs() < 0.02,
                "{model} {name}: fitted {v}, true {t}"
            );
        }
    }
}

/// Regression: on moduli whose loss dominates the storage by orders of
/// magnitude (a large parallel dashpot, as internal dissipation gives), the
/// two-element starts clamped a spring to `[floor, G'(inf)]` with the floor
/// above `G'(inf)` and panicked. Every model now fits without a panic, and
/// the Jeffreys model recovers the constants.
#[test]
fn starts_do_not_panic_when_the_loss_dominates() {
    // E1, E2, eta1, eta_inf: G'(inf) = 0.08, G''(1e3) ~ 1e3
    let p = [0.03, 0.05, 0.09, 1.0];
    let d = synthetic(Model::Jeffreys, &p);
    for name in [
        "sls",
        "burgers",
        "jeffreys",
        "burgers-jeffreys",
        "maxwell:2",
        "auto",
    ] {
        // a fit may fail with an error (a plain model cannot follow the
        // data), never with a panic
        let _ = fit(&d, name.parse::<ModelSpec>().unwrap());
    }
    let r = fit(&d, "jeffreys".parse::<ModelSpec>().unwrap()).unwrap();
    for (k, want) in ["E1", "E2", "eta1", "eta_inf"].iter().zip(p) {
        let got = r.parameters.get(k).unwrap();
        assert!((got - want).abs() < 1e-6 * want, "{k}: {got} vs {want}");
    }
}
