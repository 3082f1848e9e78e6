//! Relaxation of disordered tilings near the rigidity transition (issue 4).

use vertexrheo::model::{energy_and_forces, force_unit, ModelParams, Workspace};
use vertexrheo::solvers::{relax, RelaxParams};
use vertexrheo::t1::{shortest_junction, T1Params};
use vertexrheo::tiling::{disordered, DisorderedOptions};

/// Issue 4: in `studies/disordered_transition.toml`, 13 of 250 tilings failed
/// with "FIRE stalled at max force ~1e-8 after 300000 iterations; Newton
/// polish did not converge in 30 steps". This is one of them (N = 200,
/// L = 15, p0 = 3.90, seed 10). Its junctions are not the problem (the
/// shortest is 0.042 sqrt(A0), four times the T1 threshold): it is a solid
/// with physical soft modes down to lambda = 1.8e-7 (lambda_max = 5.8), on
/// which FIRE needs 524k iterations, and the old polish treated every mode
/// below 1e-7 lambda_max as a zero mode, leaving the force carried by the
/// modes at 0.9e-7..5e-7 (and a plain Newton step along them stretches stiff
/// edges at second order and raises the energy). The relaxation must reach
/// the paper's accuracy, and the same minimum as FIRE run to convergence.
#[test]
fn relax_does_not_stall_on_soft_modes_near_the_transition() {
    let opts = DisorderedOptions {
        cells: 200,
        side: 15.0,
        seed: 10,
        model: ModelParams::default().with_p0(3.90),
        ..Default::default()
    };
    let mut t = disordered(&opts).unwrap();
    let mut params = RelaxParams::default();
    params.fire.t1 = Some(T1Params::default());
    let report = relax(&params, &mut t).unwrap();
    // FIRE alone stalls in its 300k iterations, the polish finishes
    assert!(report.fire.is_none(), "{report:?}");
    let newton = report.newton.expect("polished");
    assert!(newton.max_force <= 1e-12, "{newton:?}");
    // an independent check of the final state
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    let e = energy_and_forces(&t, &mut ws, &mut f);
    let fmax = f.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max) / force_unit(&t);
    assert!(fmax <= 1e-12, "max force {fmax:e}");
    // FIRE with T1s run to convergence (523 693 iterations) ends at
    // E = 4.326812226444841e-3 with the same topology
    assert!(
        (e - 4.326812226444841e-3).abs() < 1e-12 * e,
        "energy {e:.15e}"
    );
    assert!(shortest_junction(&t) >= T1Params::default().threshold);
    t.topology.validate().unwrap();
}
