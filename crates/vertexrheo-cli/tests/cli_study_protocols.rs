//! Studies of protocol points: every kind runs, is stored and drawn; a
//! rerun resumes; an edited protocol parameter is named before anything is
//! written; shards merge byte for byte; bad protocol entries are refused
//! with one line.

mod common;

use common::{assert_same_files, bin, run_ok, write};

fn study(name: &str, t_max: &str) -> String {
    format!(
        r#"
name = "{name}"
[analysis]
modes = []
[[tissues]]
name = "hex"
kind = "hex"
nx = 3
p0 = [3.5, 3.6]
[[tissues]]
name = "fluid"
kind = "hex"
nx = 3
p0 = [3.9]
perturb = 0.05
seeds = [1]
[[protocols]]
name = "relax"
kind = "step"
values = [1e-7, 0.05]
[protocols.params]
t_max = {t_max}
points = 8
[[protocols]]
name = "creep"
kind = "creep"
[protocols.params]
t_max = 5.0
points = 8
[[protocols]]
name = "aqs"
kind = "quasistatic"
tissues = ["hex"]
[protocols.params]
strain_max = 0.2
steps = 4
[[protocols]]
name = "laos"
kind = "laos"
tissues = ["hex"]
[protocols.params]
amplitude_min = 0.01
amplitude_max = 0.1
points = 2
samples_per_cycle = 50
[[protocols]]
name = "flow"
kind = "flow"
tissues = ["fluid"]
[protocols.params]
rate_min = 0.05
rate_max = 0.1
points = 2
max_strain = 3.0
[[plots]]
kind = "relaxation"
protocol = "relax"
[[plots]]
kind = "creep"
protocol = "creep"
[[plots]]
kind = "stress-strain"
protocol = "aqs"
[[plots]]
kind = "yield"
protocol = "aqs"
[[plots]]
kind = "laos"
protocol = "laos"
[[plots]]
kind = "lissajous"
protocol = "laos"
[[plots]]
kind = "laos-onset"
protocol = "laos"
[[plots]]
kind = "flow-curve"
protocol = "flow"
"#
    )
}

#[test]
fn protocol_points_run_resume_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", &study("nl", "5.0"));
    let res = dir.path().join("res");
    let args = [
        "run",
        s.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
    ];
    let out = run_ok(&args, Some("2"));
    // 3 tissues x (2 step + 1 creep) + 2 x (aqs + laos) + 1 flow
    assert!(out.contains("14 points (14 computed"), "{out}");
    let root = res.join("nl");
    for name in ["relax", "creep", "aqs", "laos", "flow"] {
        let csv = std::fs::read_to_string(root.join(format!("data/protocol-{name}.csv"))).unwrap();
        assert!(
            csv.starts_with("family,p0,seed,predeform,value,x,y,linear,t1\n"),
            "{name}: {csv}"
        );
        assert!(csv.lines().count() > 2, "{name}");
    }
    let report = std::fs::read_to_string(root.join("report.md")).unwrap();
    assert!(
        report.contains("| relax | Step | shear | 6 | 0 |"),
        "{report}"
    );
    assert!(report.contains("exact linear response of the time-stepping scheme"));
    assert!(report.contains("Herschel"), "{report}");
    for k in 1..=8 {
        let n = std::fs::read_dir(root.join("figures"))
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with(&format!("{k:02}-"))
            })
            .count();
        assert_eq!(n, 2, "figure {k}: svg and png");
    }
    // a rerun computes nothing
    let out = run_ok(&args, Some("2"));
    assert!(
        out.contains("0 computed") || out.contains("(0 computed"),
        "{out}"
    );
    // shards merged equal the single run
    let many = dir.path().join("many");
    for k in ["1/2", "2/2"] {
        run_ok(
            &[
                "run",
                s.to_str().unwrap(),
                "--results",
                many.to_str().unwrap(),
                "--shard",
                k,
                "-q",
            ],
            None,
        );
    }
    run_ok(&["merge", many.join("nl").to_str().unwrap()], None);
    assert_same_files(&root, &many.join("nl"));
}

#[test]
fn an_edited_protocol_parameter_is_named_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let s = write(dir.path(), "s.toml", &study("ed", "5.0"));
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
    let before = common::files(&res.join("ed/protocols"));
    let s = write(dir.path(), "s.toml", &study("ed", "6.0"));
    let out = bin()
        .args([
            "run",
            s.to_str().unwrap(),
            "--results",
            res.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("protocol point"), "{err}");
    assert!(err.contains("protocol.params.t_max"), "{err}");
    assert_eq!(before, common::files(&res.join("ed/protocols")));
}

#[test]
fn bad_protocol_entries_are_refused_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = study("bad", "5.0");
    for (text, expect) in [
        (
            good.replace("kind = \"step\"", "kind = \"stretch\""),
            "unknown variant `stretch`",
        ),
        (
            good.replace(
                "t_max = 5.0\npoints = 8\n[[protocols]]\nname = \"aqs\"",
                "t_max = -5.0\npoints = 8\n[[protocols]]\nname = \"aqs\"",
            ),
            "t_max -5 must be finite",
        ),
        (
            good.replace("strain_max = 0.2", "strain_max = 0.2\nwobble = 1"),
            "unknown field `wobble`",
        ),
        (
            good.replace(
                "tissues = [\"fluid\"]",
                "tissues = [\"fluid\"]\nvalues = [0.1]",
            ),
            "takes no values",
        ),
        (
            good.replace(
                "protocol = \"aqs\"\n[[plots]]\nkind = \"yield\"",
                "protocol = \"relax\"\n[[plots]]\nkind = \"yield\"",
            ),
            "cannot draw protocol 'relax'",
        ),
        (
            good.replace(
                "kind = \"laos-onset\"\nprotocol = \"laos\"",
                "kind = \"laos-onset\"",
            ),
            "needs `protocol",
        ),
        (
            good.replace("name = \"creep\"\nkind", "name = \"relax\"\nkind"),
            "protocol name 'relax' used twice",
        ),
    ] {
        let s = write(dir.path(), "s.toml", &text);
        let out = bin()
            .args([
                "run",
                s.to_str().unwrap(),
                "--results",
                dir.path().join("r").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{expect}");
        assert_ne!(out.status.code(), Some(101), "panicked");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(expect), "{expect}: {err}");
    }
}
