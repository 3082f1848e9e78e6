//! Independent checks of the closed forms.
//!
//! Everything here is computed from scratch: the energy of one periodic
//! hexagon from its six corners (shoelace area + perimeter), the regular
//! hexagon from its circumradius and angles, strains as explicit matrices,
//! and derivatives by 5-point central differences (truncation `O(h^4)`;
//! mixed derivatives by nesting), so that a formula error and a test error
//! are unlikely to coincide. Tolerances are `1e-6` relative or tighter.

use super::*;
use crate::geometry::Predeformation;

type P2 = [f64; 2];
type M2 = [[f64; 2]; 2];

const P0S: [f64; 4] = [3.4, 3.5, 3.6, 3.7];
const AS: [f64; 4] = [0.9, 0.95, 1.05, 1.1];
const REL: f64 = 1e-6;

/// Step for the 5-point stencils: truncation ~h^4 ~ 1e-12, round-off
/// ~eps E / h^2 ~ 1e-11 for the energies met here.
const H: f64 = 1e-3;

fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let err = (got - want).abs();
    assert!(
        err <= tol * want.abs(),
        "{what}: got {got:.15e}, want {want:.15e}, rel err {:.3e} > {tol:e}",
        err / want.abs()
    );
}

// ---------------------------------------------------------------- geometry

/// Energy of one cell from its six corners, in order (either orientation).
fn cell_energy(c: &[P2; 6], k: f64, a0: f64, gamma: f64, p0: f64) -> f64 {
    let area = shoelace(c).abs();
    let perimeter: f64 = (0..6)
        .map(|i| {
            let (p, q) = (c[i], c[(i + 1) % 6]);
            ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
        })
        .sum();
    let p_pref = p0 * a0.sqrt();
    0.5 * k * (area - a0).powi(2) + 0.5 * gamma * (perimeter - p_pref).powi(2)
}

fn shoelace(c: &[P2; 6]) -> f64 {
    0.5 * (0..6)
        .map(|i| {
            let (p, q) = (c[i], c[(i + 1) % 6]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum::<f64>()
}

fn energy(c: &[P2; 6], p: &HexParams) -> f64 {
    cell_energy(c, p.k, p.a0, p.gamma, p.p0)
}

/// Regular pointy-top hexagon of area `a0`, corners at 90 + 60 j degrees.
fn regular_corners(a0: f64) -> [P2; 6] {
    // area = (3 sqrt3 / 2) R^2
    let r = (a0 / (1.5 * 3f64.sqrt())).sqrt();
    std::array::from_fn(|j| {
        let t = (90.0 + 60.0 * j as f64).to_radians();
        [r * t.cos(), r * t.sin()]
    })
}

fn mul(a: &M2, b: &M2) -> M2 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j]))
}

fn apply(m: &M2, v: P2) -> P2 {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

fn map(m: &M2, c: &[P2; 6]) -> [P2; 6] {
    std::array::from_fn(|j| apply(m, c[j]))
}

fn shear(e: f64) -> M2 {
    [[1.0, e], [0.0, 1.0]]
}

fn dilation(e: f64) -> M2 {
    [[1.0 + e, 0.0], [0.0, 1.0 + e]]
}

fn pre_matrix(pre: &Predeformation) -> M2 {
    match *pre {
        Predeformation::Uniaxial(a) => [[a, 0.0], [0.0, 1.0]],
        Predeformation::Biaxial(a) => [[a, 0.0], [0.0, a]],
        Predeformation::PureShear(a) => [[a, 0.0], [0.0, 1.0 / a]],
    }
}

fn scale_matrix(s: f64) -> M2 {
    [[s, 0.0], [0.0, s]]
}

// ------------------------------------------------------------ derivatives

fn d1(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)
}

/// Mixed second derivative by nested 5-point first derivatives.
fn d11(f: impl Fn(f64, f64) -> f64, h: f64) -> f64 {
    d1(|x| d1(|y| f(x, y), h), h)
}

#[derive(Clone, Copy)]
enum Mode {
    Shear,
    Bulk,
}

