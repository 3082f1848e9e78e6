//! # vertexrheo-study
//!
//! Studies of the [`vertexrheo`] physics library: a TOML file describing
//! tissues, analyses and figures, run into `results/<study>/` with
//! resumable, shardable, atomically written points; the figures ([`plot`])
//! and tissue pictures ([`render`]) drawn from the stored results. The
//! physics crate does not depend on this one (nor on plotting, PNG or TOML).
//!
//! Data flow: [`schema`] (the file) → [`points`] (expansion) and [`plan`]
//! (which shard takes which tissue, by expected cost) →
//! [`compute`] (tissues and points, stored by [`store`] with the
//! [`definition`] each was computed from, shared through the [`cache`]) →
//! [`compute`] and [`protocols`] for the nonlinear protocols, and
//! [`figure_points`] for what a few figures compute →
//! [`merge`] ([`ensemble`] statistics, fits, tables) → [`figures`] and
//! [`report`]. A stored result is reused, or merged, only if its
//! definition is the one the study asks.

pub mod cache;
pub mod collection;
pub mod compute;
pub mod definition;
pub mod ensemble;
pub mod figure_points;
pub mod figures;
pub mod merge;
pub mod plan;
pub mod plot;
pub mod points;
pub mod protocols;
pub mod render;
pub mod report;
pub mod run;
pub mod schema;
pub mod size;
pub mod store;
pub mod transition;

pub use definition::{Definition, Mismatch};
pub use points::{PointKey, Shard, TissueKey};
pub use run::{check_results, clear_stale_results, run_study, RunSummary, StudyObserver};
pub use schema::{
    Analysis, FrequencyGrid, Method, PlotKind, PlotSpec, Study, StudyError, TilingKind,
    TissueFamily,
};
pub use store::Store;

/// The built-in quick-start study (`vertexrheo run` without arguments).
pub const QUICKSTART: &str = include_str!("../../../studies/quickstart.toml");

/// Errors of running or merging a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyRunError {
    /// Reading or writing results.
    #[error(transparent)]
    Io(#[from] vertexrheo::io::IoError),
    /// A point or tissue could not be computed.
    #[error("{id}: {message}")]
    Point {
        /// Point or tissue id.
        id: String,
        /// What failed.
        message: String,
    },
    /// Merging found missing points.
    #[error("{missing} of {total} points are not computed yet (first: {first}); run the remaining shards first")]
    Incomplete {
        /// Missing count.
        missing: usize,
        /// Total.
        total: usize,
        /// First missing id.
        first: String,
    },
    /// The study file.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A figure.
    #[error("{0}")]
    Figure(String),
    /// The observer asked to stop ([`StudyObserver::stop_requested`]);
    /// the points finished before are stored.
    #[error("the run was interrupted; finished points are stored, rerun to resume")]
    Interrupted,
    /// A stored tissue or point was computed from another definition than
    /// the study asks.
    #[error(transparent)]
    Definition(#[from] Box<DefinitionError>),
}

/// Which kind of stored result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Item {
    /// A tissue file (`tissues/`).
    Tissue,
    /// A point file (`points/`).
    Point,
    /// A protocol point file (`protocols/`).
    Protocol,
    /// A figure point file (`figure-points/`).
    Figure,
}

/// Which check found a mismatch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckedBy {
    /// A run, against the study it was given.
    Run,
    /// A merge, against the folder's `study.toml`.
    Merge,
}

/// A stored result whose definition is not the one asked for (see
/// [`definition`]): one line naming the folder, the item and the first
/// differing field with its stored and asked values.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{dir}: {} {id} {}", item_name(.item), mismatch_text(.mismatch, .by))]
pub struct DefinitionError {
    /// The study's results folder.
    pub dir: String,
    /// Tissue or point.
    pub item: Item,
    /// Its id (file stem).
    pub id: String,
    /// How it differs.
    pub mismatch: Mismatch,
    /// Run or merge.
    pub by: CheckedBy,
}

