//! End-to-end tests of `flow` and `fit --model herschel-bulkley`.

mod common;
use common::*;

#[test]
fn flow_writes_the_flow_curve() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json").display().to_string();
    let (code, _, err) = run(&["tissue", "hex", "--nx", "3", "--p0", "3.6", "-o", &t]);
    assert_eq!(code, 0, "{err}");
    let out = dir.path().join("flow.csv").display().to_string();
    let (code, _, err) = run(&[
        "flow",
        &t,
        "--rates",
        "0.05..0.1",
        "--points",
        "2",
        "--max-strain",
        "3",
        "-o",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(
        csv.starts_with("rate,stress,stress_sem,t1_rate,viscosity,strain,time,converged,"),
        "{csv}"
    );
    let r = rows(&csv);
    assert_eq!(r.len(), 2);
    for (row, rate) in r.iter().zip([0.05, 0.1]) {
        let v: Vec<f64> = row.iter().map(|x| x.parse().unwrap()).collect();
        assert!((v[0] - rate).abs() < 1e-15);
        assert!(v.iter().all(|x| x.is_finite()));
        assert!((v[4] - v[1] / v[0]).abs() < 1e-12 * v[4].abs().max(1.0));
        assert!(v[5] <= 3.0 + 1e-9 && v[5] >= 2.0, "strain {}", v[5]);
    }
    assert_one_line_error(
        &["flow", &t, "--rates", "1..0.1"],
        "is empty (start above end)",
    );
}

#[test]
fn fit_herschel_bulkley_reads_a_flow_csv() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flow.csv");
    let mut csv = String::from("rate,stress,stress_sem,t1_rate,viscosity\n");
    for k in 0..10 {
        let r = 10f64.powf(-3.0 + 0.3 * k as f64);
        let s = 0.02 + 0.5 * r.powf(0.4);
        csv.push_str(&format!("{r:e},{s:e},{:e},0,{:e}\n", 1e-3 * s, s / r));
    }
    std::fs::write(&path, csv).unwrap();
    let p = path.display().to_string();
    let (code, out, err) = run(&["fit", &p, "--model", "herschel-bulkley"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "herschel-bulkley");
    assert_eq!(v["weighting"], "sem");
    assert_eq!(v["good"], true);
    for (name, x) in [("sigma_y", 0.02), ("k", 0.5), ("n", 0.4)] {
        let got = v["parameters"][name].as_f64().unwrap();
        assert!((got - x).abs() < 1e-6 * x, "{name} {got}");
        assert!(v["stderr"][name].is_number() || v["stderr"][name].is_null());
    }
    for key in ["aic", "bic", "rms_relative_residual", "converged"] {
        assert!(!v[key].is_null(), "{key}");
    }
    let (code, out, err) = run(&["fit", &p, "--model", "flow-auto"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "herschel-bulkley");
    assert_eq!(v["candidates"].as_array().unwrap().len(), 3);
}

/// Rates that did not reach the steady state (`converged = 0`) are left
/// out of the fit: a start-up transient is not a flow stress.
#[test]
fn fit_leaves_out_rates_without_a_steady_state() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flow.csv");
    let mut csv = String::from("rate,stress,stress_sem,converged\n");
    for k in 0..10 {
        let r = 10f64.powf(-3.0 + 0.3 * k as f64);
        let s = 0.02 + 0.5 * r.powf(0.4);
        csv.push_str(&format!("{r:e},{s:e},{:e},1\n", 1e-3 * s));
    }
    // a transient far off the curve, flagged
    csv.push_str("5e-3,10.0,1e-3,0\n");
    std::fs::write(&path, csv).unwrap();
    let p = path.display().to_string();
    let (code, out, err) = run(&["fit", &p, "--model", "herschel-bulkley"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["n_points"], 10);
    let n = v["parameters"]["n"].as_f64().unwrap();
    assert!((n - 0.4).abs() < 1e-6, "n {n}");
}
