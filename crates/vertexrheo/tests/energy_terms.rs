//! Every term of the energy on its own (`model::terms`): its derivatives
//! with respect to the cell measures, and the forces, Hessian, `Xi`,
//! `d sigma/dr`, average and per-cell stress and affine moduli built from
//! them, against finite differences; and the line-tension closed forms of
//! the hexagonal tiling (`docs/paper-notes.md`, "Line tension").

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::terms::{
    AreaElasticity, EnergyTerm, LineTension, Measures, PerimeterElasticity, MODEL,
};
use vertexrheo::model::{
    average_stress_of, cell_stresses_of, energy_and_forces_of, second_derivatives,
    second_derivatives_of, CellMeasures, ModelParams, Workspace,
};
use vertexrheo::rheology::{log_frequencies, Spectrum, SpectrumOptions};
use vertexrheo::theory::{self, HexParams};
use vertexrheo::tiling::{disordered, hexagonal, DisorderedOptions, HexOptions};
use vertexrheo::tissue::Tissue;

fn energy_of<T: EnergyTerm>(term: &T, t: &Tissue) -> f64 {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces_of(term, t, &mut Workspace::new(), &mut f)
}

fn forces_of<T: EnergyTerm>(term: &T, t: &Tissue) -> Vec<[f64; 2]> {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces_of(term, t, &mut Workspace::new(), &mut f);
    f
}

fn displaced(t: &Tissue, dof: usize, h: f64) -> Tissue {
    let mut u = t.clone();
    u.positions[dof / 2][dof % 2] += h;
    u
}

/// A perturbed hexagonal tissue with different parameters in every cell,
/// line tensions of both signs included.
fn heterogeneous() -> Tissue {
    let mut t = hex(3, 3.7, 0.05, 11);
    let p = &mut t.params;
    for c in 0..p.len() {
        let x = c as f64;
        p.k[c] = 1.0 + 0.3 * x.sin();
        p.a0[c] = 1.0 + 0.1 * (2.0 * x).cos();
        p.gamma[c] = 0.3 + 0.1 * (3.0 * x).sin();
        p.p0[c] = (3.6 + 0.2 * x.cos()) * p.a0[c].sqrt();
        p.line_tension[c] = 0.2 * (1.7 * x).cos() - 0.05;
    }
    t.params.validate(t.n_cells()).unwrap();
    t
}

/// `d/dx` by the fourth-order central difference.
fn diff(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (-f(2.0 * h) + 8.0 * f(h) - 8.0 * f(-h) + f(-2.0 * h)) / (12.0 * h)
}

/// The term's `derivatives` and `curvature` are the derivatives of its
/// energy with respect to the measures.
fn check_measure_derivatives<T: EnergyTerm>(term: &T, t: &Tissue) {
    let m = CellMeasures::of(t);
    let h = 1e-4;
    for c in 0..t.n_cells() {
        let at = |da: f64, dp: f64| Measures {
            area: m.area[c] + da,
            perimeter: m.perimeter[c] + dp,
        };
        let d = term.derivatives(&t.params, c, at(0.0, 0.0));
        let k = term.curvature(&t.params, c, at(0.0, 0.0));
        let e = |da: f64, dp: f64| term.derivatives(&t.params, c, at(da, dp));
        let checks = [
            (d.d_area, diff(|x| e(x, 0.0).energy, h)),
            (d.d_perimeter, diff(|x| e(0.0, x).energy, h)),
            (k.aa, diff(|x| e(x, 0.0).d_area, h)),
            (k.ap, diff(|x| e(0.0, x).d_area, h)),
            (k.ap, diff(|x| e(x, 0.0).d_perimeter, h)),
            (k.pp, diff(|x| e(0.0, x).d_perimeter, h)),
        ];
        for (i, (a, b)) in checks.into_iter().enumerate() {
            assert!(
                (a - b).abs() < 1e-9 * (1.0 + b.abs()),
                "{} cell {c} derivative {i}: {a} vs {b}",
                term.name()
            );
        }
    }
}

