//! Atomic file writes: write to a temporary file in the same directory, then
//! rename, so a reader never sees a half-written file.
//!
//! The temporary file of `dir/<name>` is `dir/.<name>.tmp<pid>-<seq>`
//! (process id, and a per-process sequence number). A write killed before
//! its rename leaves it behind; [`remove_stale_temporaries`] removes such
//! files once they are older than [`STALE_TEMPORARY_AGE`] (a write takes
//! milliseconds, so an older one belongs to no live write, whichever
//! process or machine sharing the folder made it).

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

/// Age after which a leftover temporary file is removed by
/// [`remove_stale_temporaries`] (10 minutes: far longer than any write,
/// with margin for slow shared file systems and clocks that differ a
/// little between machines).
pub const STALE_TEMPORARY_AGE: std::time::Duration = std::time::Duration::from_secs(600);

/// Whether `file_name` is the name of a temporary file of [`write_atomic`]
/// (`.<name>.tmp<pid>-<seq>`).
pub fn is_temporary_name(file_name: &str) -> bool {
    let Some(rest) = file_name.strip_prefix('.') else {
        return false;
    };
    let Some(pos) = rest.rfind(".tmp") else {
        return false;
    };
    let (stem, tail) = (&rest[..pos], &rest[pos + 4..]);
    let Some((pid, seq)) = tail.split_once('-') else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    !stem.is_empty() && digits(pid) && digits(seq)
}

/// Remove the temporary files of [`write_atomic`] in `dir` (not in its
/// sub-folders) whose last modification is at least `min_age` ago; younger
/// ones may belong to a write in progress and are kept, and so are files
/// with a modification time in the future. A missing `dir` is no error.
/// Returns how many were removed.
pub fn remove_stale_temporaries(
    dir: &Path,
    min_age: std::time::Duration,
) -> Result<usize, super::IoError> {
    let err = |source| super::IoError::Io {
        path: dir.display().to_string(),
        source,
    };
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(err(e)),
    };
    let now = std::time::SystemTime::now();
    let mut removed = 0;
    for e in entries {
        let e = e.map_err(err)?;
        if !is_temporary_name(&e.file_name().to_string_lossy()) {
            continue;
        }
        // a file that vanished meanwhile (renamed by its writer, or removed
        // by another process cleaning up) is skipped
        let Ok(meta) = e.metadata() else { continue };
        let old = meta
            .modified()
            .ok()
            .and_then(|m| now.duration_since(m).ok())
            .is_some_and(|age| age >= min_age);
        if meta.is_file() && old {
            match std::fs::remove_file(e.path()) {
                Ok(()) => removed += 1,
                Err(x) if x.kind() == std::io::ErrorKind::NotFound => {}
                Err(x) => {
                    return Err(super::IoError::Io {
                        path: e.path().display().to_string(),
                        source: x,
                    })
                }
            }
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_recognised() {
        assert!(is_temporary_name(".a.json.tmp123-0"));
        assert!(is_temporary_name(".hex_p3.6000_s0.json.tmp9-41"));
        for name in [
            "a.json",
            ".a.json",
            "a.json.tmp1-2",
            ".a.json.tmp1",
            ".a.json.tmpx-1",
            ".a.json.tmp1-",
            "..tmp1-2",
        ] {
            assert!(!is_temporary_name(name), "{name}");
        }
    }

    #[test]
    fn only_old_temporary_files_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let old = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        let mk = |name: &str, modified: Option<std::time::SystemTime>| {
            let p = dir.path().join(name);
            let f = std::fs::File::create(&p).unwrap();
            if let Some(m) = modified {
                f.set_modified(m).unwrap();
            }
            p
        };
        let stale = mk(".a.json.tmp1-0", Some(old));
        let fresh = mk(".b.json.tmp1-1", None);
        let result = mk("c.json", Some(old));
        let hidden = mk(".c.json", Some(old));
        assert_eq!(
            remove_stale_temporaries(dir.path(), STALE_TEMPORARY_AGE).unwrap(),
            1
        );
        assert!(!stale.exists());
        assert!(fresh.exists() && result.exists() && hidden.exists());
        assert_eq!(
            remove_stale_temporaries(&dir.path().join("none"), STALE_TEMPORARY_AGE).unwrap(),
            0
        );
    }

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
