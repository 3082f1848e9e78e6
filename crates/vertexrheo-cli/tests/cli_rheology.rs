//! End-to-end tests of `sweep`, `spectrum` and `bench`.

mod common;
use common::*;

fn hex(dir: &std::path::Path, name: &str, extra: &[&str]) -> String {
    let p = dir.join(name).display().to_string();
    let mut args = vec!["tissue", "hex", "--nx", "3", "--p0", "3.6", "-o", &p];
    args.extend_from_slice(extra);
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    p
}

#[test]
fn linear_and_time_sweeps_agree() {
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "t.json", &[]);
    let lin = dir.path().join("lin.csv").display().to_string();
    let tim = dir.path().join("time.csv").display().to_string();
    let blocks = dir.path().join("blocks.csv").display().to_string();
    let common = ["--omega-min", "1", "--omega-max", "3", "--points", "2"];
    let mut a = vec!["sweep", &t, "--method", "linear", "--discrete", "-o", &lin];
    a.extend_from_slice(&common);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let mut a = vec![
        "sweep", &t, "--method", "time", "--tol", "1e-9", "--blocks", &blocks, "-o", &tim,
    ];
    a.extend_from_slice(&common);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let lin = std::fs::read_to_string(&lin).unwrap();
    let tim = std::fs::read_to_string(&tim).unwrap();
    assert!(lin.starts_with(
        "omega,storage,loss,method,dt,cycles,converged,last_change,dissipative_storage,dissipative_loss\n"
    ));
    assert!(tim.starts_with("omega,storage,loss,"));
    let (l, t) = (rows(&lin), rows(&tim));
    assert_eq!((l.len(), t.len()), (2, 2));
    for (a, b) in l.iter().zip(&t) {
        assert_eq!(a[0], b[0]);
        assert_eq!(a[3], "linear-krylov");
        assert_eq!(b[3], "time");
        assert_eq!(a[4], b[4], "same time step");
        assert_eq!(b[6], "true");
        for k in [1, 2] {
            let (x, y): (f64, f64) = (a[k].parse().unwrap(), b[k].parse().unwrap());
            assert!((x - y).abs() < 1e-6 * x.abs().max(1e-3), "{x} vs {y}");
        }
    }
    let blocks = std::fs::read_to_string(&blocks).unwrap();
    assert!(blocks.starts_with("omega,block,storage,loss,rel_change\n"));
    assert!(blocks.lines().count() > 3);
}

/// `--sample before` (the paper code's ordering): the time domain matches
/// `--method linear --discrete --sample before`, which differs from the
/// default `after` response.
#[test]
fn sampling_before_the_update_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "t.json", &[]);
    let common = ["--omega-min", "1", "--omega-max", "1", "--points", "1"];
    let sweep = |name: &str, args: &[&str]| -> Vec<f64> {
        let out = dir.path().join(name).display().to_string();
        let mut a = vec!["sweep", t.as_str(), "-o", out.as_str()];
        a.extend_from_slice(args);
        a.extend_from_slice(&common);
        let (code, _, err) = run(&a);
        assert_eq!(code, 0, "{err}");
        let r = rows(&std::fs::read_to_string(&out).unwrap());
        vec![r[0][1].parse().unwrap(), r[0][2].parse().unwrap()]
    };
    let before = sweep(
        "lb.csv",
        &["--method", "linear", "--discrete", "--sample", "before"],
    );
    let after = sweep("la.csv", &["--method", "linear", "--discrete"]);
    let time = sweep(
        "tb.csv",
        &["--method", "time", "--sample", "before", "--tol", "1e-9"],
    );
    assert!(
        (before[1] - after[1]).abs() > 1e-3 * after[1],
        "{before:?} {after:?}"
    );
    for k in 0..2 {
        assert!(
            (time[k] - before[k]).abs() < 1e-6 * before[k],
            "{time:?} vs {before:?}"
        );
    }
}

#[test]
fn spectrum_json_has_the_documented_fields() {
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "t.json", &[]);
    let (code, out, err) = run(&["spectrum", &t, "--mode", "bulk"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "eigenvalues",
        "translation_modes",
        "zero_modes",
        "zero_mode_tolerance",
        "lambda_min_nontrivial",
        "phase",
        "dos",
        "relaxation_spectrum",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["phase"], "solid");
    assert_eq!(v["translation_modes"], 2);
    assert_eq!(v["zero_modes"], 0);
    assert!(v["dos"]["omega"].is_array() && v["dos"]["cumulative"].is_array());
    assert!(v["relaxation_spectrum"]["tau"].is_array());
    assert!(v["relaxation_spectrum"]["weight"].is_array());
}

#[test]
fn sweep_refuses_a_tissue_that_is_not_force_free() {
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "p.json", &["--perturb", "0.001", "--seed", "2"]);
    let args = [
        "sweep",
        &t,
        "--omega-min",
        "1",
        "--omega-max",
        "2",
        "--points",
        "2",
    ];
    let (code, out, err) = run(&args);
    assert!(code != 0 && code != 101, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("not force-free") && err.contains("vertexrheo relax"));
    assert!(out.is_empty());
}

