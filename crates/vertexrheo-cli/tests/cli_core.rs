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

/// `--line-tension` takes a negative value and is stored in the tissue
/// file (version 2), which reads back.
#[test]
fn hex_line_tension_is_stored_and_negative_values_parse() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json");
    let (code, _, err) = run(&[
        "tissue",
        "hex",
        "--nx",
        "3",
        "--line-tension",
        "-0.25",
        "-o",
        t.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&t).unwrap()).unwrap();
    assert_eq!(v["version"], 3);
    assert_eq!(v["parameters"]["uniform"]["line_tension"], -0.25);
    let (code, out, err) = run(&["measure", t.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(m["cells"], 12);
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
    assert_one_line_error(
        &["tissue", "hex", "--p0", "0"],
        "invalid value '0' for '--p0 <P0>': must be finite and > 0",
    );
    assert_one_line_error(&["tissue", "hex", "--p0", "-1"], "p0");
    assert_one_line_error(&["tissue", "hex", "--nx", "1"], "Nx = 1");
    assert_one_line_error(
        &["tissue", "hex", "--predeform", "uniaxial:0"],
        "must be in [0.1, 10]",
    );
    assert_one_line_error(
        &["tissue", "hex", "--predeform", "uniaxial:-0.5"],
        "must be in [0.1, 10]",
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
        "1",
        "--ftol",
        "1e-300",
        "-o",
        out.to_str().unwrap(),
    ]);
    // the fixture is the regular hexagon (forces ~1e-16): with ftol 1e-300
    // and one iteration a round it cannot converge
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
    // (and a good fit, its quality at round-off)
    let row = report
        .lines()
        .find(|l| l.starts_with("| hex-solid | 3.6 | none | solid | 1 | sls | good ("))
        .unwrap_or_else(|| panic!("{report}"));
    assert!(
        row.contains(") | E1 = 0.01644, E2 = 0.03289, eta1 = 0.04811"),
        "{row}"
    );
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
    // with a line tension: the closed forms at p0 - Lambda/(2 Gamma)
    let (code, out, err) = run(&["theory", "--p0", "3.6", "--line-tension", "-0.1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let gamma = 0.5 / 3f64.sqrt();
    let g = 3.0 * 3f64.sqrt() * gamma * (1.0 - 3.6 / pc) - 3.0 * 3f64.sqrt() / (2.0 * pc) * 0.1;
    assert!((v["shear_modulus_affine"].as_f64().unwrap() - g).abs() < 1e-14);
    assert!((v["p0_critical"].as_f64().unwrap() - (pc - 0.1 / (2.0 * gamma))).abs() < 1e-14);
    assert_one_line_error(
        &["theory", "--p0", "3.6", "--predeform", "biaxial:0"],
        "must be in [0.1, 10]",
    );
}

/// `args` with `-o OUT` appended fails with one stderr line containing
/// `expected` (no panic, nothing on stdout) and writes no file.
fn refused(args: &[&str], expected: &str) {
    refused_named(args, expected, "out.json")
}

/// [`refused`] with the output file named `name`.
fn refused_named(args: &[&str], expected: &str, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(name);
    let mut all = args.to_vec();
    all.extend(["-o", out.to_str().unwrap()]);
    assert_one_line_error(&all, expected);
    assert!(!out.exists(), "{args:?} wrote its output");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// Every command that reads one tissue refuses `fixture` the same way.
fn refused_everywhere(fixture_name: &str, expected: &str) {
    let f = fixture(fixture_name);
    refused(&["measure", &f], expected);
    refused(&["relax", &f], expected);
    refused(&["spectrum", &f], expected);
    refused(
        &[
            "sweep",
            &f,
            "--omega-min",
            "0.1",
            "--omega-max",
            "1",
            "--points",
            "2",
        ],
        expected,
    );
    refused_named(&["render", &f], expected, "out.svg");
}

#[test]
fn cell_listing_a_vertex_twice_is_rejected_at_load() {
    refused_everywhere(
        "bad_vertex_listed_twice.json",
        "cell 0 lists vertex 0 (image [0, 0]) twice",
    );
}

#[test]
fn zero_length_junction_is_rejected_at_load() {
    refused_everywhere(
        "bad_zero_length_junction.json",
        "cell 0: junction 0 -> 1 has length 0e0 sqrt(A0), below the minimum 1e-9 (zero-length junction)",
    );
}

#[test]
fn huge_p0_is_rejected() {
    refused_everywhere(
        "bad_huge_p0.json",
        "p0 = 1e300 is not physical: must be finite and in (0, 100]",
    );
    refused(
        &["tissue", "hex", "--nx", "4", "--p0", "1e300"],
        "p0 = 1e300 is not physical",
    );
    refused(
        &[
            "tissue",
            "disordered",
            "--cells",
            "20",
            "--box",
            "5",
            "--p0",
            "1e300",
        ],
        "p0 = 1e300 is not physical",
    );
}

#[test]
fn per_cell_parameters_are_validated() {
    refused_everywhere(
        "bad_per_cell_k.json",
        "K = -1 (cell 5) is not physical: must be finite and in [1e-6, 1e6]",
    );
    refused_everywhere(
        "bad_per_cell_p0.json",
        "P0 = 1e300 (cell 7) is not physical: must be finite and in (0, 100 sqrt(A0)]",
    );
}

#[test]
fn non_finite_geometry_is_rejected_at_load() {
    refused_everywhere("bad_huge_coordinate.json", "bad_huge_coordinate.json: ");
}

#[test]
fn sweep_of_unstable_honeycomb_is_refused() {
    // the exact honeycomb above p_c = 3.722 is force-free but a saddle point
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json");
    let (code, _, err) = run(&[
        "tissue",
        "hex",
        "--nx",
        "6",
        "--p0",
        "4.0",
        "-o",
        t.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let t = t.to_str().unwrap();
    let sweep = ["sweep", t, "--omega-min", "1e-3", "--omega-max", "1"];
    let expected = "sweep: the state is unstable: the Hessian has a negative eigenvalue";
    for extra in [
        &["--points", "3"][..],
        &["--points", "3", "--path", "dense"][..],
        &["--points", "3", "--path", "sparse"][..],
        &["--points", "3", "--path", "krylov"][..],
        &["--points", "3", "--discrete"][..],
        &["--points", "1", "--method", "time"][..],
    ] {
        let mut args = sweep.to_vec();
        args.extend_from_slice(extra);
        refused(&args, expected);
        refused(&args, "pass --allow-unstable");
    }
    // the dense and the sparse check report the same eigenvalue
    let eig = |path: &str| {
        let (_, _, err) = run(&[&sweep[..], &["--path", path]].concat());
        assert!(err.contains(expected), "{err}");
        let s = err.split("eigenvalue ").nth(1).unwrap();
        s.split(' ').next().unwrap().parse::<f64>().unwrap()
    };
    let (dense, sparse) = (eig("dense"), eig("sparse"));
    assert!(
        dense < 0.0 && (sparse - dense).abs() <= 1e-6 * dense.abs(),
        "{dense} vs {sparse}"
    );
    // on request it is computed (and a stable honeycomb is never refused)
    let (code, out, err) = run(&[&sweep[..], &["--points", "3", "--allow-unstable"]].concat());
    assert_eq!(code, 0, "{err}");
    assert_eq!(rows(&out).len(), 3);
}

#[test]
fn unknown_provenance_entries_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.json");
    let (code, _, err) = run(&[
        "relax",
        &fixture("good_extra_provenance.json"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["provenance"]["build"]["commit"], "0123abc");
    assert_eq!(v["provenance"]["future_note"], "written by a newer version");
    let (code, _, err) = run(&["measure", &fixture("good_extra_provenance.json")]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn cli_relax_uses_t1s_and_polish() {
    // an unrelaxed disordered tiling near the transition needs T1s; `relax`
    // must do what `tissue disordered --relax` and the studies do
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let gen = [
        "tissue",
        "disordered",
        "--cells",
        "40",
        "--box",
        "6.7",
        "--seed",
        "4",
        "--p0",
        "3.8",
    ];
    let (code, _, err) = run(&[&gen[..], &["-o", &p("raw.json")]].concat());
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&["relax", &p("raw.json"), "-o", &p("relaxed.json")]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&[&gen[..], &["--relax", "-o", &p("direct.json")]].concat());
    assert_eq!(code, 0, "{err}");
    let read = |n: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p(n)).unwrap()).unwrap()
    };
    let (a, b) = (read("relaxed.json"), read("direct.json"));
    assert_eq!(a["vertices"], b["vertices"]);
    assert_eq!(a["cells"], b["cells"]);
    for v in [&a, &b] {
        let r = &v["provenance"]["options"]["relax"];
        assert_eq!(r["t1_threshold"], 0.01);
        assert_eq!(r["new_junction_length"], 0.03);
        assert_eq!(r["polish"], true);
        assert!(r["max_force"].as_f64().unwrap() <= 1e-12);
    }
    let r = &a["provenance"]["options"]["relax"];
    assert_eq!(r["tiling_class"], "disordered");
    let t1s = r["report"]["fire"]["t1_transitions"].as_u64().unwrap_or(0)
        + r["report"]["polish_t1_transitions"].as_u64().unwrap();
    assert!(t1s > 0, "{r}");
    // T1s and polishing can be turned off, and the record says so (on the
    // relaxed state: without T1s FIRE collapses a junction of this one)
    let (code, _, err) = run(&[
        "relax",
        &p("relaxed.json"),
        "--t1",
        "off",
        "--no-polish",
        "-o",
        &p("off.json"),
    ]);
    assert_eq!(code, 0, "{err}");
    let r = &read("off.json")["provenance"]["options"]["relax"];
    assert!(r["t1_threshold"].is_null() && r["polish"] == false, "{r}");
    // a hexagonal tiling keeps its topology (the library's rule)
    let (code, _, err) = run(&[
        "tissue",
        "hex",
        "--nx",
        "4",
        "--perturb",
        "0.01",
        "--relax",
        "-o",
        &p("hex.json"),
    ]);
    assert_eq!(code, 0, "{err}");
    let r = &read("hex.json")["provenance"]["options"]["relax"];
    assert!(r["t1_threshold"].is_null(), "{r}");
    refused(
        &["relax", &p("raw.json"), "--t1-threshold", "-1"],
        "invalid value '-1' for '--t1-threshold <T1_THRESHOLD>': must be finite and > 0",
    );
    // checked even where T1s are off by the rule
    refused(
        &[
            "relax",
            &fixture("good_hex_nx3.json"),
            "--t1-threshold",
            "-1",
        ],
        "invalid value '-1' for '--t1-threshold <T1_THRESHOLD>': must be finite and > 0",
    );
}

#[test]
fn non_finite_results_are_errors_not_rows() {
    // a subnormal strain amplitude: the stress response underflows and the
    // time-domain estimate is 0/0; it used to be a row (marked by the
    // `converged` column), now it is an error and nothing is written
    refused(
        &[
            "sweep",
            &fixture("good_hex_nx3.json"),
            "--method",
            "time",
            "--omega-min",
            "1",
            "--omega-max",
            "1",
            "--points",
            "1",
            "--amplitude",
            "1e-320",
            "--max-cycles",
            "6",
        ],
        " at omega = 1e0 is NaN",
    );
}
