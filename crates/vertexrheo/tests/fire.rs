//! FIRE minimisation.

mod common;
use common::*;
use vertexrheo::model::CellMeasures;
use vertexrheo::solvers::{fire, FireError, FireParams, Termination};

#[test]
fn fire_restores_the_regular_hexagon_in_the_solid() {
    let reference = hex(5, 3.5, 0.0, 0);
    let mut t = hex(5, 3.5, 0.01, 42);
    let report = fire::minimize(&FireParams::default(), &mut t, &mut ()).unwrap();
    assert_eq!(report.termination, Termination::Converged);
    assert!(report.max_force <= 1e-12);
    // every cell is a regular hexagon of area A0 again (up to a translation)
    let m = CellMeasures::of(&t);
    let m0 = CellMeasures::of(&reference);
    for c in 0..t.n_cells() {
        assert!((m.area[c] - m0.area[c]).abs() < 1e-10);
        assert!((m.perimeter[c] - m0.perimeter[c]).abs() < 1e-10);
    }
    assert!(rel_err(report.energy, vertexrheo::model::energy(&reference), 1e-12) < 1e-10);
}

#[test]
fn fire_relaxes_a_fluid_state() {
    let mut t = hex(5, 3.85, 1.5e-4, 1);
    let report = fire::minimize(&FireParams::default(), &mut t, &mut ()).unwrap();
    assert!(report.max_force <= 1e-12);
    // the hexagon is a saddle: the minimum has lower energy
    let e_hex = vertexrheo::model::energy(&hex(5, 3.85, 0.0, 0));
    assert!(report.energy < e_hex);
}

#[test]
fn fire_reports_the_iteration_limit() {
    let mut t = hex(5, 3.5, 0.01, 42);
    let params = FireParams {
        max_iter: 10,
        ..FireParams::default()
    };
    match fire::minimize(&params, &mut t, &mut ()) {
        Err(FireError::NotConverged { iterations, .. }) => assert_eq!(iterations, 10),
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn fire2_relaxes_and_bad_fire2_parameters_are_refused() {
    // FIRE 2.0 reaches the regular hexagon as the classic FIRE does
    let reference = vertexrheo::model::energy(&hex(5, 3.5, 0.0, 0));
    let mut t = hex(5, 3.5, 0.01, 42);
    let report = fire::minimize(&FireParams::default().fire2(), &mut t, &mut ()).unwrap();
    assert_eq!(report.termination, Termination::Converged);
    assert!(rel_err(report.energy, reference, 1e-12) < 1e-10);
    let bad = FireParams {
        dt_min: f64::NAN,
        ..FireParams::default().fire2()
    };
    let err = fire::minimize(&bad, &mut t, &mut ()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "invalid FIRE parameter: dt_min = NaN must be >= 0"
    );
}
