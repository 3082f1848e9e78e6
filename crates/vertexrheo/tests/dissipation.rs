//! Internal dissipation (junction, perimeter and area viscosity, cell
//! friction): the rate rows against finite differences of the geometry, the
//! linear response of the dense and sparse paths against each other, the
//! time-domain protocol against the exact discrete response, the
//! relaxation spectrum's exact reconstruction, and the closed forms of the
//! high-frequency viscosity of the regular hexagonal tiling.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::cell::CellCorners;
use vertexrheo::model::dissipation::{tissue_rows, RateRows};
use vertexrheo::model::{Dissipation, RateReading};
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

const MODES: [StrainMode; 2] = [StrainMode::Shear, StrainMode::Bulk];

fn with(t: &Tissue, d: Dissipation) -> Tissue {
    t.clone().with_dissipation(d).unwrap()
}

fn only(term: &str, g: f64) -> Dissipation {
    let mut d = Dissipation::default();
    match term {
        "junction" => d.junction_viscosity = g,
        "perimeter" => d.perimeter_viscosity = g,
        "area" => d.area_viscosity = g,
        "cell" => d.cell_friction = g,
        _ => unreachable!(),
    }
    d
}

/// Every term alone, then all four together with a friction other than 1.
fn cases() -> Vec<(&'static str, Dissipation)> {
    let mut v: Vec<_> = [
        ("junction", 0.7),
        ("perimeter", 0.4),
        ("area", 0.9),
        ("cell", 1.3),
    ]
    .iter()
    .map(|&(n, g)| (n, only(n, g)))
    .collect();
    v.push((
        "all",
        Dissipation {
            friction: 0.6,
            junction_viscosity: 0.5,
            perimeter_viscosity: 0.3,
            area_viscosity: 0.2,
            cell_friction: 0.8,
            rates: RateReading::Total,
        },
    ));
    v
}

fn small_disordered() -> Tissue {
    relaxed_disordered(24, 3.5, 3)
}

// ---------------------------------------------------------------------------
// Rate rows against finite differences

/// `2 R_int = sum_r g_r (dq_r/dt)^2` from the rows.
fn twice_rayleigh_rows(rows: &RateRows, v: &[f64], rate: f64) -> f64 {
    rows.rows()
        .map(|(g, a, entries)| {
            let q: f64 = entries.map(|(i, c)| c * v[i]).sum::<f64>() + a * rate;
            g * q * q
        })
        .sum()
}

/// The measured quantities of every internal term, computed directly from
/// the geometry: junction lengths (once each), cell areas and perimeters,
/// and the vector between the centres of the two cells of every junction.
struct Measured {
    lengths: Vec<f64>,
    areas: Vec<f64>,
    perimeters: Vec<f64>,
    centre_gaps: Vec<[f64; 2]>,
}

fn measure(t: &Tissue) -> Measured {
    let juncs = t.topology.junctions();
    let lengths = juncs
        .iter()
        .map(|j| {
            let a = t.positions[j.a as usize];
            let b = t.positions[j.b as usize];
            let o = t.pbox.image(j.shift);
            ((b[0] + o[0] - a[0]).powi(2) + (b[1] + o[1] - a[1]).powi(2)).sqrt()
        })
        .collect();
    let mut areas = Vec::new();
    let mut perimeters = Vec::new();
    for c in 0..t.n_cells() {
        let cc = CellCorners::gather(t, c);
        areas.push(cc.area());
        perimeters.push(cc.perimeter());
    }
    // centre of each cell as the mean of its unwrapped corner positions
    let centre = |c: usize| {
        let cs = t.topology.cell(c);
        let s = cs.iter().fold([0.0; 2], |s, &k| {
            let p = t.corner_position(k);
            [s[0] + p[0], s[1] + p[1]]
        });
        [s[0] / cs.len() as f64, s[1] / cs.len() as f64]
    };
    // the junction's first vertex as a corner of each of its cells fixes the
    // relative image of the two cells
    let corner_of = |c: usize, v: u32, next: u32| {
        let cs = t.topology.cell(c);
        let m = cs.len();
        (0..m)
            .find(|&k| {
                cs[k].vertex == v
                    && (cs[(k + 1) % m].vertex == next || cs[(k + m - 1) % m].vertex == next)
            })
            .map(|k| t.corner_position(cs[k]))
            .unwrap()
    };
    let centre_gaps = juncs
        .iter()
        .map(|j| {
            let [c0, c1] = j.cells.map(|c| c as usize);
            let (m0, m1) = (centre(c0), centre(c1));
            let (p0, p1) = (corner_of(c0, j.a, j.b), corner_of(c1, j.a, j.b));
            [
                (m1[0] - p1[0]) - (m0[0] - p0[0]),
                (m1[1] - p1[1]) - (m0[1] - p0[1]),
            ]
        })
        .collect();
    Measured {
        lengths,
        areas,
        perimeters,
        centre_gaps,
    }
}

