//! Writing command output: stdout, or a file written atomically.

use anyhow::Context;
use std::path::Path;

/// Write `text` to `path` atomically, or to stdout when `path` is `None`.
pub fn emit(path: Option<&Path>, text: &str) -> anyhow::Result<()> {
    match path {
        Some(p) => written(vertexrheo::io::write_atomic(p, text.as_bytes())),
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())?;
            out.flush()?;
            Ok(())
        }
    }
}

/// Serialise to pretty JSON with a trailing newline.
pub fn json<T: serde::Serialize>(value: &T) -> anyhow::Result<String> {
    let mut s = serde_json::to_string_pretty(value)?;
    s.push('\n');
    Ok(s)
}

/// The command line, for provenance.
pub fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Write what `fill` produces to `path` atomically (buffered in memory, then
/// a temporary file renamed over the target).
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    let mut buf = Vec::new();
    fill(&mut buf).with_context(|| format!("cannot format {}", path.display()))?;
    written(vertexrheo::io::write_atomic(path, &buf))
}

/// A failed write as `cannot write PATH: REASON` (the path once).
fn written(r: Result<(), vertexrheo::io::IoError>) -> anyhow::Result<()> {
    r.map_err(|e| match e {
        vertexrheo::io::IoError::Io { path, source } => {
            anyhow::anyhow!("cannot write {path}: {source}")
        }
        other => other.into(),
    })
}

/// The path with its folder made canonical (the file itself need not
/// exist), so `./a.json`, `a.json` and `dir/../a.json` compare equal.
fn canonical(path: &Path) -> Option<std::path::PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(dir.canonicalize().ok()?.join(name))
}

/// Refuse, before anything runs, an output path that is one of the inputs
/// or another output of the same command (compared as canonical paths), or
/// whose folder does not exist (so a command with several outputs writes
/// all of them or none).
pub fn check_outputs<'a>(
    inputs: impl IntoIterator<Item = &'a Path>,
    outputs: impl IntoIterator<Item = Option<&'a Path>>,
) -> anyhow::Result<()> {
    let inputs: Vec<(&Path, Option<std::path::PathBuf>)> =
        inputs.into_iter().map(|p| (p, canonical(p))).collect();
    let mut seen: Vec<(&Path, std::path::PathBuf)> = Vec::new();
    for out in outputs.into_iter().flatten() {
        let Some(c) = canonical(out) else {
            let dir = out
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            anyhow::bail!(
                "cannot write {}: folder {} does not exist",
                out.display(),
                dir.display()
            );
        };
        if let Some((i, _)) = inputs.iter().find(|(_, ci)| ci.as_ref() == Some(&c)) {
            anyhow::bail!(
                "output {} is the input file {}: choose another output path",
                out.display(),
                i.display()
            );
        }
        if let Some((o, _)) = seen.iter().find(|(_, co)| *co == c) {
            anyhow::bail!(
                "outputs {} and {} are the same file: choose distinct output paths",
                o.display(),
                out.display()
            );
        }
        seen.push((out, c));
    }
    Ok(())
}

/// Serialise `rows` as CSV (header from the row type's field names, one
/// serde row type per file) and [`emit`] it.
pub fn emit_csv<R: serde::Serialize>(path: Option<&Path>, rows: &[R]) -> anyhow::Result<()> {
    emit(path, &csv_string(rows)?)
}

/// `rows` as CSV text (header from the row type's field names, `None`
/// fields empty).
pub fn csv_string<R: serde::Serialize>(rows: &[R]) -> anyhow::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(String::from_utf8(bytes)?)
}
