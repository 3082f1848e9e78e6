//! Ensembles in `sweep` and `spectrum`: several files or `--seeds`.

mod common;
use common::*;

#[test]
fn ensemble_mean_and_sem_of_files_split_by_phase() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (i, (p0, perturb, seed)) in [(3.6, "0", "0"), (3.9, "0.01", "1"), (3.9, "0.01", "2")]
        .iter()
        .enumerate()
    {
        let f = dir.path().join(format!("t{i}.json"));
        let (code, _, err) = run(&[
            "tissue",
            "hex",
            "--nx",
            "4",
            "--p0",
            &p0.to_string(),
            "--perturb",
            perturb,
            "--seed",
            seed,
            "--relax",
            "-o",
            f.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        files.push(f.to_str().unwrap().to_string());
    }
    let members = dir.path().join("members.csv");
    let mut args = vec!["sweep"];
    args.extend(files.iter().map(String::as_str));
    args.extend([
        "--omega-min",
        "0.01",
        "--omega-max",
        "10",
        "--points",
        "4",
        "--split-phase",
        "--members",
        members.to_str().unwrap(),
    ]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("omega,storage,loss,storage_sem,loss_sem,members,phase\n"));
    let r = rows(&out);
    let solid: Vec<_> = r.iter().filter(|x| x[6] == "solid").collect();
    let fluid: Vec<_> = r.iter().filter(|x| x[6] == "fluid").collect();
    assert_eq!((solid.len(), fluid.len()), (4, 4), "{out}");
    assert!(solid
        .iter()
        .all(|x| x[5] == "1" && x[3].parse::<f64>().unwrap() == 0.0));
    assert!(fluid.iter().all(|x| x[5] == "2"));
    // the fluid mean and SEM follow from the members file
    let m = rows(&std::fs::read_to_string(&members).unwrap());
    for (k, f) in fluid.iter().enumerate() {
        let vals: Vec<f64> = m
            .iter()
            .filter(|x| x[1] == "fluid")
            .skip(k)
            .step_by(4)
            .map(|x| x[3].parse().unwrap())
            .collect();
        assert_eq!(vals.len(), 2);
        let mean = 0.5 * (vals[0] + vals[1]);
        let sem = (vals[0] - vals[1]).abs() / 2.0; // sd/sqrt(2) with sd = |a-b|/sqrt(2)
        assert!((f[1].parse::<f64>().unwrap() - mean).abs() <= 1e-12 * mean.abs());
        assert!((f[3].parse::<f64>().unwrap() - sem).abs() <= 1e-9 * mean.abs());
    }
}

#[test]
fn small_disordered_ensembles_are_solid_at_low_and_fluid_at_high_p0() {
    for (p0, expected) in [("3.5", 0.0), ("4.2", 1.0)] {
        let (code, out, err) = run(&[
            "spectrum",
            "--seeds",
            "1..4",
            "--tiling",
            "disordered",
            "--cells",
            "40",
            "--box",
            "6.32",
            "--p0",
            p0,
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["count"], 4);
        assert_eq!(
            v["fluid_fraction"].as_f64().unwrap(),
            expected,
            "p0 = {p0}: {out}"
        );
    }
}

#[test]
fn ensemble_input_errors() {
    let (code, _, err) = run(&["sweep", "--omega-min", "1", "--omega-max", "2"]);
    assert!(code != 0 && code != 101);
    assert!(err.contains("no tissue file given"), "{err}");
    let (code, _, err) = run(&["spectrum", "--seeds", "5..2"]);
    assert!(code != 0 && code != 101);
    assert!(err.contains("is empty"), "{err}");
}