/// `2 R_int` by central differences of the measured quantities along the
/// motion `r -> F(h rate) (r + h v)`.
fn twice_rayleigh_fd(t: &Tissue, d: &Dissipation, mode: StrainMode, v: &[f64], rate: f64) -> f64 {
    let h = 1e-6;
    let moved = |s: f64| {
        let mut u = t.clone();
        for (i, p) in u.positions.iter_mut().enumerate() {
            p[0] += s * v[2 * i];
            p[1] += s * v[2 * i + 1];
        }
        u.deform(&mode.gradient(s * rate)).unwrap();
        measure(&u)
    };
    let (p, m) = (moved(h), moved(-h));
    let diff = |a: f64, b: f64| (a - b) / (2.0 * h);
    let sq = |xs: &[f64], ys: &[f64]| -> f64 {
        xs.iter().zip(ys).map(|(a, b)| diff(*a, *b).powi(2)).sum()
    };
    let gaps: f64 = p
        .centre_gaps
        .iter()
        .zip(&m.centre_gaps)
        .map(|(a, b)| diff(a[0], b[0]).powi(2) + diff(a[1], b[1]).powi(2))
        .sum();
    d.junction_viscosity * sq(&p.lengths, &m.lengths)
        + d.perimeter_viscosity * sq(&p.perimeters, &m.perimeters)
        + d.area_viscosity * sq(&p.areas, &m.areas)
        + d.cell_friction * gaps
}

