//! The tissue file: a documented, versioned JSON format.
//!
//! ```json
//! {
//!   "format": "vertexrheo-tissue",
//!   "version": 3,
//!   "box": [[Bxx, Bxy], [Byx, Byy]],          // row-major; columns are the box vectors
//!   "vertices": [[x, y], ...],                 // units sqrt(A0)
//!   "cells": [[[v, nx, ny], ...], ...],        // counter-clockwise corners: vertex, image shift
//!   "parameters": {"uniform": {"k": 1, "a0": 1, "gamma": 0.2887, "p0": 3.6, "line_tension": 0}},
//!   "dissipation": {"friction": 1, "junction_viscosity": 0.5},  // optional, see below
//!   "provenance": {"generator": "hex", "command": "...", "seed": 0, "version": "0.1.0", "options": {...}}
//! }
//! ```
//! `parameters` is either `{"uniform": ModelParams}` (`p0` is the shape
//! index) or `{"per_cell": {"k": [..], "a0": [..], "gamma": [..], "p0": [..],
//! "line_tension": [..]}}` (there `p0` holds preferred *perimeters* `P_C0`).
//!
//! Versions: 2 added the junction line tension `line_tension` (`Lambda`,
//! [`crate::model::terms::LineTension`]); version 1 files are read as
//! `Lambda = 0` (they have no such field; one that has it is refused). An
//! absent `line_tension` means 0 in later versions too. 3 added the
//! `dissipation` ([`crate::model::Dissipation`]: `friction`,
//! `junction_viscosity`, `perimeter_viscosity`, `area_viscosity`,
//! `cell_friction`, `rates`, each with its default when absent); it is
//! written only when it differs from substrate friction 1 alone, an absent
//! one means that default, and version 1 and 2 files that have it are
//! refused. Files are always written as version 3. Unknown fields of the
//! geometry and parameters are rejected; unknown `provenance` entries (from
//! newer versions) are kept and written back, since the format `version`
//! alone decides what is incompatible. Floats are written in shortest
//! round-trip form, so a file read and written again is identical.
//!
//! Loading validates everything a computation relies on: the topology
//! (every junction shared by two cells in opposite directions, no corner
//! listed twice), the parameters (admitted ranges in
//! [`crate::model::param_ranges`], per cell in the `per_cell` form) and the
//! geometry ([`Tissue::check_geometry`]: finite vertices, no junction
//! shorter than [`crate::tissue::MIN_JUNCTION_FRACTION`] `sqrt(A0)`,
//! positive areas, finite perimeters, energy and forces).

use super::IoError;
use crate::geometry::PeriodicBox;
use crate::model::{CellParams, Dissipation, ModelParams};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format tag.
pub const FORMAT: &str = "vertexrheo-tissue";
/// Largest box entry accepted, in `sqrt(A0)` (a box of 1e12 cells).
pub const MAX_BOX_ENTRY: f64 = 1e6;
/// Current version (written; [`READ_VERSIONS`] are read).
pub const VERSION: u32 = 3;
/// Versions this build reads: 1 (no line tension), 2 (no dissipation) and 3.
pub const READ_VERSIONS: [u32; 3] = [1, 2, 3];

/// Where a tissue came from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Generator name (`hex`, `disordered`, `relax`, ...).
    #[serde(default)]
    pub generator: String,
    /// Command line that produced the file.
    #[serde(default)]
    pub command: String,
    /// Random seed, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// vertexrheo version.
    #[serde(default)]
    pub version: String,
    /// Generator options and further history (free-form JSON).
    #[serde(default, skip_serializing_if = "serde_json::Value::is_null")]
    pub options: serde_json::Value,
    /// Entries this version does not know (written by newer versions),
    /// kept so that they are written back unchanged.
    #[serde(flatten)]
    pub other: std::collections::BTreeMap<String, serde_json::Value>,
}

impl Provenance {
    /// The tiling class of the relaxation defaults
    /// ([`crate::solvers::relax::TilingClass`]): hexagonal when the
    /// generator is `hex` or the generator options (or the study's
    /// `options.tiling`) are those of a hexagonal tiling (they have `nx`),
    /// else disordered.
    pub fn tiling_class(&self) -> crate::solvers::TilingClass {
        let o = &self.options;
        if self.generator == "hex" || o.get("nx").is_some() || o["tiling"].get("nx").is_some() {
            crate::solvers::TilingClass::Hexagonal
        } else {
            crate::solvers::TilingClass::Disordered
        }
    }
}

