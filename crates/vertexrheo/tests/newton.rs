//! Trust-region Newton polish on the sparse Hessian, against a second
//! method (FIRE to the same tolerance) and against the saddle of the
//! regular hexagon above p_c.

mod common;
use common::*;
use vertexrheo::model::{energy_and_forces, force_unit, ModelParams, Workspace};
use vertexrheo::solvers::{
    fire, polish, relax, FireParams, NewtonParams, RelaxParams, TilingClass,
};
use vertexrheo::t1::T1Params;
use vertexrheo::tiling::{disordered, DisorderedOptions};
use vertexrheo::tissue::Tissue;

fn max_force(t: &Tissue) -> f64 {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces(t, &mut Workspace::new(), &mut f);
    f.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max) / force_unit(t)
}

fn tiling() -> Tissue {
    disordered(&DisorderedOptions {
        cells: 60,
        side: 15.0 * (60.0f64 / 200.0).sqrt(),
        seed: 4,
        model: ModelParams::default().with_p0(3.7),
        ..Default::default()
    })
    .unwrap()
}

/// A disordered solid relaxed by FIRE alone (with T1s).
fn fire_minimum() -> (Tissue, f64) {
    let mut t = tiling();
    let params = FireParams {
        t1: Some(T1Params::default()),
        ..FireParams::default()
    };
    let r = fire::minimize(&params, &mut t, &mut ()).unwrap();
    (t, r.energy)
}

#[test]
fn newton_reaches_the_minimum_fire_finds() {
    let (minimum, e_fire) = fire_minimum();
    // displace every vertex by up to 1e-3 sqrt(A0) and polish from there
    let mut t = minimum.clone();
    for (v, r) in t.positions.iter_mut().enumerate() {
        r[0] += 1e-3 * ((v as f64 * 0.618).fract() - 0.5);
        r[1] += 1e-3 * ((v as f64 * 0.414).fract() - 0.5);
    }
    let report = polish(&NewtonParams::default(), &mut t).unwrap();
    assert!(report.max_force <= 1e-12 && max_force(&t) <= 1e-12);
    assert!(
        rel_err(report.energy, e_fire, 1e-300) < 1e-12,
        "{} vs {e_fire}",
        report.energy
    );
    // the same vertices, up to a uniform translation (which Newton leaves
    // alone and FIRE does not fix)
    let n = t.n_vertices() as f64;
    let shift: Vec<f64> = (0..2)
        .map(|k| {
            t.positions
                .iter()
                .zip(&minimum.positions)
                .map(|(a, b)| a[k] - b[k])
                .sum::<f64>()
                / n
        })
        .collect();
    let worst = t
        .positions
        .iter()
        .zip(&minimum.positions)
        .map(|(a, b)| (a[0] - b[0] - shift[0]).hypot(a[1] - b[1] - shift[1]))
        .map(|d| {
            // wrapped into the box at the end: compare modulo the box side
            let side = t.pbox.matrix[0][0];
            d.min((d - side).abs())
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "largest displacement {worst:e}");
    // Newton converges in a handful of steps from there (FIRE needs
    // thousands of iterations)
    assert!(report.iterations <= 20, "{} steps", report.iterations);
}

#[test]
fn newton_leaves_the_saddle_of_the_hexagon_above_p_c() {
    // above p_c = 3.722 the regular hexagon is a saddle; from a tiny
    // perturbation the polish must go down, not converge onto it
    let e_hex = vertexrheo::model::energy(&hex(4, 3.85, 0.0, 0));
    let mut t = hex(4, 3.85, 1e-4, 1);
    let report = polish(&NewtonParams::default(), &mut t).unwrap();
    assert!(report.max_force <= 1e-12);
    assert!(
        report.energy < e_hex - 1e-6 * e_hex,
        "{} vs {e_hex}",
        report.energy
    );
}

#[test]
fn relax_hands_a_slow_fire_run_over_to_newton() {
    // FIRE's handoff: after newton_after iterations below polish_below the
    // polish finishes; the minimum is FIRE's own
    let (_, e_fire) = fire_minimum();
    let mut t2 = tiling();
    let params = RelaxParams {
        newton_after: 200,
        ..RelaxParams::for_tiling(TilingClass::Disordered)
    };
    let report = relax(&params, &mut t2).unwrap();
    let newton = report.newton.expect("the polish finished");
    assert!(report.fire_iterations < 1000, "{}", report.fire_iterations);
    assert!(newton.max_force <= 1e-12);
    assert!(
        rel_err(newton.energy, e_fire, 1e-300) < 1e-12,
        "{} vs {e_fire}: {report:?}",
        newton.energy
    );
}
