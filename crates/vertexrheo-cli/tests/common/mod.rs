//! Shared helpers of the CLI tests.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The built binary.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vertexrheo"))
}

/// Run and return (exit code, stdout, stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The command fails (without a panic) with one line on stderr containing
/// `expected`, and prints nothing on stdout.
pub fn assert_one_line_error(args: &[&str], expected: &str) {
    let (code, stdout, stderr) = run(args);
    assert!(
        code != 0 && code != 101,
        "exit {code} for {args:?}: {stderr}"
    );
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(
        stderr.contains(expected),
        "{args:?}: '{stderr}' lacks '{expected}'"
    );
    assert!(!stderr.contains("panicked"));
    assert!(stdout.is_empty());
}

/// Data rows of a CSV (header skipped), split at commas.
pub fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

/// Write `text` to `dir/name` and return the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Run successfully (with `RAYON_NUM_THREADS` set if given); returns stderr.
pub fn run_ok(args: &[&str], threads: Option<&str>) -> String {
    let mut c = bin();
    c.args(args);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t);
    }
    let out = c.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

/// Every non-hidden file below `root`, by relative path.
pub fn files(root: &Path) -> BTreeMap<String, Vec<u8>> {
    walk(root, false)
}

/// Every file below `root`, hidden ones (the cache, temporary files)
/// included, by relative path.
pub fn all_files(root: &Path) -> BTreeMap<String, Vec<u8>> {
    walk(root, true)
}

fn walk(root: &Path, hidden: bool) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if !hidden && e.file_name().to_string_lossy().starts_with('.') {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// The two folders hold the same non-hidden files, byte for byte.
pub fn assert_same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (k, v) in &fa {
        assert!(v == &fb[k], "{k} differs");
    }
}
