//! The step-strain protocol against the exact linear relaxation modulus:
//! the discrete Euler response (same scheme, to 1e-6) and the continuous
//! `G(t) = G_eq + sum g_n e^{-t/tau_n}` (to the scheme's first-order error),
//! with substrate friction alone and with internal dissipation.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::Dissipation;
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

fn check(t: &Tissue, what: &str, t_max: f64) {
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let s = Spectrum::compute(t, mode, &SpectrumOptions::default()).unwrap();
        let p = StepStrainParams {
            t_max,
            points: 30,
            dt: 0.002,
            ..StepStrainParams::default()
        };
        let r = step_strain(t, mode, &p).unwrap();
        let exact = relaxation_modulus_discrete(&s, p.dt, &r.steps);
        let cont = relaxation_modulus(&s, &r.time);
        let scale = s.affine_modulus.abs();
        for k in 0..r.time.len() {
            let g = r.relaxation_modulus[k];
            assert!(
                (g - exact[k]).abs() < 1e-6 * scale.max(exact[k].abs()),
                "{what} {mode:?} t {}: {g} vs discrete {}",
                r.time[k],
                exact[k]
            );
            // the continuous curve, away from the first steps
            if r.time[k] >= 0.1 {
                assert!(
                    (g - cont[k]).abs() < 1e-2 * scale,
                    "{what} {mode:?} t {}: {g} vs continuous {}",
                    r.time[k],
                    cont[k]
                );
            }
        }
        // relaxed: the equilibrium modulus after many relaxation times
        let tau = s.slowest_coupled_relaxation_time().unwrap_or(0.0);
        if t_max > 30.0 * tau {
            let last = *r.relaxation_modulus.last().unwrap();
            assert!(
                (last - s.equilibrium_modulus()).abs() < 1e-6 * scale,
                "{what} {mode:?}"
            );
        }
        assert!(r.t1_events.is_empty());
    }
}

#[test]
fn step_strain_matches_the_exact_relaxation_with_friction_alone() {
    check(&hex(3, 3.0, 0.0, 0), "honeycomb p0 3.0", 20.0);
    check(&fluid(3, 3.9, 0.05, 1), "fluid minimum", 5.0);
}

#[test]
fn step_strain_matches_the_exact_relaxation_with_internal_dissipation() {
    let d = Dissipation {
        friction: 0.6,
        junction_viscosity: 0.5,
        perimeter_viscosity: 0.3,
        area_viscosity: 0.2,
        cell_friction: 0.8,
        ..Dissipation::default()
    };
    let t = hex(3, 3.0, 0.0, 0).with_dissipation(d).unwrap();
    check(&t, "honeycomb, internal dissipation", 20.0);
}

#[test]
fn bad_step_strain_parameters_are_refused() {
    let t = hex(2, 3.6, 0.0, 0);
    for (p, expect) in [
        (
            StepStrainParams {
                strain: 0.0,
                ..Default::default()
            },
            "strain step 0",
        ),
        (
            StepStrainParams {
                dt: -1.0,
                ..Default::default()
            },
            "time step -1",
        ),
        (
            StepStrainParams {
                t_max: 1e-5,
                ..Default::default()
            },
            "t_max",
        ),
        (
            StepStrainParams {
                points: 0,
                ..Default::default()
            },
            "at least one sample",
        ),
    ] {
        assert_bad_parameter(step_strain(&t, StrainMode::Shear, &p), expect);
    }
}
