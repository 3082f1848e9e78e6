//! Stored results are reused only when their full definition matches the
//! study's: edited studies, two studies with one name, shards of two
//! versions of a study, results from before definitions were stored, and
//! the removal of stale temporary files.

mod common;

use common::{all_files, assert_one_line_error, assert_same_files, files, run_ok, write};
use std::path::{Path, PathBuf};

/// A small study: exact hexagonal tilings of `nx` cells per row at two
/// `p0`, shear only, `points` frequencies from `min` to 10.
fn study(name: &str, nx: usize, points: usize, min: &str) -> String {
    format!(
        "name = \"{name}\"\n[frequencies]\nmin = {min}\nmax = 10.0\npoints = {points}\n\
         [[tissues]]\nname = \"hex\"\nkind = \"hex\"\nnx = {nx}\np0 = [3.6, 3.65]\n\
         [analysis]\nmodes = [\"shear\"]\n"
    )
}

fn run_args<'a>(s: &'a Path, res: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "run",
        s.to_str().unwrap(),
        "--results",
        res.to_str().unwrap(),
        "-q",
    ];
    v.extend_from_slice(extra);
    v
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn cells(p: &Path) -> usize {
    json(p)["cells"].as_array().unwrap().len()
}

/// The frequencies of the `p0 = 3.6` member in a raw moduli CSV.
fn omegas(csv: &Path) -> Vec<f64> {
    common::rows(&std::fs::read_to_string(csv).unwrap())
        .iter()
        .filter(|r| r[3] == "3.6")
        .map(|r| r[0].parse().unwrap())
        .collect()
}

#[test]
fn edited_study_rerun_is_refused_naming_the_field() {
    // regression: results were found by name only, so an edited study
    // reused tissues of the old nx and points of the old frequencies
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let s = write(dir.path(), "s.toml", &study("edited", 5, 3, "0.01"));
    run_ok(&run_args(&s, &res, &[]), None);
    let before = all_files(&res);
    let folder = res.join("edited").display().to_string();
    let nx = write(dir.path(), "nx.toml", &study("edited", 6, 3, "0.01"));
    assert_one_line_error(
        &run_args(&nx, &res, &[]),
        &format!(
            "{folder}: tissue hex_p3.6000_s0 was computed with tissues.nx = 5, the study now asks 6; \
             rerun with --fresh to recompute, or use another --results folder"
        ),
    );
    // a shard that owns only the other tissue is refused too
    assert_one_line_error(
        &run_args(&nx, &res, &["--shard", "2/2"]),
        "tissue hex_p3.6000_s0 was computed with tissues.nx = 5, the study now asks 6",
    );
    let freq = write(dir.path(), "freq.toml", &study("edited", 5, 4, "0.01"));
    assert_one_line_error(
        &run_args(&freq, &res, &[]),
        &format!(
            "{folder}: point hex_p3.6000_s0_shear was computed with frequencies.points = 3, \
             the study now asks 4; rerun with --fresh"
        ),
    );
    // nothing was written: not even study.toml, the cache or a folder
    assert_eq!(before, all_files(&res));
    // an unchanged study still resumes
    run_ok(&run_args(&s, &res, &[]), None);
    assert_eq!(before, all_files(&res));
}

#[test]
fn edited_study_with_fresh_is_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let s = write(dir.path(), "s.toml", &study("fresh", 5, 3, "0.01"));
    run_ok(&run_args(&s, &res, &[]), None);
    let tissue = res.join("fresh/tissues/hex_p3.6000_s0.json");
    let old_cells = cells(&tissue);
    // an independent count: the tiling built by `tissue hex`
    let t6 = dir.path().join("t6.json");
    run_ok(
        &[
            "tissue",
            "hex",
            "--nx",
            "6",
            "--p0",
            "3.6",
            "-o",
            t6.to_str().unwrap(),
        ],
        None,
    );
    assert_ne!(cells(&t6), old_cells);
    let edited = write(dir.path(), "e.toml", &study("fresh", 6, 4, "0.01"));
    run_ok(&run_args(&edited, &res, &["--fresh"]), None);
    assert_eq!(cells(&tissue), cells(&t6));
    let w = omegas(&res.join("fresh/data/hex-shear.csv"));
    assert_eq!(w.len(), 4, "{w:?}");
    // log-spaced from 1e-2 to 1e1: 1e-2, 1e-1, 1, 10
    for (got, want) in w.iter().zip([1e-2, 1e-1, 1.0, 10.0]) {
        assert!((got / want - 1.0).abs() < 1e-12, "{w:?}");
    }
    assert!(
        res.join(".cache").is_dir(),
        "--fresh keeps the shared cache"
    );
    // the result equals a run of the edited study into a new folder
    let alone = dir.path().join("alone");
    run_ok(&run_args(&edited, &alone, &[]), None);
    assert_same_files(&res.join("fresh"), &alone.join("fresh"));
    // and going back to the first version with --fresh takes the cache's
    // results of that version, again equal to a new run
    run_ok(&run_args(&s, &res, &["--fresh"]), None);
    let first = dir.path().join("first");
    run_ok(&run_args(&s, &first, &[]), None);
    assert_same_files(&res.join("fresh"), &first.join("fresh"));
}

