//! The creep protocol against the exact linear compliance: the discrete
//! response of the same scheme (to 1e-6), the continuous `J(t)` of the
//! retardation spectrum (to the scheme's first-order error), and, for a
//! fluid, the flow at the zero-shear viscosity `eta_0`, which is also
//! `lim G''/omega` of the linear response.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::Dissipation;
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

/// `stress`: small enough for the linear regime (a fluid minimum near zero
/// tension has an affine modulus of 0.016 and a quadratic term that
/// changes `J` by `1.6e-5` at `S0 = 1e-7`, by `1.7e-6` at `1e-8`).
fn check(t: &Tissue, what: &str, stress: f64, t_max: f64, modes: &[StrainMode]) {
    for &mode in modes {
        let s = Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap();
        let ret = Retardation::of(&s).unwrap();
        let p = CreepParams {
            t_max,
            points: 30,
            dt: 0.002,
            stress,
            ..CreepParams::default()
        };
        let r = creep(t, mode, &p).unwrap();
        assert_eq!(r.end, CreepEnd::Completed);
        let exact = creep_compliance_discrete(&s, p.dt, &r.steps);
        for (k, &exact_k) in exact.iter().enumerate() {
            let j = r.compliance[k];
            assert!(
                (j - exact_k).abs() < 1e-6 * exact_k.abs(),
                "{what} {mode:?} t {}: {j} vs discrete {exact_k}",
                r.time[k]
            );
            assert!(
                (r.held_stress[k] / p.stress - 1.0).abs() < 1e-6,
                "{what} {mode:?}: held {}",
                r.held_stress[k]
            );
            if r.time[k] >= 0.1 {
                let cont = ret.compliance(r.time[k]);
                assert!(
                    (j / cont - 1.0).abs() < 1e-2,
                    "{what} {mode:?} t {}: {j} vs continuous {cont}",
                    r.time[k]
                );
            }
        }
        assert!(r.t1_events.is_empty());
    }
}

#[test]
fn creep_matches_the_exact_compliance_with_friction_alone() {
    let both = [StrainMode::Shear, StrainMode::Bulk];
    check(&hex(3, 3.0, 0.0, 0), "honeycomb p0 3.0", 1e-7, 20.0, &both);
    check(&fluid(3, 3.9, 0.05, 1), "fluid minimum", 1e-9, 5.0, &both);
}

#[test]
fn creep_matches_the_exact_compliance_with_internal_dissipation() {
    let d = Dissipation {
        friction: 0.6,
        junction_viscosity: 0.5,
        perimeter_viscosity: 0.3,
        area_viscosity: 0.2,
        cell_friction: 0.8,
        ..Dissipation::default()
    };
    let t = hex(3, 3.0, 0.0, 0).with_dissipation(d).unwrap();
    check(
        &t,
        "honeycomb, internal dissipation",
        1e-7,
        10.0,
        &[StrainMode::Shear],
    );
}

#[test]
fn a_solid_creeps_to_the_inverse_equilibrium_modulus() {
    let t = hex(3, 3.6, 0.0, 0);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let tau = s.slowest_coupled_relaxation_time().unwrap();
    let p = CreepParams {
        t_max: 40.0 * tau,
        points: 10,
        ..CreepParams::default()
    };
    let r = creep(&t, StrainMode::Shear, &p).unwrap();
    let j = *r.compliance.last().unwrap();
    assert!(
        (j * s.equilibrium_modulus() - 1.0).abs() < 1e-5,
        "J(inf) {j} vs 1/G_eq {}",
        1.0 / s.equilibrium_modulus()
    );
    assert!(Retardation::of(&s).unwrap().viscosity.is_none());
}

#[test]
fn a_fluid_flows_at_its_zero_shear_viscosity() {
    let t = fluid(3, 3.9, 0.05, 1);
    let s = Spectrum::compute(&t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    let ret = Retardation::of(&s).unwrap();
    let eta0 = ret.viscosity.expect("a fluid");
    // eta_0 is lim G''/omega of the linear response
    let w = 1e-4 / s.slowest_coupled_relaxation_time().unwrap();
    assert!((s.modulus(w).im / w / eta0 - 1.0).abs() < 1e-6);
    let tau = s.slowest_coupled_relaxation_time().unwrap();
    let p = CreepParams {
        t_max: 30.0 * tau,
        points: 12,
        stress: 1e-9,
        ..CreepParams::default()
    };
    let r = creep(&t, StrainMode::Shear, &p).unwrap();
    let eta = r.apparent_viscosity().unwrap();
    assert!(
        (eta / eta0 - 1.0).abs() < 1e-2,
        "creep viscosity {eta} vs eta_0 {eta0}"
    );
}

#[test]
fn a_large_stress_on_a_fluid_ends_at_the_strain_limit() {
    let t = fluid(3, 3.9, 0.05, 1);
    let p = CreepParams {
        stress: 0.05,
        t_max: 1e4,
        strain_max: 0.2,
        t1: None,
        ..CreepParams::default()
    };
    let r = creep(&t, StrainMode::Shear, &p).unwrap();
    assert_eq!(r.end, CreepEnd::StrainLimit);
    assert!(r.strain.last().unwrap().abs() > 0.2);
    assert!(r.time.last().unwrap() < &1e4);
}

#[test]
fn bad_creep_parameters_are_refused() {
    let t = hex(2, 3.6, 0.0, 0);
    for (p, expect) in [
        (
            CreepParams {
                stress: 0.0,
                ..Default::default()
            },
            "imposed stress 0",
        ),
        (
            CreepParams {
                dt: f64::NAN,
                ..Default::default()
            },
            "time step NaN",
        ),
        (
            CreepParams {
                rel_tol: 0.0,
                ..Default::default()
            },
            "tolerance 0",
        ),
        (
            CreepParams {
                strain_max: -1.0,
                ..Default::default()
            },
            "strain limit -1",
        ),
    ] {
        assert_bad_parameter(creep(&t, StrainMode::Shear, &p), expect);
    }
}
