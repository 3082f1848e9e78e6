//! A content-addressed cache of tissues and points shared by the studies
//! of one results folder (`<results>/.cache/`), so that studies with the
//! same tissues (e.g. the figure studies of `paper.toml`) build, relax and
//! probe each tissue once.
//!
//! The address of an entry is the BLAKE3 digest of its
//! [definition](super::definition) (everything the result depends on: the
//! crate version, [`NUMERICS_VERSION`], the family's definition without its
//! name and member lists, the member's `p0`, seed and pre-deformation, plus
//! for points the mode, method, fitted models and frequency grid): entries
//! are `.cache/tissues/<hex>.json` and `.cache/points/<hex>.json`. Each
//! entry stores its definition (the address JSON) and digest like a study's
//! own files do, and a hit is accepted only if both equal what is asked, so
//! a collision of addresses is a miss, never a wrong result. A hit is
//! relabelled with the asking study's family, so a study's files do not
//! depend on whether the cache was warm. Failed points are not cached. The
//! cache is best-effort: an unreadable, corrupt or mismatching entry is a
//! miss, a failed write is ignored (the study's own files are what counts).
//! [`NUMERICS_VERSION`] is bumped with every change of the code that
//! changes numbers; delete `.cache/` to force recomputation anyway.

pub use super::definition::NUMERICS_VERSION;

use super::compute::PointResult;
use super::definition::{tissue_stamp, Definition};
use super::points::PointKey;
use super::store::Store;
use std::path::Path;
use vertexrheo::io::IoError;

/// The shared cache of a results folder.
pub struct Cache {
    store: Store,
}

impl Cache {
    /// Open (creating) `<results_root>/.cache`.
    pub fn open(results_root: &Path) -> Result<Self, IoError> {
        Ok(Cache {
            store: Store::open(&results_root.join(".cache"))?,
        })
    }

    /// The cache's store (for removing stale temporary files).
    pub fn store(&self) -> &Store {
        &self.store
    }

    /// A cached tissue record with the definition `def`, relabelled for
    /// `family` (`None` on a miss, an unreadable entry, or an entry whose
    /// stored definition or digest differs from `def`).
    pub fn tissue(&self, def: &Definition, family: &str) -> Option<serde_json::Value> {
        let mut v = self
            .store
            .load::<serde_json::Value>("tissues", def.hex())
            .ok()
            .flatten()?;
        def.check(&tissue_stamp(&v)).ok()?;
        let p = v.get_mut("provenance")?.as_object_mut()?;
        p.insert(
            "generator".into(),
            serde_json::Value::String(format!("study:{family}")),
        );
        Some(v)
    }

    /// Whether a tissue is cached (without reading it; a hit is still
    /// checked by [`Cache::tissue`]).
    pub fn has_tissue(&self, def: &Definition) -> bool {
        self.store
            .path("tissues", &format!("{}.json", def.hex()))
            .exists()
    }

    /// Cache a tissue record (stamped with `def`; best-effort: a failed
    /// write is ignored).
    pub fn save_tissue(&self, def: &Definition, record: &serde_json::Value) {
        let _ = self.store.save("tissues", def.hex(), record);
    }

    /// A cached point with the definition `def`, relabelled with `key`
    /// (`None` on a miss, an unreadable entry, or an entry whose stored
    /// definition or digest differs from `def`).
    pub fn point(&self, def: &Definition, key: &PointKey) -> Option<PointResult> {
        let mut p = self
            .store
            .load::<PointResult>("points", def.hex())
            .ok()
            .flatten()?;
        def.check(&p.stamp()).ok()?;
        p.key = key.clone();
        Some(p)
    }

    /// Cache a point (stamped with `def`; failed points are not cached;
    /// best-effort).
    pub fn save_point(&self, def: &Definition, p: &PointResult) {
        if p.failure.is_none() {
            let _ = self.store.save("points", def.hex(), p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::definition::{point_definition, tissue_definition};
    use crate::points::TissueKey;
    use crate::schema::{Method, Study};

    fn study(nx: usize) -> Study {
        let text = format!(
            "name = \"s\"\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\np0 = [3.6]\nnx = {nx}\n"
        );
        Study::from_toml(&text, "s.toml").unwrap()
    }

    fn key() -> PointKey {
        PointKey {
            tissue: TissueKey {
                family: "h".into(),
                p0: 3.6,
                seed: 0,
                predeform: None,
            },
            mode: vertexrheo::geometry::StrainMode::Shear,
        }
    }

    #[test]
    fn an_entry_whose_stored_definition_differs_is_a_miss() {
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::open(dir.path()).unwrap();
        let (s5, s6) = (study(5), study(6));
        let (f5, f6) = (&s5.tissues[0], &s6.tissues[0]);
        let asked = point_definition(&s5, &key(), f5);
        let other = point_definition(&s6, &key(), f6);
        assert_ne!(asked.digest, other.digest);
        let mut p = PointResult::failed(&key(), String::new(), Method::Linear);
        p.failure = None;
        p.omega = vec![1.0];
        // a proper entry is a hit
        p.set_stamp(&asked);
        cache.save_point(&asked, &p);
        assert_eq!(cache.point(&asked, &key()), Some(p.clone()));
        // an entry at the asked address holding another definition (as a
        // collision of addresses would) is a miss
        p.set_stamp(&other);
        cache.store().save("points", asked.hex(), &p).unwrap();
        assert_eq!(cache.point(&asked, &key()), None);
        // and so is one without a definition
        p.definition = None;
        p.digest = None;
        cache.store().save("points", asked.hex(), &p).unwrap();
        assert_eq!(cache.point(&asked, &key()), None);
        // tissues alike
        let (t5, t6) = (
            tissue_definition(&key().tissue, f5),
            tissue_definition(&key().tissue, f6),
        );
        let mut record = serde_json::json!({"provenance": {"generator": "study:x"}});
        crate::definition::stamp_tissue(&mut record, &t6);
        cache.save_tissue(&t5, &record);
        assert!(cache.has_tissue(&t5));
        assert_eq!(cache.tissue(&t5, "h"), None);
        crate::definition::stamp_tissue(&mut record, &t5);
        cache.save_tissue(&t5, &record);
        let hit = cache.tissue(&t5, "h").unwrap();
        assert_eq!(hit["provenance"]["generator"], "study:h");
    }
}
