//! End-to-end tests of `tissue disordered` and `render`.

mod common;
use common::*;

#[test]
fn disordered_relax_render_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json");
    let ts = t.to_str().unwrap();
    let (code, _, err) = run(&[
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
        "--relax",
        "-o",
        ts,
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&t).unwrap()).unwrap();
    assert_eq!(v["provenance"]["generator"], "disordered");
    let relax = &v["provenance"]["options"]["relax"];
    assert!(relax["max_force"].as_f64().unwrap() <= 1e-12);
    assert_eq!(relax["t1_threshold"], 0.01);
    assert!(relax["report"]["rounds"].as_u64().unwrap() >= 1);
    // measurement of the written file works
    let (code, out, err) = run(&["measure", ts]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("cells") || out.contains("area"), "{out}");
    for ext in ["svg", "png", "vtp"] {
        let o = dir.path().join(format!("t.{ext}"));
        let (code, _, err) = run(&["render", ts, "-o", o.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(std::fs::metadata(&o).unwrap().len() > 100);
    }
    let png = std::fs::read(dir.path().join("t.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn disordered_defaults_are_the_papers() {
    let (code, out, err) = run(&["tissue", "disordered"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let o = &v["provenance"]["options"];
    assert_eq!(o["cells"], 200);
    assert_eq!(o["side"], 15.0);
    assert_eq!(o["a0_input_units"], 1.125);
    assert!((o["exclusion_distance"].as_f64().unwrap() - 0.5 * 15.0 / 200f64.sqrt()).abs() < 1e-12);
}

#[test]
fn bad_options_are_one_line_errors() {
    assert_one_line_error(
        &["tissue", "disordered", "--cells", "2"],
        "at least 3 cells",
    );
    assert_one_line_error(
        &["tissue", "disordered", "--box", "0"],
        "must be finite and > 0",
    );
    assert_one_line_error(
        &["tissue", "disordered", "--box", "-3"],
        "must be finite and > 0",
    );
    assert_one_line_error(
        &[
            "tissue",
            "disordered",
            "--exclusion",
            "1.2",
            "--max-attempts",
            "5000",
        ],
        "random sequential addition jams",
    );
    assert_one_line_error(
        &["tissue", "disordered", "--exclusion", "-1"],
        "invalid value '-1' for '--exclusion <EXCLUSION>'",
    );
    assert_one_line_error(&["tissue", "disordered", "--p0", "-1"], "p0");
    assert_one_line_error(&["tissue", "disordered", "--cells", "x"], "invalid value");
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.json");
    let (code, _, _) = run(&[
        "tissue",
        "disordered",
        "--cells",
        "20",
        "--box",
        "5",
        "-o",
        t.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let ts = t.to_str().unwrap();
    let bmp = dir.path().join("t.bmp");
    assert_one_line_error(
        &["render", ts, "-o", bmp.to_str().unwrap()],
        "unknown image format",
    );
    let svg = dir.path().join("t.svg");
    assert_one_line_error(
        &["render", ts, "-o", svg.to_str().unwrap(), "--scale", "0"],
        "scale",
    );
    assert_one_line_error(
        &["render", "/nonexistent/t.json", "-o", svg.to_str().unwrap()],
        "nonexistent",
    );
}

#[test]
fn several_frames_render_to_a_pvd_series() {
    let dir = tempfile::tempdir().unwrap();
    let mut inputs = Vec::new();
    for seed in ["1", "2"] {
        let t = dir.path().join(format!("t{seed}.json"));
        let (code, _, err) = run(&[
            "tissue",
            "disordered",
            "--cells",
            "30",
            "--box",
            "5.809475",
            "--seed",
            seed,
            "--p0",
            "3.7",
            "-o",
            t.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        inputs.push(t.to_str().unwrap().to_string());
    }
    let pvd = dir.path().join("series.pvd");
    let mut args = vec!["render"];
    args.extend(inputs.iter().map(|s| s.as_str()));
    args.extend(["-o", pvd.to_str().unwrap()]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&pvd).unwrap();
    assert!(
        text.contains("series_0000.vtp") && text.contains("series_0001.vtp"),
        "{text}"
    );
    for i in 0..2 {
        let vtp = std::fs::read_to_string(dir.path().join(format!("series_{i:04}.vtp"))).unwrap();
        assert!(vtp.contains("NumberOfPolys=\"30\""));
    }
    // several inputs need a series output
    let svg = dir.path().join("two.svg");
    let mut args = vec!["render"];
    args.extend(inputs.iter().map(|s| s.as_str()));
    args.extend(["-o", svg.to_str().unwrap()]);
    assert_one_line_error(&args, "need a .pvd output");
    assert!(!svg.exists());
}

/// A long relaxation logs its progress with `-v` (FIRE iterations, largest
/// force, T1s) and says nothing without it when stderr is not a terminal.
#[test]
fn relax_logs_progress_with_verbose() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.json").display().to_string();
    let args = [
        "tissue",
        "disordered",
        "--cells",
        "400",
        "--box",
        "20",
        "--seed",
        "1",
        "--p0",
        "3.85",
        "--relax",
        "-o",
        &out,
    ];
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    // FIRE alone up to 20000 iterations (by default it hands over to the
    // Newton polish after 5000), so that a FIRE log line is due
    let mut verbose = args.to_vec();
    verbose.extend(["-v", "--newton-after", "20000"]);
    let (code, _, err) = run(&verbose);
    assert_eq!(code, 0, "{err}");
    // the memory estimate up front, then the progress
    let mut lines = err.lines();
    let estimate = lines.next().unwrap_or_default();
    assert!(
        estimate.starts_with("relaxing 400 cells: estimated memory ") && estimate.ends_with("MB"),
        "{err}"
    );
    let first = lines.next().unwrap_or_default();
    assert!(
        first.starts_with("relaxing 400 cells: 10000 FIRE iterations, max force "),
        "{err}"
    );
    assert!(first.contains(" T1s, "), "{first}");
}

/// The relaxation's memory estimate (Newton polish on the sparse Hessian)
/// is checked before anything is built.
#[test]
fn relaxing_beyond_the_memory_limit_is_refused_up_front() {
    let (code, out, err) = run(&[
        "tissue",
        "disordered",
        "--cells",
        "100000",
        "--relax",
        "--memory-limit",
        "100M",
    ]);
    assert_ne!(code, 0);
    assert!(out.is_empty());
    assert!(
        err.contains("relaxing a disordered tiling of 100000 cells needs about")
            && err.contains("more than the limit of 100.0 MB"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}
