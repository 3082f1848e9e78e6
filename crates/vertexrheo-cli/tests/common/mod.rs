//! Shared helpers of the CLI tests.
#![allow(dead_code)]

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
