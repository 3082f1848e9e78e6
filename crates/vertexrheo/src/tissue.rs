//! The tissue: box, vertex positions, topology and cell parameters.

use crate::geometry::{mat_vec, Mat2, PeriodicBox, Vec2};
use crate::model::{CellParams, Dissipation};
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
    /// Dissipation: substrate friction and internal viscosities (default
    /// substrate friction 1 alone).
    pub dissipation: Dissipation,
}

/// Errors building a tissue.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TissueError {
    /// Inconsistent sizes.
    #[error("{0}")]
    Inconsistent(String),
    /// Bad topology.
    #[error(transparent)]
    Topology(#[from] crate::topology::TopologyError),
    /// Bad parameters.
    #[error(transparent)]
    Params(#[from] crate::model::ParamError),
    /// Bad dissipation parameters.
    #[error(transparent)]
    Dissipation(#[from] crate::model::DissipationError),
    /// Degenerate deformation.
    #[error("the deformation gradient makes the box degenerate or flips it")]
    BadDeformation,
    /// Degenerate or non-finite geometry.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// Shortest admitted junction of a cell, as a fraction of its `sqrt(A_C0)`:
/// `1e-9`. A junction of zero length makes the perimeter gradient `0/0`,
/// and one of length `l` gives Hessian entries `~ Gamma/l`; T1 transitions
/// (threshold `0.01`) keep relaxed tissues far above this bound.
pub const MIN_JUNCTION_FRACTION: f64 = 1e-9;

/// Degenerate or non-finite geometry, found when a tissue is built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A vertex position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite position ({x}, {y})")]
    NonFiniteVertex {
        /// Vertex index.
        vertex: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
    },
    /// A cell has more corners than the kernels support.
    #[error("cell {cell} has {sides} sides (at most {max})")]
    TooManySides {
        /// Cell index.
        cell: usize,
        /// Its number of sides.
        sides: usize,
        /// [`crate::model::MAX_SIDES`].
        max: usize,
    },
    /// A junction shorter than [`MIN_JUNCTION_FRACTION`] `sqrt(A_C0)`.
    #[error("cell {cell}: junction {a} -> {b} has length {length:e} sqrt(A0), below the minimum {min:e} (zero-length junction)")]
    ShortJunction {
        /// Cell index.
        cell: usize,
        /// First vertex.
        a: u32,
        /// Second vertex.
        b: u32,
        /// Its length.
        length: f64,
        /// Admitted minimum.
        min: f64,
    },
    /// A cell's area is zero, negative or NaN.
    #[error("cell {cell} has non-positive area {area:e} (clockwise, inverted or degenerate)")]
    NonPositiveArea {
        /// Cell index.
        cell: usize,
        /// Its signed area.
        area: f64,
    },
    /// A derived quantity (area, perimeter, energy, force) is not finite.
    #[error("{quantity} is {value} (not finite)")]
    NonFinite {
        /// What, e.g. `perimeter of cell 3`, `energy`, `force on vertex 7`.
        quantity: String,
        /// Its value.
        value: f64,
    },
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
        if let Some(v) = positions
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(GeometryError::NonFiniteVertex {
                vertex: v,
                x: positions[v][0],
                y: positions[v][1],
            }
            .into());
        }
        params.validate(topology.n_cells())?;
        let t = Tissue {
            pbox,
            positions,
            topology,
            params,
            dissipation: Dissipation::default(),
        };
        t.check_geometry()?;
        Ok(t)
    }

    /// The tissue with dissipation `d` (validated).
    pub fn with_dissipation(mut self, d: Dissipation) -> Result<Self, TissueError> {
        d.validate()?;
        self.dissipation = d;
        Ok(self)
    }

    /// Check the geometry: at most [`crate::model::MAX_SIDES`] sides, no
    /// junction shorter than [`MIN_JUNCTION_FRACTION`] `sqrt(A_C0)`,
    /// positive finite areas, finite perimeters, energy and forces.
    pub fn check_geometry(&self) -> Result<(), GeometryError> {
        use crate::model::cell::CellCorners;
        let max = crate::model::MAX_SIDES;
        for (c, cell) in self.topology.cells().enumerate() {
            if cell.len() > max {
                return Err(GeometryError::TooManySides {
                    cell: c,
                    sides: cell.len(),
                    max,
                });
            }
        }
        for c in 0..self.n_cells() {
            let cc = CellCorners::gather(self, c);
            let min = MIN_JUNCTION_FRACTION * self.params.a0[c].sqrt();
            for k in 0..cc.m {
                let e = cc.edge(k);
                let length = e[0].hypot(e[1]);
                if length.is_nan() || length < min {
                    return Err(GeometryError::ShortJunction {
                        cell: c,
                        a: cc.vertex[k],
                        b: cc.vertex[(k + 1) % cc.m],
                        length,
                        min,
                    });
                }
            }
            let (area, perimeter) = (cc.area(), cc.perimeter());
            if !perimeter.is_finite() {
                return Err(GeometryError::NonFinite {
                    quantity: format!("perimeter of cell {c}"),
                    value: perimeter,
                });
            }
            if !area.is_finite() {
                return Err(GeometryError::NonFinite {
                    quantity: format!("area of cell {c}"),
                    value: area,
                });
            }
            if area <= 0.0 {
                return Err(GeometryError::NonPositiveArea { cell: c, area });
            }
        }
        let mut f = vec![[0.0; 2]; self.n_vertices()];
        let e = crate::model::energy_and_forces(self, &mut crate::model::Workspace::new(), &mut f);
        if !e.is_finite() {
            return Err(GeometryError::NonFinite {
                quantity: "energy".into(),
                value: e,
            });
        }
        if let Some(v) = f
            .iter()
            .position(|x| !(x[0].is_finite() && x[1].is_finite()))
        {
            let value = if f[v][0].is_finite() {
                f[v][1]
            } else {
                f[v][0]
            };
            return Err(GeometryError::NonFinite {
                quantity: format!("force on vertex {v}"),
                value,
            });
        }
        Ok(())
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