impl Mode {
    fn gradient(self, e: f64) -> M2 {
        match self {
            Mode::Shear => shear(e),
            Mode::Bulk => dilation(e),
        }
    }
    /// `sigma = (1/(c V)) dE/d(incremental strain)`.
    fn factor(self) -> f64 {
        match self {
            Mode::Shear => 1.0,
            Mode::Bulk => 2.0,
        }
    }
}

/// Conjugate stress of the affinely deformed tiling whose cell is
/// `g(e) f X`: `(1/(c V(e))) d/d eps E(g(eps) g(e) f X)` at `eps = 0`.
fn conjugate_stress(mode: Mode, e: f64, f: &M2, p: &HexParams) -> f64 {
    let base = map(&mul(&mode.gradient(e), f), &regular_corners(p.a0));
    let v = shoelace(&base).abs();
    let de = d1(|eps| energy(&map(&mode.gradient(eps), &base), p), H);
    de / (mode.factor() * v)
}

/// Affine modulus `d sigma / de` at `e = 0` of the tiling pre-deformed by `f`.
fn fd_modulus(mode: Mode, f: &M2, p: &HexParams) -> f64 {
    d1(|e| conjugate_stress(mode, e, f, p), H)
}

fn paper(p0: f64) -> HexParams {
    HexParams::paper_default(p0).unwrap()
}

/// Parameter sets: the paper's, plus one with `K`, `A0`, `Gamma` far from 1
/// to catch unit errors.
fn param_sets() -> Vec<HexParams> {
    let mut v: Vec<HexParams> = P0S.iter().map(|&p0| paper(p0)).collect();
    v.extend(
        P0S.iter()
            .map(|&p0| HexParams::new(2.5, 1.7, 0.4, p0).unwrap()),
    );
    v
}

// ------------------------------------------------------------------ tests

#[test]
fn p_c_is_hexagon_shape_index_and_192_to_quarter() {
    assert_rel(p_c(), 192f64.powf(0.25), 1e-15, "p_c vs 192^(1/4)");
    for a0 in [1.0, 2.3] {
        let c = regular_corners(a0);
        let area = shoelace(&c).abs();
        let per: f64 = (0..6)
            .map(|i| {
                let (p, q) = (c[i], c[(i + 1) % 6]);
                ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
            })
            .sum();
        assert_rel(area, a0, 1e-14, "area");
        assert_rel(per / area.sqrt(), p_c(), 1e-14, "shape index");
        assert_rel(per / 6.0, hex_side(a0), 1e-14, "side");
    }
}

#[test]
fn affine_shear_modulus_matches_fd_and_paper() {
    let id = [[1.0, 0.0], [0.0, 1.0]];
    for p in param_sets() {
        let fd = fd_modulus(Mode::Shear, &id, &p);
        assert_rel(shear_modulus_affine(&p), fd, REL, "G_affine vs FD");
        // The paper's Eq. Gaffine as printed.
        let printed = 3.0 * 3f64.sqrt() * p.gamma * (1.0 - p.p0 / (8.0 * 3f64.sqrt()).sqrt());
        assert_rel(printed, fd, REL, "paper Eq. Gaffine vs FD");
    }
}

#[test]
fn affine_bulk_modulus_matches_fd_and_paper() {
    let id = [[1.0, 0.0], [0.0, 1.0]];
    for p in param_sets() {
        let fd = fd_modulus(Mode::Bulk, &id, &p);
        assert_rel(bulk_modulus_affine(&p), fd, REL, "B vs FD");
        let printed = 2.0 * p.k * p.a0 + 12f64.powf(0.25) * p.gamma * p.p0;
        assert_rel(printed, fd, REL, "paper Eq. bulk_solid vs FD");
    }
}

#[test]
fn rescaled_tiling_moduli_match_fd() {
    for p in param_sets() {
        let alpha = rescaling_factor_alpha(&p).unwrap();
        for s in [alpha, 0.93, 1.04] {
            let f = scale_matrix(s);
            assert_rel(
                shear_modulus_affine_scaled(&p, s),
                fd_modulus(Mode::Shear, &f, &p),
                REL,
                "scaled G_affine",
            );
            assert_rel(
                bulk_modulus_affine_scaled(&p, s),
                fd_modulus(Mode::Bulk, &f, &p),
                REL,
                "scaled B",
            );
        }
    }
}

