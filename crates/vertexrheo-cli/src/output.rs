//! Writing command output: stdout, or a file written atomically.

use anyhow::Context;
use std::path::Path;

/// Write `text` to `path` atomically, or to stdout when `path` is `None`.
pub fn emit(path: Option<&Path>, text: &str) -> anyhow::Result<()> {
    match path {
        Some(p) => vertexrheo::io::write_atomic(p, text.as_bytes())
            .with_context(|| format!("cannot write {}", p.display())),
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
    vertexrheo::io::write_atomic(path, &buf)
        .with_context(|| format!("cannot write {}", path.display()))
}