/// Forces, Hessian, `Xi`, `d sigma/dr`, average stress (virial), per-cell
/// stress (its area-weighted mean) and the affine modulus of `term` alone,
/// against finite differences of its energy and forces.
fn check_tissue_derivatives<T: EnergyTerm>(term: &T, t: &Tissue) {
    let name = term.name();
    let n = 2 * t.n_vertices();
    let f = forces_of(term, t);
    let scale = f.iter().flatten().map(|x| x.abs()).fold(1e-3, f64::max);
    for dof in 0..n {
        let d = diff(|x| energy_of(term, &displaced(t, dof, x)), 1e-5);
        let err = (-d - f[dof / 2][dof % 2]).abs() / scale;
        assert!(err < 1e-7, "{name}: force {dof} error {err:e}");
    }
    let v = t.pbox.area();
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let sd = second_derivatives_of(term, t, mode);
        let h = 1e-6;
        for dof in 0..n {
            let (fp, fm) = (
                forces_of(term, &displaced(t, dof, h)),
                forces_of(term, &displaced(t, dof, -h)),
            );
            for row in 0..n {
                let d = -(fp[row / 2][row % 2] - fm[row / 2][row % 2]) / (2.0 * h);
                let a = sd.hessian.get(row, dof);
                assert!(
                    (a - d).abs() < 1e-7 * (1.0 + d.abs()),
                    "{name}: H[{row},{dof}] {a} vs {d}"
                );
                assert!((a - sd.hessian.get(dof, row)).abs() < 1e-12);
            }
        }
        let e = 1e-6;
        let (fp, fm) = (
            forces_of(term, &strained(t, mode, e)),
            forces_of(term, &strained(t, mode, -e)),
        );
        for row in 0..n {
            let d = (fp[row / 2][row % 2] - fm[row / 2][row % 2]) / (2.0 * e);
            assert!(
                (sd.xi[row] - d).abs() < 1e-7 * (1.0 + d.abs()),
                "{name} {mode:?}: Xi[{row}] {} vs {d}",
                sd.xi[row]
            );
        }
        let sigma = |u: &Tissue| mode.conjugate_stress(&average_stress_of(term, u));
        for dof in 0..n {
            let d = (sigma(&displaced(t, dof, h)) - sigma(&displaced(t, dof, -h))) / (2.0 * h);
            assert!(
                (sd.dsigma_dr[dof] - d).abs() < 1e-8,
                "{name} {mode:?}: dsigma/dr[{dof}] {} vs {d}",
                sd.dsigma_dr[dof]
            );
        }
        // the stress is the virial (1/(c V)) dE/de
        let virial =
            diff(|x| energy_of(term, &strained(t, mode, x)), 1e-5) / (mode.virial_factor() * v);
        assert!(
            (sd.stress - virial).abs() < 1e-9,
            "{name} {mode:?}: stress {} vs virial {virial}",
            sd.stress
        );
        // the affine modulus is d sigma/de along the affine path
        let da = diff(|x| sigma(&strained(t, mode, x)), 1e-4);
        assert!(
            (sd.affine_modulus - da).abs() < 1e-8 * (1.0 + da.abs()),
            "{name} {mode:?}: affine modulus {} vs {da}",
            sd.affine_modulus
        );
    }
    // per-cell stresses average (area-weighted) to the virial stress
    let m = CellMeasures::of(t);
    let cells = cell_stresses_of(term, t);
    let avg = average_stress_of(term, t);
    for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
        let mean: f64 = cells
            .iter()
            .zip(&m.area)
            .map(|(s, area)| s[a][b] * area)
            .sum::<f64>()
            / v;
        assert!(
            (mean - avg[a][b]).abs() < 1e-12 * (1.0 + avg[a][b].abs()),
            "{name}: mean cell stress [{a}][{b}] {mean} vs {}",
            avg[a][b]
        );
    }
}

#[test]
fn area_elasticity_derivatives_match_finite_differences() {
    let t = heterogeneous();
    check_measure_derivatives(&AreaElasticity, &t);
    check_tissue_derivatives(&AreaElasticity, &t);
}

#[test]
fn perimeter_elasticity_derivatives_match_finite_differences() {
    let t = heterogeneous();
    check_measure_derivatives(&PerimeterElasticity, &t);
    check_tissue_derivatives(&PerimeterElasticity, &t);
}

#[test]
fn line_tension_derivatives_match_finite_differences() {
    let t = heterogeneous();
    check_measure_derivatives(&LineTension, &t);
    check_tissue_derivatives(&LineTension, &t);
}

