//! Running a study: compute the points of a shard (skipping finished ones),
//! then, for a whole run, merge.

use super::cache::Cache;
use super::compute::{build_tissue, compute_point, tissue_from_record, tissue_record, PointResult};

use super::points::{points, tissues, PointKey, Shard, TissueKey};
use super::schema::Study;
use super::store::Store;
use super::StudyRunError;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Progress reports from a run (implemented by the CLI for its progress
/// bar and logging; the library never prints).
pub trait StudyObserver: Sync {
    /// Total points this run will look at.
    fn start(&self, _total: usize) {}
    /// A point was finished now (`computed`) or found done (`!computed`).
    fn point_done(&self, _key: &PointKey, _computed: bool) {}
    /// A tissue was built (and relaxed).
    fn tissue_built(&self, _key: &TissueKey) {}
}

/// The observer that does nothing.
impl StudyObserver for () {}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunSummary {
    /// Points of this shard.
    pub points: usize,
    /// Of which computed now.
    pub computed: usize,
    /// Of which found finished.
    pub skipped: usize,
    /// Of which taken from the shared cache (`<results>/.cache`, see
    /// [`super::cache`]); counted in `computed` too.
    pub cached: usize,
    /// Points of this shard that failed (recorded, listed in the report).
    pub failed: usize,
    /// Whether the merged outputs were written.
    pub merged: bool,
}

/// Run (the shard of) a study into `results_root/<name>/`. The study text
/// is stored as `study.toml`. Points are computed in parallel (rayon over
/// tissues); faer runs single-threaded inside each point, so results do
/// not depend on the thread count.
pub fn run_study(
    study: &Study,
    study_text: &str,
    results_root: &Path,
    shard: Shard,
    observer: &dyn StudyObserver,
) -> Result<RunSummary, StudyRunError> {
    faer::set_global_parallelism(faer::Par::Seq);
    let store = Store::open(&results_root.join(&study.name))?;
    let cache = Cache::open(results_root)?;
    store.write_text("study.toml", study_text)?;
    let all = tissues(study);
    let mine: Vec<&(TissueKey, &super::schema::TissueFamily)> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.owns(*i))
        .map(|(_, t)| t)
        .collect();
    let n_modes = study.analysis.modes.len();
    observer.start(mine.len() * n_modes);
    let computed = AtomicUsize::new(0);
    let skipped = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let cached = AtomicUsize::new(0);
    mine.par_iter()
        .map(|(tkey, fam)| -> Result<(), StudyRunError> {
            let keys: Vec<PointKey> = study
                .analysis
                .modes
                .iter()
                .map(|&mode| PointKey {
                    tissue: tkey.clone(),
                    mode,
                })
                .collect();
            // the tissue record: the study's own, else the cache's (copied:
            // figures read the stored tissues); a tissue of the study's own
            // store that the cache lacks is added to it
            let tid = tkey.id();
            let stored = match store.load::<serde_json::Value>("tissues", &tid)? {
                Some(v) => {
                    if !cache.has_tissue(tkey, fam) {
                        cache.save_tissue(tkey, fam, &v);
                    }
                    Some(v)
                }
                None => {
                    let v = cache.tissue(tkey, fam);
                    if let Some(v) = &v {
                        store.save("tissues", &tid, v)?;
                    }
                    v
                }
            };
            let mut todo = Vec::new();
            for k in keys {
                if let Some(p) = store.load::<PointResult>("points", &k.id())? {
                    if p.failure.is_some() {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    skipped.fetch_add(1, Ordering::Relaxed);
                    observer.point_done(&k, false);
                    continue;
                }
                // a cached point is used only with its tissue at hand
                let hit = stored.as_ref().and_then(|_| cache.point(study, &k, fam));
                if let Some(p) = hit {
                    store.save("points", &k.id(), &p)?;
                    cached.fetch_add(1, Ordering::Relaxed);
                    computed.fetch_add(1, Ordering::Relaxed);
                    observer.point_done(&k, true);
                } else {
                    todo.push(k);
                }
            }
            if todo.is_empty() {
                return Ok(());
            }
            // building may fail (a recorded, permanent point failure); the
            // store failing is an error of the run, never recorded
            let tissue = match stored {
                Some(v) => tissue_from_record(&v, &tid),
                None => match build_tissue(tkey, fam) {
                    Ok((t, prov)) => {
                        let record = tissue_record(&t, &prov);
                        store.save("tissues", &tid, &record)?;
                        cache.save_tissue(tkey, fam, &record);
                        observer.tissue_built(tkey);
                        Ok(t)
                    }
                    Err(e) => Err(e),
                },
            };
            let method = study.analysis.method;
            for k in todo {
                let r = match &tissue {
                    Ok(t) => compute_point(study, &k, t)
                        .unwrap_or_else(|m| PointResult::failed(&k, m, method)),
                    Err(m) => PointResult::failed(&k, format!("tissue {tid}: {m}"), method),
                };
                if r.failure.is_some() {
                    failed.fetch_add(1, Ordering::Relaxed);
                }
                store.save("points", &k.id(), &r)?;
                cache.save_point(study, fam, &r);
                computed.fetch_add(1, Ordering::Relaxed);
                observer.point_done(&k, true);
            }
            Ok(())
        })
        .collect::<Result<Vec<()>, _>>()?;
    let merged = shard == Shard::ALL;
    if merged {
        super::merge_study(study, &store)?;
    }
    Ok(RunSummary {
        points: mine.len() * n_modes,
        computed: computed.into_inner(),
        skipped: skipped.into_inner(),
        failed: failed.into_inner(),
        cached: cached.into_inner(),
        merged,
    })
}

/// Number of points of a study.
pub fn count_points(study: &Study) -> usize {
    points(study).len()
}