#[test]
fn bench_reports_its_figures() {
    let (code, out, err) = run(&["bench", "--nx", "3"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["cells"], 12);
    assert!(v["vertex_steps_per_second"].as_f64().unwrap() > 0.0);
    assert!(v["linear_sweep_seconds"].as_f64().unwrap() >= 0.0);
    let single = &v["time_domain_single_thread"];
    assert_eq!(single["threads"], 1);
    for key in ["ns_per_vertex_step", "force_ns", "update_ns"] {
        assert!(single[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(single["stress_ns"].as_f64().unwrap().is_finite());
    let (code, out, err) = run(&["bench", "--nx", "3", "--no-linear", "--no-time"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["linear_sweep_seconds"].is_null() && v["vertex_steps_per_second"].is_null());
    // every back end on the same sweep; auto takes Krylov (substrate
    // friction), which agrees with the dense modal sum
    let (code, out, err) = run(&["bench", "--nx", "4", "--no-time", "--backends"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["linear_method"], "krylov");
    let b = &v["linear_backends"];
    for m in ["dense", "sparse", "krylov"] {
        assert!(b[m]["seconds"].as_f64().unwrap() >= 0.0, "{m}");
    }
    assert!(b["dense"]["max_relative_difference"].is_null());
    for m in ["sparse", "krylov"] {
        let d = b[m]["max_relative_difference"].as_f64().unwrap();
        assert!(d < 1e-9, "{m}: {d}");
    }
}

/// `creep`: the time domain equals the exact discrete response
/// (`--method linear --discrete`), the summary gives the linear limits.
#[test]
fn creep_time_and_linear_discrete_agree() {
    let dir = tempfile::tempdir().unwrap();
    let t = hex(dir.path(), "t.json", &[]);
    let tim = dir.path().join("time.csv").display().to_string();
    let lin = dir.path().join("lin.csv").display().to_string();
    let sum = dir.path().join("s.json").display().to_string();
    let common = ["--t-max", "5", "--points", "5"];
    let mut a = vec!["creep", &t, "--summary", &sum, "-o", &tim];
    a.extend_from_slice(&common);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let mut a = vec!["creep", &t, "--method", "linear", "--discrete", "-o", &lin];
    a.extend_from_slice(&common);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let (tim, lin) = (
        std::fs::read_to_string(&tim).unwrap(),
        std::fs::read_to_string(&lin).unwrap(),
    );
    let header = "time,compliance,strain,strain_rate,held_stress,method,t1_events\n";
    assert!(tim.starts_with(header) && lin.starts_with(header));
    let (t, l) = (rows(&tim), rows(&lin));
    assert_eq!((t.len(), l.len()), (5, 5));
    for (a, b) in t.iter().zip(&l) {
        assert_eq!(a[0], b[0]);
        assert_eq!((a[5].as_str(), b[5].as_str()), ("time", "linear-discrete"));
        for k in [1, 3] {
            let (x, y): (f64, f64) = (a[k].parse().unwrap(), b[k].parse().unwrap());
            assert!((x - y).abs() < 1e-6 * x.abs(), "{x} vs {y}");
        }
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sum).unwrap()).unwrap();
    assert_eq!(s["end"], "completed");
    let j0 = s["linear"]["glassy_compliance"].as_f64().unwrap();
    assert!(j0 > 0.0 && s["linear"]["zero_shear_viscosity"].is_null());
}

#[test]
fn spectrum_lowest_and_kpm_agree_with_the_dense_summary() {
    // a relaxed 40-cell disordered tiling at p0 = 3.71 (a solid)
    let gen = [
        "--seeds",
        "1",
        "--cells",
        "40",
        "--box",
        "6.3245553",
        "--p0",
        "3.71",
    ];
    let mut dense = vec!["spectrum"];
    dense.extend_from_slice(&gen);
    let (code, out, err) = run(&dense);
    assert_eq!(code, 0, "{err}");
    let d: serde_json::Value = serde_json::from_str(&out).unwrap();
    let l1 = d["members"][0]["lambda_min_nontrivial"].as_f64().unwrap();
    let mut partial = vec!["spectrum", "--lowest", "5", "--kpm", "--moments", "400"];
    partial.extend_from_slice(&gen);
    let (code, out, err) = run(&partial);
    assert_eq!(code, 0, "{err}");
    let p: serde_json::Value = serde_json::from_str(&out).unwrap();
    let low = p["lowest"]["eigenvalues"].as_array().unwrap();
    assert_eq!(low.len(), 5);
    let got = low[0].as_f64().unwrap();
    assert!((got - l1).abs() <= 1e-8 * l1, "{got} vs {l1}");
    // the KPM count reaches every non-trivial mode at the top of its grid
    let counts = p["kpm"]["count"].as_array().unwrap();
    let modes = p["kpm"]["modes"].as_f64().unwrap();
    let top = counts.last().unwrap().as_f64().unwrap();
    assert!((top - modes).abs() < 0.05 * modes, "{top} vs {modes}");
}