#[test]
fn full_model_derivatives_match_finite_differences() {
    let t = heterogeneous();
    check_measure_derivatives(&MODEL, &t);
    check_tissue_derivatives(&MODEL, &t);
}

/// The model is the sum of its terms, in every quantity.
#[test]
fn model_is_the_sum_of_its_terms() {
    let t = heterogeneous();
    let e: f64 = energy_of(&AreaElasticity, &t)
        + energy_of(&PerimeterElasticity, &t)
        + energy_of(&LineTension, &t);
    assert!((energy_of(&MODEL, &t) - e).abs() < 1e-12 * e.abs());
    let sd = second_derivatives(&t, StrainMode::Shear);
    let parts = [
        second_derivatives_of(&AreaElasticity, &t, StrainMode::Shear),
        second_derivatives_of(&PerimeterElasticity, &t, StrainMode::Shear),
        second_derivatives_of(&LineTension, &t, StrainMode::Shear),
    ];
    let sum: f64 = parts.iter().map(|p| p.affine_modulus).sum();
    assert!((sd.affine_modulus - sum).abs() < 1e-12);
    for (i, x) in sd.xi.iter().enumerate() {
        let s: f64 = parts.iter().map(|p| p.xi[i]).sum();
        assert!((x - s).abs() < 1e-12);
    }
}

/// Uniform line tension is the junction sum `Lambda sum_j l_j`, i.e.
/// `Lambda/2` times the total perimeter.
#[test]
fn uniform_line_tension_is_lambda_times_total_junction_length() {
    let mut t = hex(4, 3.6, 0.05, 3);
    let lambda = -0.37;
    t.params.line_tension.iter_mut().for_each(|l| *l = lambda);
    let total: f64 = t
        .topology
        .junctions()
        .into_iter()
        .map(|j| {
            let (ra, rb) = (t.positions[j.a as usize], t.positions[j.b as usize]);
            let o = t.pbox.image(j.shift);
            (rb[0] + o[0] - ra[0]).hypot(rb[1] + o[1] - ra[1])
        })
        .sum();
    let e = energy_of(&LineTension, &t);
    assert!(
        (e - lambda * total).abs() < 1e-12 * e.abs(),
        "{e} vs {}",
        lambda * total
    );
}

fn with_line_tension(t: &Tissue, lambda: f64) -> Tissue {
    let mut u = t.clone();
    u.params.line_tension.iter_mut().for_each(|l| *l = lambda);
    u
}

fn with_p0(t: &Tissue, p0: f64) -> Tissue {
    let mut u = t.clone();
    u.params.set_p0(p0);
    u
}

/// With uniform `Lambda` and `Gamma > 0`, `Gamma/2 (P - P0)^2 + Lambda/2 P`
/// is `Gamma/2 (P - P0 + Lambda/(2 Gamma))^2 + const`: the model with
/// `(p0, Lambda)` has the forces, Hessian, `Xi` and stress of the model with
/// `(p0 - Lambda/(2 Gamma sqrt(A0)), 0)`, on any tiling.
#[test]
fn uniform_line_tension_shifts_the_shape_index() {
    let dis = disordered(&DisorderedOptions {
        cells: 30,
        seed: 4,
        ..DisorderedOptions::default()
    })
    .unwrap();
    for t in [hex(4, 3.7, 0.05, 5), dis] {
        let (gamma, a0, p0) = (t.params.gamma[0], t.params.a0[0], 3.7);
        for lambda in [-0.3, 0.05, 0.4] {
            let a = with_line_tension(&with_p0(&t, p0), lambda);
            let b = with_p0(&t, p0 - lambda / (2.0 * gamma * a0.sqrt()));
            let (fa, fb) = (forces_of(&MODEL, &a), forces_of(&MODEL, &b));
            for (x, y) in fa.iter().flatten().zip(fb.iter().flatten()) {
                assert!((x - y).abs() < 1e-12, "force {x} vs {y}");
            }
            for mode in [StrainMode::Shear, StrainMode::Bulk] {
                let (sa, sb) = (second_derivatives(&a, mode), second_derivatives(&b, mode));
                assert!((sa.stress - sb.stress).abs() < 1e-12);
                assert!((sa.affine_modulus - sb.affine_modulus).abs() < 1e-12);
                for (x, y) in sa.hessian.values.iter().zip(&sb.hessian.values) {
                    assert!((x - y).abs() < 1e-12);
                }
                for (x, y) in sa.xi.iter().zip(&sb.xi) {
                    assert!((x - y).abs() < 1e-12);
                }
            }
        }
    }
}

