//! Studies: run, resume after SIGKILL, shards + merge, thread-count
//! independence, and bad study files.

mod common;

use common::{assert_same_files as assert_same, bin, files, run_ok, write};
use std::path::Path;
use std::process::Stdio;

/// The start of a small study: its frequencies and the hexagonal solids
/// `solid` (p0 = 3.5, 3.6).
fn solid_study(name: &str) -> String {
    format!(
        r#"
name = "{name}"
description = "test study"
[frequencies]
min = 1e-3
max = 1e2
points = 10
[[tissues]]
name = "solid"
kind = "hex"
nx = 3
p0 = [3.5, 3.6]
"#
    )
}

/// A small study: hexagonal solids and perturbed fluid minima, both modes.
fn small_study(name: &str, fluid_seeds: &str) -> String {
    solid_study(name)
        + &format!(
            r#"[[tissues]]
name = "fluid"
kind = "hex"
nx = 4
p0 = [3.85, 3.95]
perturb = 0.02
seeds = {fluid_seeds}
[analysis]
modes = ["shear", "bulk"]
[[plots]]
kind = "moduli"
tissues = ["solid"]
[[plots]]
kind = "springs"
[[plots]]
kind = "fluid-fraction"
[[plots]]
kind = "dos"
[[plots]]
kind = "slopes"
tissues = ["solid"]
[[plots]]
kind = "springs"
name = "springs-total"
total = true
"#
        )
}

#[test]
fn study_writes_data_figures_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", &small_study("small", "[1]"));
    let res = dir.path().join("results");
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            res.to_str().unwrap(),
            "-q",
        ],
        None,
    );
    let root = res.join("small");
    for f in [
        "study.toml",
        "report.md",
        "data/solid-shear.csv",
        "data/solid-shear-mean.csv",
        "data/solid-shear-fits.csv",
        "data/fluid-bulk-fits.csv",
        "data/phases.csv",
        "figures/01-moduli-solid-shear.png",
        "figures/01-moduli-solid-shear.svg",
    ] {
        assert!(root.join(f).exists(), "missing {f}");
    }
    let report = std::fs::read_to_string(root.join("report.md")).unwrap();
    assert!(
        report.contains("| solid | 3.6 | none | solid | 1 | sls |"),
        "{report}"
    );
    // the local exponent of G'' of the exact SLS falls from 1 to -1 without
    // an anomalous plateau, and the report says so (with the phase)
    assert!(
        report.contains("`solid` p0 = 3.500 (solid): no plateau of d ln G''/d ln w"),
        "{report}"
    );
    // `total = true` adds E1 + E2 to the springs figure
    let svg = std::fs::read_to_string(root.join("figures/springs-total.svg")).unwrap();
    assert!(svg.contains("E1 + E2 solid"), "no E1 + E2 curve");
    let plain = std::fs::read_to_string(root.join("figures/02-springs-all-shear.svg")).unwrap();
    assert!(!plain.contains("E1 + E2 solid"));
    // the moduli figure says what its error bars are (default: as the paper)
    assert!(
        report.contains(
            "- Error bars: standard deviation across the members (seeds) of each ensemble."
        ),
        "{report}"
    );
    let means = std::fs::read_to_string(root.join("data/solid-shear-mean.csv")).unwrap();
    assert!(
        means.starts_with("omega,storage,loss,storage_sem,loss_sem,p0,predeform,phase,members,storage_sd,loss_sd\n"),
        "{means}"
    );
    // the hexagonal solid is an exact SLS with E2 = 2/3 G_affine
    let fits = std::fs::read_to_string(root.join("data/solid-shear-fits.csv")).unwrap();
    assert!(
        fits.starts_with("p0,predeform,phase,members,model,rms_log_residual,rms_rel_storage,rms_rel_loss,peak_error,good_fit,E1,E1_stderr,E2,"),
        "{fits}"
    );
    // an exact fit is a good one
    for row in fits.lines().skip(1) {
        let cols: Vec<&str> = row.split(',').collect();
        assert_eq!(cols[9], "true", "{row}");
        for c in &cols[6..=8] {
            assert!(c.parse::<f64>().unwrap() < 1e-6, "{row}");
        }
    }
    let phases = std::fs::read_to_string(root.join("data/phases.csv")).unwrap();
    assert!(phases.contains("solid,3.5,none,1,0,0,0"), "{phases}");
    assert!(phases.contains("fluid,3.95,none,1,1,0,1"), "{phases}");
    // rerunning skips everything and leaves the files as they were
    let before = files(&root);
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            res.to_str().unwrap(),
            "-q",
        ],
        None,
    );
    assert_eq!(before, files(&root));
}