#[test]
fn two_studies_with_one_name_do_not_share_results() {
    // regression: a second study with the same name (and family names)
    // took the first one's tissues and points
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let a = write(dir.path(), "a.toml", &study("same", 5, 3, "0.01"));
    let b = write(dir.path(), "b.toml", &study("same", 5, 3, "0.001"));
    run_ok(&run_args(&a, &res, &[]), None);
    assert_one_line_error(
        &run_args(&b, &res, &[]),
        "point hex_p3.6000_s0_shear was computed with frequencies.min = 0.01, the study now asks 0.001",
    );
    run_ok(&run_args(&b, &res, &["--fresh"]), None);
    let alone = dir.path().join("alone");
    run_ok(&run_args(&b, &alone, &[]), None);
    assert_same_files(&res.join("same"), &alone.join("same"));
    let w = omegas(&res.join("same/data/hex-shear.csv"));
    assert!((w[0] / 1e-3 - 1.0).abs() < 1e-12, "{w:?}");
}

fn copy_results(from: &Path, to: &Path) {
    for sub in ["tissues", "points"] {
        for e in std::fs::read_dir(from.join(sub)).unwrap().flatten() {
            std::fs::copy(e.path(), to.join(sub).join(e.file_name())).unwrap();
        }
    }
    std::fs::copy(from.join("study.toml"), to.join("study.toml")).unwrap();
}

#[test]
fn shards_of_two_study_versions_are_not_merged() {
    // regression: shards run from two versions of a study were merged into
    // one family
    let dir = tempfile::tempdir().unwrap();
    let v1 = write(dir.path(), "v1.toml", &study("versions", 5, 3, "0.01"));
    let v2 = write(dir.path(), "v2.toml", &study("versions", 5, 4, "0.01"));
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_ok(&run_args(&v1, &a, &["--shard", "1/2"]), None);
    // the other shard from the new version into the same folder is refused
    assert_one_line_error(
        &run_args(&v2, &a, &["--shard", "2/2"]),
        "point hex_p3.6000_s0_shear was computed with frequencies.points = 3, the study now asks 4",
    );
    // run elsewhere and gathered into one folder, the merge refuses them
    run_ok(&run_args(&v2, &b, &["--shard", "2/2"]), None);
    copy_results(&b.join("versions"), &a.join("versions"));
    let folder = a.join("versions").display().to_string();
    assert_one_line_error(
        &["merge", &folder],
        &format!(
            "{folder}: point hex_p3.6000_s0_shear was computed with frequencies.points = 3, \
             but study.toml asks 4; results of different versions of a study are not merged"
        ),
    );
    assert!(!a.join("versions/report.md").exists());
    assert!(files(&a.join("versions/data")).is_empty());
    // with the first shard rerun from the same version, the merge works
    run_ok(&run_args(&v2, &a, &["--shard", "1/2", "--fresh"]), None);
    run_ok(&["merge", &folder], None);
    let one = dir.path().join("one");
    run_ok(&run_args(&v2, &one, &[]), None);
    assert_same_files(&a.join("versions"), &one.join("versions"));
}