fn regular(p0: f64, gamma: f64, a0: f64, lambda: f64) -> Tissue {
    hexagonal(&HexOptions {
        nx: 5,
        model: ModelParams {
            gamma,
            a0,
            ..ModelParams::default()
        }
        .with_p0(p0)
        .with_line_tension(lambda),
        ..HexOptions::default()
    })
    .unwrap()
}

/// `G_affine = 3 sqrt(3) Gamma (1 - p0/p_c) + 3 sqrt(3)/(2 p_c) Lambda/sqrt(A0)`.
fn g_affine(p0: f64, gamma: f64, a0: f64, lambda: f64) -> f64 {
    let pc = theory::p_c();
    3.0 * 3f64.sqrt() * gamma * (1.0 - p0 / pc)
        + 3.0 * 3f64.sqrt() / (2.0 * pc) * lambda / a0.sqrt()
}

/// `B = 2 K A0 + 12^(1/4) (Gamma p0 - Lambda/(2 sqrt(A0)))` (`K = 1`).
fn b_affine(p0: f64, gamma: f64, a0: f64, lambda: f64) -> f64 {
    2.0 * a0 + 12f64.powf(0.25) * (gamma * p0 - lambda / (2.0 * a0.sqrt()))
}

const CASES: [(f64, f64, f64, f64); 7] = [
    // (p0, Gamma, A0, Lambda)
    (3.6, 0.288_675_134_594_812_9, 1.0, 0.0),
    (3.6, 0.288_675_134_594_812_9, 1.0, 0.1),
    (3.6, 0.288_675_134_594_812_9, 1.0, -0.1),
    (3.9, 0.288_675_134_594_812_9, 1.0, 0.25),
    (3.5, 0.5, 2.0, -0.2),
    (3.5, 0.5, 2.0, 0.3),
    (3.6, 0.0, 1.0, 0.4),
];

#[test]
fn hexagonal_affine_moduli_with_line_tension_match_closed_forms() {
    for (p0, gamma, a0, lambda) in CASES {
        let t = regular(p0, gamma, a0, lambda);
        let g = second_derivatives(&t, StrainMode::Shear).affine_modulus;
        let b = second_derivatives(&t, StrainMode::Bulk).affine_modulus;
        let (gt, bt) = (
            g_affine(p0, gamma, a0, lambda),
            b_affine(p0, gamma, a0, lambda),
        );
        assert!(
            rel_err(g, gt, 1e-12) < 1e-9,
            "p0 {p0} Gamma {gamma} A0 {a0} Lambda {lambda}: G {g} vs {gt}"
        );
        assert!(
            rel_err(b, bt, 1e-12) < 1e-9,
            "p0 {p0} Gamma {gamma} A0 {a0} Lambda {lambda}: B {b} vs {bt}"
        );
    }
}

/// The critical shape index moves to `p_c + Lambda/(2 Gamma sqrt(A0))`:
/// there the affine and relaxed shear moduli vanish, and the tiling is
/// stable just below and unstable just above.
#[test]
fn hexagonal_critical_shape_index_shifts_with_line_tension() {
    let gamma = ModelParams::default().gamma;
    for lambda in [-0.2, 0.1, 0.3] {
        let pc = theory::p_c() + lambda / (2.0 * gamma);
        let t = regular(pc, gamma, 1.0, lambda);
        let sd = second_derivatives(&t, StrainMode::Shear);
        assert!(
            sd.affine_modulus.abs() < 1e-12,
            "G_affine {}",
            sd.affine_modulus
        );
        let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        assert!(sp.equilibrium_modulus().abs() < 1e-12);
        assert!(lowest_nontrivial_eigenvalue(&regular(pc - 0.01, gamma, 1.0, lambda)) > 1e-7);
        assert!(lowest_nontrivial_eigenvalue(&regular(pc + 0.01, gamma, 1.0, lambda)) < -1e-7);
    }
}

