//! A content-addressed cache of tissues and points shared by the studies
//! of one results folder (`<results>/.cache/`), so that studies with the
//! same tissues (e.g. the figure studies of `paper.toml`) build, relax and
//! probe each tissue once.
//!
//! The address is the 64-bit FNV-1a hash of the JSON of everything the
//! result depends on: the crate version, the family's definition without
//! its name and member lists, the member's `p0`, seed and pre-deformation
//! (tissues), plus the mode, the
//! analysis and the frequency grid (points). A hit is relabelled with the
//! asking study's family, so a study's files do not depend on whether the
//! cache was warm. Failed points are not cached. The cache is best-effort:
//! an unreadable or corrupt entry is a miss, a failed write is ignored (the
//! study's own files are what counts). The address includes
//! [`NUMERICS_VERSION`], bumped with every change of the code that changes
//! numbers; delete `.cache/` to force recomputation anyway.

/// Version of the numerics behind cached results: bump it whenever a
/// change of the code changes any tissue or point (history: 1 = first
/// cache; 2 = trust-region Newton polish in `solvers::relax`).
pub const NUMERICS_VERSION: u32 = 2;

use super::compute::PointResult;
use super::points::{PointKey, TissueKey};
use super::schema::{Study, TissueFamily};
use super::store::Store;
use crate::io::IoError;
use serde::Serialize;
use std::path::Path;

/// The shared cache of a results folder.
pub struct Cache {
    store: Store,
}

fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[derive(Serialize)]
struct TissueAddress<'a> {
    version: &'a str,
    numerics: u32,
    family: TissueFamily,
    p0: f64,
    seed: u64,
    predeform: &'a Option<String>,
}

#[derive(Serialize)]
struct PointAddress<'a> {
    tissue: String,
    mode: crate::geometry::StrainMode,
    method: super::schema::Method,
    fit_solid: &'a super::schema::ModeModels,
    fit_fluid: &'a super::schema::ModeModels,
    frequencies: &'a super::schema::FrequencyGrid,
}

impl Cache {
    /// Open (creating) `<results_root>/.cache`.
    pub fn open(results_root: &Path) -> Result<Self, IoError> {
        Ok(Cache {
            store: Store::open(&results_root.join(".cache"))?,
        })
    }

    /// Address of a tissue.
    pub fn tissue_address(key: &TissueKey, fam: &TissueFamily) -> String {
        // the family's definition without what names or enumerates its
        // members (the member itself is given by p0, seed and predeform)
        let mut family = fam.clone();
        family.name = String::new();
        family.p0 = Vec::new();
        family.seeds = Vec::new();
        family.predeform = Vec::new();
        let a = TissueAddress {
            version: env!("CARGO_PKG_VERSION"),
            numerics: NUMERICS_VERSION,
            family,
            p0: key.p0,
            seed: key.seed,
            predeform: &key.predeform,
        };
        fnv1a(&serde_json::to_string(&a).expect("address serialises"))
    }

    /// Address of a point.
    pub fn point_address(study: &Study, key: &PointKey, fam: &TissueFamily) -> String {
        let a = &study.analysis;
        let p = PointAddress {
            tissue: Self::tissue_address(&key.tissue, fam),
            mode: key.mode,
            method: a.method,
            fit_solid: &a.fit_solid,
            fit_fluid: &a.fit_fluid,
            frequencies: &study.frequencies,
        };
        fnv1a(&serde_json::to_string(&p).expect("address serialises"))
    }

    /// A cached tissue record, relabelled for `key`'s family (`None` on a
    /// miss or an unreadable entry).
    pub fn tissue(&self, key: &TissueKey, fam: &TissueFamily) -> Option<serde_json::Value> {
        let mut v = self
            .store
            .load::<serde_json::Value>("tissues", &Self::tissue_address(key, fam))
            .ok()
            .flatten()?;
        let p = v.get_mut("provenance")?.as_object_mut()?;
        p.insert(
            "generator".into(),
            serde_json::Value::String(format!("study:{}", key.family)),
        );
        Some(v)
    }

    /// Whether a tissue is cached (without reading it).
    pub fn has_tissue(&self, key: &TissueKey, fam: &TissueFamily) -> bool {
        let id = Self::tissue_address(key, fam);
        self.store.path("tissues", &format!("{id}.json")).exists()
    }

    /// Cache a tissue record (best-effort: a failed write is ignored).
    pub fn save_tissue(&self, key: &TissueKey, fam: &TissueFamily, record: &serde_json::Value) {
        let _ = self
            .store
            .save("tissues", &Self::tissue_address(key, fam), record);
    }

    /// A cached point, relabelled with `key` (`None` on a miss or an
    /// unreadable entry).
    pub fn point(&self, study: &Study, key: &PointKey, fam: &TissueFamily) -> Option<PointResult> {
        let mut p = self
            .store
            .load::<PointResult>("points", &Self::point_address(study, key, fam))
            .ok()
            .flatten()?;
        p.key = key.clone();
        Some(p)
    }

    /// Cache a point (failed points are not cached; best-effort).
    pub fn save_point(&self, study: &Study, fam: &TissueFamily, p: &PointResult) {
        if p.failure.is_none() {
            let _ = self
                .store
                .save("points", &Self::point_address(study, &p.key, fam), p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn family(name: &str, p0: Vec<f64>) -> TissueFamily {
        let text = format!("name = \"{name}\"\nkind = \"hex\"\np0 = {p0:?}\nnx = 5\n");
        toml::from_str(&text).unwrap()
    }

    #[test]
    fn addresses_ignore_family_names_and_member_lists() {
        let key = TissueKey {
            family: "a".into(),
            p0: 3.6,
            seed: 0,
            predeform: None,
        };
        let a = Cache::tissue_address(&key, &family("a", vec![3.6]));
        let b = Cache::tissue_address(&key, &family("b", vec![3.5, 3.6]));
        assert_eq!(a, b);
        let other = TissueKey {
            p0: 3.5,
            ..key.clone()
        };
        assert_ne!(a, Cache::tissue_address(&other, &family("a", vec![3.6])));
        let mut f = family("a", vec![3.6]);
        f.nx = Some(7);
        assert_ne!(a, Cache::tissue_address(&key, &f));
    }

    #[test]
    fn fnv1a_reference_values() {
        // published FNV-1a 64 test vectors
        assert_eq!(fnv1a(""), "cbf29ce484222325");
        assert_eq!(fnv1a("a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a("foobar"), "85944171f73967e8");
    }
}