fn kinds(a: f64) -> [Predeformation; 3] {
    [
        Predeformation::Uniaxial(a),
        Predeformation::Biaxial(a),
        Predeformation::PureShear(a),
    ]
}

#[test]
fn predeformed_affine_moduli_match_fd() {
    for p in param_sets() {
        for a in AS {
            for pre in kinds(a) {
                let f = pre_matrix(&pre);
                let g = shear_modulus_affine_predeformed(&p, &pre).unwrap();
                assert_rel(
                    g,
                    fd_modulus(Mode::Shear, &f, &p),
                    REL,
                    &format!("G {pre:?}"),
                );
                let b = bulk_modulus_affine_predeformed(&p, &pre).unwrap();
                assert_rel(
                    b,
                    fd_modulus(Mode::Bulk, &f, &p),
                    REL,
                    &format!("B {pre:?}"),
                );
            }
        }
    }
}

/// The paper's printed formulas for `G'_affine(a)` (main text and SI).
fn paper_g_affine(pre: &Predeformation, gamma: f64, p0: f64) -> f64 {
    let r3 = 3f64.sqrt();
    let pc = (8.0 * r3).sqrt();
    match *pre {
        Predeformation::Uniaxial(a) => {
            let q = 1.0 + 3.0 * a * a;
            2.0 * 2f64.sqrt() * gamma / (3f64.powf(1.75) * a)
                * (1.0 + 1.0 / q.powf(1.5))
                * (-3.0 * p0 + 192f64.powf(0.25) * (1.0 + q.sqrt()))
        }
        Predeformation::Biaxial(a) => 3.0 * r3 * gamma * (1.0 - p0 / (a * pc)),
        Predeformation::PureShear(a) => {
            let q = 1.0 + 3.0 * a.powi(4);
            2.0 * 2f64.sqrt()
                * (1.0 + q.sqrt() + 3.0 * a.powi(4) * q.sqrt())
                * (2.0 * 2f64.sqrt() * 3f64.powf(0.25) * (1.0 + q.sqrt()) - 3.0 * a * p0)
                * gamma
                / (3f64.powf(1.75) * a * q.powf(1.5))
        }
    }
}

/// The paper's printed phase boundaries `p_c(a)`.
fn paper_p_c(pre: &Predeformation) -> f64 {
    let pc = (8.0 * 3f64.sqrt()).sqrt();
    match *pre {
        Predeformation::Uniaxial(a) => pc * (1.0 + (1.0 + 3.0 * a * a).sqrt()) / 3.0,
        Predeformation::Biaxial(a) => a * pc,
        Predeformation::PureShear(a) => pc * (1.0 + (1.0 + 3.0 * a.powi(4)).sqrt()) / (3.0 * a),
    }
}

#[test]
fn paper_predeformed_formulas_vs_derivation() {
    for p0 in P0S {
        let p = paper(p0);
        for a in AS {
            for pre in kinds(a) {
                let f = pre_matrix(&pre);
                let fd = fd_modulus(Mode::Shear, &f, &p);
                let printed = paper_g_affine(&pre, p.gamma, p0);
                match pre {
                    Predeformation::Uniaxial(_) | Predeformation::Biaxial(_) => {
                        assert_rel(printed, fd, REL, &format!("paper {pre:?}"))
                    }
                    // Printed pure-shear formula = a * (derivation): wrong.
                    Predeformation::PureShear(a) => {
                        assert_rel(printed, a * fd, REL, "paper pure shear = a * FD");
                        assert!((printed - fd).abs() > 0.04 * fd.abs());
                    }
                }
                assert_rel(
                    p_c_predeformed(&pre).unwrap(),
                    paper_p_c(&pre),
                    1e-14,
                    "p_c(a) vs paper",
                );
            }
        }
    }
}

#[test]
fn p_c_predeformed_is_zero_of_affine_shear_modulus() {
    for a in AS {
        for pre in kinds(a) {
            let pc = p_c_predeformed(&pre).unwrap();
            let f = pre_matrix(&pre);
            let at = fd_modulus(Mode::Shear, &f, &paper(pc));
            let below = fd_modulus(Mode::Shear, &f, &paper(pc - 1e-2));
            let above = fd_modulus(Mode::Shear, &f, &paper(pc + 1e-2));
            assert!(below > 0.0 && above < 0.0, "{pre:?}: sign change");
            // Linear in p0: |G(p_c)| far below the slope times the step.
            assert!(at.abs() < 1e-8 * below, "{pre:?}: G(p_c) = {at:e}");
            assert!(
                shear_modulus_affine_predeformed(&paper(pc), &pre)
                    .unwrap()
                    .abs()
                    < 1e-14
            );
        }
    }
}

