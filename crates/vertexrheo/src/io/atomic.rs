//! Atomic file writes: write to a temporary file in the same directory, then
//! rename, so a reader never sees a half-written file.

use std::io::Write;
use std::path::Path;

/// Sequence number of temporary files of this process.
static TMP_COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Write `bytes` to `path` atomically (safe when several threads write the
/// same path at once: the last rename wins, and every version is whole).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), super::IoError> {
    let err = |source| super::IoError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    // unique per write: process, and a counter shared by the threads of
    // this process (regression: two threads writing the same file shared
    // one temporary name, so one rename failed or a mixed file was published)
    let seq = TMP_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp{}-{seq}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concurrent_writes_of_one_path_never_fail_or_mix() {
        // regression: the temporary name was per process, not per write
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("same.json");
        std::thread::scope(|s| {
            for k in 0..8u8 {
                let path = &path;
                s.spawn(move || {
                    let text = vec![b'a' + k; 200_000];
                    for _ in 0..20 {
                        write_atomic(path, &text).unwrap();
                    }
                });
            }
        });
        let got = std::fs::read(&path).unwrap();
        assert_eq!(got.len(), 200_000);
        assert!(got.iter().all(|&b| b == got[0]), "mixed contents");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "temporary files left behind");
    }
}