/// Remove the stored definition and digest, as files written before
/// definitions were stored had none.
fn strip_definition(p: &Path, tissue: bool) {
    let mut v = json(p);
    let o = if tissue {
        v["provenance"]["options"].as_object_mut().unwrap()
    } else {
        v.as_object_mut().unwrap()
    };
    assert!(o.remove("definition").is_some() && o.remove("digest").is_some());
    std::fs::write(p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

#[test]
fn results_without_a_definition_are_not_reused() {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let s = write(dir.path(), "s.toml", &study("old", 5, 3, "0.01"));
    run_ok(&run_args(&s, &res, &[]), None);
    let root = res.join("old");
    strip_definition(&root.join("points/hex_p3.6500_s0_shear.json"), false);
    assert_one_line_error(
        &run_args(&s, &res, &[]),
        "point hex_p3.6500_s0_shear predates definition checks (its file stores no definition, \
         so what it was computed from is unknown); rerun with --fresh",
    );
    strip_definition(&root.join("tissues/hex_p3.6000_s0.json"), true);
    assert_one_line_error(
        &run_args(&s, &res, &[]),
        "tissue hex_p3.6000_s0 predates definition checks",
    );
    let folder = root.display().to_string();
    assert_one_line_error(
        &["merge", &folder],
        "tissue hex_p3.6000_s0 predates definition checks (its file stores no definition, \
         so what it was computed from is unknown); rerun the study's shards with --fresh",
    );
    // a stored digest that is not its definition's is refused too
    let p = root.join("points/hex_p3.6000_s0_shear.json");
    let mut v = json(&p);
    v["digest"] = serde_json::json!(format!("blake3:{}", "0".repeat(64)));
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    std::fs::remove_file(root.join("tissues/hex_p3.6000_s0.json")).unwrap();
    assert_one_line_error(
        &run_args(&s, &res, &[]),
        "point hex_p3.6000_s0_shear stores a digest that does not match its stored definition",
    );
    run_ok(&run_args(&s, &res, &["--fresh"]), None);
    let alone = dir.path().join("alone");
    run_ok(&run_args(&s, &alone, &[]), None);
    assert_same_files(&root, &alone.join("old"));
}

fn touch(p: &Path, age_seconds: u64) -> PathBuf {
    let f = std::fs::File::create(p).unwrap();
    f.set_modified(std::time::SystemTime::now() - std::time::Duration::from_secs(age_seconds))
        .unwrap();
    p.to_path_buf()
}

#[test]
fn stale_temporary_files_are_removed_on_resume() {
    // regression: a write killed before its rename left a hidden
    // `.<name>.tmp<pid>-<seq>` file that nothing ever removed
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    let s = write(dir.path(), "s.toml", &study("tmp", 5, 3, "0.01"));
    run_ok(&run_args(&s, &res, &["--shard", "1/2"]), None);
    let root = res.join("tmp");
    let stale = [
        touch(
            &root.join("points/.hex_p3.6500_s0_shear.json.tmp4242-0"),
            3600,
        ),
        touch(&root.join("tissues/.hex_p3.6500_s0.json.tmp4242-1"), 3600),
        touch(&root.join(".study.toml.tmp4242-2"), 3600),
        touch(&res.join(".cache/points/.0123.json.tmp4242-3"), 3600),
    ];
    // another shard's write in progress: fresh, kept
    let live = touch(&root.join("points/.hex_p3.6500_s0_shear.json.tmp4343-0"), 0);
    // hidden files that are not temporary files of a write are kept
    let other = touch(&root.join("points/.keep"), 3600);
    run_ok(&run_args(&s, &res, &["--shard", "2/2"]), None);
    for p in &stale {
        assert!(!p.exists(), "{} was not removed", p.display());
    }
    assert!(live.exists() && other.exists());
    // a merge removes them too
    let again = touch(&root.join("data/.hex-shear.csv.tmp4242-4"), 3600);
    run_ok(&["merge", root.to_str().unwrap()], None);
    assert!(!again.exists());
    assert!(live.exists());
    // and the results equal one run
    let one = dir.path().join("one");
    run_ok(&run_args(&s, &one, &[]), None);
    assert_same_files(&root, &one.join("tmp"));
}

#[test]
fn edited_member_of_a_collection_is_refused_before_any_study_runs() {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("res");
    write(dir.path(), "a.toml", &study("first", 5, 3, "0.01"));
    write(dir.path(), "b.toml", &study("second", 5, 3, "0.01"));
    let c = write(
        dir.path(),
        "all.toml",
        "name = \"all\"\ninclude = [\"a.toml\", \"b.toml\"]\n",
    );
    run_ok(&run_args(&c, &res, &[]), None);
    let before = all_files(&res);
    // the first study is edited in a way that changes nothing it stores
    // (a description), the second one's frequencies
    write(
        dir.path(),
        "a.toml",
        &format!("description = \"edited\"\n{}", study("first", 5, 3, "0.01")),
    );
    write(dir.path(), "b.toml", &study("second", 5, 4, "0.01"));
    assert_one_line_error(
        &run_args(&c, &res, &[]),
        "second: point hex_p3.6000_s0_shear was computed with frequencies.points = 3, the study now asks 4",
    );
    assert_eq!(before, all_files(&res), "the first study was run");
    run_ok(&run_args(&c, &res, &["--fresh"]), None);
    assert_eq!(omegas(&res.join("second/data/hex-shear.csv")).len(), 4);
    let report = std::fs::read_to_string(res.join("first/report.md")).unwrap();
    assert!(report.contains("edited"), "{report}");
}
