//! Studies: a TOML file describing tissues, analyses and figures, run into
//! `results/<study>/` with resumable, shardable, atomically written points.

pub mod points;
pub mod schema;
pub mod store;

pub use points::{PointKey, Shard, TissueKey};
pub use schema::{
    Analysis, FrequencyGrid, Method, PlotKind, PlotSpec, Study, StudyError, TilingKind,
    TissueFamily,
};
pub use store::Store;
