//! The figure kinds that read stored tissues (snapshot, overlay, procedure,
//! phase diagram, stress signal, blocks, model comparison), collections of
//! studies (`include`) and the shared cache.

mod common;

use common::{assert_same_files, bin, write};

fn run_ok(args: &[&str]) -> String {
    common::run_ok(args, None)
}

const FIGURES: &str = r#"
name = "kinds"
[frequencies]
min = 1e-3
max = 1e2
points = 12
[[tissues]]
name = "solid"
kind = "hex"
nx = 5
p0 = [3.6]
[[tissues]]
name = "fluid"
kind = "hex"
nx = 5
p0 = [3.9]
perturb = 0.02
seeds = [1, 2]
[[tissues]]
name = "dis"
kind = "disordered"
cells = 30
box = 5.809475
p0 = [3.7]
seeds = [1]
[[tissues]]
name = "biaxial"
kind = "hex"
nx = 5
p0 = [3.5, 3.8]
predeform = ["biaxial:0.98", "biaxial:1.02"]
[analysis]
modes = ["shear"]
[[plots]]
kind = "snapshot"
name = "snap"
tissues = ["solid", "dis"]
[[plots]]
kind = "overlay"
name = "overlay"
tissues = ["solid", "fluid"]
strain = 0.3
[[plots]]
kind = "procedure"
name = "procedure"
[[plots]]
kind = "phase-diagram"
name = "phase"
tissues = ["biaxial"]
[[plots]]
kind = "stress-signal"
name = "signal"
tissues = ["solid", "fluid"]
omega = 1.0
cycles = 6
[[plots]]
kind = "blocks"
name = "blocks"
tissues = ["solid"]
omega = 1.0
[[plots]]
kind = "fits"
name = "fits"
tissues = ["fluid"]
models = ["burgers", "maxwell-fluid:3"]
[[plots]]
kind = "moduli"
name = "solid-only"
tissues = ["solid", "fluid"]
phase = "solid"
[[plots]]
kind = "moduli"
name = "nothing"
tissues = ["solid"]
phase = "fluid"
"#;

#[test]
fn every_tissue_figure_kind_is_drawn_with_its_key_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "kinds.toml", FIGURES);
    let res = dir.path().join("res");
    run_ok(&[
        "run",
        s.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
        "-q",
    ]);
    let root = res.join("kinds");
    for stem in [
        "snap",
        "overlay",
        "procedure",
        "phase",
        "signal",
        "blocks",
        "fits",
    ] {
        for ext in ["svg", "png"] {
            let p = root.join(format!("figures/{stem}.{ext}"));
            assert!(p.exists(), "{} missing", p.display());
        }
    }
    let vtp = std::fs::read_to_string(root.join("snapshots/solid_p3.6000_s0.vtp")).unwrap();
    assert!(
        vtp.contains("NumberOfPolys=\"30\""),
        "hex nx = 5 has 30 cells"
    );
    assert!(root.join("snapshots/solid_p3.6000_s0-shear.pvd").exists());
    assert!(root.join("snapshots/dis_p3.7000_s1-voronoi.vtp").exists());
    for data in ["phase", "signal", "blocks"] {
        assert!(root.join(format!("data/{data}.csv")).exists(), "{data}.csv");
    }
    let report = std::fs::read_to_string(root.join("report.md")).unwrap();
    // the phase diagram of biaxial pre-deformation brackets a p_c(a) on
    // each side of the boundary: 3.5 < 0.98 * 3.7224 = 3.648 <= 3.8 and
    // 3.5 < 1.02 * 3.7224 = 3.797 <= 3.8
    assert!(
        report.contains("inside the Hessian bracket for 2 of 2 values of a (affine closed form)"),
        "{report}"
    );
    // the time-domain blocks reach the exact steady state of the Euler scheme
    let line = report
        .lines()
        .find(|l| l.contains("exact discrete steady state"))
        .expect("blocks note");
    assert!(line.contains("steady after"), "{line}");
    let rel: f64 = line
        .rsplit("relative difference ")
        .next()
        .unwrap()
        .trim_end_matches(')')
        .parse()
        .unwrap();
    assert!(rel < 1e-5, "{line}");
    assert!(
        report.contains("mean number of neighbours 6.0000"),
        "{report}"
    );
    // the phase filter: only solid ensembles; an empty selection is drawn
    // as an empty frame and said so
    let section = |stem: &str| {
        let i = report.find(&format!("figures/{stem}.png")).unwrap();
        let rest = &report[i..];
        rest[..rest[1..].find("## Figure").map_or(rest.len(), |j| j + 1)].to_string()
    };
    let solid = section("solid-only");
    assert!(
        solid.contains("| solid |") && !solid.contains("| fluid |"),
        "{solid}"
    );
    assert!(section("nothing").contains("no data"));
    assert!(root.join("figures/nothing.png").exists());
    assert!(report.contains("burgers: rms log residual"), "{report}");
    assert!(
        report.contains("maxwell-fluid:3: rms log residual"),
        "{report}"
    );
    // the signal has 25 samples per cycle for each of the 6 cycles
    let csv = std::fs::read_to_string(root.join("data/signal.csv")).unwrap();
    let solid_rows = csv.lines().filter(|l| l.starts_with("solid_")).count();
    assert_eq!(solid_rows, 6 * 25);
    // the overlay is drawn around the box, not blown up by a re-wrapped
    // vertex (regression: corners of the deformed copy used the reference
    // topology's image shifts)
    for line in report.lines().filter(|l| l.contains("non-affine / affine")) {
        let ratio: f64 = line
            .split("(rms) = ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .unwrap()
            .parse()
            .unwrap();
        assert!(ratio < 0.5, "{line}");
    }
}

