//! Steady shear: the start-up stress at a tiny rate against the exact
//! linear `sigma(t) = rate [G_eq t + sum g_n tau_n (1 - e^{-t/tau_n}) +
//! eta_inf]` of the relaxation spectrum, the low-rate viscosity of a fluid
//! against `eta_0 = sum g_n tau_n + eta_inf` and `lim G''/omega`, a flow
//! with T1s to a strain of several units, and the box reduction.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{average_stress, energy};
use vertexrheo::rheology::*;

#[test]
fn startup_at_a_tiny_rate_is_the_exact_linear_response() {
    let t = hex(3, 3.0, 0.0, 0);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let rate = 1e-6;
    let p = FlowParams {
        block_time_max: 1.0,
        window_blocks: 4,
        max_time: 20.0,
        rel_tol: 1e-12,
        t1: None,
        ..FlowParams::default()
    };
    let mut samples = Vec::new();
    let r = steady_shear(
        &t,
        StrainMode::Shear,
        rate,
        &p,
        &mut |x| samples.push(x),
        &|| false,
    )
    .unwrap();
    // a solid: the stress grows without end, never steady
    assert!(!r.converged);
    assert!(s.equilibrium_modulus() > 0.1);
    let times: Vec<f64> = samples.iter().map(|x| x.time).collect();
    let exact = startup_stress(&s, rate, &times);
    let mut worst: f64 = 0.0;
    for (x, e) in samples.iter().zip(&exact) {
        if x.time < 0.5 {
            continue;
        }
        let err = ((x.stress - r.reference_stress) - e).abs() / e.abs();
        worst = worst.max(err);
    }
    assert!(worst < 1e-2, "worst relative error {worst}");
    assert!(samples.last().unwrap().time > 19.0);
}

#[test]
fn the_low_rate_viscosity_of_a_fluid_is_eta0() {
    let t = fluid(3, 3.9, 0.05, 1);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    assert!(s.equilibrium_modulus().abs() < 1e-10, "a fluid");
    let eta0 = zero_rate_viscosity(&s);
    // lim G''/omega of the linear response, a second evaluation
    let w = 1e-6;
    let loss_ratio = s.modulus(w).im / w;
    assert!(
        rel_err(loss_ratio, eta0, 1e-12) < 1e-4,
        "{loss_ratio} {eta0}"
    );
    // blocks of time 20 keep the run (to t ~ 400) at strain 4e-4: with the
    // default 200 the strain reaches 4e-3, where the floppy fluid is
    // already nonlinear (viscosity 4% lower)
    let p = FlowParams {
        rel_tol: 1e-4,
        block_time_max: 20.0,
        ..FlowParams::default()
    };
    let r = steady_shear(&t, StrainMode::Shear, 1e-6, &p, &mut |_| {}, &|| false).unwrap();
    assert!(r.converged, "{r:?}");
    assert_eq!(r.t1_count, 0);
    let eta = (r.stress - r.reference_stress) / r.rate;
    assert!(rel_err(eta, eta0, 1e-12) < 1e-2, "{eta} vs eta0 {eta0}");
    assert!(rel_err(r.viscosity, eta0, 1e-12) < 1e-2);
}

#[test]
fn a_disordered_fluid_flows_with_t1s_to_a_steady_state() {
    let t = relaxed_disordered(30, 3.9, 1);
    let p = FlowParams {
        min_strain: 4.0,
        max_strain: 10.0,
        ..FlowParams::default()
    };
    let r = steady_shear(&t, StrainMode::Shear, 0.1, &p, &mut |_| {}, &|| false).unwrap();
    assert!(r.converged, "{r:?}");
    assert!(r.strain >= 4.0);
    assert!(r.t1_count > 10, "{r:?}");
    assert!(r.t1_rate > 0.0 && r.t1_per_strain > 0.0);
    assert!(r.stress > 0.0 && r.stress_sem < 0.2 * r.stress, "{r:?}");
    assert!((r.viscosity - r.stress / r.rate).abs() < 1e-12);
}

