//! Running a study: check the stored results against the study's
//! definitions, compute the points of a shard (skipping finished ones),
//! then, for a whole run, merge.

use super::cache::Cache;
use super::compute::{build_tissue, compute_point, tissue_from_record, tissue_record, PointResult};
use super::definition::{
    point_definition, read_point_stamp, read_tissue_stamp, stamp_tissue, tissue_definition,
    tissue_stamp, Definition,
};
use super::figure_points::{
    compute_figure_point, figure_definition, figure_keys, FigureKey, FigurePoint,
};
use super::points::{points, tissues, PointKey, Shard, TissueKey};
use super::protocols::{
    compute_protocol, protocol_definition, protocol_keys, spec_of, ProtocolKey, ProtocolPoint,
};
use super::schema::Study;
use super::store::Store;
use super::{CheckedBy, DefinitionError, Item, StudyRunError};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use vertexrheo::io::IoError;

/// Progress reports from a run (implemented by the CLI for its progress
/// bar and logging; the library never prints).
pub trait StudyObserver: Sync {
    /// Total points this run will look at.
    fn start(&self, _total: usize) {}
    /// A point was finished now (`computed`) or found done (`!computed`).
    fn point_done(&self, _key: &PointKey, _computed: bool) {}
    /// A protocol point was finished now (`computed`) or found done.
    fn protocol_done(&self, _key: &ProtocolKey, _computed: bool) {}
    /// A figure point was finished now (`computed`) or found done.
    fn figure_done(&self, _key: &FigureKey, _computed: bool) {}
    /// A tissue was built (and relaxed).
    fn tissue_built(&self, _key: &TissueKey) {}
    /// Polled before each tissue is built and each point is computed;
    /// `true` ends the run with [`StudyRunError::Interrupted`]. Finished
    /// points are stored, so a rerun resumes where this one stopped.
    fn stop_requested(&self) -> bool {
        false
    }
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

/// Check every stored tissue and point of `study` in
/// `results_root/<name>/` (of every shard, not only one's own) against the
/// definition the study asks; writes nothing. The first item that differs
/// (or has no stored definition) is a [`DefinitionError`] naming it and the
/// first differing field. A missing folder or item is no error.
pub fn check_results(study: &Study, results_root: &Path) -> Result<(), StudyRunError> {
    let store = Store::at(&results_root.join(&study.name));
    if !store.root().exists() {
        return Ok(());
    }
    for (tkey, fam) in tissues(study) {
        let id = tkey.id();
        if let Some(stamp) = read_tissue_stamp(&store, &id)? {
            tissue_definition(&tkey, fam).check(&stamp).map_err(|m| {
                DefinitionError::boxed(&store, Item::Tissue, &id, m, CheckedBy::Run)
            })?;
        }
        for &mode in &study.analysis.modes {
            let k = PointKey {
                tissue: tkey.clone(),
                mode,
            };
            let id = k.id();
            if let Some(stamp) = read_point_stamp(&store, &id)? {
                point_definition(study, &k, fam)
                    .check(&stamp)
                    .map_err(|m| {
                        DefinitionError::boxed(&store, Item::Point, &id, m, CheckedBy::Run)
                    })?;
            }
        }
        for k in protocol_keys(study, &tkey) {
            let id = k.id();
            if let Some(p) = store.load::<ProtocolPoint>("protocols", &id)? {
                protocol_definition(study, &k, fam)
                    .check(&p.stamp())
                    .map_err(|m| {
                        DefinitionError::boxed(&store, Item::Protocol, &id, m, CheckedBy::Run)
                    })?;
            }
        }
    }
    for (k, spec) in figure_keys(study) {
        let id = k.id();
        if let Some(p) = store.load::<FigurePoint>(FIGURE_POINTS, &id)? {
            figure_definition(study, &k, spec)
                .check(&p.stamp)
                .map_err(|m| {
                    DefinitionError::boxed(&store, Item::Figure, &id, m, CheckedBy::Run)
                })?;
        }
    }
    Ok(())
}

/// The folder of the figure points.
pub const FIGURE_POINTS: &str = "figure-points";

/// What `run --fresh` removes before a run: from `results_root/<name>/`,
/// every file of `tissues/`, `points/`, `protocols/` and `figure-points/`
/// that is not a tissue or point of
/// the study stored with the definition the study asks (computed from
/// another definition, without one, unreadable, or no longer part of the
/// study), and the merged outputs (`data/`, `figures/`, `snapshots/`,
/// `report.md`). Results that match are kept: recomputing them would give
/// the same bytes, and so the shards of one job may all pass `--fresh`
/// without removing each other's new results. The shared `.cache/` is not
/// touched (its entries are checked on every hit). Hidden temporary files
/// are left to [`Store::remove_stale_temporaries`]. Returns how many
/// tissue and point files were removed.
pub fn clear_stale_results(study: &Study, results_root: &Path) -> Result<usize, StudyRunError> {
    let store = Store::at(&results_root.join(&study.name));
    if !store.root().exists() {
        return Ok(0);
    }
    let mut wanted: HashMap<(&str, String), Definition> = HashMap::new();
    for (tkey, fam) in tissues(study) {
        for &mode in &study.analysis.modes {
            let k = PointKey {
                tissue: tkey.clone(),
                mode,
            };
            wanted.insert(("points", k.id()), point_definition(study, &k, fam));
        }
        for k in protocol_keys(study, &tkey) {
            wanted.insert(("protocols", k.id()), protocol_definition(study, &k, fam));
        }
        wanted.insert(("tissues", tkey.id()), tissue_definition(&tkey, fam));
    }
    for (k, spec) in figure_keys(study) {
        wanted.insert((FIGURE_POINTS, k.id()), figure_definition(study, &k, spec));
    }
    let io = |path: &Path, source| IoError::Io {
        path: path.display().to_string(),
        source,
    };
    let mut removed = 0;
    for sub in ["tissues", "points", "protocols", FIGURE_POINTS] {
        let dir = store.root().join(sub);
        let entries = match std::fs::read_dir(&dir) {
            Ok(e) => e,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(e) => return Err(io(&dir, e).into()),
        };
        for e in entries {
            let e = e.map_err(|x| io(&dir, x))?;
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') || !e.file_type().map_err(|x| io(&dir, x))?.is_file() {
                continue;
            }
            let keep = name
                .strip_suffix(".json")
                .and_then(|id| wanted.get(&(sub, id.to_string())).map(|d| (id, d)))
                .is_some_and(|(id, def)| {
                    let stamp = match sub {
                        "tissues" => read_tissue_stamp(&store, id),
                        "protocols" => store
                            .load::<ProtocolPoint>("protocols", id)
                            .map(|p| p.map(|p| p.stamp())),
                        FIGURE_POINTS => store
                            .load::<FigurePoint>(FIGURE_POINTS, id)
                            .map(|p| p.map(|p| p.stamp)),
                        _ => read_point_stamp(&store, id),
                    };
                    matches!(stamp, Ok(Some(s)) if def.check(&s).is_ok())
                });
            if !keep {
                match std::fs::remove_file(e.path()) {
                    Ok(()) => removed += 1,
                    Err(x) if x.kind() == std::io::ErrorKind::NotFound => {}
                    Err(x) => return Err(io(&e.path(), x).into()),
                }
            }
        }
    }
    for sub in ["data", "figures", "snapshots"] {
        let d = store.root().join(sub);
        match std::fs::remove_dir_all(&d) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&d, e).into()),
        }
    }
    let report = store.root().join("report.md");
    match std::fs::remove_file(&report) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io(&report, e).into()),
    }
    Ok(removed)
}

