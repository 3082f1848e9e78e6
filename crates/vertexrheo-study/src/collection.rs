//! Collections: a study file with `include = [...]` runs other study files
//! in order (e.g. `studies/paper.toml`: one study per figure of the paper),
//! each into its own `results/<name>/`, and writes an index
//! `results/<collection>/report.md` linking their reports (deterministic:
//! rewritten by `merge`, wall times only in the run's log).

use super::compute::PointResult;
use super::points::points;
use super::schema::{Study, StudyError};
use super::store::Store;
use super::StudyRunError;
use serde::{Deserialize, Serialize};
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
            path: shown.clone(),
            message: format!(
                "cannot read included study (include '{inc}' of '{}'): {e}",
                collection.name
            ),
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

/// One member as listed in `results/<collection>/studies.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Listed {
    /// Study name (its results folder is a sibling of the collection's).
    pub name: String,
    /// Path as included.
    pub path: String,
    /// Its description.
    pub description: String,
}

impl Member {
    /// The listing of this member.
    pub fn listed(&self) -> Listed {
        Listed {
            name: self.study.name.clone(),
            path: self.path.clone(),
            description: self.study.description.clone(),
        }
    }
}

/// Write `studies.json` and the index `report.md` of a collection into
/// `results_root/<collection>/`, from the members' stored results (points
/// and failures), so that it is the same after a run, after shards and a
/// merge, and whatever the cache held (wall times go to the caller's log).
pub fn write_index(
    collection: &Study,
    collection_text: &str,
    results_root: &Path,
    members: &[Listed],
) -> Result<(), StudyRunError> {
    let store = Store::open(&results_root.join(&collection.name))?;
    store.write_text("study.toml", collection_text)?;
    store.write_text(
        "studies.json",
        &serde_json::to_string_pretty(members).expect("listing serialises"),
    )?;
    let mut s = String::new();
    let _ = writeln!(s, "# Collection `{}`\n", collection.name);
    if !collection.description.is_empty() {
        let _ = writeln!(s, "{}\n", collection.description);
    }
    let _ = writeln!(
        s,
        "| study | file | points | done | failed |\n|---|---|---|---|---|"
    );
    for m in members {
        let dir = results_root.join(&m.name);
        let text =
            std::fs::read_to_string(dir.join("study.toml")).map_err(|e| StudyRunError::Point {
                id: m.name.clone(),
                message: format!("cannot read {}: {e}", dir.join("study.toml").display()),
            })?;
        let study = Study::from_toml(&text, &dir.join("study.toml").display().to_string())?;
        let member_store = Store::open(&dir)?;
        let keys = points(&study);
        let (mut done, mut failed) = (0, 0);
        for k in &keys {
            if let Some(p) = member_store.load::<PointResult>("points", &k.id())? {
                done += 1;
                failed += usize::from(p.failure.is_some());
            }
        }
        let _ = writeln!(
            s,
            "| [{}](../{}/report.md) | `{}` | {} | {done} | {failed} |",
            m.name,
            m.name,
            m.path,
            keys.len()
        );
    }
    s.push('\n');
    for m in members {
        if !m.description.is_empty() {
            let _ = writeln!(s, "- **{}**: {}", m.name, m.description);
        }
    }
    store.write_text("report.md", &s)?;
    Ok(())
}
