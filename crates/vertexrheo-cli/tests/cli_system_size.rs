//! The system-size figures end to end: a small study with two sizes, its
//! slow-modes figure points on every tissue, the per-size and per-seed
//! tables, and a merge that redraws them from the stored results alone.

mod common;

use common::write;

const STUDY: &str = r#"
name = "size"
[frequencies]
min = 1e-5
max = 1e2
points = 36
[[tissues]]
name = "N30"
kind = "disordered"
cells = 30
box = 5.809475
p0 = [3.71]
seeds = [1, 2, 3]
[[tissues]]
name = "N60"
kind = "disordered"
cells = 60
box = 8.215838
p0 = [3.71]
seeds = [1, 2, 3]
[analysis]
modes = ["shear"]
[[plots]]
kind = "system-size"
name = "exponent"
[[plots]]
kind = "slow-modes"
name = "modes"
"#;

#[test]
fn system_size_and_slow_modes_are_drawn_from_stored_results() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "size.toml", STUDY);
    let res = dir.path().join("res");
    common::run_ok(
        &[
            "run",
            s.to_str().unwrap(),
            "--results",
            res.to_str().unwrap(),
            "-q",
        ],
        None,
    );
    let root = res.join("size");
    // a slow-modes figure point on every tissue, none for system-size
    let n = std::fs::read_dir(root.join("figure-points"))
        .unwrap()
        .count();
    assert_eq!(n, 6);
    let per_size = std::fs::read_to_string(root.join("data/exponent.csv")).unwrap();
    let lines: Vec<&str> = per_size.lines().collect();
    assert_eq!(lines.len(), 3, "{per_size}");
    assert!(lines[0].starts_with("family,cells,seeds,plateau_mean,plateau_se"));
    assert!(lines[1].starts_with("N30,30,3,"), "{per_size}");
    let per_seed = std::fs::read_to_string(root.join("data/exponent-seeds.csv")).unwrap();
    assert_eq!(per_seed.lines().count(), 7, "{per_seed}");
    let modes = std::fs::read_to_string(root.join("data/modes.csv")).unwrap();
    assert!(
        modes.lines().nth(1).unwrap().starts_with("N30,30,"),
        "{modes}"
    );
    let report = std::fs::read_to_string(root.join("report.md")).unwrap();
    assert!(
        report.contains("lowest relaxation rate lambda_1/gamma"),
        "{report}"
    );
    assert!(report.contains("plateau slope"), "{report}");
    // redrawn from the stored results: the same bytes
    let before = common::files(&root.join("figures"));
    let data = common::files(&root.join("data"));
    std::fs::remove_dir_all(root.join("figures")).unwrap();
    std::fs::remove_dir_all(root.join("data")).unwrap();
    common::run_ok(&["merge", root.to_str().unwrap()], None);
    assert_eq!(before, common::files(&root.join("figures")));
    assert_eq!(data, common::files(&root.join("data")));
}