/// The whole complex shear modulus of the hexagonal solid with line
/// tension is the closed-form SLS at the effective shape index
/// `p0 - Lambda/(2 Gamma sqrt(A0))`.
#[test]
fn hexagonal_dynamic_modulus_with_line_tension_is_the_shifted_sls() {
    let gamma = ModelParams::default().gamma;
    for (p0, lambda) in [(3.6, 0.1), (3.7, -0.15), (3.8, 0.2)] {
        let t = regular(p0, gamma, 1.0, lambda);
        let hp = HexParams::paper_default(p0 - lambda / (2.0 * gamma)).unwrap();
        let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        let g0 = theory::hex_shear_relaxed_modulus(&hp);
        assert!(rel_err(sp.equilibrium_modulus(), g0, 1e-12) < 1e-9);
        assert!(rel_err(g0, 2.0 / 3.0 * g_affine(p0, gamma, 1.0, lambda), 1e-12) < 1e-12);
        for w in log_frequencies(1e-4, 1e3, 15).unwrap() {
            let g = sp.modulus(w);
            let (s, l) = theory::hex_dynamic_shear_modulus(&hp, 1.0, 1.0, w).unwrap();
            assert!(
                rel_err(g.re, s, 1e-12) < 1e-9,
                "p0 {p0} w {w}: G' {} vs {s}",
                g.re
            );
            assert!(
                rel_err(g.im, l, 1e-12) < 1e-9,
                "p0 {p0} w {w}: G'' {} vs {l}",
                g.im
            );
        }
    }
}

/// `theory --line-tension`: the report at the effective shape index equals
/// the closed forms above and the numerics of the tiling with line tension.
#[test]
fn theory_report_with_line_tension_matches_numerics() {
    let gamma = ModelParams::default().gamma;
    for (p0, lambda) in [(3.6, 0.1), (3.7, -0.15)] {
        let r = theory::theory_report_with_line_tension(p0, gamma, 1.0, 1.0, lambda, None).unwrap();
        assert_eq!((r.p0, r.line_tension), (p0, lambda));
        assert!((r.p0_effective - (p0 - lambda / (2.0 * gamma))).abs() < 1e-15);
        assert!((r.p0_critical - (theory::p_c() + lambda / (2.0 * gamma))).abs() < 1e-15);
        let t = regular(p0, gamma, 1.0, lambda);
        let g = second_derivatives(&t, StrainMode::Shear).affine_modulus;
        let b = second_derivatives(&t, StrainMode::Bulk).affine_modulus;
        assert!(rel_err(r.shear_modulus_affine, g, 1e-12) < 1e-9);
        assert!(rel_err(r.bulk_modulus, b, 1e-12) < 1e-9);
        let sp = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
        assert!(
            rel_err(
                r.shear_modulus_relaxed.unwrap(),
                sp.equilibrium_modulus(),
                1e-12
            ) < 1e-9
        );
    }
    let r = theory::theory_report(3.6, gamma, 1.0, 1.0, None).unwrap();
    assert_eq!(
        (r.line_tension, r.p0_effective, r.p0_critical),
        (0.0, 3.6, theory::p_c())
    );
    let err = theory::theory_report_with_line_tension(3.6, gamma, 1.0, 1.0, 10.0, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("effective shape index"), "{err}");
}

/// The oscillatory engine evaluates the same terms through the same
/// per-cell kernel: with per-cell line tensions (and all other parameters
/// per cell) its forces and stress equal the model's, at zero strain and
/// after an affine strain.
#[test]
fn engine_agrees_with_the_model_with_line_tension() {
    use vertexrheo::model::{average_stress, energy_and_forces};
    use vertexrheo::rheology::OscillatoryEngine;
    let t = heterogeneous();
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let mut eng = OscillatoryEngine::new(&t, mode).expect("substrate friction alone");
        for e in [0.0, 1e-3] {
            eng.step(e, 0.0);
            let u = strained(&t, mode, e);
            let s = mode.conjugate_stress(&average_stress(&u));
            assert!((eng.stress() - s).abs() < 1e-13, "{} vs {s}", eng.stress());
            let mut f = vec![[0.0; 2]; u.n_vertices()];
            energy_and_forces(&u, &mut Workspace::new(), &mut f);
            // the engine's forces are in the current frame (before the
            // F^{-1} of its update)
            for (a, b) in eng.forces().iter().flatten().zip(f.iter().flatten()) {
                assert!((a - b).abs() < 1e-13, "{a} vs {b}");
            }
        }
    }
}
