//! Input and output: the tissue file format and atomic file writes.

mod atomic;
pub mod rheovm;
pub mod tissue_file;

pub use atomic::{is_temporary_name, remove_stale_temporaries, write_atomic, STALE_TEMPORARY_AGE};
pub use rheovm::{tissue_from_rheovm, tissue_to_rheovm, RheoVmUnits};
pub use tissue_file::{
    read_tissue, tissue_from_json, tissue_to_json, write_tissue, Provenance, TissueFile,
    TissueFileError,
};

/// Errors of reading or writing files.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The file is not valid JSON of the expected schema.
    #[error("{path}: {message}")]
    Parse {
        /// File path.
        path: String,
        /// What is wrong (serde's message with line and column).
        message: String,
    },
    /// The content parses but is not a valid tissue.
    #[error("{path}: {reason}")]
    Invalid {
        /// File path.
        path: String,
        /// What is wrong.
        reason: TissueFileError,
    },
}
