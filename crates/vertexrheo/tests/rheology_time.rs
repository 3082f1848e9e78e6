//! The time-domain oscillatory protocol against the exact responses: the
//! discrete-Euler `G*_dt` (same scheme, to 1e-6) and the continuous
//! `G*(omega)` (within 1%).

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::average_stress;
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

fn params() -> TimeDomainParams {
    TimeDomainParams {
        rel_tol: 1e-9,
        ..TimeDomainParams::default()
    }
}

/// Time domain at each `(omega, dt_max)`; `dt_max = None` is the paper's
/// step. The paper's step has an `O(omega dt)` error with respect to the
/// continuous `G*`; it is below 1% at `omega <= 1` in these systems, and a
/// smaller step is passed at higher frequencies.
fn check(t: &Tissue, mode: StrainMode, cases: &[(f64, Option<f64>)]) {
    let s = Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap();
    for &(w, dt) in cases {
        let p = TimeDomainParams { dt, ..params() };
        let r = oscillate(t, mode, w, &p).unwrap();
        assert!(
            r.converged,
            "w={w}: not converged after {} cycles",
            r.cycles
        );
        let g = r.modulus();
        let g_dt = s.modulus_dt(w, r.schedule.dt);
        let g_c = s.modulus(w);
        assert!(rel(g, g_dt) < 1e-6, "{mode:?} w={w}: {g} vs G*_dt {g_dt}");
        assert!(rel(g, g_c) < 1e-2, "{mode:?} w={w}: {g} vs G* {g_c}");
        assert!(g.im >= 0.0);
    }
}

#[test]
fn solid_shear_matches_exact_responses() {
    check(
        &hex(3, 3.6, 0.0, 0),
        StrainMode::Shear,
        &[
            (0.3, None),
            (1.0, None),
            (3.0, None),
            (10.0, None),
            (30.0, None),
        ],
    );
}

#[test]
fn fluid_shear_matches_exact_responses() {
    check(
        &fluid(4, 3.8, 1e-2, 3),
        StrainMode::Shear,
        &[(0.3, None), (1.0, None), (3.0, Some(2e-3))],
    );
}

#[test]
fn fluid_bulk_matches_exact_responses() {
    check(&fluid(4, 3.8, 1e-2, 3), StrainMode::Bulk, &[(2.0, None)]);
}

#[test]
fn solid_bulk_is_affine_and_lossless() {
    let p0 = 3.6;
    let t = hex(3, p0, 0.0, 0);
    let expected = 2.0 + 12f64.powf(0.25) * vertexrheo::model::DEFAULT_GAMMA * p0;
    let r = oscillate(&t, StrainMode::Bulk, 1.0, &params()).unwrap();
    assert!(r.converged);
    assert!(
        (r.storage - expected).abs() < 1e-6 * expected,
        "{}",
        r.storage
    );
    assert!(r.loss.abs() < 1e-6 * expected, "B'' = {}", r.loss);
}

#[test]
fn schedule_follows_the_paper() {
    let s = schedule(1.0, None, 25).unwrap();
    assert_eq!(s.steps_per_cycle / 25 * 25, s.steps_per_cycle);
    assert!(s.dt <= 0.00866 && s.dt > 0.00866 * (1.0 - 25.0 / s.steps_per_cycle as f64));
    let period = 2.0 * std::f64::consts::PI;
    assert!((s.dt * s.steps_per_cycle as f64 - period).abs() < 1e-12);
    assert_eq!(s.steps_per_sample * 25, s.steps_per_cycle);
    // just below the threshold a period is slightly longer than 25 steps of
    // 0.00866, so it is rounded up to 50 steps
    let below = schedule(29.0, None, 25).unwrap();
    assert_eq!(below.steps_per_cycle, 50);
    assert!((below.dt - 2.0 * std::f64::consts::PI / 29.0 / 50.0).abs() < 1e-15);
    let hi = schedule(100.0, None, 25).unwrap();
    assert!(hi.dt <= 0.000866 && hi.steps_per_cycle >= 25);
    assert_eq!(hi.steps_per_cycle / 25 * 25, hi.steps_per_cycle);
    // very high frequencies keep at least 25 steps a cycle
    assert_eq!(schedule(1e4, None, 25).unwrap().steps_per_cycle, 25);
    assert!(schedule(0.0, None, 25).is_err());
}