fn item_name(i: &Item) -> &'static str {
    match i {
        Item::Tissue => "tissue",
        Item::Point => "point",
        Item::Protocol => "protocol point",
        Item::Figure => "figure point",
    }
}

fn mismatch_text(m: &Mismatch, by: &CheckedBy) -> String {
    let by = *by;
    let advice = match by {
        CheckedBy::Run => "rerun with --fresh to recompute, or use another --results folder",
        CheckedBy::Merge => "rerun the study's shards with --fresh",
    };
    match (m, by) {
        (Mismatch::Field(d), CheckedBy::Run) => format!(
            "was computed with {} = {}, the study now asks {}; {advice}",
            d.path, d.stored, d.asked
        ),
        (Mismatch::Field(d), CheckedBy::Merge) => format!(
            "was computed with {} = {}, but study.toml asks {}; results of different versions of a study are not merged ({advice})",
            d.path, d.stored, d.asked
        ),
        (Mismatch::Missing, _) => format!(
            "predates definition checks (its file stores no definition, so what it was computed from is unknown); {advice}"
        ),
        (Mismatch::Digest, _) => {
            format!("stores a digest that does not match its stored definition; {advice}")
        }
    }
}

impl DefinitionError {
    /// The boxed error of a run or merge.
    pub fn boxed(
        store: &Store,
        item: Item,
        id: &str,
        mismatch: Mismatch,
        by: CheckedBy,
    ) -> StudyRunError {
        StudyRunError::Definition(Box::new(DefinitionError {
            dir: store.root().display().to_string(),
            item,
            id: id.to_string(),
            mismatch,
            by,
        }))
    }
}

/// Merge all points of a study in `store` into `data/`, `figures/` and
/// `report.md`. faer runs single-threaded, so fits and figures do not
/// depend on the thread count.
///
/// Every stored tissue and point of the study must have been computed from
/// the definition the study asks (else a [`DefinitionError`] and nothing is
/// written), so results of two versions of a study are never mixed. Then
/// stale temporary files of interrupted writes are removed (see
/// [`store`]).
pub fn merge_study(study: &Study, store: &Store) -> Result<(), StudyRunError> {
    faer::set_global_parallelism(faer::Par::Seq);
    merge::check_tissues(study, store)?;
    let pts = merge::load_points(study, store)?;
    let protocol_points = merge::load_protocol_points(study, store)?;
    let figure_points = merge::load_figure_points(study, store)?;
    store.remove_stale_temporaries()?;
    let fits = merge::fit_ensembles(study, &pts);
    let phases = merge::phase_table(study, &pts);
    for fam in &study.tissues {
        for &mode in &study.analysis.modes {
            let base = format!("data/{}-{}", fam.name, mode.name());
            store.write_text(
                &format!("{base}.csv"),
                &merge::raw_csv(&pts, &fam.name, mode),
            )?;
            store.write_text(
                &format!("{base}-mean.csv"),
                &merge::mean_csv(&fits, &fam.name, mode),
            )?;
            store.write_text(
                &format!("{base}-fits.csv"),
                &merge::fits_csv(&fits, &fam.name, mode),
            )?;
        }
    }
    store.write_text("data/phases.csv", &merge::phases_csv(&phases))?;
    for spec in &study.protocols {
        store.write_text(
            &format!("data/protocol-{}.csv", spec.name),
            &merge::protocol_csv(&protocol_points, &spec.name),
        )?;
    }
    let input = figures::FigureInput {
        study,
        store,
        fits: &fits,
        points: &pts,
        phases: &phases,
        protocols: &protocol_points,
        figure_points: &figure_points,
    };
    let drawn =
        figures::draw_all(&input, &store.root().join("figures")).map_err(StudyRunError::Figure)?;
    store.write_text(
        "report.md",
        &report::report(study, &fits, &phases, &drawn, &pts, &protocol_points),
    )?;
    Ok(())
}