/// A merge only reads stored results: the figures' computations are figure
/// points of the run (`figure-points/`), a merge redraws the same bytes
/// from them, refuses when one is missing instead of recomputing it, and a
/// changed plot field that decides a computation is a changed definition
/// (a caption is not).
#[test]
fn merge_reads_stored_figure_points_only() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "kinds.toml", FIGURES);
    let res = dir.path().join("res");
    let (study, results) = (s.to_str().unwrap(), res.to_str().unwrap());
    run_ok(&["run", study, "--results", results, "-q"]);
    let root = res.join("kinds");
    let mut stored: Vec<String> = std::fs::read_dir(root.join("figure-points"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    stored.sort();
    assert_eq!(
        stored,
        [
            "blocks_solid_p3.6000_s0.json",
            "overlay_fluid_p3.9000_s1.json",
            "overlay_solid_p3.6000_s0.json",
            "procedure_dis_p3.7000_s1.json",
            "signal_fluid_p3.9000_s1.json",
            "signal_solid_p3.6000_s0.json",
        ]
    );
    // redrawn from the stored results: the same bytes
    let before = common::files(&root.join("figures"));
    std::fs::remove_dir_all(root.join("figures")).unwrap();
    std::fs::remove_dir_all(root.join("data")).unwrap();
    run_ok(&["merge", root.to_str().unwrap()]);
    assert_eq!(before, common::files(&root.join("figures")));
    // a missing figure point is not recomputed by a merge
    let blocks = root.join("figure-points/blocks_solid_p3.6000_s0.json");
    let kept = std::fs::read(&blocks).unwrap();
    std::fs::remove_file(&blocks).unwrap();
    let (code, _, err) = common::run(&["merge", root.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(
        err.contains("not computed yet") && err.contains("blocks_solid_p3.6000_s0"),
        "{err}"
    );
    std::fs::write(&blocks, kept).unwrap();
    // a caption is drawing only; omega decides the computation
    let captioned = FIGURES.replace(
        "name = \"blocks\"\ntissues",
        "name = \"blocks\"\ncaption = \"new words\"\ntissues",
    );
    assert_ne!(captioned, FIGURES);
    write(dir.path(), "kinds.toml", &captioned);
    run_ok(&["run", study, "--results", results, "-q"]);
    let faster = captioned.replace(
        "omega = 1.0\n[[plots]]\nkind = \"fits\"",
        "omega = 2.0\n[[plots]]\nkind = \"fits\"",
    );
    assert_ne!(faster, captioned);
    write(dir.path(), "kinds.toml", &faster);
    let (code, _, err) = common::run(&["run", study, "--results", results, "-q"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("figure point blocks_solid_p3.6000_s0") && err.contains("figure.omega"),
        "{err}"
    );
}

fn member(name: &str, family: &str, p0: &str) -> String {
    format!(
        r#"
name = "{name}"
[frequencies]
min = 1e-3
max = 1e2
points = 8
[[tissues]]
name = "{family}"
kind = "hex"
nx = 4
p0 = {p0}
perturb = 0.02
seeds = [1, 2]
[analysis]
modes = ["shear", "bulk"]
[[plots]]
kind = "moduli"
"#
    )
}

#[test]
fn collection_runs_its_studies_and_shares_tissues_through_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "a.toml",
        &member("first", "fluid", "[3.9, 4.0]"),
    );
    // same tissues under another family name and a different p0 list
    write(dir.path(), "b.toml", &member("second", "minima", "[3.9]"));
    let c = write(
        dir.path(),
        "all.toml",
        "name = \"all\"\ninclude = [\"a.toml\", \"b.toml\"]\n",
    );
    let res = dir.path().join("res");
    let err = run_ok(&[
        "run",
        c.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
    ]);
    assert!(
        err.contains("second: 4 points (4 computed, of which 4 from the cache"),
        "{err}"
    );
    let index = std::fs::read_to_string(res.join("all/report.md")).unwrap();
    assert!(index.contains("[first](../first/report.md)"), "{index}");
    assert!(index.contains("[second](../second/report.md)"), "{index}");
    // a study's files do not depend on whether the cache was warm
    let alone = dir.path().join("alone");
    run_ok(&[
        "run",
        dir.path().join("b.toml").to_str().unwrap(),
        "--results",
        alone.to_str().unwrap(),
        "-q",
    ]);
    assert_same_files(&res.join("second"), &alone.join("second"));
    // merging the collection merges each of its studies
    std::fs::remove_file(res.join("second/report.md")).unwrap();
    run_ok(&["merge", res.join("all").to_str().unwrap()]);
    assert!(res.join("second/report.md").exists());
}

#[test]
fn bad_collections_and_plot_options_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.toml", &member("first", "fluid", "[3.9]"));
    write(
        dir.path(),
        "nested.toml",
        "name = \"nested\"\ninclude = [\"a.toml\"]\n",
    );
    let cases = [
        (
            "name = \"c\"\ninclude = [\"nested.toml\"]\n",
            "cannot be nested",
        ),
        (
            "name = \"c\"\ninclude = [\"missing.toml\"]\n",
            "cannot read",
        ),
        (
            "name = \"c\"\ninclude = [\"a.toml\", \"a.toml\"]\n",
            "used twice",
        ),
        (
            &format!("include = [\"a.toml\"]\n{}", member("c", "x", "[3.9]")),
            "cannot have [[tissues]]",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("c{i}.toml"), text);
        common::assert_one_line_error(
            &[
                "run",
                p.to_str().unwrap(),
                "--results",
                dir.path().to_str().unwrap(),
            ],
            expected,
        );
    }
    let base = member("p", "fluid", "[3.9]");
    for (extra, expected) in [
        (
            "kind = \"fits\"\nmodels = [\"springy\"]\n",
            "unknown model 'springy'",
        ),
        (
            "kind = \"stress-signal\"\ncycles = 3\n",
            "cycles must be >= 6",
        ),
        (
            "kind = \"overlay\"\nstrain = -0.1\n",
            "must be finite and in (0, 2]",
        ),
    ] {
        let text = format!("{base}[[plots]]\n{extra}");
        let p = write(dir.path(), "p.toml", &text);
        let args = [
            "run",
            p.to_str().unwrap(),
            "--results",
            dir.path().to_str().unwrap(),
        ];
        common::assert_one_line_error(&args, expected);
        let (_, _, err) = common::run(&args);
        assert!(err.contains("line") && err.contains("column"), "{err}");
    }
}

#[test]
fn identical_families_in_parallel_do_not_race_on_the_cache() {
    // regression: threads writing the same cache address shared one
    // temporary file name; renames failed and were recorded as point failures
    let dir = tempfile::tempdir().unwrap();
    let mut text =
        String::from("name = \"twins\"\n[frequencies]\nmin = 1e-2\nmax = 1e1\npoints = 4\n");
    for i in 0..6 {
        text.push_str(&format!(
            "[[tissues]]\nname = \"f{}\"\nkind = \"hex\"\nnx = 4\np0 = [3.6, 3.65]\n",
            "x".repeat(i + 1)
        ));
    }
    let s = write(dir.path(), "twins.toml", &text);
    for round in 0..3 {
        let res = dir.path().join(format!("r{round}"));
        common::run_ok(
            &[
                "run",
                s.to_str().unwrap(),
                "--results",
                res.to_str().unwrap(),
                "-q",
            ],
            Some("4"),
        );
        let report = std::fs::read_to_string(res.join("twins/report.md")).unwrap();
        assert!(!report.contains("Failed points"), "{report}");
    }
}

#[test]
fn a_cached_point_without_its_tissue_is_recomputed() {
    // regression: points were taken from the cache while their tissue was
    // in neither the study nor the cache, so figures reading tissues failed
    let dir = tempfile::tempdir().unwrap();
    let base = "[frequencies]\nmin = 1e-2\nmax = 1e1\npoints = 4\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\nnx = 4\np0 = [3.6]\n";
    let a = write(
        dir.path(),
        "a.toml",
        &format!("name = \"a\"\n{base}[analysis]\nmodes = [\"shear\"]\n"),
    );
    let a2 = write(
        dir.path(),
        "a2.toml",
        &format!("name = \"a\"\n{base}[analysis]\nmodes = [\"shear\", \"bulk\"]\n"),
    );
    let b = write(
        dir.path(),
        "b.toml",
        &format!(
            "name = \"b\"\n{base}[analysis]\nmodes = [\"bulk\"]\n[[plots]]\nkind = \"snapshot\"\n"
        ),
    );
    let res = dir.path().join("res");
    let r = res.to_str().unwrap();
    run_ok(&["run", a.to_str().unwrap(), "--results", r, "-q"]);
    std::fs::remove_dir_all(res.join(".cache")).unwrap();
    run_ok(&["run", a2.to_str().unwrap(), "--results", r, "-q"]);
    run_ok(&["run", b.to_str().unwrap(), "--results", r, "-q"]);
    assert!(res.join("b/tissues/h_p3.6000_s0.json").exists());
    assert!(res.join("b/figures/01-snapshot-all-shear.png").exists());
}

#[test]
fn collection_shards_merged_equal_one_run_and_merge_works_from_inside() {
    // regression: the collection index held wall times and the last
    // shard's counts, and `merge .` looked for members in the wrong folder
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "a.toml",
        &member("first", "fluid", "[3.9, 4.0]"),
    );
    write(dir.path(), "b.toml", &member("second", "minima", "[3.9]"));
    let c = write(
        dir.path(),
        "all.toml",
        "name = \"all\"\ninclude = [\"a.toml\", \"b.toml\"]\n",
    );
    let (one, many) = (dir.path().join("one"), dir.path().join("many"));
    run_ok(&[
        "run",
        c.to_str().unwrap(),
        "--results",
        one.to_str().unwrap(),
        "-q",
    ]);
    for k in ["1/2", "2/2"] {
        run_ok(&[
            "run",
            c.to_str().unwrap(),
            "--results",
            many.to_str().unwrap(),
            "--shard",
            k,
            "-q",
        ]);
    }
    let out = bin()
        .args(["merge", "."])
        .current_dir(many.join("all"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_files(&one, &many);
}

#[test]
fn a_fit_that_cannot_be_made_is_a_note_not_a_failed_merge() {
    // regression: a `fits` figure propagated the fit error and aborted the merge
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"few\"\n[frequencies]\nmin = 1e-2\nmax = 1e1\npoints = 3\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\nnx = 4\np0 = [3.6]\n[analysis]\nmodes = [\"shear\"]\n[[plots]]\nkind = \"fits\"\nmodels = [\"maxwell:3\", \"sls\"]\n";
    let s = write(dir.path(), "few.toml", text);
    let res = dir.path().join("res");
    run_ok(&[
        "run",
        s.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
        "-q",
    ]);
    let report = std::fs::read_to_string(res.join("few/report.md")).unwrap();
    assert!(report.contains("maxwell:3: fit failed"), "{report}");
}
