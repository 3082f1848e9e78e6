//! End-to-end tests of `vertexrheo fit` and `vertexrheo slopes`.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vertexrheo"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// Moduli `g(omega) = (G', G'')` over 7 decades (40 frequencies), with an
/// extra column.
fn write_moduli(path: &Path, comment: &str, g: impl Fn(f64) -> (f64, f64)) {
    let mut s = format!("# {comment}\nomega,storage,loss,residual_norm\n");
    for k in 0..40 {
        let w = 10f64.powf(-4.0 + 7.0 * k as f64 / 39.0);
        let (gp, gpp) = g(w);
        s += &format!("{w:e},{gp:e},{gpp:e},0\n");
    }
    std::fs::write(path, s).unwrap();
}

/// SLS moduli E1 = 0.8, E2 = 0.3, eta1 = 2, plus `omega eta_inf` in `G''`.
fn write_sls_with_dashpot(path: &Path, eta_inf: f64) {
    let (e1, e2, tau) = (0.8f64, 0.3f64, 2.5f64);
    write_moduli(path, "synthetic SLS", |w| {
        let x = w * tau;
        (
            e2 + e1 * x * x / (1.0 + x * x),
            e1 * x / (1.0 + x * x) + w * eta_inf,
        )
    });
}

/// SLS moduli E1 = 0.8, E2 = 0.3, eta1 = 2 over 7 decades, with an extra column.
fn write_sls(path: &Path) {
    write_sls_with_dashpot(path, 0.0);
}

/// The JSON a successful `vertexrheo fit ARGS` prints.
fn fit_json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Fitted parameters within `1e-6` of `expected`, each with a standard error.
fn assert_parameters(v: &serde_json::Value, expected: &[(&str, f64)]) {
    for &(name, t) in expected {
        let p = v["parameters"][name].as_f64().unwrap();
        assert!(((p - t) / t).abs() < 1e-6, "{} {name} = {p}", v["model"]);
        assert!(v["stderr"][name].is_number());
    }
}

#[test]
fn fit_sls_prints_json_and_writes_collapse() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("moduli.csv");
    write_sls(&input);
    let v = fit_json(&["fit", input.to_str().unwrap(), "--model", "sls"]);
    assert_eq!(v["model"], "sls");
    assert_eq!(v["n_points"], 40);
    assert_eq!(v["converged"], true);
    assert_parameters(&v, &[("E1", 0.8), ("E2", 0.3), ("eta1", 2.0)]);
    let tau = v["timescales"]["tau1"].as_f64().unwrap();
    assert!((tau - 2.5).abs() < 1e-6);
    for key in ["rms_log_residual", "aic", "bic"] {
        assert!(v[key].is_number(), "{key}");
    }
    // an exact fit: rms relative residual per channel and loss-peak error
    // at round-off, a good fit
    for key in ["storage", "loss", "peak"] {
        let q = v["quality"][key].as_f64().unwrap();
        assert!((0.0..1e-8).contains(&q), "quality {key} = {q}");
    }
    assert_eq!(v["quality"]["good"], true);
    assert!(v["termination"].is_string());

    let json = dir.path().join("fit.json");
    let coll = dir.path().join("collapse.csv");
    let out = run(&[
        "fit",
        input.to_str().unwrap(),
        "--model",
        "sls",
        "-o",
        json.to_str().unwrap(),
        "--collapse",
        coll.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let v2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v2["model"], "sls");
    let text = std::fs::read_to_string(&coll).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("omega,x,storage_scaled,loss_scaled"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 40);
    for r in rows {
        let x = r[1];
        assert!((x - r[0] * 2.5).abs() < 1e-6 * x);
        assert!((r[2] - (0.3 / 0.8 + x * x / (1.0 + x * x))).abs() < 1e-6);
        assert!((r[3] - x / (1.0 + x * x)).abs() < 1e-6);
    }
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
}