#[test]
fn rate_rows_match_finite_differences_of_the_geometry() {
    let t = small_disordered();
    let n = 2 * t.n_vertices();
    let v: Vec<f64> = (0..n)
        .map(|i| ((i as f64 + 1.0) * 0.618_033_988_7).fract() - 0.5)
        .collect();
    let zero = vec![0.0; n];
    for (name, d) in cases() {
        let t = with(&t, d);
        for mode in MODES {
            let mut rows = RateRows::default();
            tissue_rows(&t, mode, &mut rows);
            // the non-affine gradients, the affine derivatives, both
            for (vel, rate, what) in [(&v, 0.0, "J"), (&zero, 0.8, "a"), (&v, -0.5, "J + a")] {
                let exact = twice_rayleigh_rows(&rows, vel, rate);
                let fd = twice_rayleigh_fd(&t, &d, mode, vel, rate);
                assert!(
                    rel_err(exact, fd, 1e-9) < 1e-7,
                    "{name} {mode:?} {what}: rows {exact} vs finite differences {fd}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Linear response

fn omegas() -> Vec<f64> {
    log_frequencies(1e-3, 1e3, 13).unwrap()
}

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

fn sweep(t: &Tissue, mode: StrainMode, method: LinearMethod, dt: Option<f64>) -> Vec<C64> {
    let opts = LinearOptions {
        method,
        dt,
        ..LinearOptions::default()
    };
    sweep_linear(t, mode, &omegas(), &opts)
        .unwrap()
        .points
        .iter()
        .map(|p| C64::new(p.storage, p.loss))
        .collect()
}

#[test]
fn dense_and_sparse_paths_agree_with_internal_dissipation() {
    let bases = [hex(3, 3.6, 0.0, 0), small_disordered()];
    for base in &bases {
        for (name, d) in cases() {
            for rates in [RateReading::Total, RateReading::Nonaffine] {
                let t = with(base, Dissipation { rates, ..d });
                for mode in MODES {
                    for dt in [None, Some(0.01)] {
                        let a = sweep(&t, mode, LinearMethod::Dense, dt);
                        let b = sweep(&t, mode, LinearMethod::Sparse, dt);
                        for (x, y) in a.iter().zip(&b) {
                            assert!(
                                rel(*x, *y) < 1e-9,
                                "{name} {rates:?} {mode:?} dt {dt:?}: dense {x} sparse {y}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn the_krylov_path_is_refused_with_internal_dissipation() {
    let t = with(&hex(3, 3.6, 0.0, 0), only("junction", 1.0));
    let opts = LinearOptions {
        method: LinearMethod::Krylov,
        ..LinearOptions::default()
    };
    assert_bad_parameter(sweep_linear(&t, StrainMode::Shear, &[1.0], &opts), "Krylov");
}

#[test]
fn zero_friction_is_refused_with_the_reason() {
    let t = hex(3, 3.6, 0.0, 0);
    let d = Dissipation {
        friction: 0.0,
        junction_viscosity: 1.0,
        ..Dissipation::default()
    };
    let e = t.with_dissipation(d).unwrap_err().to_string();
    assert!(
        e.contains("friction 0") && e.contains("dissipates nothing"),
        "{e}"
    );
}

#[test]
fn the_relaxation_spectrum_rebuilds_the_modulus_exactly() {
    for base in [
        hex(3, 3.6, 0.0, 0),
        small_disordered(),
        fluid(3, 3.9, 0.05, 1),
    ] {
        for (name, d) in cases() {
            for rates in [RateReading::Total, RateReading::Nonaffine] {
                let t = with(&base, Dissipation { rates, ..d });
                for mode in MODES {
                    let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
                    for w in omegas() {
                        let (a, b) = (s.modulus_from_relaxation(w), s.modulus(w));
                        assert!(
                            rel(a, b) < 1e-9,
                            "{name} {rates:?} {mode:?} w {w}: {a} vs {b}"
                        );
                    }
                    // eta_inf = lim G''/omega, G'' >= 0
                    let w = 1e7;
                    let g = s.modulus(w);
                    let eta = s.high_frequency_viscosity();
                    assert!(eta >= -1e-12, "{name} {mode:?}: eta_inf {eta}");
                    assert!(
                        (g.im / w - eta).abs() <= 1e-5 * eta.abs().max(1e-6),
                        "{name} {rates:?} {mode:?}: G''/w {} vs eta_inf {eta}",
                        g.im / w
                    );
                    // passive: the total rates make the response variational
                    if rates == RateReading::Total {
                        for w in omegas() {
                            assert!(s.modulus(w).im >= -1e-12, "{name} {mode:?} G'' < 0 at {w}");
                        }
                    }
                }
            }
        }
    }
}

/// The high-frequency viscosity of the regular hexagonal tiling, derived in
/// `docs/paper-notes.md` ("Internal dissipation"): junction viscosity
/// `gJ gamma / (4 sqrt 3 (gamma + 3 gJ))` in shear (the optical sublattice
/// mode relaxes part of the affine dissipation) and `gJ / sqrt 3` in bulk;
/// perimeter viscosity 0 and `4 sqrt 3 gP`; area viscosity 0 and `2 gA A`;
/// cell friction `sqrt 3 zeta` in both.
#[test]
fn hexagonal_high_frequency_viscosity_matches_closed_forms() {
    let base = hex(4, 3.6, 0.0, 0);
    let area = CellCorners::gather(&base, 0).area();
    let s3 = 3f64.sqrt();
    for gamma in [1.0, 0.4] {
        let cases: [(&str, f64, f64, f64); 4] = [
            (
                "junction",
                0.7,
                0.7 * gamma / (4.0 * s3 * (gamma + 2.1)),
                0.7 / s3,
            ),
            ("perimeter", 0.4, 0.0, 4.0 * s3 * 0.4),
            ("area", 0.9, 0.0, 2.0 * 0.9 * area),
            ("cell", 1.3, s3 * 1.3, s3 * 1.3),
        ];
        for (name, g, shear, bulk) in cases {
            let t = with(
                &base,
                Dissipation {
                    friction: gamma,
                    ..only(name, g)
                },
            );
            for (mode, want) in [(StrainMode::Shear, shear), (StrainMode::Bulk, bulk)] {
                let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
                let eta = s.high_frequency_viscosity();
                assert!(
                    (eta - want).abs() < 1e-10 * want.max(1.0),
                    "{name} gamma {gamma} {mode:?}: eta_inf {eta} vs closed form {want}"
                );
            }
        }
    }
}

#[test]
fn nonaffine_rates_have_no_high_frequency_viscosity() {
    let t = with(
        &small_disordered(),
        Dissipation {
            rates: RateReading::Nonaffine,
            ..cases()[4].1
        },
    );
    for mode in MODES {
        let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
        assert_eq!(s.high_frequency_viscosity(), 0.0);
        assert!(s.modulus(1e6).im / 1e6 < 1e-8);
    }
}

// ---------------------------------------------------------------------------
// Time domain

/// The time-domain protocol equals the exact discrete response to 1e-6 and
/// the continuous one within 1% (`omega dt = 0.01`, at most 0.02), for
/// every term alone and combined.
fn check_time(t: &Tissue, what: &str, freqs: &[f64]) {
    for mode in MODES {
        let s = Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap();
        for &w in freqs {
            let p = TimeDomainParams {
                rel_tol: 1e-8,
                dt: Some((0.01 / w).min(0.02)),
                ..TimeDomainParams::default()
            };
            let r = oscillate(t, mode, w, &p).unwrap();
            assert!(r.converged, "{what} {mode:?} w {w}: not converged");
            let g = r.modulus();
            let g_dt = s.modulus_discrete(w, r.schedule.dt, SampleOrder::After);
            let g_c = s.modulus(w);
            assert!(
                rel(g, g_dt) < 1e-6,
                "{what} {mode:?} w {w}: {g} vs G*_dt {g_dt}"
            );
            assert!(rel(g, g_c) < 1e-2, "{what} {mode:?} w {w}: {g} vs G* {g_c}");
        }
    }
}

#[test]
fn time_domain_matches_the_exact_response_on_the_hexagonal_solid() {
    let base = hex(2, 3.0, 0.0, 0);
    for (name, d) in cases() {
        check_time(&with(&base, d), name, &[1.0]);
    }
}

#[test]
fn time_domain_matches_the_exact_response_on_a_disordered_tiling() {
    let base = small_disordered();
    for (name, d) in cases() {
        check_time(&with(&base, d), name, &[0.5]);
    }
    let nonaffine = Dissipation {
        rates: RateReading::Nonaffine,
        ..cases()[4].1
    };
    check_time(&with(&base, nonaffine), "all, non-affine", &[0.5]);
}

#[test]
fn time_domain_sampling_before_matches_its_discrete_response() {
    let t = with(&hex(2, 3.0, 0.0, 0), cases()[4].1);
    let mode = StrainMode::Shear;
    let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
    let p = TimeDomainParams {
        rel_tol: 1e-8,
        dt: Some(0.01),
        sample: SampleOrder::Before,
        ..TimeDomainParams::default()
    };
    let r = oscillate(&t, mode, 1.0, &p).unwrap();
    let g_dt = s.modulus_discrete(1.0, r.schedule.dt, SampleOrder::Before);
    assert!(rel(r.modulus(), g_dt) < 1e-6, "{} vs {g_dt}", r.modulus());
    // the dissipative part is reported separately and is part of the total
    assert!(r.dissipative_loss > 0.0 && r.dissipative_loss < r.loss);
}

#[test]
fn substrate_friction_other_than_one_scales_time() {
    // gamma only rescales time: G*(omega; gamma) = G*(gamma omega; 1)
    let base = hex(3, 3.6, 0.0, 0);
    let t = with(&base, Dissipation::substrate(2.5));
    for mode in MODES {
        let a = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
        let b = Spectrum::compute(&base, mode, &SpectrumOptions::default()).unwrap();
        for w in omegas() {
            assert!(rel(a.modulus(w), b.modulus(2.5 * w)) < 1e-10);
        }
    }
}

/// The non-affine reading (frictions on the velocity relative to the affine
/// flow, the dissipative stress still their virial) is not variational:
/// measured on the relaxed disordered solid, `G''` of the bulk response
/// goes negative (`docs/paper-notes.md`, "Internal dissipation"), while the
/// total reading keeps `G'' > 0`.
#[test]
fn the_nonaffine_reading_is_not_passive() {
    let base = small_disordered();
    let min_loss = |rates| {
        let t = with(
            &base,
            Dissipation {
                rates,
                ..only("junction", 0.7)
            },
        );
        let s = Spectrum::compute(&t, StrainMode::Bulk, &SpectrumOptions::default()).unwrap();
        log_frequencies(1e-2, 1e3, 41)
            .unwrap()
            .iter()
            .map(|&w| s.modulus(w).im)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(min_loss(RateReading::Total) > 0.0);
    assert!(min_loss(RateReading::Nonaffine) < -1e-3);
}

/// In the linear regime the reference factor of `D` preconditions the
/// solve so well that one CG iteration per step suffices (at most two) and
/// it is never refactorised.
#[test]
fn the_velocity_solve_converges_in_one_or_two_iterations() {
    let t = with(&small_disordered(), cases()[4].1);
    let mut eng = OscillatoryEngine::new(&t, StrainMode::Shear).unwrap();
    for k in 0..200 {
        eng.step(1e-7 * (0.05 * k as f64).sin(), 0.01);
    }
    let s = eng.solve_stats().unwrap();
    assert_eq!(s.solves, 200);
    assert_eq!(s.refactorisations, 0);
    assert!(s.iterations <= 2 * s.solves, "{s:?}");
    assert!(!eng.failed());
}