/// The engine's reference-frame kernel reproduces the model's stress of the
/// affinely strained tissue.
#[test]
fn engine_stress_matches_the_model() {
    let t = fluid(4, 3.8, 1e-2, 3);
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let mut eng = OscillatoryEngine::new(&t, mode).expect("substrate friction alone");
        let s0 = mode.conjugate_stress(&average_stress(&t));
        assert!((eng.stress() - s0).abs() < 1e-14);
        let e = 1e-3;
        eng.step(e, 0.0);
        let s1 = mode.conjugate_stress(&average_stress(&strained(&t, mode, e)));
        assert!(
            (eng.stress() - s1).abs() < 1e-13,
            "{} vs {s1}",
            eng.stress()
        );
    }
}

#[test]
fn reports_non_convergence() {
    let t = hex(3, 3.6, 0.0, 0);
    let p = TimeDomainParams {
        rel_tol: 1e-15,
        max_cycles: 6,
        ..TimeDomainParams::default()
    };
    let r = oscillate(&t, StrainMode::Shear, 3.0, &p).unwrap();
    assert!(!r.converged);
    assert_eq!(r.cycles, 6);
    assert_eq!(r.blocks.len(), 2);
    assert!(r.last_change.is_some());
}

#[test]
fn observed_samples_reproduce_the_block_estimates() {
    // the samples handed out are the protocol's: their Fourier transform
    // over the last block (an independent sum here) is the last estimate
    let t = hex(5, 3.6, 0.0, 0);
    let w = 2.0;
    let mut samples = Vec::new();
    let r = oscillate_observed(&t, StrainMode::Shear, w, &params(), &mut |s| {
        samples.push(s)
    })
    .unwrap();
    let per_block = 25 * 3;
    assert_eq!(samples.len(), r.blocks.len() * per_block);
    assert!(samples.windows(2).all(|p| p[1].time > p[0].time));
    let last = &samples[samples.len() - per_block..];
    let transform = |sign: f64| {
        let (mut num, mut den) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        for s in last {
            let e = C64::new(0.0, sign * w * s.time).exp();
            num += e * s.stress;
            den += e * s.strain;
        }
        num / den
    };
    // e^{-i w t} gives G'' >= 0; the paper's printed e^{+i w t} gives the
    // conjugate (docs/paper-notes.md, Fourier sign)
    let g = transform(-1.0);
    assert!(rel(g, r.modulus()) < 1e-9, "{g} vs {}", r.modulus());
    assert!(rel(transform(1.0), r.modulus().conj()) < 1e-9);
    assert!(r.loss > 0.0);
    // strain e0 sin(w t) at the sample times
    for s in last {
        assert!((s.strain - 1e-7 * (w * s.time).sin()).abs() < 1e-12);
    }
}

fn short_run() -> TimeDomainParams {
    TimeDomainParams {
        max_cycles: 6,
        rel_tol: f64::MIN_POSITIVE,
        ..TimeDomainParams::default()
    }
}

#[test]
fn t1s_allowed_without_short_junctions_change_nothing() {
    let t = hex(5, 3.6, 0.0, 0);
    let with = oscillate(&t, StrainMode::Shear, 1.0, &short_run()).unwrap();
    let without = oscillate(
        &t,
        StrainMode::Shear,
        1.0,
        &TimeDomainParams {
            t1: None,
            ..short_run()
        },
    )
    .unwrap();
    assert!(with.t1_events.is_empty());
    assert_eq!(with.blocks, without.blocks);
}

