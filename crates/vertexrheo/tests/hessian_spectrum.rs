//! The smallest non-trivial Hessian eigenvalue of the regular hexagonal
//! tiling changes sign at p_c = sqrt(8 sqrt 3).

mod common;
use common::*;
use vertexrheo::model::hessian;

fn lowest_nontrivial(p0: f64) -> f64 {
    let t = hex(5, p0, 0.0, 0);
    let h = hessian(&t).to_dense();
    let ev = h.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    // the two smallest in magnitude are the rigid translations
    let mut by_mag: Vec<f64> = ev.clone();
    by_mag.sort_by(|a, b| a.abs().partial_cmp(&b.abs()).unwrap());
    assert!(by_mag[0].abs() < 1e-10 && by_mag[1].abs() < 1e-10);
    let mut rest: Vec<f64> = by_mag[2..].to_vec();
    rest.sort_by(|a, b| a.partial_cmp(b).unwrap());
    rest[0]
}

#[test]
fn lowest_eigenvalue_changes_sign_at_pc() {
    let pc = (8.0 * 3f64.sqrt()).sqrt();
    assert!(lowest_nontrivial(pc - 0.02) > 1e-6);
    assert!(lowest_nontrivial(3.5) > lowest_nontrivial(pc - 0.02));
    assert!(lowest_nontrivial(pc + 0.02) < -1e-6);
}
