//! Collections: a study file with `include = [...]` runs other study files
//! in order (e.g. `studies/paper.toml`: one study per figure of the paper),
//! each into its own `results/<name>/`, and writes an index
//! `results/<collection>/report.md` linking their reports.

use super::schema::{Study, StudyError};
use std::fmt::Write;
use std::path::Path;

/// One included study.
#[derive(Debug, Clone)]
pub struct Member {
    /// Path as written in `include`.
    pub path: String,
    /// The study file's text.
    pub text: String,
    /// The parsed study.
    pub study: Study,
}

/// Read and parse the studies a collection includes (paths relative to
/// `base`, the collection file's folder). Nested collections and repeated
/// study names are errors.
pub fn members(collection: &Study, base: &Path) -> Result<Vec<Member>, StudyError> {
    let mut out: Vec<Member> = Vec::new();
    for inc in &collection.include {
        let path = base.join(inc);
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| StudyError::Invalid {
            path: collection.name.clone(),
            message: format!("include '{inc}': cannot read {shown}: {e}"),
        })?;
        let study = Study::from_toml(&text, &shown)?;
        if !study.include.is_empty() {
            return Err(StudyError::Invalid {
                path: shown,
                message: "collections cannot be nested (this included study has `include`)".into(),
            });
        }
        if study.name == collection.name || out.iter().any(|m| m.study.name == study.name) {
            return Err(StudyError::Invalid {
                path: shown,
                message: format!(
                    "study name '{}' is used twice in collection '{}'",
                    study.name, collection.name
                ),
            });
        }
        out.push(Member {
            path: inc.clone(),
            text,
            study,
        });
    }
    Ok(out)
}

/// What became of one member in a run.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberRun {
    /// Study name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// Path as included.
    pub path: String,
    /// Points of the run, computed now, taken from the cache, failed.
    pub points: usize,
    /// Computed now (including cache hits).
    pub computed: usize,
    /// From the cache.
    pub cached: usize,
    /// Failed.
    pub failed: usize,
    /// Wall time in seconds.
    pub seconds: f64,
}

/// The index report of a collection run.
pub fn index(collection: &Study, runs: &[MemberRun]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Collection `{}`\n", collection.name);
    if !collection.description.is_empty() {
        let _ = writeln!(s, "{}\n", collection.description);
    }
    let total: f64 = runs.iter().map(|r| r.seconds).sum();
    let _ = writeln!(
        s,
        "| study | file | points | computed (cached) | failed | wall time [s] |\n|---|---|---|---|---|---|"
    );
    for r in runs {
        let _ = writeln!(
            s,
            "| [{}](../{}/report.md) | `{}` | {} | {} ({}) | {} | {:.1} |",
            r.name, r.name, r.path, r.points, r.computed, r.cached, r.failed, r.seconds
        );
    }
    let _ = writeln!(s, "\nTotal wall time of this run: {total:.1} s.\n");
    for r in runs {
        if !r.description.is_empty() {
            let _ = writeln!(s, "- **{}**: {}", r.name, r.description);
        }
    }
    s
}
