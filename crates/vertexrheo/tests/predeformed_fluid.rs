//! The fluid minima of the uniaxially pre-deformed honeycomb (paper
//! Fig. 10b, c; `docs/paper-notes.md`, "Fluid minima of the uniaxially
//! pre-deformed honeycomb").
//!
//! Relaxed from a small random perturbation (the paper's protocol), every
//! cell reaches `P = P0` (zero tension) and stays mirror symmetric about the
//! box axes: the pre-deformation makes the honeycomb's unstable mode
//! non-degenerate and aligned with an axis, so the perimeter's first-order
//! change under simple shear, `dP_c/de`, is left at the size of the
//! perturbation. With zero tension and area-preserving shear the affine
//! modulus is `G'(inf) = Gamma sum_c (dP_c/de)^2 / V`: it scales as the
//! perturbation squared. Without pre-deformation the unstable mode is
//! degenerate, the relaxed cells elongate in a random direction, and
//! `G'(inf)` does not depend on the perturbation.

mod common;

use common::strained;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::model::cell::CellCorners;
use vertexrheo::model::{affine_modulus, ModelParams};
use vertexrheo::solvers::{relax, RelaxParams, TilingClass};
use vertexrheo::tiling::{hexagonal, HexOptions};
use vertexrheo::tissue::Tissue;

/// A relaxed fluid minimum: Nx = 5, perturbed by `sigma`, pre-deformed by
/// `a` (uniaxial; none at 1).
fn minimum(a: f64, p0: f64, sigma: f64) -> Tissue {
    let mut t = hexagonal(&HexOptions {
        nx: 5,
        model: ModelParams::default().with_p0(p0),
        perturb: sigma,
        seed: 1,
        predeform: (a != 1.0).then_some(Predeformation::Uniaxial(a)),
        ..HexOptions::default()
    })
    .expect("valid tiling");
    relax(&RelaxParams::for_tiling(TilingClass::Hexagonal), &mut t).expect("relaxes");
    t
}

/// Largest `|P_c - P0|` and the rms of `dP_c/de` (simple shear, central
/// differences).
fn perimeters(t: &Tissue, p0: f64) -> (f64, f64) {
    let h = 1e-6;
    let (plus, minus) = (
        strained(t, StrainMode::Shear, h),
        strained(t, StrainMode::Shear, -h),
    );
    let n = t.n_cells();
    let mut worst = 0.0f64;
    let mut sum = 0.0;
    for c in 0..n {
        worst = worst.max((CellCorners::gather(t, c).perimeter() - p0).abs());
        let d = (CellCorners::gather(&plus, c).perimeter()
            - CellCorners::gather(&minus, c).perimeter())
            / (2.0 * h);
        sum += d * d;
    }
    (worst, (sum / n as f64).sqrt())
}

#[test]
fn pre_deformed_fluid_minima_are_mirror_symmetric_with_moduli_set_by_the_perturbation() {
    let gamma = ModelParams::default().gamma;
    for (a, p0) in [(0.95, 3.8), (1.05, 3.9)] {
        let small = minimum(a, p0, 1.5e-4);
        let large = minimum(a, p0, 1.5e-3);
        let (dp_small, slope_small) = perimeters(&small, p0);
        let (dp_large, slope_large) = perimeters(&large, p0);
        // zero tension: every perimeter at P0
        assert!(dp_small < 1e-8 && dp_large < 1e-8, "{dp_small} {dp_large}");
        // dP/de of the order of the perturbation, tenfold with it
        assert!(slope_small < 1e-2, "a = {a}: rms dP/de {slope_small}");
        let r = slope_large / slope_small;
        assert!(r > 7.0 && r < 14.0, "a = {a}: dP/de ratio {r}");
        // G'(inf) = Gamma sum (dP/de)^2 / V, a hundredfold
        let g_small = affine_modulus(&small, StrainMode::Shear);
        let g_large = affine_modulus(&large, StrainMode::Shear);
        let v = small.pbox.area();
        let identity = gamma * slope_small * slope_small * small.n_cells() as f64 / v;
        assert!(
            (g_small - identity).abs() < 1e-3 * g_small,
            "{g_small} {identity}"
        );
        let r = g_large / g_small;
        assert!(r > 50.0 && r < 200.0, "a = {a}: G'(inf) ratio {r}");
    }
    // no pre-deformation: the same perturbations give a finite G'(inf)
    // that barely depends on them, a thousand times the pre-deformed one
    let g1 = affine_modulus(&minimum(1.0, 3.8, 1.5e-4), StrainMode::Shear);
    let g2 = affine_modulus(&minimum(1.0, 3.8, 1.5e-3), StrainMode::Shear);
    assert!(g1 > 1e-3 && (g2 / g1 - 1.0).abs() < 0.5, "{g1} {g2}");
    let g_pre = affine_modulus(&minimum(0.95, 3.8, 1.5e-4), StrainMode::Shear);
    assert!(g1 > 300.0 * g_pre, "{g1} {g_pre}");
}
