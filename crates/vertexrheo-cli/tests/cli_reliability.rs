//! Regression tests of the reliability rules at the command line: sizes
//! that cannot fit, outputs that are inputs, option values, error lines and
//! closed pipes.

mod common;
use common::*;

use std::path::Path;
use std::process::Stdio;

fn hex(dir: &Path, nx: &str) -> String {
    let t = dir.join("t.json");
    let (code, _, err) = run(&["tissue", "hex", "--nx", nx, "-o", t.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    t.display().to_string()
}

#[test]
fn tissue_hex_nx_100000_is_refused_with_the_estimate_not_aborted() {
    // regression: tried to allocate hundreds of GB and died with SIGABRT
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h.json");
    assert_one_line_error(
        &["tissue", "hex", "--nx", "100000", "-o", out.to_str().unwrap()],
        "a hexagonal tiling of 10000200000 cells needs about 41.0 TB of memory, more than the limit of",
    );
    assert_one_line_error(
        &["tissue", "disordered", "--cells", "100000000000"],
        "raise it with --memory-limit",
    );
    assert!(files(dir.path()).is_empty());
}

#[test]
fn sweep_of_a_billion_points_is_refused_before_allocating() {
    // regression: grew to about 8 GB before it aborted
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "4");
    let out = dir.path().join("m.csv");
    let args = [
        "sweep",
        &t,
        "--omega-min",
        "1e-3",
        "--omega-max",
        "1",
        "--points",
        "1000000000",
        "-o",
        out.to_str().unwrap(),
    ];
    assert_one_line_error(&args, "a sweep of 1000000000 frequencies");
    assert!(!out.exists());
}

#[test]
fn memory_limit_option_sets_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    assert_one_line_error(
        &["tissue", "hex", "--nx", "20", "--memory-limit", "1M"],
        "a hexagonal tiling of 440 cells needs about 1.8 MB of memory, more than the limit of 1.0 MB (--memory-limit)",
    );
    assert_one_line_error(
        &["tissue", "hex", "--memory-limit", "1X"],
        "invalid value '1X' for '--memory-limit <MEMORY_LIMIT>'",
    );
    let t = hex(dir.path(), "15");
    assert_one_line_error(
        &["spectrum", &t, "--memory-limit", "10M"],
        "a dense eigendecomposition of 960 degrees of freedom needs about 44.2 MB",
    );
}

#[test]
fn oversized_study_is_refused_and_leaves_no_results_folder() {
    // regression: the study equivalents aborted and left a results folder
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    for body in [
        "[[tissues]]\nname = \"h\"\nkind = \"hex\"\np0 = [3.6]\nnx = 40000\n",
        "[frequencies]\npoints = 1000000000\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\np0 = [3.6]\nnx = 4\n",
    ] {
        let s = write(dir.path(), "big.toml", &format!("name = \"big\"\n{body}"));
        assert_one_line_error(
            &[
                "run",
                s.to_str().unwrap(),
                "--results",
                results.to_str().unwrap(),
            ],
            "study 'big' (1 tissues of up to",
        );
        assert!(!results.exists());
    }
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    // regression: `sweep good.json -o good.json` replaced the tissue by a CSV
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "4");
    let before = std::fs::read(&t).unwrap();
    let dot = dir.path().join(".").join("t.json");
    let args = |out: &str| {
        vec![
            "sweep".to_string(),
            t.clone(),
            "--omega-min".into(),
            "0.1".into(),
            "--omega-max".into(),
            "1".into(),
            "-o".into(),
            out.to_string(),
        ]
    };
    for out in [t.clone(), dot.display().to_string()] {
        let a = args(&out);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        assert_one_line_error(&a, "is the input file");
    }
    assert_eq!(std::fs::read(&t).unwrap(), before);
    // and `fit data.csv -o data.csv` replaced the data by JSON
    let csv = write(
        dir.path(),
        "d.csv",
        "omega,storage,loss\n0.1,1,0.1\n1,1,1\n10,1,0.1\n",
    );
    let c = csv.to_str().unwrap();
    assert_one_line_error(&["fit", c, "-o", c], "is the input file");
    assert_one_line_error(&["slopes", c, "-o", c], "is the input file");
    let a = dir.path().join("a.csv");
    let a = a.to_str().unwrap();
    assert_one_line_error(
        &[
            "sweep",
            &t,
            "--omega-min",
            "0.1",
            "--omega-max",
            "1",
            "--method",
            "time",
            "-o",
            a,
            "--blocks",
            a,
        ],
        "are the same file",
    );
    assert_eq!(files(dir.path()).len(), 2);
}

#[test]
fn a_negative_option_value_names_the_option() {
    // regression: `--omega-min -1` said "unexpected argument '-1'"
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "4");
    assert_one_line_error(
        &["sweep", &t, "--omega-min", "-1", "--omega-max", "1"],
        "invalid value '-1' for '--omega-min <OMEGA_MIN>': must be finite and > 0",
    );
    assert_one_line_error(
        &[
            "sweep",
            &t,
            "--omega-min",
            "0.1",
            "--omega-max",
            "1",
            "--points",
            "0",
        ],
        "invalid value '0' for '--points <POINTS>': must be >= 1",
    );
    assert_one_line_error(
        &["tissue", "hex", "--perturb", "-0.1"],
        "must be finite and >= 0",
    );
}

#[test]
fn an_os_error_is_printed_once() {
    // regression: "x.json: No such file or directory (os error 2): No such file ..."
    let (code, _, err) = run(&["measure", "does-not-exist.json"]);
    assert_eq!(code, 1);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    let (_, _, err) = run(&["fit", "does-not-exist.csv"]);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // regression: `vertexrheo tissue hex | head` printed "error: Broken pipe"
    let mut child = bin()
        .args(["tissue", "hex", "--nx", "60"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.is_empty(), "{err}");
    assert_eq!(out.status.code(), Some(0));
}