#[test]
fn fit_maxwell_one_is_sls_with_spring_e0() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("moduli.csv");
    write_sls(&input);
    let v = fit_json(&["fit", input.to_str().unwrap(), "--model", "maxwell:1"]);
    assert_eq!(v["model"], "maxwell:1");
    assert!((v["parameters"]["E0"].as_f64().unwrap() - 0.3).abs() < 1e-6);
    assert!(v.get("candidates").is_none());
}

/// `fit --model jeffreys` reports the parallel dashpot `eta_inf` with the
/// SLS constants; `auto` picks it on data with one and the SLS without.
#[test]
fn fit_jeffreys_reports_the_parallel_dashpot() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("moduli.csv");
    write_sls_with_dashpot(&input, 0.01);
    let file = input.to_str().unwrap();
    for model in ["jeffreys", "auto"] {
        let v = fit_json(&["fit", file, "--model", model]);
        assert_eq!(v["model"], "jeffreys", "--model {model}");
        let expected = [("E1", 0.8), ("E2", 0.3), ("eta1", 2.0), ("eta_inf", 0.01)];
        assert_parameters(&v, &expected);
        assert_eq!(v["quality"]["good"], true);
    }
    write_sls(&input);
    let v = fit_json(&["fit", file, "--model", "auto"]);
    assert_eq!(v["model"], "sls");
    let tried: Vec<&str> = v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["model"].as_str().unwrap())
        .collect();
    assert!(
        tried.contains(&"jeffreys") && tried.contains(&"burgers-jeffreys"),
        "{tried:?}"
    );
}

#[test]
fn slopes_writes_csv() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("power.csv");
    let mut s = String::from("omega,storage,loss\n");
    for w in [0.01f64, 0.03, 0.5, 2.0, 70.0] {
        s += &format!("{w:e},{:e},{:e}\n", 3.0 * w * w, 0.2 * w.powf(0.73));
    }
    std::fs::write(&input, s).unwrap();
    let output = dir.path().join("slopes.csv");
    let out = run(&[
        "slopes",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&output).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("omega,slope_storage,slope_loss"));
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (f[1] - 2.0).abs() < 1e-10 && (f[2] - 0.73).abs() < 1e-10,
            "{l}"
        );
    }
}

fn assert_one_line_error(out: &Output, needle: &str) {
    assert!(!out.status.success());
    // 1 for a failed command, 2 for a value its option's parser refuses
    // (`--model kelvin`, parsed by clap since `fit --model` is a ModelSpec)
    assert!(matches!(out.status.code(), Some(1 | 2)), "{:?}", out.status);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_csv_gives_one_line_error_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("bad.csv");
    std::fs::write(&input, "omega,storage,loss\n0.1,1,2\n-1,1,2\n").unwrap();
    let out = run(&["fit", input.to_str().unwrap(), "--model", "sls"]);
    assert_one_line_error(
        &out,
        &format!(
            "{}: line 3: non-positive frequency omega = -1",
            input.display()
        ),
    );
    let out = run(&["slopes", input.to_str().unwrap()]);
    assert_one_line_error(&out, "line 3: non-positive frequency");
}

#[test]
fn unknown_model_and_missing_file_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("moduli.csv");
    write_sls(&input);
    let out = run(&["fit", input.to_str().unwrap(), "--model", "kelvin"]);
    assert_one_line_error(&out, "unknown model `kelvin`");
    let out = run(&["fit", dir.path().join("nope.csv").to_str().unwrap()]);
    assert_one_line_error(&out, "nope.csv: cannot read");
    for model in ["burgers", "burgers-jeffreys"] {
        let out = run(&[
            "fit",
            input.to_str().unwrap(),
            "--model",
            model,
            "--collapse",
            dir.path().join("c.csv").to_str().unwrap(),
            "--collapse-subtract-spring",
        ]);
        assert_one_line_error(&out, &format!("model {model} has no parallel spring"));
        assert!(out.stdout.is_empty() && !dir.path().join("c.csv").exists());
    }
    let out = run(&[
        "fit",
        input.to_str().unwrap(),
        "--model",
        "sls",
        "-o",
        dir.path().join("no/such/dir/fit.json").to_str().unwrap(),
    ]);
    assert_one_line_error(&out, "cannot write");
}