#[test]
fn alpha_makes_mean_normal_stress_vanish() {
    let mut sets = param_sets();
    // Small Gamma: G p_c^2 < 2, where the cubic is not monotonic.
    sets.extend(
        P0S.iter()
            .map(|&p0| HexParams::new(1.0, 1.0, 0.05, p0).unwrap()),
    );
    for p in sets {
        let alpha = rescaling_factor_alpha(&p).unwrap();
        assert!(alpha > 0.0 && alpha < 1.0, "alpha = {alpha} in the solid");
        let sigma = conjugate_stress(Mode::Bulk, 0.0, &scale_matrix(alpha), &p);
        // Compare with the size of either stress contribution.
        let pressure_scale = p.k * p.a0 * (1.0 - alpha * alpha);
        assert!(
            sigma.abs() < 1e-9 * pressure_scale,
            "sigma = {sigma:e} vs {pressure_scale:e}"
        );
        // The root of the printed e_C'(alpha) (reduced units).
        let g = p.gamma_reduced();
        let pc = 192f64.powf(0.25);
        let de = 2.0 * alpha * (alpha * alpha - 1.0) + g * pc * (alpha * pc - p.p0);
        assert!(de.abs() < 1e-13);
        let dde = 6.0 * alpha * alpha - 2.0 + g * pc * pc;
        assert!(dde > 0.0, "minimum of e_C");
    }
    assert_rel(
        rescaling_factor_alpha(&paper(p_c())).unwrap(),
        1.0,
        1e-14,
        "alpha(p_c)",
    );
    assert!(rescaling_factor_alpha(&paper(3.9)).unwrap() > 1.0);
}

#[test]
fn non_physical_input_is_rejected() {
    assert!(matches!(
        HexParams::paper_default(0.0),
        Err(TheoryError::NonPositive { name: "p0", .. })
    ));
    assert!(HexParams::paper_default(-3.0).is_err());
    assert!(matches!(
        HexParams::paper_default(f64::NAN),
        Err(TheoryError::NonFinite { name: "p0", .. })
    ));
    assert!(HexParams::new(1.0, 1.0, 0.0, 3.5).is_err());
    assert!(HexParams::new(1.0, f64::INFINITY, 0.3, 3.5).is_err());
    assert!(HexParams::new(-1.0, 1.0, 0.3, 3.5).is_err());
    let edited = HexParams {
        gamma: -0.2,
        ..paper(3.5)
    };
    assert!(rescaling_factor_alpha(&edited).is_err());
    assert!(e2_quasistatic_murisic(&edited).is_err());
    for pre in kinds(0.0)
        .into_iter()
        .chain(kinds(-1.0))
        .chain(kinds(f64::NAN))
    {
        assert!(shear_modulus_affine_predeformed(&paper(3.5), &pre).is_err());
        assert!(p_c_predeformed(&pre).is_err());
        assert!(theory_report(3.5, 0.3, 1.0, 1.0, Some(pre)).is_err());
    }
    assert!(hex_sls_parameters(&paper(3.5), 0.0).is_err());
    assert!(hex_dynamic_shear_modulus(&paper(3.5), 1.0, 1.0, f64::NAN).is_err());
    assert!(theory_report(0.0, 0.3, 1.0, 1.0, None).is_err());
    assert!(theory_report(3.5, 0.0, 1.0, 1.0, None).is_err());
    assert!(theory_report(3.5, 0.3, f64::NAN, 1.0, None).is_err());
}

// --------------------------------------------------------------- unit cell

/// Periodic unit cell of the pointy-top honeycomb: lattice vectors and the
/// two basis vertices of the regular tiling of area `a0`, all mapped by `m`.
struct UnitCell {
    a1: P2,
    a2: P2,
    ra: P2,
    rb: P2,
}

