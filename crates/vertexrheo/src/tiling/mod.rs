//! Tilings: regular hexagonal (optionally perturbed, pre-deformed and
//! rescaled to zero residual stress), and disordered (random sequential
//! addition + periodic Voronoi, as in the paper).

pub mod disordered;
pub mod hex;
mod rescale;
pub mod voronoi;

pub use disordered::{disordered, rsa_points, DisorderedOptions};
pub use hex::{hexagonal, HexOptions};
pub use rescale::{rescale, stress_free_scale};
pub use voronoi::{periodic_voronoi, Voronoi, VoronoiError};

/// Errors building a tiling.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TilingError {
    /// An option is out of range.
    #[error("{0}")]
    BadOption(String),
    /// Bad model parameters.
    #[error(transparent)]
    Params(#[from] crate::model::ParamError),
    /// The tissue could not be assembled.
    #[error(transparent)]
    Tissue(#[from] crate::tissue::TissueError),
    /// No stress-free rescaling exists.
    #[error("no box rescaling removes the residual pressure: {0}")]
    NoStressFreeScale(String),
}
