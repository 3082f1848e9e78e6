//! The results directory of a study: every finished tissue and point is
//! one JSON file written atomically, so a killed run loses at most the
//! points in progress, and a rerun skips what is there.
//!
//! Layout of `results/<study>/`: `study.toml` (the study file itself),
//! `tissues/<tissue>.json`, `points/<point>.json`, `protocols/<point>.json`,
//! `figure-points/<point>.json` (what a few figures compute, see
//! [`super::figure_points`]), then the merged outputs
//! `data/`, `figures/`, `snapshots/` and `report.md`. Every tissue and point
//! file stores the [definition](super::definition) it was computed from; a
//! run reuses a file only if that definition is the one the study asks, and
//! otherwise stops before writing anything (see [`super::run`]).
//!
//! A write cut short by a kill can leave a hidden `.<name>.tmp<pid>-<seq>`
//! file, never a partial result file. Such files are ignored, and removed
//! by a run (before computing) and by a merge once they are older than
//! [`vertexrheo::io::STALE_TEMPORARY_AGE`] (10 minutes): a write takes
//! milliseconds, so an older temporary file belongs to no live write,
//! while a younger one may be another shard's write in progress sharing
//! the folder, and is kept.

use serde::{de::DeserializeOwned, Serialize};
use std::path::{Path, PathBuf};
use vertexrheo::io::{remove_stale_temporaries, write_atomic, IoError, STALE_TEMPORARY_AGE};

/// `rows` as CSV text: the header from the row type's field names (one
/// serde row type per file), `None` fields empty; without rows, the header
/// alone (that of a default row).
pub fn csv_text<R: Serialize + Default>(rows: impl IntoIterator<Item = R>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut any = false;
    for r in rows {
        w.serialize(r).expect("flat rows serialise");
        any = true;
    }
    if !any {
        w.serialize(R::default()).expect("flat rows serialise");
    }
    let text = String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields");
    if any {
        text
    } else {
        text.lines()
            .next()
            .map(|h| format!("{h}\n"))
            .unwrap_or_default()
    }
}

/// The folders a store opens (the root first); `snapshots/` is made by
/// the figures that write VTK files.
const FOLDERS: [&str; 7] = [
    "",
    "tissues",
    "points",
    "protocols",
    super::run::FIGURE_POINTS,
    "data",
    "figures",
];

/// A study's results directory.
#[derive(Debug, Clone)]
pub struct Store {
    root: PathBuf,
}

impl Store {
    /// Open (creating the folders) `root`.
    pub fn open(root: &Path) -> Result<Self, IoError> {
        for sub in FOLDERS {
            let d = root.join(sub);
            std::fs::create_dir_all(&d).map_err(|source| IoError::Io {
                path: d.display().to_string(),
                source,
            })?;
        }
        Ok(Store {
            root: root.to_path_buf(),
        })
    }

    /// The store at `root` without creating anything (for reading and
    /// checking; writes need [`Store::open`]).
    pub fn at(root: &Path) -> Self {
        Store {
            root: root.to_path_buf(),
        }
    }

    /// Remove the stale temporary files of interrupted writes from the
    /// store's folders (the root, `tissues/`, `points/`, `protocols/`,
    /// `figure-points/`,
    /// `data/`, `figures/`, `snapshots/`): those older than
    /// [`STALE_TEMPORARY_AGE`]. Returns how many were removed.
    pub fn remove_stale_temporaries(&self) -> Result<usize, IoError> {
        let mut n = 0;
        for sub in FOLDERS.into_iter().chain(["snapshots"]) {
            n += remove_stale_temporaries(&self.root.join(sub), STALE_TEMPORARY_AGE)?;
        }
        Ok(n)
    }

    /// Root folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Path of an item in a sub-folder.
    pub fn path(&self, sub: &str, name: &str) -> PathBuf {
        self.root.join(sub).join(name)
    }

    /// Read a JSON item if present and valid; `None` if absent.
    pub fn load<T: DeserializeOwned>(&self, sub: &str, id: &str) -> Result<Option<T>, IoError> {
        let p = self.path(sub, &format!("{id}.json"));
        match std::fs::read_to_string(&p) {
            Ok(text) => serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| IoError::Parse {
                    path: p.display().to_string(),
                    message: format!(
                        "corrupt result file (rerun with --fresh, or delete it, to recompute): {e}"
                    ),
                }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(IoError::Io {
                path: p.display().to_string(),
                source,
            }),
        }
    }

    /// Write a JSON item atomically.
    pub fn save<T: Serialize>(&self, sub: &str, id: &str, value: &T) -> Result<(), IoError> {
        let mut text = serde_json::to_string_pretty(value).expect("results serialise");
        text.push('\n');
        write_atomic(&self.path(sub, &format!("{id}.json")), text.as_bytes())
    }

    /// Write a text file atomically (relative path under the root).
    pub fn write_text(&self, rel: &str, text: &str) -> Result<(), IoError> {
        let p = self.root.join(rel);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|source| IoError::Io {
                path: parent.display().to_string(),
                source,
            })?;
        }
        write_atomic(&p, text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::csv_text;

    #[derive(serde::Serialize, Default)]
    struct Row {
        omega: f64,
        label: Option<f64>,
    }

    /// Regression (csv-crate writers): a table without rows keeps its header.
    #[test]
    fn an_empty_table_is_its_header() {
        assert_eq!(csv_text(Vec::<Row>::new()), "omega,label\n");
        assert_eq!(
            csv_text([Row {
                omega: 0.5,
                label: None
            }]),
            "omega,label\n0.5,\n"
        );
    }
}
