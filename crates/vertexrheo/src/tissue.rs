//! The tissue: box, vertex positions, topology and cell parameters.

use crate::geometry::{mat_vec, Mat2, PeriodicBox, Vec2};
use crate::model::CellParams;
use crate::topology::Topology;

/// Complete state of a vertex-model tissue.
#[derive(Debug, Clone, PartialEq)]
pub struct Tissue {
    /// Periodic box.
    pub pbox: PeriodicBox,
    /// Vertex positions (in units of `sqrt(A0)`).
    pub positions: Vec<Vec2>,
    /// Cells as vertex loops.
    pub topology: Topology,
    /// Per-cell parameters.
    pub params: CellParams,
}

/// Errors building a tissue.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TissueError {
    /// Inconsistent sizes.
    #[error("{0}")]
    Inconsistent(String),
    /// Bad topology.
    #[error("topology: {0}")]
    Topology(#[from] crate::topology::TopologyError),
    /// Bad parameters.
    #[error("parameters: {0}")]
    Params(#[from] crate::model::ParamError),
    /// Degenerate deformation.
    #[error("the deformation gradient makes the box degenerate or flips it")]
    BadDeformation,
}

impl Tissue {
    /// A validated tissue.
    pub fn new(
        pbox: PeriodicBox,
        positions: Vec<Vec2>,
        topology: Topology,
        params: CellParams,
    ) -> Result<Self, TissueError> {
        if positions.len() != topology.n_vertices() {
            return Err(TissueError::Inconsistent(format!(
                "{} vertex positions for a topology with {} vertices",
                positions.len(),
                topology.n_vertices()
            )));
        }
        if positions
            .iter()
            .any(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(TissueError::Inconsistent(
                "a vertex position is not finite".into(),
            ));
        }
        params.validate(topology.n_cells())?;
        Ok(Tissue {
            pbox,
            positions,
            topology,
            params,
        })
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.topology.n_cells()
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Unwrapped position of a corner: `r[v] + B n`.
    #[inline(always)]
    pub fn corner_position(&self, c: crate::topology::Corner) -> Vec2 {
        let r = self.positions[c.vertex as usize];
        let o = self.pbox.image(c.shift);
        [r[0] + o[0], r[1] + o[1]]
    }

    /// Apply an affine deformation `r -> F r`, `B -> F B` to box and
    /// vertices together.
    pub fn deform(&mut self, f: &Mat2) -> Result<(), TissueError> {
        self.pbox = self.pbox.deformed(f).ok_or(TissueError::BadDeformation)?;
        for r in self.positions.iter_mut() {
            *r = mat_vec(f, *r);
        }
        Ok(())
    }

    /// Move every vertex into the primary box, adjusting corner shifts so
    /// that no cell's geometry changes.
    pub fn wrap_vertices(&mut self) {
        let mut dn = vec![[0i32; 2]; self.positions.len()];
        for (r, d) in self.positions.iter_mut().zip(dn.iter_mut()) {
            let n = self.pbox.wrap_shift(*r);
            if n != [0, 0] {
                let o = self.pbox.image(n);
                *r = [r[0] - o[0], r[1] - o[1]];
                *d = n;
            }
        }
        self.topology.shift_vertices(&dn);
    }
}