/// A study fitting `jeffreys` stores the parallel dashpot: `eta_inf` and
/// its standard error are columns of the fits CSV, and the dashpots figure
/// draws it. The hexagonal solid has no internal dissipation, so `eta_inf`
/// is at its lower bound, `1e-9 max|G*|/omega_max`, i.e. zero.
#[test]
fn a_study_fitting_jeffreys_reports_eta_inf() {
    let dir = tempfile::tempdir().unwrap();
    let study = solid_study("jeffreys")
        + r#"[analysis]
modes = ["shear"]
fit_solid = { shear = "jeffreys", bulk = "spring" }
[[plots]]
kind = "dashpots"
"#;
    let s = write(dir.path(), "s.toml", &study);
    let res = dir.path().join("results");
    let args = [
        "run",
        s.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
        "-q",
    ];
    run_ok(&args, None);
    let root = res.join("jeffreys");
    let fits = std::fs::read_to_string(root.join("data/solid-shear-fits.csv")).unwrap();
    let mut lines = fits.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert_eq!(row[col("model")], "jeffreys");
    assert_eq!(header[col("eta_inf") + 1], "eta_inf_stderr");
    let eta_inf: f64 = row[col("eta_inf")].parse().unwrap();
    let eta1: f64 = row[col("eta1")].parse().unwrap();
    assert!(eta_inf > 0.0 && eta_inf < 1e-9 * eta1, "{fits}");
    let svg = std::fs::read_to_string(root.join("figures/01-dashpots-all-shear.svg")).unwrap();
    assert!(svg.contains("eta_inf solid") && svg.contains("eta1 solid"));
}

/// The dissipation fields of a study family reach its points and not its
/// tissues: the bulk points of a honeycomb with junction viscosity carry
/// the closed-form `eta_inf = gJ/sqrt(3)` in their mode elements, the
/// family without it shares its (cached) tissues, and the elements figure
/// is drawn.
#[test]
fn study_dissipation_fields_reach_the_points() {
    let dir = tempfile::tempdir().unwrap();
    let study = solid_study("dissipation")
        + r#"[[tissues]]
name = "viscous"
kind = "hex"
nx = 3
p0 = [3.5, 3.6]
junction_viscosity = 0.6
[analysis]
modes = ["bulk"]
fit_solid = { shear = "auto", bulk = "auto" }
[[plots]]
kind = "elements"
mode = "bulk"
[[plots]]
kind = "moduli"
mode = "bulk"
"#;
    let s = write(dir.path(), "s.toml", &study);
    let res = dir.path().join("results");
    let out = run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            res.to_str().unwrap(),
        ],
        None,
    );
    let root = res.join("dissipation");
    let mut etas = Vec::new();
    for e in std::fs::read_dir(root.join("points")).unwrap() {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
        let fam = v["key"]["tissue"]["family"].as_str().unwrap().to_string();
        etas.push((fam, v["elements"]["eta_inf"].as_f64().unwrap()));
    }
    assert_eq!(etas.len(), 4, "{etas:?}");
    for (fam, eta) in etas {
        let want = if fam == "viscous" {
            0.6 / 3f64.sqrt()
        } else {
            0.0
        };
        assert!((eta - want).abs() < 1e-10, "{fam}: eta_inf {eta} vs {want}");
    }
    assert!(out.contains("4 points"), "{out}");
    // the two families have the same tissue definitions (the dissipation is
    // not part of them): the stored tissues carry equal digests pairwise
    let mut digests: Vec<String> = std::fs::read_dir(root.join("tissues"))
        .unwrap()
        .map(|e| {
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(e.unwrap().path()).unwrap()).unwrap();
            v["provenance"]["options"]["digest"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    digests.sort();
    assert_eq!(digests.len(), 4);
    assert!(
        digests[0] == digests[1] && digests[2] == digests[3],
        "{digests:?}"
    );
    assert!(root.join("figures/01-elements-all-bulk.svg").exists());
}

#[test]
fn three_shards_merged_equal_one_run_and_threads_do_not_matter() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", &small_study("sharded", "[1, 2]"));
    let one = dir.path().join("one");
    let many = dir.path().join("many");
    let single_thread = dir.path().join("single");
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            one.to_str().unwrap(),
            "-q",
        ],
        Some("2"),
    );
    for k in 1..=3 {
        let shard = format!("{k}/3");
        run_ok(
            &[
                "run",
                s.to_str().unwrap(),
                "--results",
                many.to_str().unwrap(),
                "--shard",
                &shard,
                "-q",
            ],
            Some("2"),
        );
    }
    assert!(
        !many.join("sharded/report.md").exists(),
        "a shard must not merge"
    );
    run_ok(&["merge", many.join("sharded").to_str().unwrap()], None);
    assert_same(&one.join("sharded"), &many.join("sharded"));
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            single_thread.to_str().unwrap(),
            "-q",
        ],
        Some("1"),
    );
    assert_same(&one.join("sharded"), &single_thread.join("sharded"));
}

