//! End-to-end tests of the core commands, with good and bad input fixtures.

mod common;
use common::*;

use std::path::Path;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
        .display()
        .to_string()
}

/// Run and return (exit code, stdout, stderr).
#[test]
fn hex_relax_measure_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json");
    let r = dir.path().join("r.json");
    let (code, _, err) = run(&[
        "tissue",
        "hex",
        "--nx",
        "5",
        "--p0",
        "3.5",
        "--perturb",
        "0.001",
        "--seed",
        "4",
        "-o",
        t.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&["relax", t.to_str().unwrap(), "-o", r.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = run(&["measure", r.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "cells",
        "vertices",
        "energy",
        "area_mean",
        "perimeter_mean",
        "shape_index_mean",
        "stress",
        "pressure",
        "max_force",
        "neighbour_counts",
        "shear_modulus_affine",
        "bulk_modulus_affine",
    ] {
        assert!(m.get(key).is_some(), "missing {key}");
    }
    assert_eq!(m["cells"], 30);
    assert_eq!(m["neighbour_counts"]["6"], 30);
    assert!(m["max_force"].as_f64().unwrap() < 1e-12);
    // relaxed back to the regular hexagon: affine modulus equals the closed form
    let g = m["shear_modulus_affine"].as_f64().unwrap();
    let pc = (8.0 * 3f64.sqrt()).sqrt();
    let closed = 3.0 * 3f64.sqrt() * (1.0 / (2.0 * 3f64.sqrt())) * (1.0 - 3.5 / pc);
    assert!((g - closed).abs() < 1e-8 * closed, "{g} vs {closed}");
    for key in ["xx", "xy", "yy"] {
        assert!(m["stress"][key].is_number());
    }
}

#[test]
fn good_fixture_measures() {
    let (code, out, err) = run(&["measure", &fixture("good_hex_nx3.json")]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(m["cells"], 12);
}

#[test]
fn bad_inputs_give_one_line_errors() {
    assert_one_line_error(&["measure", "/nonexistent/t.json"], "No such file");
    assert_one_line_error(
        &["measure", &fixture("bad_malformed.json")],
        "not a valid tissue file",
    );
    assert_one_line_error(
        &["measure", &fixture("bad_unknown_field.json")],
        "unknown field `colour`",
    );
    assert_one_line_error(&["measure", &fixture("bad_negative_p0.json")], "p0 = -3.6");
    assert_one_line_error(&["measure", &fixture("bad_topology.json")], "vertex 99");
    assert_one_line_error(&["tissue", "hex", "--p0", "0"], "p0 = 0");
    assert_one_line_error(&["tissue", "hex", "--p0", "-1"], "p0");
    assert_one_line_error(&["tissue", "hex", "--nx", "1"], "Nx = 1");
    assert_one_line_error(
        &["tissue", "hex", "--predeform", "uniaxial:0"],
        "must be positive",
    );
    assert_one_line_error(
        &["tissue", "hex", "--predeform", "uniaxial:-0.5"],
        "must be positive",
    );
    assert_one_line_error(
        &["tissue", "hex", "--predeform", "twist:1"],
        "unknown pre-deformation",
    );
    assert_one_line_error(&["tissue", "hex", "--nx", "x"], "invalid value");
}

#[test]
fn failed_relaxation_leaves_no_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.json");
    let (code, _, err) = run(&[
        "relax",
        &fixture("good_hex_nx3.json"),
        "--max-iter",
        "0",
        "--ftol",
        "1e-300",
        "-o",
        out.to_str().unwrap(),
    ]);
    // the fixture is the regular hexagon (forces ~1e-16): with ftol 1e-300
    // and no iterations it cannot converge
    assert_ne!(code, 0);
    assert!(err.contains("did not converge"), "{err}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "temporary file left behind"
    );
}

#[test]
fn run_without_arguments_runs_the_quickstart_study() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = run(&["run", "--results", dir.path().to_str().unwrap(), "-q"]);
    assert_eq!(code, 0, "{err}");
    let root = dir.path().join("quickstart");
    let report = std::fs::read_to_string(root.join("report.md")).unwrap();
    // the hexagonal solid at p0 = 3.6 is an exact SLS: E1 = G_aff/3, E2 = 2 G_aff/3
    assert!(report.contains("| hex-solid | 3.6 | none | solid | 1 | sls | E1 = 0.01644, E2 = 0.03289, eta1 = 0.04811"), "{report}");
    assert!(
        report.contains("| hex-fluid | 3.8 | none | fluid | 3 | burgers |"),
        "{report}"
    );
    for f in [
        "figures/01-moduli-hex-solid-shear.png",
        "data/hex-fluid-shear-mean.csv",
        "study.toml",
    ] {
        assert!(root.join(f).exists(), "missing {f}");
    }
}

#[test]
fn theory_prints_closed_forms() {
    let (code, out, err) = run(&["theory", "--p0", "3.6"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "p_c",
        "shear_modulus_affine",
        "alpha",
        "e2_quasistatic",
        "bulk_modulus",
    ] {
        assert!(v[key].is_number(), "missing {key}");
    }
    let pc = (8.0 * 3f64.sqrt()).sqrt();
    assert!((v["p_c"].as_f64().unwrap() - pc).abs() < 1e-14);
    let (code, out, err) = run(&["theory", "--p0", "3.6", "--predeform", "biaxial:1.05"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["p_c"].as_f64().unwrap() - 1.05 * pc).abs() < 1e-12);
    assert_one_line_error(&["theory", "--p0", "-2"], "p0");
    assert_one_line_error(
        &["theory", "--p0", "3.6", "--predeform", "biaxial:0"],
        "must be positive",
    );
}
