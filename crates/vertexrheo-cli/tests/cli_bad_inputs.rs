//! The corpus of bad inputs (`tests/bad_inputs/cases.toml`): every case must
//! fail with exactly one line on stderr naming the problem, a non-zero exit
//! status that is neither a panic (101) nor a signal, nothing on stdout, and
//! no file or folder created, removed or changed.
//!
//! A case is `{ name, args, files, expect }` (optional `also`: further
//! phrases that must appear). `files` maps a path in the case's fresh
//! temporary folder to its content: `"@sub/file"` copies the fixture
//! `tests/bad_inputs/sub/file`, any other string is written as is, and a
//! path ending in `/` makes an empty folder. The command runs in that folder.

use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a case may run before it counts as a failure (a bad input is
/// refused before any work starts).
const TIMEOUT: Duration = Duration::from_secs(120);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Corpus {
    case: Vec<Case>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    args: Vec<String>,
    #[serde(default)]
    files: BTreeMap<String, String>,
    expect: String,
    #[serde(default)]
    also: Vec<String>,
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

fn corpus() -> Corpus {
    let path = corpus_dir().join("cases.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every entry below `root` (hidden ones included, so a left-behind
/// temporary file is seen): folders as `None`, files with their bytes.
fn snapshot(root: &Path) -> BTreeMap<String, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let rel = p.strip_prefix(root).unwrap().display().to_string();
            if p.is_dir() {
                out.insert(format!("{rel}/"), None);
                stack.push(p);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    out
}

/// Lay out the case's files in `dir`.
fn prepare(case: &Case, dir: &Path) -> Result<(), String> {
    for (name, content) in &case.files {
        let target = dir.join(name);
        if name.ends_with('/') {
            std::fs::create_dir_all(&target).map_err(|e| format!("{name}: {e}"))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{name}: {e}"))?;
        }
        match content.strip_prefix('@') {
            Some(fixture) => {
                std::fs::copy(corpus_dir().join(fixture), &target)
                    .map_err(|e| format!("fixture {fixture}: {e}"))?;
            }
            None => std::fs::write(&target, content).map_err(|e| format!("{name}: {e}"))?,
        }
    }
    Ok(())
}

/// Run the binary in `dir`, with a time limit.
fn run_in(dir: &Path, args: &[String]) -> Result<std::process::Output, String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_vertexrheo"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the binary: {e}"))?;
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("still running after {} s", TIMEOUT.as_secs()));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => return Err(format!("wait failed: {e}")),
        }
    }
    child
        .wait_with_output()
        .map_err(|e| format!("cannot collect the output: {e}"))
}

/// Check one case; the list of broken rules (empty if it passes).
fn check(case: &Case) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    if let Err(e) = prepare(case, dir.path()) {
        return vec![e];
    }
    let before = snapshot(dir.path());
    let out = match run_in(dir.path(), &case.args) {
        Ok(o) => o,
        Err(e) => return vec![e],
    };
    let after = snapshot(dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut broken = Vec::new();
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = out.status.signal() {
            broken.push(format!("killed by signal {sig}"));
        }
    }
    match out.status.code() {
        Some(0) => broken.push("exit status 0".into()),
        Some(101) => broken.push("exit status 101 (panic)".into()),
        _ => {}
    }
    let lines = stderr.lines().count();
    if lines != 1 {
        broken.push(format!("stderr has {lines} lines"));
    }
    for phrase in std::iter::once(&case.expect).chain(&case.also) {
        if !stderr.contains(phrase.as_str()) {
            broken.push(format!("stderr lacks '{phrase}'"));
        }
    }
    if stderr.contains("panicked") {
        broken.push("stderr says 'panicked'".into());
    }
    if stderr.matches("(os error").count() > 1 {
        broken.push("the OS error is printed more than once".into());
    }
    if !stdout.is_empty() {
        broken.push(format!("stdout not empty ({} bytes)", stdout.len()));
    }
    let is_run = matches!(case.args.first().map(String::as_str), Some("run" | "merge"));
    if is_run && after.contains_key("results/") && !before.contains_key("results/") {
        broken.push("a results folder was created".into());
    }
    for (k, v) in &after {
        match before.get(k) {
            None => broken.push(format!("left behind: {k}")),
            Some(b) if b != v => broken.push(format!("changed: {k}")),
            _ => {}
        }
    }
    for k in before.keys().filter(|k| !after.contains_key(*k)) {
        broken.push(format!("removed: {k}"));
    }
    if !broken.is_empty() {
        let first = stderr.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
        let code = out
            .status
            .code()
            .map_or("none".to_string(), |c| c.to_string());
        broken.push(format!("(exit {code}, stderr: {first})"));
    }
    broken
}

#[test]
fn every_bad_input_gives_one_line_and_leaves_no_trace() {
    let corpus = corpus();
    let mut failures = Vec::new();
    for case in &corpus.case {
        let broken = check(case);
        if !broken.is_empty() {
            failures.push(format!(
                "{} ({}): {}",
                case.name,
                case.args.join(" "),
                broken.join("; ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases break the rules:\n{}",
        failures.len(),
        corpus.case.len(),
        failures.join("\n")
    );
}

#[test]
fn corpus_is_well_formed() {
    let corpus = corpus();
    assert!(corpus.case.len() >= 70, "only {} cases", corpus.case.len());
    let mut names = BTreeSet::new();
    for c in &corpus.case {
        assert!(names.insert(&c.name), "case name '{}' used twice", c.name);
        assert!(!c.args.is_empty(), "{}: no arguments", c.name);
        assert!(!c.expect.trim().is_empty(), "{}: empty expect", c.name);
    }
}

#[test]
fn every_fixture_is_used_and_every_reference_exists() {
    let corpus = corpus();
    let used: BTreeSet<String> = corpus
        .case
        .iter()
        .flat_map(|c| c.files.values())
        .filter_map(|v| v.strip_prefix('@'))
        .map(str::to_owned)
        .collect();
    let on_disk: BTreeSet<String> = snapshot(&corpus_dir())
        .into_iter()
        .filter(|(k, v)| v.is_some() && k != "cases.toml")
        .map(|(k, _)| k)
        .collect();
    let unused: Vec<_> = on_disk.difference(&used).collect();
    assert!(unused.is_empty(), "fixtures used by no case: {unused:?}");
    let missing: Vec<_> = used.difference(&on_disk).collect();
    assert!(
        missing.is_empty(),
        "cases name missing fixtures: {missing:?}"
    );
}
