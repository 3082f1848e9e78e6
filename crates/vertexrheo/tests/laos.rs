//! The LAOS protocol against independent values: at small amplitude the
//! first harmonic is the exact discrete linear response of the same scheme;
//! in the weakly nonlinear range `I_3/I_1` grows as `e0^2`.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::*;

fn params(a_min: f64, a_max: f64, points: usize, rel_tol: f64) -> LaosParams {
    LaosParams {
        amplitude_min: a_min,
        amplitude_max: a_max,
        points,
        rel_tol,
        ..LaosParams::default()
    }
}

/// `e0 = 1e-6`: `G*_1` equals `G*_dt` (same `dt`, 100 samples a cycle) to
/// 1e-6 relative, shear and bulk; the higher harmonics are at round-off.
#[test]
fn small_amplitude_first_harmonic_is_the_exact_discrete_linear_response() {
    let t = hex(4, 3.6, 0.0, 0);
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let p = params(1e-6, 1e-6, 1, 1e-9);
        let r = laos(&t, mode, &p, &|| false, None).unwrap();
        // independent: the linear sweep at the schedule's time step
        let sched = schedule(p.omega, None, 100).unwrap();
        let opts = LinearOptions {
            dt: Some(sched.dt),
            ..LinearOptions::default()
        };
        let lin = sweep_linear(&t, mode, &[p.omega], &opts).unwrap().points[0];
        let row = &r.rows[0];
        assert!(row.converged, "{mode:?}");
        let scale = lin.storage.hypot(lin.loss);
        let (ds, dl) = (row.storage1() - lin.storage, row.loss1() - lin.loss);
        println!(
            "{mode:?}: G'1 {} G''1 {} vs G'_dt {} G''_dt {}: rel {:.2e} {:.2e}; i3_i1 {:.2e}",
            row.storage1(),
            row.loss1(),
            lin.storage,
            lin.loss,
            ds.abs() / scale,
            dl.abs() / scale,
            row.i3_i1
        );
        assert!(
            ds.abs() < 1e-6 * scale && dl.abs() < 1e-6 * scale,
            "{mode:?}"
        );
        assert_eq!(r.linear_discrete, [lin.storage, lin.loss]);
        assert!(row.i3_i1 < 1e-6 && row.i5_i1 < 1e-6, "{row:?}");
        assert_eq!(row.last_cycle.len(), 100);
        assert_eq!(row.t1_total, 0);
    }
}

/// Honeycomb `p0 = 3.6` (nx 4) in shear at `omega = 1`, `e0 = 0.005, 0.01,
/// 0.02` (weakly nonlinear: `I_3/I_1 ~ 1e-4`, far above the transient
/// `~ rel_tol = 1e-9`): `I_3/I_1` grows by 4 per doubling (exponent 2 within
/// 2%), `|G*_1 - G*_dt|` grows as `e0^2` too, and the fifth harmonic as
/// `e0^4`. The stress is odd in the shear of the honeycomb, so the
/// departures are even in `e0`.
#[test]
fn third_harmonic_grows_as_amplitude_squared() {
    let t = hex(4, 3.6, 0.0, 0);
    let p = params(0.005, 0.02, 3, 1e-9);
    let mut seen = 0;
    let mut count = |_: &LaosRow| seen += 1;
    let r = laos(&t, StrainMode::Shear, &p, &|| false, Some(&mut count)).unwrap();
    assert_eq!(seen, 3);
    let lin = C64::new(r.linear_discrete[0], r.linear_discrete[1]);
    let rows = &r.rows;
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(a.converged && b.converged);
        let k = (b.amplitude / a.amplitude).ln();
        let exponent = (b.i3_i1 / a.i3_i1).ln() / k;
        let d = |r: &LaosRow| (C64::new(r.storage1(), r.loss1()) - lin).norm();
        let first = (d(b) / d(a)).ln() / k;
        let fifth = (b.i5_i1 / a.i5_i1).ln() / k;
        println!(
            "e0 {} -> {}: i3_i1 {:.4e} -> {:.4e} (ratio {:.4}, exponent {exponent:.4}); \
             |G*_1 - G*_dt| exponent {first:.4}; i5_i1 exponent {fifth:.4}",
            a.amplitude,
            b.amplitude,
            a.i3_i1,
            b.i3_i1,
            b.i3_i1 / a.i3_i1
        );
        assert!((exponent - 2.0).abs() < 0.04, "{exponent}");
        assert!((b.i3_i1 / a.i3_i1 - 4.0).abs() < 0.12);
        assert!((first - 2.0).abs() < 0.05, "{first}");
        assert!((fifth - 4.0).abs() < 0.2, "{fifth}");
        assert!(a.i3_i1 > 1e-5 && a.i3_i1 < 1e-3);
    }
}

