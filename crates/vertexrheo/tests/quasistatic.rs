//! Quasistatic strain against the exact linear response: the initial slope
//! of the relaxed stress is the equilibrium modulus `G'(omega -> 0)`.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::*;
use vertexrheo::solvers::{RelaxParams, TilingClass};

#[test]
fn initial_slope_is_the_equilibrium_modulus() {
    let t = hex(3, 3.6, 0.0, 0);
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let s = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
        let e = 1e-5;
        let p = QuasistaticParams {
            strain_max: e,
            steps: 2,
            relax: RelaxParams::for_tiling(TilingClass::Hexagonal),
        };
        let rows = quasistatic(&t, mode, &p).unwrap();
        assert_eq!(rows.len(), 3);
        // central slope of the two steps, second order in e
        let slope = (rows[2].stress - rows[0].stress) / e;
        let g0 = s.equilibrium_modulus();
        assert!(
            (slope - g0).abs() < 1e-4 * g0.abs().max(s.affine_modulus.abs()),
            "{mode:?}: slope {slope} vs G_eq {g0}"
        );
        assert!(rows.iter().all(|r| !r.t1 && r.max_force <= 1e-9));
    }
}

#[test]
fn large_shear_of_a_disordered_tiling_flows_with_t1s() {
    let t = relaxed_disordered(24, 3.7, 3);
    let p = QuasistaticParams {
        strain_max: 0.6,
        steps: 12,
        ..QuasistaticParams::default()
    };
    let rows = quasistatic(&t, StrainMode::Shear, &p).unwrap();
    assert_eq!(rows.len(), 13);
    assert!(rows.iter().any(|r| r.t1), "no T1 up to strain 0.6");
    assert!(rows
        .iter()
        .all(|r| r.max_force <= 1e-9 && r.stress.is_finite()));
    // the analysis: every drop is a fall of the stress between two rows
    let a = analyse_quasistatic(&rows);
    assert_eq!(a.t1_steps, rows.iter().filter(|r| r.t1).count());
    for d in &a.drops {
        let k = rows.iter().position(|r| r.strain == d.strain).unwrap();
        assert!((rows[k - 1].stress - rows[k].stress - d.size).abs() < 1e-15);
        assert!(d.size > 0.0);
    }
}

#[test]
fn the_analysis_finds_drops_and_the_stress_maximum() {
    let row = |strain: f64, stress: f64, t1: bool| QuasistaticStep {
        strain,
        stress,
        energy: 0.0,
        pressure: 0.0,
        t1,
        t1_events: usize::from(t1),
        max_force: 0.0,
    };
    let rows = [
        row(0.0, 0.1, false),
        row(0.1, 0.3, false),
        row(0.2, 0.5, false),
        row(0.3, 0.2, true),
        row(0.4, 0.4, false),
        row(0.5, 0.35, true),
    ];
    let a = analyse_quasistatic(&rows);
    assert_eq!(a.drops.len(), 2);
    assert!((a.drops[0].size - 0.3).abs() < 1e-12 && a.drops[0].t1);
    assert!((a.drops[1].size - 0.05).abs() < 1e-12);
    assert_eq!(a.yield_strain, Some(0.2));
    assert!((a.yield_stress.unwrap() - 0.4).abs() < 1e-12);
    assert_eq!(a.t1_steps, 2);
    // still rising at the end: not yielded; negative loading mirrored
    let rising: Vec<_> = (0..4)
        .map(|k| row(-0.1 * k as f64, -0.2 * k as f64, false))
        .collect();
    let a = analyse_quasistatic(&rising);
    assert!(a.drops.is_empty() && a.yield_strain.is_none());
}

#[test]
fn the_honeycomb_yields_by_a_t1_at_a_finite_strain() {
    // the regular honeycomb sheared quasistatically with T1s: the stress
    // rises until the junctions along the shear shrink to the threshold
    // (affinely at e = 2/sqrt(3)), the T1 drops the stress to about zero
    // (nx = 4: in a 2 x 2 tiling a T1 can join the same vertex pairs
    // through other images, which the topology comparison does not see)
    let t = hex(4, 3.6, 0.0, 0);
    let relax = RelaxParams::for_tiling(TilingClass::Disordered);
    let p = QuasistaticParams {
        strain_max: 1.2,
        steps: 24,
        relax,
    };
    let rows = quasistatic(&t, StrainMode::Shear, &p).unwrap();
    let a = analyse_quasistatic(&rows);
    let ys = a.yield_strain.expect("yields within strain 1.2");
    assert!(ys > 1.0 && ys < 2.0 / 3f64.sqrt(), "yield strain {ys}");
    assert!(a.yield_stress.unwrap() > 0.0);
    let first = a.drops.first().expect("a drop");
    assert!(first.t1, "the first drop is a T1");
    let k = rows.iter().position(|r| r.strain == first.strain).unwrap();
    assert!(rows[k].t1_events >= 1, "{:?}", rows[k]);
}

#[test]
fn one_t1_is_counted_once() {
    // regression: counting the vertex pairs of the junctions counted each
    // T1 twice (two pairs leave, two join)
    let t = hex(4, 3.6, 0.0, 0);
    let mut after = t.clone();
    let j = after.topology.junctions()[0];
    let ev = vertexrheo::t1::t1_transition(&mut after, &j, 0.03);
    assert!(ev.changed_topology());
    assert_eq!(net_t1_transitions(&t, &after), 1);
    assert_eq!(net_t1_transitions(&t, &t), 0);
}

#[test]
fn bad_quasistatic_parameters_are_refused() {
    let t = hex(2, 3.6, 0.0, 0);
    for (p, expect) in [
        (
            QuasistaticParams {
                strain_max: 0.0,
                ..Default::default()
            },
            "largest strain 0",
        ),
        (
            QuasistaticParams {
                steps: 0,
                ..Default::default()
            },
            "steps 0",
        ),
    ] {
        assert_bad_parameter(quasistatic(&t, StrainMode::Shear, &p), expect);
    }
}