/// Run (the shard of) a study into `results_root/<name>/`. The study text
/// is stored as `study.toml`. Points are computed in parallel (rayon over
/// tissues); faer runs single-threaded inside each point, so results do
/// not depend on the thread count.
///
/// First every stored tissue and point of the study (all shards') is
/// checked with [`check_results`]: a result is reused only if it was
/// computed from the definition the study asks, and on a mismatch the run
/// stops before writing anything. Then stale temporary files of
/// interrupted writes are removed from the study's folders and the cache
/// (see [`super::store`]).
pub fn run_study(
    study: &Study,
    study_text: &str,
    results_root: &Path,
    shard: Shard,
    observer: &dyn StudyObserver,
) -> Result<RunSummary, StudyRunError> {
    faer::set_global_parallelism(faer::Par::Seq);
    check_results(study, results_root)?;
    let store = Store::open(&results_root.join(&study.name))?;
    let cache = Cache::open(results_root)?;
    store.remove_stale_temporaries()?;
    // the cache is best-effort, its cleaning too
    let _ = cache.store().remove_stale_temporaries();
    store.write_text("study.toml", study_text)?;
    let all = tissues(study);
    // the shards of a job split the tissues by expected cost (the same
    // assignment in every shard: it depends on the study file alone)
    let plan = super::plan::plan(study, shard.count);
    let mine: Vec<&(TissueKey, &super::schema::TissueFamily)> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| plan.shard_of[*i] == shard.index - 1)
        .map(|(_, t)| t)
        .collect();
    let n_modes = study.analysis.modes.len();
    let figure_points = figure_keys(study);
    let figures_of = |t: &TissueKey| {
        figure_points
            .iter()
            .filter(|(k, _)| k.tissue == *t)
            .collect::<Vec<_>>()
    };
    let per_tissue = |t: &TissueKey| n_modes + protocol_keys(study, t).len() + figures_of(t).len();
    let total: usize = mine.iter().map(|(t, _)| per_tissue(t)).sum();
    observer.start(total);
    let computed = AtomicUsize::new(0);
    let skipped = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let cached = AtomicUsize::new(0);
    mine.par_iter()
        .map(|(tkey, fam)| -> Result<(), StudyRunError> {
            let check = || {
                if observer.stop_requested() {
                    Err(StudyRunError::Interrupted)
                } else {
                    Ok(())
                }
            };
            check()?;
            let keys: Vec<(PointKey, Definition)> = study
                .analysis
                .modes
                .iter()
                .map(|&mode| {
                    let k = PointKey {
                        tissue: tkey.clone(),
                        mode,
                    };
                    let d = point_definition(study, &k, fam);
                    (k, d)
                })
                .collect();
            // the tissue record: the study's own, else the cache's (copied:
            // figures read the stored tissues); a tissue of the study's own
            // store that the cache lacks is added to it. Items were checked
            // before the run; they are checked again as they are read, in
            // case another process wrote them meanwhile.
            let tid = tkey.id();
            let tdef = tissue_definition(tkey, fam);
            let stored = match store.load::<serde_json::Value>("tissues", &tid)? {
                Some(v) => {
                    tdef.check(&tissue_stamp(&v)).map_err(|m| {
                        DefinitionError::boxed(&store, Item::Tissue, &tid, m, CheckedBy::Run)
                    })?;
                    if !cache.has_tissue(&tdef) {
                        cache.save_tissue(&tdef, &v);
                    }
                    Some(v)
                }
                None => {
                    let v = cache.tissue(&tdef, &tkey.family);
                    if let Some(v) = &v {
                        store.save("tissues", &tid, v)?;
                    }
                    v
                }
            };
            let mut todo = Vec::new();
            let mut todo_protocols: Vec<(ProtocolKey, Definition)> = Vec::new();
            for k in protocol_keys(study, tkey) {
                let pid = k.id();
                let pdef = protocol_definition(study, &k, fam);
                if let Some(p) = store.load::<ProtocolPoint>("protocols", &pid)? {
                    pdef.check(&p.stamp()).map_err(|m| {
                        DefinitionError::boxed(&store, Item::Protocol, &pid, m, CheckedBy::Run)
                    })?;
                    if p.failure.is_some() {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    skipped.fetch_add(1, Ordering::Relaxed);
                    observer.protocol_done(&k, false);
                } else {
                    todo_protocols.push((k, pdef));
                }
            }
            let mut todo_figures = Vec::new();
            for (k, spec) in figures_of(tkey) {
                let fid = k.id();
                let fdef = figure_definition(study, k, spec);
                if let Some(p) = store.load::<FigurePoint>(FIGURE_POINTS, &fid)? {
                    fdef.check(&p.stamp).map_err(|m| {
                        DefinitionError::boxed(&store, Item::Figure, &fid, m, CheckedBy::Run)
                    })?;
                    if p.failure.is_some() {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    skipped.fetch_add(1, Ordering::Relaxed);
                    observer.figure_done(k, false);
                } else {
                    todo_figures.push((k, *spec, fdef));
                }
            }
            for (k, pdef) in keys {
                let pid = k.id();
                if let Some(p) = store.load::<PointResult>("points", &pid)? {
                    pdef.check(&p.stamp()).map_err(|m| {
                        DefinitionError::boxed(&store, Item::Point, &pid, m, CheckedBy::Run)
                    })?;
                    if p.failure.is_some() {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    skipped.fetch_add(1, Ordering::Relaxed);
                    observer.point_done(&k, false);
                    continue;
                }
                // a cached point is used only with its tissue at hand
                let hit = stored.as_ref().and_then(|_| cache.point(&pdef, &k));
                if let Some(p) = hit {
                    store.save("points", &pid, &p)?;
                    cached.fetch_add(1, Ordering::Relaxed);
                    computed.fetch_add(1, Ordering::Relaxed);
                    observer.point_done(&k, true);
                } else {
                    todo.push((k, pdef));
                }
            }
            if todo.is_empty() && todo_protocols.is_empty() && todo_figures.is_empty() {
                return Ok(());
            }
            // building may fail (a recorded, permanent point failure); the
            // store failing is an error of the run, never recorded
            check()?;
            let tissue = match stored {
                Some(v) => tissue_from_record(&v, &tid),
                None => match build_tissue(tkey, fam) {
                    Ok((t, prov)) => {
                        let mut record = tissue_record(&t, &prov);
                        stamp_tissue(&mut record, &tdef);
                        store.save("tissues", &tid, &record)?;
                        cache.save_tissue(&tdef, &record);
                        observer.tissue_built(tkey);
                        Ok(t)
                    }
                    Err(e) => Err(e),
                },
            };
            let method = study.analysis.method;
            for (k, pdef) in todo {
                check()?;
                let mut r = match &tissue {
                    Ok(t) => t
                        .clone()
                        .with_dissipation(fam.dissipation())
                        .map_err(|e| e.to_string())
                        .and_then(|t| compute_point(study, &k, &t))
                        .unwrap_or_else(|m| PointResult::failed(&k, m, method)),
                    Err(m) => PointResult::failed(&k, format!("tissue {tid}: {m}"), method),
                };
                r.set_stamp(&pdef);
                if r.failure.is_some() {
                    failed.fetch_add(1, Ordering::Relaxed);
                }
                store.save("points", &k.id(), &r)?;
                cache.save_point(&pdef, &r);
                computed.fetch_add(1, Ordering::Relaxed);
                observer.point_done(&k, true);
            }
            for (k, pdef) in todo_protocols {
                check()?;
                let mode = spec_of(study, &k).mode();
                let mut r = match &tissue {
                    Ok(t) => t
                        .clone()
                        .with_dissipation(fam.dissipation())
                        .map_err(|e| e.to_string())
                        .and_then(|t| compute_protocol(study, &k, &t))
                        .unwrap_or_else(|m| ProtocolPoint::failed(&k, mode, m)),
                    Err(m) => ProtocolPoint::failed(&k, mode, format!("tissue {tid}: {m}")),
                };
                r.set_stamp(&pdef);
                if r.failure.is_some() {
                    failed.fetch_add(1, Ordering::Relaxed);
                }
                store.save("protocols", &k.id(), &r)?;
                computed.fetch_add(1, Ordering::Relaxed);
                observer.protocol_done(&k, true);
            }
            for (k, spec, fdef) in todo_figures {
                check()?;
                let data = match &tissue {
                    Ok(t) => t
                        .clone()
                        .with_dissipation(fam.dissipation())
                        .map_err(|e| e.to_string())
                        .and_then(|t| compute_figure_point(study, k, spec, &t)),
                    Err(m) => Err(format!("tissue {tid}: {m}")),
                };
                let mut r = match data {
                    Ok(d) => FigurePoint {
                        key: k.clone(),
                        data: Some(d),
                        failure: None,
                        stamp: fdef.stamp(),
                    },
                    Err(m) => FigurePoint::failed(k, m),
                };
                r.stamp = fdef.stamp();
                if r.failure.is_some() {
                    failed.fetch_add(1, Ordering::Relaxed);
                }
                store.save(FIGURE_POINTS, &k.id(), &r)?;
                computed.fetch_add(1, Ordering::Relaxed);
                observer.figure_done(k, true);
            }
            Ok(())
        })
        .collect::<Result<Vec<()>, _>>()?;
    let merged = shard == Shard::ALL;
    if merged {
        super::merge_study(study, &store)?;
    }
    Ok(RunSummary {
        points: total,
        computed: computed.into_inner(),
        skipped: skipped.into_inner(),
        failed: failed.into_inner(),
        cached: cached.into_inner(),
        merged,
    })
}

/// Number of points of a study (moduli, protocol and figure points).
pub fn count_points(study: &Study) -> usize {
    points(study).len()
        + figure_keys(study).len()
        + tissues(study)
            .iter()
            .map(|(t, _)| protocol_keys(study, t).len())
            .sum::<usize>()
}