/// The analysed window is whole cycles of the kept signal: the last
/// cycle's strain is `e0 sin(omega t)` at the 100 sample phases, its
/// strain rate `e0 omega cos(omega t)`, and the Lissajous loop closes on
/// the previous cycle's values in the steady state.
#[test]
fn the_last_cycle_is_kept_for_lissajous_figures() {
    let t = hex(4, 3.6, 0.0, 0);
    let p = params(0.2, 0.2, 1, 1e-8);
    let r = laos(&t, StrainMode::Shear, &p, &|| false, None).unwrap();
    let row = &r.rows[0];
    let c = &row.last_cycle;
    assert_eq!(c.len(), 100);
    for (j, s) in c.iter().enumerate() {
        let th = 2.0 * std::f64::consts::PI * (j + 1) as f64 / 100.0;
        assert!((s.strain - 0.2 * th.sin()).abs() < 1e-12);
        assert!((s.strain_rate - 0.2 * th.cos()).abs() < 1e-9);
    }
    // the period: 100 samples of 8 steps
    let period = 2.0 * std::f64::consts::PI;
    assert!((c[99].time - c[0].time - 0.99 * period).abs() < 1e-9);
    // the first harmonic of the last cycle alone is the row's
    let stress: Vec<f64> = c.iter().map(|s| s.stress).collect();
    let h = vertexrheo::rheology::laos::harmonics::harmonic(&stress, 100, 0.2, 1).unwrap();
    assert!((h.storage - row.storage1()).abs() < 1e-6 * row.storage1());
    // the honeycomb's shear stress is odd in the strain: no 2nd harmonic
    let h2 = vertexrheo::rheology::laos::harmonics::harmonic(&stress, 100, 0.2, 2).unwrap();
    println!(
        "I_2/I_1 = {:.3e}, I_3/I_1 = {:.3e}",
        h2.intensity() / h.intensity(),
        row.i3_i1
    );
    assert!(h2.intensity() < 1e-6 * h.intensity());
}

#[test]
fn laos_is_interruptible_and_refuses_bad_parameters() {
    let t = hex(3, 3.6, 0.0, 0);
    let p = params(0.01, 0.1, 2, 1e-6);
    let r = laos(&t, StrainMode::Shear, &p, &|| true, None);
    assert_eq!(r.unwrap_err(), RheologyError::Interrupted);
    let bad = LaosParams {
        amplitude_max: 2.0,
        ..p
    };
    assert_bad_parameter(
        laos(&t, StrainMode::Shear, &bad, &|| false, None),
        "amplitude_max < 1",
    );
}

/// T1 transitions during the protocol: a relaxed disordered tiling (64
/// cells, `p0 = 3.7`) sheared at `e0 = 0.8` rearranges during the start-up
/// and reaches a steady state; the row is finite and its harmonics are
/// those of the analysed block.
#[test]
fn large_amplitude_with_t1_transitions_reaches_a_steady_state() {
    let t = relaxed_disordered(64, 3.7, 3);
    let p = params(0.8, 0.8, 1, 1e-5);
    let r = laos(&t, StrainMode::Shear, &p, &|| false, None).unwrap();
    let row = &r.rows[0];
    println!(
        "t1_total {} t1_per_cycle {} cycles {} converged {} storage1 {} i3_i1 {} (linear {:?})",
        row.t1_total,
        row.t1_per_cycle,
        row.cycles,
        row.converged,
        row.storage1(),
        row.i3_i1,
        r.linear_discrete
    );
    assert!(row.t1_total > 0, "{row:?}");
    assert!(row.converged);
    assert!(row.storage1() > 0.0 && row.loss1() > 0.0 && row.i3_i1 > 0.01);
    let no_t1 = LaosParams { t1: None, ..p };
    let fixed = laos(&t, StrainMode::Shear, &no_t1, &|| false, None).unwrap();
    assert_eq!(fixed.rows[0].t1_total, 0);
    assert_ne!(fixed.rows[0].storage1(), row.storage1());
}
