//! The tissue file: a documented, versioned JSON format.
//!
//! ```json
//! {
//!   "format": "vertexrheo-tissue",
//!   "version": 1,
//!   "box": [[Bxx, Bxy], [Byx, Byy]],          // row-major; columns are the box vectors
//!   "vertices": [[x, y], ...],                 // units sqrt(A0)
//!   "cells": [[[v, nx, ny], ...], ...],        // counter-clockwise corners: vertex, image shift
//!   "parameters": {"uniform": {"k": 1, "a0": 1, "gamma": 0.2887, "p0": 3.6}},
//!   "provenance": {"generator": "hex", "command": "...", "seed": 0, "version": "0.1.0", "options": {...}}
//! }
//! ```
//! `parameters` is either `{"uniform": ModelParams}` (`p0` is the shape
//! index) or `{"per_cell": {"k": [..], "a0": [..], "gamma": [..], "p0": [..]}}`
//! (there `p0` holds preferred *perimeters* `P_C0`). Unknown fields are
//! rejected. Floats are written in shortest round-trip form, so a file read
//! and written again is identical.

use super::IoError;
use crate::geometry::PeriodicBox;
use crate::model::{CellParams, ModelParams};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format tag.
pub const FORMAT: &str = "vertexrheo-tissue";
/// Current version.
pub const VERSION: u32 = 1;

/// Where a tissue came from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Format version (1).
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
            provenance: provenance.clone(),
        }
    }

    /// Build and validate the tissue.
    pub fn to_tissue(&self) -> Result<Tissue, String> {
        if self.format != FORMAT {
            return Err(format!("format is '{}', expected '{FORMAT}'", self.format));
        }
        if self.version != VERSION {
            return Err(format!(
                "unsupported version {} (this build reads {VERSION})",
                self.version
            ));
        }
        let pbox = PeriodicBox::new(self.box_matrix)
            .ok_or("box matrix is degenerate, flipped or not finite")?;
        let cells: Vec<Vec<Corner>> = self
            .cells
            .iter()
            .map(|c| c.iter().map(|&(v, x, y)| Corner::new(v, [x, y])).collect())
            .collect();
        if let Some((i, c)) = cells
            .iter()
            .enumerate()
            .find(|(_, c)| c.len() > crate::model::MAX_SIDES)
        {
            return Err(format!(
                "cell {i} has {} sides (at most {})",
                c.len(),
                crate::model::MAX_SIDES
            ));
        }
        let topology =
            Topology::from_cells(self.vertices.len(), &cells).map_err(|e| e.to_string())?;
        let params = match &self.parameters {
            StoredParams::Uniform(m) => {
                m.validate().map_err(|e| e.to_string())?;
                CellParams::uniform(cells.len(), m)
            }
            StoredParams::PerCell(p) => p.clone(),
        };
        let t = Tissue::new(pbox, self.vertices.clone(), topology, params)
            .map_err(|e| e.to_string())?;
        let inverted = crate::model::CellMeasures::of(&t)
            .area
            .iter()
            .position(|a| a.is_nan() || *a <= 0.0);
        if let Some(c) = inverted {
            return Err(format!(
                "cell {c} has non-positive area (clockwise or inverted)"
            ));
        }
        Ok(t)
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
    let t = file.to_tissue().map_err(|message| IoError::Invalid {
        path: origin.into(),
        message,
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