/// `plan` prints one line per shard and the tissue assignment; each shard
/// of a run stores exactly the tissues the plan gives it, and the shards
/// together hold every tissue once.
#[test]
fn plan_lists_the_assignment_that_shards_use() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", &small_study("planned", "[1, 2, 3]"));
    let (code, out, err) =
        common::run(&["plan", s.to_str().unwrap(), "--shards", "2", "--tissues"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("over 2 shard(s) the slowest takes"), "{out}");
    let assigned: Vec<(String, String)> = out
        .lines()
        .skip_while(|l| !l.starts_with("tissue\t"))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f[0].to_string(), f[1].to_string())
        })
        .collect();
    assert!(!assigned.is_empty(), "{out}");
    for k in 1..=2 {
        let res = dir.path().join(format!("r{k}"));
        let shard = format!("{k}/2");
        run_ok(
            &[
                "run",
                s.to_str().unwrap(),
                "--results",
                res.to_str().unwrap(),
                "--shard",
                &shard,
                "-q",
            ],
            None,
        );
        let mut stored: Vec<String> = std::fs::read_dir(res.join("planned/tissues"))
            .unwrap()
            .map(|e| {
                e.unwrap()
                    .file_name()
                    .to_string_lossy()
                    .replace(".json", "")
            })
            .filter(|n| !n.starts_with('.'))
            .collect();
        stored.sort();
        let mut want: Vec<String> = assigned
            .iter()
            .filter(|(_, sh)| *sh == shard)
            .map(|(t, _)| t.clone())
            .collect();
        want.sort();
        assert_eq!(stored, want, "shard {shard}");
    }
    let (code, _, err) = common::run(&["plan", s.to_str().unwrap(), "--shards", "0"]);
    assert_ne!(code, 0);
    assert!(err.contains("--shards must be at least 1"), "{err}");
}

#[test]
fn sigkill_halfway_then_resume_equals_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(
        dir.path(),
        "s.toml",
        &small_study("killed", "[1, 2, 3, 4, 5, 6, 7, 8]"),
    );
    let reference = dir.path().join("reference");
    let killed = dir.path().join("killed");
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            reference.to_str().unwrap(),
            "-q",
        ],
        Some("1"),
    );
    let total = std::fs::read_dir(reference.join("killed/points"))
        .unwrap()
        .count();
    let mut child = bin()
        .args([
            "run",
            s.to_str().unwrap(),
            "--results",
            killed.to_str().unwrap(),
            "-q",
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let points = killed.join("killed/points");
    let done = |p: &Path| {
        std::fs::read_dir(p)
            .map(|d| {
                d.flatten()
                    .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
                    .count()
            })
            .unwrap_or(0)
    };
    let start = std::time::Instant::now();
    while done(&points) < 2 && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let finished = done(&points);
    assert!(
        finished >= 2 && finished < total,
        "killed after {finished} of {total} points"
    );
    assert!(!killed.join("killed/report.md").exists());
    // every point file present is complete JSON
    for e in std::fs::read_dir(&points).unwrap().flatten() {
        if !e.file_name().to_string_lossy().starts_with('.') {
            let text = std::fs::read_to_string(e.path()).unwrap();
            serde_json::from_str::<serde_json::Value>(&text).unwrap();
        }
    }
    run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            killed.to_str().unwrap(),
            "-q",
        ],
        Some("1"),
    );
    assert_same(&reference.join("killed"), &killed.join("killed"));
}

fn run_err(args: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    assert!(!out.status.success());
    assert_ne!(out.status.code(), Some(101), "panicked");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err
}

#[test]
fn bad_study_files_name_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let good = small_study("bad", "[1]");
    let cases = [
        (
            good.replace("nx = 3", "nx = 3\ncolour = 1"),
            "unknown field `colour`",
        ),
        (
            good.replace("p0 = [3.5, 3.6]", "p0 = [3.5, -3.6]"),
            "must be finite and > 0",
        ),
        (
            good.replace("min = 1e-3", "min = 0.0"),
            "must be finite and > 0",
        ),
        (
            good.replace(
                "perturb = 0.02",
                "perturb = 0.02\npredeform = [\"twist:1\"]",
            ),
            "unknown pre-deformation",
        ),
        (
            good.replace("modes = [\"shear\", \"bulk\"]", "modes = [\"twist\"]"),
            "unknown variant",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{i}.toml"), text);
        let err = run_err(&[
            "run",
            p.to_str().unwrap(),
            "--results",
            dir.path().to_str().unwrap(),
        ]);
        assert!(err.contains(expected), "{err}");
        assert!(
            err.contains("line") && err.contains("column"),
            "no position: {err}"
        );
    }
    let p = write(
        dir.path(),
        "unknown.toml",
        &good.replace("tissues = [\"solid\"]", "tissues = [\"nope\"]"),
    );
    let err = run_err(&[
        "run",
        p.to_str().unwrap(),
        "--results",
        dir.path().to_str().unwrap(),
    ]);
    assert!(err.contains("unknown tissue family 'nope'"), "{err}");
    let err = run_err(&["run", "/nonexistent.toml"]);
    assert!(err.contains("cannot read"), "{err}");
    let err = run_err(&["merge", dir.path().join("nothing").to_str().unwrap()]);
    assert!(err.contains("cannot read"), "{err}");
}