impl UnitCell {
    fn new(a0: f64, m: &M2) -> Self {
        let c = regular_corners(a0);
        // c[0] is the top vertex (sublattice A), c[5] the upper-right one
        // (sublattice B). Lattice: a1 = horizontal cell spacing,
        // a2 = to the centre of the upper-right neighbour.
        let s = c[0][1];
        let w = 2.0 * c[5][0];
        UnitCell {
            a1: apply(m, [w, 0.0]),
            a2: apply(m, [0.5 * w, 1.5 * s]),
            ra: apply(m, c[0]),
            rb: apply(m, c[5]),
        }
    }

    /// The hexagon's corners with vertex displacements `x = (wA, wB)`.
    fn corners(&self, x: &[f64; 4]) -> [P2; 6] {
        let ra = [self.ra[0] + x[0], self.ra[1] + x[1]];
        let rb = [self.rb[0] + x[2], self.rb[1] + x[3]];
        let (a1, a2) = (self.a1, self.a2);
        [
            ra,
            rb,
            [ra[0] + a1[0] - a2[0], ra[1] + a1[1] - a2[1]],
            [rb[0] - a2[0], rb[1] - a2[1]],
            [ra[0] - a2[0], ra[1] - a2[1]],
            [rb[0] - a1[0], rb[1] - a1[1]],
        ]
    }
}

/// Energy per unit cell with strain `g(e)` applied affinely on top of the
/// base map `f`, plus non-affine vertex displacements `x`.
fn unit_cell_energy(p: &HexParams, f: &M2, mode: Mode, e: f64, x: &[f64; 4]) -> f64 {
    let cell = UnitCell::new(p.a0, &mul(&mode.gradient(e), f));
    energy(&cell.corners(x), p)
}

fn with(i: usize, t: f64, j: usize, u: f64) -> [f64; 4] {
    let mut x = [0.0; 4];
    x[i] += t;
    x[j] += u;
    x
}

struct Linearized {
    hessian: [[f64; 4]; 4],
    coupling: [f64; 4],
    e_ee: f64,
    volume: f64,
}

fn linearize(p: &HexParams, f: &M2, mode: Mode) -> Linearized {
    let hessian = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            d11(
                |t, u| unit_cell_energy(p, f, mode, 0.0, &with(i, t, j, u)),
                H,
            )
        })
    });
    let coupling = std::array::from_fn(|i| {
        d11(
            |t, e| unit_cell_energy(p, f, mode, e, &with(i, t, i, 0.0)),
            H,
        )
    });
    let e_ee = d11(|e1, e2| unit_cell_energy(p, f, mode, e1 + e2, &[0.0; 4]), H);
    let volume = shoelace(&UnitCell::new(p.a0, f).corners(&[0.0; 4])).abs();
    Linearized {
        hessian,
        coupling,
        e_ee,
        volume,
    }
}

