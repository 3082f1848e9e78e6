//! Studies: a TOML file describing tissues, analyses and figures, run into
//! `results/<study>/` with resumable, shardable, atomically written points.
//!
//! Data flow: [`schema`] (the file) → [`points`] (expansion, shards) →
//! [`compute`] (tissues and points, stored by [`store`]) → [`merge`]
//! ([`ensemble`] statistics, fits, tables) → [`figures`] and [`report`].

pub mod cache;
pub mod collection;
pub mod compute;
pub mod ensemble;
pub mod figures;
pub mod merge;
pub mod points;
pub mod report;
pub mod run;
pub mod schema;
pub mod size;
pub mod store;

pub use points::{PointKey, Shard, TissueKey};
pub use run::{run_study, RunSummary, StudyObserver};
pub use schema::{
    Analysis, FrequencyGrid, Method, PlotKind, PlotSpec, Study, StudyError, TilingKind,
    TissueFamily,
};
pub use store::Store;

/// The built-in quick-start study (`vertexrheo run` without arguments).
pub const QUICKSTART: &str = include_str!("../../../../studies/quickstart.toml");

/// Errors of running or merging a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyRunError {
    /// Reading or writing results.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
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
}

/// Merge all points of a study in `store` into `data/`, `figures/` and
/// `report.md`. faer runs single-threaded, so fits and figures do not
/// depend on the thread count.
pub fn merge_study(study: &Study, store: &Store) -> Result<(), StudyRunError> {
    faer::set_global_parallelism(faer::Par::Seq);
    let pts = merge::load_points(study, store)?;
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
    let input = figures::FigureInput {
        study,
        store,
        fits: &fits,
        points: &pts,
        phases: &phases,
    };
    let drawn =
        figures::draw_all(&input, &store.root().join("figures")).map_err(StudyRunError::Figure)?;
    store.write_text(
        "report.md",
        &report::report(study, &fits, &phases, &drawn, &pts),
    )?;
    Ok(())
}