/// Why a parsed tissue file is not a valid tissue.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TissueFileError {
    /// The `format` tag is wrong.
    #[error("format is '{0}', expected '{FORMAT}'")]
    Format(String),
    /// The format version is not one this build reads.
    #[error("unsupported version {0} (this build reads versions 1 to {VERSION})")]
    Version(u32),
    /// A field the file's version does not have.
    #[error("{field} is not part of version {version} files (it needs version {needs} or later)")]
    NotInVersion {
        /// The field.
        field: &'static str,
        /// The first version that has it.
        needs: u32,
        /// The file's version.
        version: u32,
    },
    /// The box matrix is unusable.
    #[error("box matrix is degenerate, flipped or not finite")]
    BadBox,
    /// A box entry beyond [`MAX_BOX_ENTRY`].
    #[error("box entry {} is beyond +-{MAX_BOX_ENTRY:e} sqrt(A0)", crate::model::short_number(*.0))]
    BoxTooLarge(f64),
    /// The topology is malformed.
    #[error(transparent)]
    Topology(#[from] crate::topology::TopologyError),
    /// The parameters are out of range.
    #[error(transparent)]
    Params(#[from] crate::model::ParamError),
    /// The tissue is inconsistent or its geometry degenerate.
    #[error(transparent)]
    Tissue(#[from] crate::tissue::TissueError),
}

/// Parameters as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum StoredParams {
    /// All cells alike.
    Uniform(ModelParams),
    /// One value per cell.
    PerCell(CellParams),
}

/// The file's schema.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TissueFile {
    /// Must be `vertexrheo-tissue`.
    pub format: String,
    /// Format version (1, 2 or 3).
    pub version: u32,
    /// Box matrix.
    #[serde(rename = "box")]
    pub box_matrix: [[f64; 2]; 2],
    /// Vertex positions.
    pub vertices: Vec<[f64; 2]>,
    /// Cells as `[vertex, nx, ny]` corners.
    pub cells: Vec<Vec<(u32, i32, i32)>>,
    /// Cell parameters.
    pub parameters: StoredParams,
    /// Dissipation (version 3; absent: substrate friction 1 alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dissipation: Option<Dissipation>,
    /// Provenance.
    #[serde(default)]
    pub provenance: Provenance,
}

impl TissueFile {
    /// Capture a tissue.
    pub fn from_tissue(t: &Tissue, provenance: &Provenance) -> Self {
        let parameters = match t.params.as_uniform() {
            Some(m) if CellParams::uniform(t.n_cells(), &m) == t.params => StoredParams::Uniform(m),
            _ => StoredParams::PerCell(t.params.clone()),
        };
        TissueFile {
            format: FORMAT.into(),
            version: VERSION,
            box_matrix: t.pbox.matrix,
            vertices: t.positions.clone(),
            cells: t
                .topology
                .cells()
                .map(|c| {
                    c.iter()
                        .map(|k| (k.vertex, k.shift[0], k.shift[1]))
                        .collect()
                })
                .collect(),
            parameters,
            dissipation: (t.dissipation != Dissipation::default()).then_some(t.dissipation),
            provenance: provenance.clone(),
        }
    }

    /// Build and validate the tissue.
    pub fn to_tissue(&self) -> Result<Tissue, TissueFileError> {
        if self.format != FORMAT {
            return Err(TissueFileError::Format(self.format.clone()));
        }
        if !READ_VERSIONS.contains(&self.version) {
            return Err(TissueFileError::Version(self.version));
        }
        if let Some(&x) = self
            .box_matrix
            .iter()
            .flatten()
            .find(|x| x.abs() > MAX_BOX_ENTRY)
        {
            return Err(TissueFileError::BoxTooLarge(x));
        }
        let pbox = PeriodicBox::new(self.box_matrix).ok_or(TissueFileError::BadBox)?;
        let cells: Vec<Vec<Corner>> = self
            .cells
            .iter()
            .map(|c| c.iter().map(|&(v, x, y)| Corner::new(v, [x, y])).collect())
            .collect();
        let topology = Topology::from_cells(self.vertices.len(), &cells)?;
        let has_line_tension = match &self.parameters {
            StoredParams::Uniform(m) => m.line_tension != 0.0,
            StoredParams::PerCell(p) => !p.line_tension.is_empty(),
        };
        if self.version == 1 && has_line_tension {
            return Err(TissueFileError::NotInVersion {
                field: "line_tension",
                version: 1,
                needs: 2,
            });
        }
        if self.version < 3 && self.dissipation.is_some() {
            return Err(TissueFileError::NotInVersion {
                field: "dissipation",
                version: self.version,
                needs: 3,
            });
        }
        let params = match &self.parameters {
            StoredParams::Uniform(m) => {
                m.validate()?;
                CellParams::uniform(cells.len(), m)
            }
            StoredParams::PerCell(p) => {
                let mut p = p.clone();
                p.fill_defaults(cells.len());
                p
            }
        };
        Ok(Tissue::new(pbox, self.vertices.clone(), topology, params)?
            .with_dissipation(self.dissipation.unwrap_or_default())?)
    }
}

/// Serialise a tissue to pretty JSON.
pub fn tissue_to_json(t: &Tissue, provenance: &Provenance) -> String {
    let mut s = serde_json::to_string_pretty(&TissueFile::from_tissue(t, provenance))
        .expect("tissue serialises");
    s.push('\n');
    s
}

/// Parse a tissue from JSON text; `origin` names the source in errors.
pub fn tissue_from_json(text: &str, origin: &str) -> Result<(Tissue, Provenance), IoError> {
    let file: TissueFile = serde_json::from_str(text).map_err(|e| IoError::Parse {
        path: origin.into(),
        message: format!("not a valid tissue file: {e}"),
    })?;
    let t = file.to_tissue().map_err(|reason| IoError::Invalid {
        path: origin.into(),
        reason,
    })?;
    Ok((t, file.provenance))
}

/// Read a tissue file.
pub fn read_tissue(path: &Path) -> Result<(Tissue, Provenance), IoError> {
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Io {
        path: path.display().to_string(),
        source,
    })?;
    tissue_from_json(&text, &path.display().to_string())
}

/// Write a tissue file atomically.
pub fn write_tissue(path: &Path, t: &Tissue, provenance: &Provenance) -> Result<(), IoError> {
    super::write_atomic(path, tissue_to_json(t, provenance).as_bytes())
}
