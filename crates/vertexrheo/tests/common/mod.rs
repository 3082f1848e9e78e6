//! Shared helpers of the integration tests.
#![allow(dead_code)]

use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{energy, ModelParams};
use vertexrheo::tiling::{hexagonal, HexOptions};
use vertexrheo::tissue::Tissue;

/// Small hexagonal tissue, optionally perturbed.
pub fn hex(nx: usize, p0: f64, sigma: f64, seed: u64) -> Tissue {
    hexagonal(&HexOptions {
        nx,
        model: ModelParams::default().with_p0(p0),
        perturb: sigma,
        seed,
        ..HexOptions::default()
    })
    .expect("valid tiling")
}

/// The tissue strained affinely by `e` in `mode`.
pub fn strained(t: &Tissue, mode: StrainMode, e: f64) -> Tissue {
    let mut u = t.clone();
    u.deform(&mode.gradient(e)).unwrap();
    u
}

/// Energy of the tissue with degree of freedom `dof` displaced by `h`.
pub fn energy_displaced(t: &Tissue, dof: usize, h: f64) -> f64 {
    let mut u = t.clone();
    u.positions[dof / 2][dof % 2] += h;
    energy(&u)
}

/// Relative difference with an absolute floor.
pub fn rel_err(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

/// The lowest Hessian eigenvalue after removing the two rigid translations
/// (the two eigenvalues smallest in magnitude, which must vanish).
pub fn lowest_nontrivial_eigenvalue(t: &Tissue) -> f64 {
    let ev = vertexrheo::model::hessian(t)
        .to_dense()
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .unwrap();
    let mut by_mag = ev.clone();
    by_mag.sort_by(|a, b| a.abs().partial_cmp(&b.abs()).unwrap());
    assert!(by_mag[0].abs() < 1e-10 && by_mag[1].abs() < 1e-10);
    let mut rest = by_mag[2..].to_vec();
    rest.sort_by(|a, b| a.partial_cmp(b).unwrap());
    rest[0]
}

/// A fluid energy minimum: hexagonal tiling at `p0` (above `p_c`) with
/// vertices perturbed by `sigma`, relaxed with FIRE to forces `1e-12`.
pub fn fluid(nx: usize, p0: f64, sigma: f64, seed: u64) -> Tissue {
    let mut t = hex(nx, p0, sigma, seed);
    vertexrheo::solvers::fire::minimize(
        &vertexrheo::solvers::FireParams::default(),
        &mut t,
        &mut (),
    )
    .expect("FIRE converges");
    t
}

/// A relaxed disordered tiling of `cells` cells (box side `sqrt(cells)`,
/// `A0 = 1`) at `p0`, seed `seed`, relaxed with the relaxation's defaults
/// for disordered tilings (T1s on).
pub fn relaxed_disordered(cells: usize, p0: f64, seed: u64) -> Tissue {
    let mut t = vertexrheo::tiling::disordered(&vertexrheo::tiling::DisorderedOptions {
        cells,
        side: (cells as f64).sqrt(),
        seed,
        model: ModelParams::default().with_p0(p0),
        ..Default::default()
    })
    .expect("valid tiling");
    vertexrheo::solvers::relax(
        &vertexrheo::solvers::RelaxParams::for_tiling(vertexrheo::solvers::TilingClass::Disordered),
        &mut t,
    )
    .expect("relaxes");
    t
}

/// `r` is a [`vertexrheo::rheology::RheologyError::BadParameter`] whose
/// message contains `expect`.
pub fn assert_bad_parameter<T: std::fmt::Debug>(
    r: Result<T, vertexrheo::rheology::RheologyError>,
    expect: &str,
) {
    match r {
        Err(vertexrheo::rheology::RheologyError::BadParameter(m)) => {
            assert!(m.contains(expect), "{m}")
        }
        other => panic!("expected a refusal naming '{expect}', got {other:?}"),
    }
}
