//! Analytic forces, Hessian, Xi, stress and affine moduli against finite
//! differences (independent second method).

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{
    average_stress, cell_stresses, energy, energy_and_forces, second_derivatives, CellMeasures,
    Workspace,
};
use vertexrheo::tissue::Tissue;

fn forces(t: &Tissue) -> Vec<[f64; 2]> {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces(t, &mut Workspace::new(), &mut f);
    f
}

fn check_forces(t: &Tissue) {
    let f = forces(t);
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    let scale = f
        .iter()
        .map(|v| v[0].abs().max(v[1].abs()))
        .fold(1e-3, f64::max);
    for dof in 0..2 * t.n_vertices() {
        // fourth-order central difference
        let d = (-energy_displaced(t, dof, 2.0 * h) + 8.0 * energy_displaced(t, dof, h)
            - 8.0 * energy_displaced(t, dof, -h)
            + energy_displaced(t, dof, -2.0 * h))
            / (12.0 * h);
        worst = worst.max((-d - f[dof / 2][dof % 2]).abs() / scale);
    }
    assert!(worst < 1e-7, "force error {worst:e}");
}

#[test]
fn forces_match_energy_differences_hexagonal() {
    // forces vanish by symmetry on the regular tiling: compare against
    // differences of a slightly sheared copy instead, and the regular one.
    check_forces(&hex(4, 3.6, 0.0, 0));
    check_forces(&strained(&hex(4, 3.6, 0.0, 0), StrainMode::Shear, 0.05));
}

#[test]
fn forces_match_energy_differences_perturbed() {
    for (p0, seed) in [(3.5, 1), (3.8, 2), (3.9, 3)] {
        check_forces(&hex(4, p0, 0.05, seed));
    }
}

#[test]
fn hessian_and_xi_match_force_differences() {
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let t = hex(3, 3.75, 0.04, 7);
        let sd = second_derivatives(&t, mode);
        let n = 2 * t.n_vertices();
        let h = 1e-6;
        let f0 = |u: &Tissue| forces(u);
        for dof in 0..n {
            let mut up = t.clone();
            up.positions[dof / 2][dof % 2] += h;
            let mut dn = t.clone();
            dn.positions[dof / 2][dof % 2] -= h;
            let (fp, fm) = (f0(&up), f0(&dn));
            for row in 0..n {
                let d = -(fp[row / 2][row % 2] - fm[row / 2][row % 2]) / (2.0 * h);
                let a = sd.hessian.get(row, dof);
                assert!(
                    (a - d).abs() < 1e-7 * (1.0 + d.abs()),
                    "H[{row},{dof}] {a} vs {d}"
                );
            }
        }
        // symmetry
        for r in 0..n {
            for c in 0..n {
                assert!((sd.hessian.get(r, c) - sd.hessian.get(c, r)).abs() < 1e-12);
            }
        }
        // Xi = dF/de at fixed reference positions
        let e = 1e-6;
        let (fp, fm) = (f0(&strained(&t, mode, e)), f0(&strained(&t, mode, -e)));
        for row in 0..n {
            let d = (fp[row / 2][row % 2] - fm[row / 2][row % 2]) / (2.0 * e);
            assert!((sd.xi[row] - d).abs() < 1e-7 * (1.0 + d.abs()), "Xi[{row}]");
        }
        // d sigma / dr
        let s_of = |u: &Tissue| mode.conjugate_stress(&average_stress(u));
        for dof in 0..n {
            let mut up = t.clone();
            up.positions[dof / 2][dof % 2] += h;
            let mut dn = t.clone();
            dn.positions[dof / 2][dof % 2] -= h;
            let d = (s_of(&up) - s_of(&dn)) / (2.0 * h);
            assert!((sd.dsigma_dr[dof] - d).abs() < 1e-8, "dsigma/dr[{dof}]");
        }
    }
}

