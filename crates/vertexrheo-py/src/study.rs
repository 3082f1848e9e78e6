//! Studies: `vertexrheo.run_study`, the library's `run_study` with the CLI's
//! files and resume semantics.

use crate::budget;
use crate::errors::{Error, Result};
use crate::interrupt::{interruptible, Cancel};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use vertexrheo_study::{
    clear_stale_results, collection, run_study as run, Shard, Study, StudyRunError,
};

fn study_error(e: StudyRunError) -> Error {
    Error::input("", &e)
}

/// What one study's run did.
struct Summary {
    name: String,
    points: usize,
    computed: usize,
    cached: usize,
    skipped: usize,
    failed: usize,
    merged: bool,
    seconds: f64,
}

fn run_one(
    study: &Study,
    text: &str,
    results: &Path,
    shard: Shard,
    cancel: Cancel<'_>,
) -> Result<Summary> {
    budget::check(&vertexrheo_study::size::estimate(
        study,
        rayon::current_num_threads(),
    ))?;
    let start = std::time::Instant::now();
    let s = run(study, text, results, shard, &cancel).map_err(study_error)?;
    Ok(Summary {
        name: study.name.clone(),
        points: s.points,
        computed: s.computed,
        cached: s.cached,
        skipped: s.skipped,
        failed: s.failed,
        merged: s.merged,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Run a study (``vertexrheo run``) into ``results/<study name>/``: data
/// CSVs, figures, ``report.md``. Reruns resume exactly as the CLI's (a
/// stored tissue or point is reused only if it was computed from the same
/// definition; an edited study stops before anything is written, naming
/// the changed field, unless ``fresh=True``).
///
/// Parameters
/// ----------
/// study : str or os.PathLike, optional
///     A study file (a path ending in ``.toml``, or any existing file), or
///     the text of a study in TOML; ``None``: the built-in quick-start study.
/// results : str or os.PathLike
///     Folder that receives ``<study name>/``.
/// shard : str, optional
///     ``"K/N"``: only shard K of N (merge later with ``vertexrheo merge``).
/// fresh : bool
///     First remove the stored results that do not match the study.
///
/// Returns
/// -------
/// dict
///     ``name``, ``dir``, ``points``, ``computed``, ``cached``, ``skipped``,
///     ``failed``, ``merged``, ``seconds``; for a collection, ``studies``
///     (one such dict per member). Failed points are recorded (and listed
///     in the report); they raise ``RuntimeError`` after the run, as the
///     CLI exits non-zero.
#[pyfunction]
#[pyo3(signature = (study = None, results = PathBuf::from("results"), *, shard = None, fresh = false))]
pub fn run_study<'py>(
    py: Python<'py>,
    study: Option<&Bound<'py, PyAny>>,
    results: PathBuf,
    shard: Option<&str>,
    fresh: bool,
) -> PyResult<Bound<'py, PyDict>> {
    // the study: a path (os.PathLike, or a string naming a file), or TOML text
    let (text, origin, base) = match study {
        None => (
            vertexrheo_study::QUICKSTART.to_string(),
            "built-in quickstart".to_string(),
            PathBuf::new(),
        ),
        Some(s) => {
            let as_path: Option<PathBuf> = if let Ok(text) = s.extract::<String>() {
                let looks_like_path = !text.contains('\n')
                    && (text.trim_end().ends_with(".toml") || Path::new(&text).is_file());
                if looks_like_path {
                    Some(PathBuf::from(text))
                } else {
                    None
                }
            } else {
                Some(s.extract::<PathBuf>()?)
            };
            match as_path {
                Some(p) => {
                    let text = std::fs::read_to_string(&p).map_err(|e| {
                        Error::Os(e.kind(), format!("cannot read {}: {e}", p.display()))
                    })?;
                    let base = p.parent().map(PathBuf::from).unwrap_or_default();
                    (text, p.display().to_string(), base)
                }
                None => (
                    s.extract::<String>()?,
                    "<string>".to_string(),
                    PathBuf::new(),
                ),
            }
        }
    };
    let shard = match shard {
        Some(s) => Shard::parse(s).map_err(|e| Error::Value(format!("shard: {e}")))?,
        None => Shard::ALL,
    };
    let results_dir = results.clone();
    let (runs, collection_name) = interruptible(py, move |cancel| {
        let study = Study::from_toml(&text, &origin).map_err(|e| Error::input("", &e))?;
        if study.include.is_empty() {
            if fresh {
                clear_stale_results(&study, &results).map_err(study_error)?;
            }
            return Ok((vec![run_one(&study, &text, &results, shard, cancel)?], None));
        }
        let members = collection::members(&study, &base).map_err(|e| Error::input("", &e))?;
        for m in &members {
            if fresh {
                clear_stale_results(&m.study, &results).map_err(study_error)?;
            }
        }
        for m in &members {
            vertexrheo_study::check_results(&m.study, &results).map_err(study_error)?;
        }
        let mut runs = Vec::new();
        for m in &members {
            runs.push(run_one(&m.study, &m.text, &results, shard, cancel)?);
        }
        let listed: Vec<collection::Listed> = members.iter().map(|m| m.listed()).collect();
        collection::write_index(&study, &text, &results, &listed).map_err(study_error)?;
        Ok((runs, Some(study.name.clone())))
    })?;
    let dict_of = |s: &Summary| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("name", &s.name)?;
        d.set_item("dir", results_dir.join(&s.name))?;
        d.set_item("points", s.points)?;
        d.set_item("computed", s.computed)?;
        d.set_item("cached", s.cached)?;
        d.set_item("skipped", s.skipped)?;
        d.set_item("failed", s.failed)?;
        d.set_item("merged", s.merged)?;
        d.set_item("seconds", s.seconds)?;
        Ok(d)
    };
    let failed: usize = runs.iter().map(|s| s.failed).sum();
    let out = match &collection_name {
        None => dict_of(&runs[0])?,
        Some(name) => {
            let d = PyDict::new(py);
            d.set_item("name", name)?;
            d.set_item("dir", results_dir.join(name))?;
            let list: Vec<_> = runs.iter().map(dict_of).collect::<PyResult<_>>()?;
            d.set_item("studies", list)?;
            d.set_item("failed", failed)?;
            d
        }
    };
    if failed > 0 {
        let total: usize = runs.iter().map(|s| s.points).sum();
        let name = collection_name.unwrap_or_else(|| runs[0].name.clone());
        return Err(Error::Runtime(format!(
            "{failed} of {total} points failed (recorded; listed in {}/report.md after the merge)",
            results_dir.join(name).display()
        ))
        .into());
    }
    Ok(out)
}
