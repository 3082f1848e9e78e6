//! The smallest non-trivial Hessian eigenvalue of the regular hexagonal
//! tiling changes sign at p_c = sqrt(8 sqrt 3).

mod common;
use common::*;

fn lowest_nontrivial(p0: f64) -> f64 {
    lowest_nontrivial_eigenvalue(&hex(5, p0, 0.0, 0))
}

#[test]
fn lowest_eigenvalue_changes_sign_at_pc() {
    let pc = (8.0 * 3f64.sqrt()).sqrt();
    assert!(lowest_nontrivial(pc - 0.02) > 1e-6);
    assert!(lowest_nontrivial(3.5) > lowest_nontrivial(pc - 0.02));
    assert!(lowest_nontrivial(pc + 0.02) < -1e-6);
}