#[test]
fn a_short_junction_during_the_protocol_undergoes_a_t1() {
    // one junction of a fluid hexagonal tiling squeezed to half the T1
    // threshold: the dynamics shrink it further and the protocol exchanges
    // the neighbours at a stress sample, then carries on with finite stresses
    let mut t = hex(5, 3.9, 0.0, 0);
    let threshold = vertexrheo::t1::T1Params::default().threshold;
    let j = t.topology.junctions()[0];
    let (ra, rb) = (t.positions[j.a as usize], t.positions[j.b as usize]);
    let o = t.pbox.image(j.shift);
    let d = [rb[0] + o[0] - ra[0], rb[1] + o[1] - ra[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let mid = [ra[0] + 0.5 * d[0], ra[1] + 0.5 * d[1]];
    let h = 0.25 * threshold / l;
    t.positions[j.a as usize] = [mid[0] - h * d[0], mid[1] - h * d[1]];
    t.positions[j.b as usize] = [mid[0] + h * d[0] - o[0], mid[1] + h * d[1] - o[1]];
    let r = oscillate(&t, StrainMode::Shear, 1.0, &short_run()).unwrap();
    let done: Vec<_> = r.t1_events.iter().filter(|e| e.performed()).collect();
    assert_eq!(done.len(), 1, "{:?}", r.t1_events);
    let ev = done[0];
    assert!(ev.old_length < threshold && ev.new_length > threshold);
    // at a stress sample of the run
    let every = r.schedule.dt * r.schedule.steps_per_sample as f64;
    let n = ev.time / every;
    assert!((n - n.round()).abs() < 1e-9 && n >= 1.0, "{}", ev.time);
    assert!(ev.time <= r.cycles as f64 * r.schedule.dt * r.schedule.steps_per_cycle as f64);
    let mut cells = ev.cells.to_vec();
    cells.dedup();
    assert_eq!(cells.len(), 4);
    assert!(r
        .blocks
        .iter()
        .all(|b| b.storage.is_finite() && b.loss.is_finite()));
}

/// Regression (issue 14): the paper's code samples the stress before the
/// Euler update. With `sample = before` the protocol reaches the exact
/// steady state of that ordering (prefactor 1 instead of `e^{i omega dt}`),
/// which differs from the `after` value by far more than the tolerance.
#[test]
fn sampling_before_the_update_matches_its_discrete_response() {
    let cases: [(Tissue, &[f64]); 2] = [
        (hex(3, 3.6, 0.0, 0), &[0.1, 1.0, 3.0]),
        (fluid(4, 3.8, 1e-2, 3), &[0.3, 1.0]),
    ];
    for (t, omegas) in cases {
        let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        for &w in omegas {
            let mut by_order = Vec::new();
            for order in [SampleOrder::Before, SampleOrder::After] {
                let p = TimeDomainParams {
                    sample: order,
                    ..params()
                };
                let r = oscillate(&t, StrainMode::Shear, w, &p).unwrap();
                assert!(r.converged && r.sample == order);
                let exact = s.modulus_discrete(w, r.schedule.dt, order);
                assert!(
                    rel(r.modulus(), exact) < 1e-6,
                    "{order:?} w={w}: {} vs {exact}",
                    r.modulus()
                );
                by_order.push((r.modulus(), exact));
            }
            let (before, after) = (by_order[0].1, by_order[1].1);
            assert!(
                rel(before, after) > 1e-4,
                "w={w}: orderings {before} vs {after}"
            );
            // and `before` is not an `after` run shifted by one step: the
            // loss moduli differ by O(omega dt) of the non-affine part
            assert!((before.im - after.im).abs() > 1e-3 * after.im);
        }
    }
}

/// The exact discrete responses of both orderings from the linear paths
/// (dense and Krylov) agree with the modal formula.
#[test]
fn discrete_linear_sweep_gives_both_orderings() {
    let t = fluid(4, 3.8, 1e-2, 3);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let ws = [0.1, 1.0, 10.0, 100.0];
    for order in [SampleOrder::Before, SampleOrder::After] {
        for method in [
            LinearMethod::Dense,
            LinearMethod::Krylov,
            LinearMethod::Sparse,
        ] {
            let opts = LinearOptions {
                method,
                sample: order,
                ..LinearOptions::default()
            };
            let sw = sweep_linear_discrete(&t, StrainMode::Shear, &ws, None, &opts).unwrap();
            for p in &sw.points {
                let dt = schedule(p.omega, None, 25).unwrap().dt;
                let exact = s.modulus_discrete(p.omega, dt, order);
                let g = C64::new(p.storage, p.loss);
                assert!(rel(g, exact) < 1e-9, "{order:?} {method:?} {g} vs {exact}");
            }
        }
    }
    // `after` is the historical G*_dt
    let dt = schedule(1.0, None, 25).unwrap().dt;
    assert_eq!(
        s.modulus_discrete(1.0, dt, SampleOrder::After),
        s.modulus_dt(1.0, dt)
    );
}

/// Regression (issue 14): with the default tolerance the successive-block
/// test alone stopped after 6 cycles at `omega = 100` with `G''` 7.6e-4 off
/// (a block is 0.19 time units, the coupled relaxation time 2.9). With the
/// settling time the protocol reaches the exact discrete response at high
/// frequency, in both orderings, with the default parameters.
#[test]
fn high_frequency_time_domain_reaches_the_exact_discrete_response() {
    let t = hex(3, 3.6, 0.0, 0);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let tau = s.slowest_coupled_relaxation_time().unwrap();
    for w in [100.0, 1e3] {
        for order in [SampleOrder::Before, SampleOrder::After] {
            let p = TimeDomainParams {
                sample: order,
                ..TimeDomainParams::default()
            };
            let r = oscillate(&t, StrainMode::Shear, w, &p).unwrap();
            assert!(r.converged, "w={w}: {} cycles", r.cycles);
            let exact = s.modulus_discrete(w, r.schedule.dt, order);
            let g = r.modulus();
            assert!(rel(g, exact) < 1e-6, "{order:?} w={w}: {g} vs {exact}");
            assert!(
                (g.im - exact.im).abs() < 1e-5 * exact.im,
                "{order:?} w={w}: G'' {} vs {}",
                g.im,
                exact.im
            );
            // the protocol's Lanczos settling time is the spectrum's
            let ts = settling_time(&s.relaxation_spectrum(), s.affine_modulus, w, p.rel_tol);
            assert!(
                (r.settle_time - ts).abs() < 1e-6 * ts,
                "{} vs {ts}",
                r.settle_time
            );
            assert!(r.settle_time > 10.0 * tau);
            let period = 2.0 * std::f64::consts::PI / w;
            assert!(r.cycles as f64 * period >= r.settle_time);
        }
        // the successive-block test alone stops early and is off
        let old = TimeDomainParams {
            settle_time: Some(0.0),
            ..TimeDomainParams::default()
        };
        let r = oscillate(&t, StrainMode::Shear, w, &old).unwrap();
        let exact = s.modulus_discrete(w, r.schedule.dt, SampleOrder::After);
        assert!(r.converged && r.cycles == 6, "{} cycles", r.cycles);
        assert!(
            (r.loss - exact.im).abs() > 1e-5 * exact.im,
            "w={w}: G'' {} vs {}",
            r.loss,
            exact.im
        );
    }
}

/// The Lanczos estimate of the slowest coupled relaxation time against
/// the dense spectrum: exact for the hexagonal solid (the strain couples to
/// one degenerate eigenvalue), close for a fluid minimum; none for the
/// affine bulk response of the hexagonal solid.
#[test]
fn slowest_coupled_relaxation_time_from_lanczos_and_spectrum() {
    use vertexrheo::model::second_derivatives;
    use vertexrheo::rheology::krylov::{slowest_coupled_rate, COUPLED_RATE_STEPS};
    for (t, tol) in [(hex(5, 3.6, 0.0, 0), 1e-9), (fluid(4, 3.8, 1e-2, 3), 1e-2)] {
        let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        let exact = s.slowest_coupled_relaxation_time().unwrap();
        let sd = second_derivatives(&t, StrainMode::Shear);
        let est = 1.0 / slowest_coupled_rate(&sd, COUPLED_RATE_STEPS).unwrap();
        eprintln!("tau_c: Lanczos {est}, spectrum {exact}");
        assert!((est - exact).abs() <= tol * exact, "{est} vs {exact}");
        // the slowest mode overall is far slower but not coupled (solid)
        assert!(exact <= 1.0 / s.lambda_min_nontrivial.unwrap() + 1e-9);
    }
    let t = hex(3, 3.6, 0.0, 0);
    let s = Spectrum::compute(&t, StrainMode::Bulk, &SpectrumOptions::default()).unwrap();
    assert_eq!(s.slowest_coupled_relaxation_time(), None);
    let sd = second_derivatives(&t, StrainMode::Bulk);
    assert_eq!(slowest_coupled_rate(&sd, COUPLED_RATE_STEPS), None);
}

/// The settling time of one relaxation mode is the closed form
/// `tau ln(2 g / (tol |G*|))`; nothing coupled, or a bound already below
/// the tolerance, gives 0.
#[test]
fn settling_time_of_one_mode_is_the_closed_form() {
    let (tau, g, a, w, tol) = (2.5, 0.3, 1.0, 7.0, 1e-6);
    let gs = (C64::new(a, 0.0) - C64::new(g, 0.0) / C64::new(1.0, w * tau)).norm();
    let ts = settling_time(&[(tau, g)], a, w, tol);
    let exact = tau * (2.0 * g / (tol * gs)).ln();
    assert!((ts - exact).abs() < 1e-9 * exact, "{ts} vs {exact}");
    assert_eq!(settling_time(&[], a, w, tol), 0.0);
    assert_eq!(settling_time(&[(tau, 1e-12)], a, w, tol), 0.0);
    // a second, faster mode only lengthens it, by less than its own share
    let two = settling_time(&[(tau, g), (0.1, g)], a, w, tol);
    assert!(two >= ts && two < ts + tau * 2f64.ln() + 1e-9);
}