#[test]
fn average_stress_is_virial() {
    for t in [hex(4, 3.6, 0.0, 0), hex(4, 3.85, 0.05, 9)] {
        let s = average_stress(&t);
        let v = t.pbox.area();
        let e = 1e-5;
        for mode in [StrainMode::Shear, StrainMode::Bulk] {
            let de = (-energy(&strained(&t, mode, 2.0 * e)) + 8.0 * energy(&strained(&t, mode, e))
                - 8.0 * energy(&strained(&t, mode, -e))
                + energy(&strained(&t, mode, -2.0 * e)))
                / (12.0 * e);
            let virial = de / (mode.virial_factor() * v);
            let ours = mode.conjugate_stress(&s);
            assert!((ours - virial).abs() < 1e-9, "{mode:?}: {ours} vs {virial}");
        }
    }
}

#[test]
fn average_of_cell_stresses_is_virial() {
    let t = hex(4, 3.85, 0.05, 11);
    let m = CellMeasures::of(&t);
    let cs = cell_stresses(&t);
    let mut avg = [[0.0; 2]; 2];
    let total: f64 = m.area.iter().sum();
    for (s, a) in cs.iter().zip(&m.area) {
        for i in 0..2 {
            for j in 0..2 {
                avg[i][j] += s[i][j] * a / total;
            }
        }
    }
    let v = average_stress(&t);
    for i in 0..2 {
        for j in 0..2 {
            assert!((avg[i][j] - v[i][j]).abs() < 1e-13, "{avg:?} vs {v:?}");
        }
    }
    assert!((total - t.pbox.area()).abs() < 1e-11 * total);
}

#[test]
fn affine_modulus_matches_stress_differences() {
    for t in [hex(4, 3.6, 0.0, 0), hex(4, 3.85, 0.05, 9)] {
        for mode in [StrainMode::Shear, StrainMode::Bulk] {
            let e = 1e-5;
            let s = |x: f64| mode.conjugate_stress(&average_stress(&strained(&t, mode, x)));
            let d = (-s(2.0 * e) + 8.0 * s(e) - 8.0 * s(-e) + s(-2.0 * e)) / (12.0 * e);
            let a = second_derivatives(&t, mode).affine_modulus;
            assert!(rel_err(a, d, 1e-3) < 1e-7, "{mode:?}: {a} vs {d}");
        }
    }
}

/// The paper's stress formula read literally (each cell's own tension
/// `Gamma (P_C - P0)` with the prefactor `1/(2 A_C)`) averages to a stress
/// whose perimeter part is half the virial: the finite-difference virial
/// decides for the junction-tension reading implemented in
/// `model::stress` (see docs/paper-notes.md).
#[test]
fn paper_literal_stress_misses_half_the_perimeter_term() {
    let t = hex(5, 3.6, 0.0, 0);
    let m = CellMeasures::of(&t);
    let p = &t.params;
    let mut literal = 0.0;
    for c in 0..t.n_cells() {
        let cell = t.topology.cell(c);
        let mut sxx = 0.0;
        for k in 0..cell.len() {
            let a = t.corner_position(cell[k]);
            let b = t.corner_position(cell[(k + 1) % cell.len()]);
            let l = [b[0] - a[0], b[1] - a[1]];
            let len = (l[0] * l[0] + l[1] * l[1]).sqrt();
            sxx += p.gamma[c] * (m.perimeter[c] - p.p0[c]) * l[0] * l[0] / len;
        }
        let sigma_c = p.k[c] * (m.area[c] - p.a0[c]) + sxx / (2.0 * m.area[c]);
        literal += sigma_c * m.area[c] / t.pbox.area();
    }
    let virial = average_stress(&t)[0][0];
    // regular hexagons have A = A0: the stress is all perimeter term
    assert!(
        (literal - 0.5 * virial).abs() < 1e-14,
        "{literal} vs {virial}"
    );
    assert!(virial > 0.06);
}