#[test]
fn reducing_a_sheared_box_keeps_every_cell() {
    let mut t = fluid(3, 3.9, 0.05, 1);
    t.deform(&StrainMode::Shear.gradient(3.3)).unwrap();
    let mut u = t.clone();
    let k = reduce_shear_box(&mut u).unwrap();
    assert_ne!(k, 0);
    let (a1, a2) = u.pbox.vectors();
    let tilt = (a2[0] * a1[0] + a2[1] * a1[1]) / (a1[0] * a1[0] + a1[1] * a1[1]);
    assert!(tilt.abs() <= 0.5 + 1e-12, "{tilt}");
    assert!((u.pbox.area() - t.pbox.area()).abs() < 1e-9);
    u.check_geometry().unwrap();
    for c in 0..t.n_cells() {
        let (ct, cu) = (t.topology.cell(c), u.topology.cell(c));
        for i in 0..ct.len() {
            let j = (i + 1) % ct.len();
            let et = vertexrheo::geometry::sub(t.corner_position(ct[j]), t.corner_position(ct[i]));
            let eu = vertexrheo::geometry::sub(u.corner_position(cu[j]), u.corner_position(cu[i]));
            assert!((et[0] - eu[0]).abs() < 1e-9 && (et[1] - eu[1]).abs() < 1e-9);
        }
    }
    assert!(rel_err(energy(&u), energy(&t), 1e-12) < 1e-10);
    let (st, su) = (average_stress(&t), average_stress(&u));
    assert!((st[0][1] - su[0][1]).abs() < 1e-10);
}

#[test]
fn bad_flow_parameters_are_refused() {
    let t = hex(2, 3.6, 0.0, 0);
    let run = |p: &FlowParams| flow(&t, StrainMode::Shear, p, &|| false);
    assert_bad_parameter(
        flow(&t, StrainMode::Bulk, &FlowParams::default(), &|| false),
        "needs the shear mode",
    );
    for (p, expect) in [
        (
            FlowParams {
                rate_min: 0.0,
                ..FlowParams::default()
            },
            "0 < rate_min <= rate_max",
        ),
        (
            FlowParams {
                window_blocks: 5,
                ..FlowParams::default()
            },
            "must be even and in 4..=10000",
        ),
        (
            // regression: an unbounded window overflowed the block count
            FlowParams {
                window_blocks: usize::MAX - 1,
                ..FlowParams::default()
            },
            "must be even and in 4..=10000",
        ),
        (
            FlowParams {
                points: 1,
                ..FlowParams::default()
            },
            "one point for the rate range",
        ),
        (
            FlowParams {
                max_strain: 0.5,
                ..FlowParams::default()
            },
            "fewer than the 2 x 10",
        ),
        (
            FlowParams {
                dt: -1.0,
                ..FlowParams::default()
            },
            "time step -1",
        ),
    ] {
        assert_bad_parameter(run(&p), expect);
    }
    let stopped = steady_shear(
        &t,
        StrainMode::Shear,
        0.1,
        &FlowParams::default(),
        &mut |_| {},
        &|| true,
    );
    assert_eq!(stopped, Err(RheologyError::Interrupted));
}

/// Synthetic Herschel–Bulkley data with 2% Gaussian noise (seeded), sem
/// given: the fit recovers every constant within three standard errors,
/// and the automatic choice keeps the yield stress.
#[test]
fn herschel_bulkley_recovers_noisy_synthetic_constants() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    use vertexrheo::fit::{fit_flow_curve, FlowCurveData, FlowModel};
    let (sy, k, n) = (0.03, 0.4, 0.55);
    let model = FlowModel::HerschelBulkley;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let noise = Normal::new(0.0, 1.0).unwrap();
    let rate: Vec<f64> = (0..16)
        .map(|i| 10f64.powf(-4.0 + 0.25 * i as f64))
        .collect();
    let exact: Vec<f64> = rate.iter().map(|&r| model.stress(&[sy, k, n], r)).collect();
    let sem: Vec<f64> = exact.iter().map(|s| 0.02 * s).collect();
    let stress = exact
        .iter()
        .zip(&sem)
        .map(|(s, e)| s + e * noise.sample(&mut rng))
        .collect();
    let d = FlowCurveData {
        rate,
        stress,
        sem: Some(sem),
    };
    let f = fit_flow_curve(&d, model).unwrap();
    assert!(f.converged && f.good, "{f:?}");
    assert_eq!(f.weighting, "sem");
    for (name, v) in [("sigma_y", sy), ("k", k), ("n", n)] {
        let (p, e) = (f.parameters.get(name).unwrap(), f.stderr.get(name).unwrap());
        let e = e.expect("a standard error");
        assert!(e > 0.0 && e < 0.2 * v, "{name}: {p} +- {e}");
        assert!((p - v).abs() < 3.0 * e, "{name}: {p} +- {e} vs {v}");
    }
    let auto = fit_flow_curve(&d, FlowModel::Auto).unwrap();
    assert_eq!(auto.model, "herschel-bulkley", "{:?}", auto.candidates);
}