/// Cyclic Jacobi eigen-decomposition of a symmetric 4x4 matrix:
/// (eigenvalues, eigenvectors as columns).
fn jacobi(mut a: [[f64; 4]; 4]) -> ([f64; 4], [[f64; 4]; 4]) {
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _ in 0..100 {
        let off: f64 = (0..4)
            .flat_map(|i| (0..4).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..4 {
            for q in p + 1..4 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (row_p, row_q) = (a[p], a[q]);
                for (k, (&apk, &aqk)) in row_p.iter().zip(row_q.iter()).enumerate() {
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    (std::array::from_fn(|i| a[i][i]), v)
}

#[test]
fn unit_cell_hessian_gives_relaxed_modulus_rate_and_sls() {
    let friction = 1.7;
    let mut sets = param_sets();
    sets.extend(
        P0S.iter()
            .map(|&p0| HexParams::new(5.0, 1.0, 0.2887, p0).unwrap()),
    );
    for p in sets {
        let alpha = rescaling_factor_alpha(&p).unwrap();
        for scale in [1.0, alpha] {
            let lin = linearize(&p, &scale_matrix(scale), Mode::Shear);
            let h = &lin.hessian;
            let g_aff = lin.e_ee / lin.volume;
            assert_rel(shear_modulus_affine_scaled(&p, scale), g_aff, REL, "E_ee/V");

            // Relaxed modulus: pin vertex A (removes the translations) and
            // minimise over vertex B.
            let hb = [[h[2][2], h[2][3]], [h[3][2], h[3][3]]];
            let xb = [lin.coupling[2], lin.coupling[3]];
            let det = hb[0][0] * hb[1][1] - hb[0][1] * hb[1][0];
            let sol = [
                (hb[1][1] * xb[0] - hb[0][1] * xb[1]) / det,
                (hb[0][0] * xb[1] - hb[1][0] * xb[0]) / det,
            ];
            let relaxed = (lin.e_ee - (xb[0] * sol[0] + xb[1] * sol[1])) / lin.volume;
            assert_rel(
                hex_shear_relaxed_modulus_scaled(&p, scale),
                relaxed,
                REL,
                "G'(0)",
            );

            // Spectrum: two translation zero modes and the internal mode(s).
            let (vals, vecs) = jacobi(*h);
            let lambda = hex_shear_relaxation_stiffness_scaled(&p, scale);
            let mut internal = Vec::new();
            for (m, &val) in vals.iter().enumerate() {
                if val.abs() < 1e-6 * lambda {
                    continue;
                }
                assert_rel(val, lambda, REL, "internal eigenvalue");
                let v: [f64; 4] = std::array::from_fn(|i| vecs[i][m]);
                let xi: f64 = (0..4).map(|i| lin.coupling[i] * v[i]).sum();
                internal.push((val, xi));
            }
            assert_eq!(internal.len(), 2, "two internal modes");

            // G*(w) from the modes vs the SLS closed form.
            let sls = hex_sls_parameters_scaled(&p, scale, friction).unwrap();
            assert_rel(sls.eta1, friction / (12.0 * 3f64.sqrt()), 1e-12, "eta1");
            assert_rel(sls.tau * lambda, friction, 1e-12, "tau lambda");
            for omega in [0.0, 0.1 / sls.tau, 1.0 / sls.tau, 30.0 / sls.tau] {
                let (mut re, mut im) = (g_aff, 0.0);
                for &(val, xi) in &internal {
                    // -(xi^2 / V) / (val + i w friction)
                    let d = val * val + (omega * friction).powi(2);
                    re -= xi * xi / lin.volume * val / d;
                    im += xi * xi / lin.volume * omega * friction / d;
                }
                let (gp, gpp) = sls.dynamic_modulus(omega);
                assert_rel(gp, re, REL, "G'");
                if omega > 0.0 {
                    assert_rel(gpp, im, REL, "G''");
                }
            }
            if scale == 1.0 {
                assert_rel(
                    hex_shear_relaxation_rate(&p, friction).unwrap(),
                    lambda / friction,
                    1e-15,
                    "rate",
                );
            }
        }
    }
}

#[test]
fn bulk_strain_does_not_couple_to_internal_mode() {
    for p in param_sets() {
        let alpha = rescaling_factor_alpha(&p).unwrap();
        for scale in [1.0, alpha] {
            let lin = linearize(&p, &scale_matrix(scale), Mode::Bulk);
            // Natural unit of a strain-vertex coupling: Gamma sqrt(A0) (the
            // shear coupling is (3/2) Gamma (P - P0)).
            let unit = p.gamma * p.a0.sqrt();
            for xi in lin.coupling {
                assert!(xi.abs() < 1e-9 * unit, "bulk coupling {xi:e}");
            }
            // Hence the relaxed bulk modulus is the affine one (B'' = 0):
            // the non-affine correction xi^T H^+ xi / (2V), bounded with the
            // smallest internal eigenvalue, is negligible.
            let lambda = hex_shear_relaxation_stiffness_scaled(&p, scale);
            let xi2: f64 = lin.coupling.iter().map(|x| x * x).sum();
            let correction = xi2 / (lambda * 2.0 * lin.volume);
            assert!(correction < 1e-12 * bulk_modulus_affine_scaled(&p, scale));
        }
    }
}

#[test]
fn murisic_e2_is_relaxed_modulus_of_stress_free_tiling_only() {
    for p in param_sets() {
        let alpha = rescaling_factor_alpha(&p).unwrap();
        let e2 = e2_quasistatic_murisic(&p).unwrap();
        assert_rel(e2, hex_shear_relaxed_modulus_scaled(&p, alpha), 1e-12, "E2");
        // ... and not of the A = A0 tiling the paper simulates.
        let relaxed = hex_shear_relaxed_modulus(&p);
        // The ratio is about 1 + 2 sqrt3 Gamma/(K A0) (2 for the paper's
        // Gamma, 1.33 for the second parameter set).
        assert!(relaxed > 1.25 * e2, "G'(0) = {relaxed} vs E2 = {e2}");
        assert_rel(relaxed, 2.0 / 3.0 * shear_modulus_affine(&p), 1e-14, "2/3");
    }
    // Near p_c the ratio tends to 1 + 2 sqrt3 Gamma/(K A0).
    let p = HexParams::new(1.0, 1.0, 0.4, p_c() * (1.0 - 1e-7)).unwrap();
    let ratio = hex_shear_relaxed_modulus(&p) / e2_quasistatic_murisic(&p).unwrap();
    assert_rel(ratio, 1.0 + 2.0 * 3f64.sqrt() * 0.4, 1e-5, "ratio near p_c");
}

#[test]
fn predeformed_vertex_force_matches_fd() {
    for p in param_sets() {
        for a in AS {
            for pre in kinds(a) {
                let f = pre_matrix(&pre);
                let grad: [f64; 4] = std::array::from_fn(|i| {
                    d1(
                        |t| unit_cell_energy(&p, &f, Mode::Shear, 0.0, &with(i, t, i, 0.0)),
                        H,
                    )
                });
                let force = predeformed_vertex_force(&p, &pre).unwrap();
                let scale = p.gamma * p.a0.sqrt();
                assert!(grad[0].abs() < 1e-10 * scale && grad[2].abs() < 1e-10 * scale);
                assert!((grad[1] + grad[3]).abs() < 1e-10 * scale);
                match pre {
                    Predeformation::Biaxial(_) => {
                        assert!(force.abs() < 1e-14 * scale);
                        assert!(grad[1].abs() < 1e-10 * scale);
                    }
                    _ => assert_rel(force, -grad[1], REL, &format!("force {pre:?}")),
                }
            }
        }
    }
}

#[test]
fn report_is_consistent_and_serializes() {
    let g = default_gamma();
    let r = theory_report(3.6, g, 1.0, 1.0, None).unwrap();
    let p = paper(3.6);
    assert_eq!(r.p_c, p_c());
    assert_eq!(r.shear_modulus_affine, shear_modulus_affine(&p));
    assert_eq!(r.bulk_modulus, bulk_modulus_affine(&p));
    assert_eq!(r.shear_modulus_relaxed, Some(hex_shear_relaxed_modulus(&p)));
    assert_eq!(
        r.relaxation_rate,
        Some(hex_shear_relaxation_rate(&p, 1.0).unwrap())
    );
    assert_rel(
        r.e2_quasistatic,
        r.shear_modulus_relaxed_stress_free,
        1e-12,
        "E2",
    );
    let sls = r.sls.unwrap();
    assert_rel(sls.e1 + sls.e2, r.shear_modulus_affine, 1e-14, "E1+E2");
    let json = serde_json::to_string(&r).unwrap();
    assert!(json.contains("\"shear_modulus_relaxed\""));

    let pre = Predeformation::Uniaxial(0.95);
    let r = theory_report(3.5, g, 1.0, 1.0, Some(pre)).unwrap();
    assert_eq!(r.p_c, p_c_predeformed(&pre).unwrap());
    assert_eq!(
        r.shear_modulus_affine,
        shear_modulus_affine_predeformed(&paper(3.5), &pre).unwrap()
    );
    assert_eq!(r.alpha, rescaling_factor_alpha(&paper(3.5)).unwrap());
    assert!(r.shear_modulus_relaxed.is_none() && r.vertex_force.unwrap() != 0.0);
    assert!(serde_json::to_string(&r).unwrap().contains("uniaxial"));

    let pre = Predeformation::Biaxial(1.05);
    let r = theory_report(3.5, g, 1.0, 1.0, Some(pre)).unwrap();
    assert_rel(
        r.shear_modulus_relaxed.unwrap(),
        2.0 / 3.0 * r.shear_modulus_affine,
        1e-14,
        "biaxial relaxed",
    );
}
