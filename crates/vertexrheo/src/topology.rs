//! Cell topology: cells as counter-clockwise loops of vertex corners.
//!
//! Every corner of a cell names a vertex and an integer periodic-image shift
//! `n`: the corner's unwrapped position is `r[vertex] + B n`. Only shift
//! differences within a cell matter, so a cell's geometry never depends on
//! where its vertices were wrapped, and affine deformations (`r -> F r`,
//! `B -> F B`) keep the shifts valid. There is no minimum-image search in the
//! force loop and no wrapping bug when a cell straddles the boundary.
//!
//! Storage is compressed (one flat corner array with per-cell offsets), which
//! keeps the force loop cache friendly; local edits such as a T1 transition
//! replace the loops of the few cells involved ([`Topology::replace_cells`]).

use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// One corner of a cell: a vertex and the periodic image it is taken in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Corner {
    /// Vertex index.
    pub vertex: u32,
    /// Image shift in units of the box vectors.
    pub shift: [i32; 2],
}

impl Corner {
    /// A corner.
    pub fn new(vertex: u32, shift: [i32; 2]) -> Self {
        Corner { vertex, shift }
    }
}

/// A junction: the edge from vertex `a` to vertex `b`, where `b` is taken in
/// image `shift` relative to `a`, bordered by `cells[0]` (which traverses it
/// a -> b) and `cells[1]` (which traverses it b -> a).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Junction {
    /// First vertex.
    pub a: u32,
    /// Second vertex.
    pub b: u32,
    /// Image of `b` relative to `a`.
    pub shift: [i32; 2],
    /// The two cells sharing the junction.
    pub cells: [u32; 2],
}

/// Errors of a malformed topology.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TopologyError {
    /// A cell has fewer than three corners.
    #[error("cell {0} has {1} corners (at least 3 needed)")]
    DegenerateCell(usize, usize),
    /// A corner names a vertex that does not exist.
    #[error("cell {cell} names vertex {vertex}, but there are only {n_vertices} vertices")]
    BadVertex {
        /// Cell index.
        cell: usize,
        /// Offending vertex index.
        vertex: u32,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// A directed edge appears twice, or a junction is not shared by exactly
    /// two cells traversing it in opposite directions.
    #[error("junction {a} -> {b} (image {shift:?}) {problem}")]
    BadJunction {
        /// First vertex.
        a: u32,
        /// Second vertex.
        b: u32,
        /// Relative image.
        shift: [i32; 2],
        /// What is wrong.
        problem: &'static str,
    },
    /// No cells at all.
    #[error("the tissue has no cells")]
    NoCells,
    /// A corner's periodic image shift is out of range.
    #[error(
        "cell {cell}: vertex {vertex} has image shift {shift:?}, beyond +-{MAX_SHIFT} box periods"
    )]
    BadShift {
        /// Cell index.
        cell: usize,
        /// Vertex.
        vertex: u32,
        /// Its image shift.
        shift: [i32; 2],
    },
    /// A vertex belongs to no cell.
    #[error("vertex {0} belongs to no cell")]
    OrphanVertex(u32),
    /// A cell lists the same corner (vertex and image) twice: a zero-length
    /// junction or a pinched loop. (The same vertex in two different images
    /// is allowed: small periodic systems have such cells.)
    #[error("cell {cell} lists vertex {vertex} (image {shift:?}) twice")]
    RepeatedCorner {
        /// Cell index.
        cell: usize,
        /// Repeated vertex.
        vertex: u32,
        /// Its image shift.
        shift: [i32; 2],
    },
}

/// Largest image shift of a corner, in box periods.
pub const MAX_SHIFT: i32 = 1 << 16;

/// Cell topology in compressed storage.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topology {
    offsets: Vec<u32>,
    corners: Vec<Corner>,
    n_vertices: usize,
}

fn rel(a: [i32; 2], b: [i32; 2]) -> [i32; 2] {
    [b[0] - a[0], b[1] - a[1]]
}

impl Topology {
    /// Build from cell loops, validating the result.
    pub fn from_cells(n_vertices: usize, cells: &[Vec<Corner>]) -> Result<Self, TopologyError> {
        if cells.is_empty() {
            return Err(TopologyError::NoCells);
        }
        // shifts are small integers (a junction crosses at most a few box
        // periods); bounding them keeps every shift difference in range
        for (cell, c) in cells.iter().enumerate() {
            if let Some(k) = c
                .iter()
                .find(|k| k.shift.iter().any(|s| s.unsigned_abs() > MAX_SHIFT as u32))
            {
                return Err(TopologyError::BadShift {
                    cell,
                    vertex: k.vertex,
                    shift: k.shift,
                });
            }
        }
        let mut offsets = Vec::with_capacity(cells.len() + 1);
        let mut corners = Vec::new();
        offsets.push(0);
        for c in cells {
            corners.extend_from_slice(c);
            offsets.push(corners.len() as u32);
        }
        let t = Topology {
            offsets,
            corners,
            n_vertices,
        };
        t.validate()?;
        Ok(t)
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Corners of cell `c`, counter-clockwise.
    #[inline(always)]
    pub fn cell(&self, c: usize) -> &[Corner] {
        &self.corners[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// All corners, flat (cell after cell), and the per-cell offsets into it.
    #[inline(always)]
    pub fn raw(&self) -> (&[u32], &[Corner]) {
        (&self.offsets, &self.corners)
    }

    /// Iterator over the cells' corner loops.
    pub fn cells(&self) -> impl Iterator<Item = &[Corner]> + '_ {
        (0..self.n_cells()).map(move |c| self.cell(c))
    }

    /// Replace the loops of some cells and optionally change the number of
    /// vertices, then validate. On error the topology is left unchanged.
    pub fn replace_cells(
        &mut self,
        replacements: &[(usize, Vec<Corner>)],
        n_vertices: usize,
    ) -> Result<(), TopologyError> {
        let mut loops: Vec<Vec<Corner>> = self.cells().map(|c| c.to_vec()).collect();
        for (c, l) in replacements {
            loops[*c] = l.clone();
        }
        *self = Topology::from_cells(n_vertices, &loops)?;
        Ok(())
    }

    /// Shift every corner of vertex `v` by `dn` image units. Used when vertex
    /// `v` is moved by `-B dn` (wrapping), which leaves all geometry unchanged.
    pub fn shift_vertex(&mut self, v: u32, dn: [i32; 2]) {
        for c in self.corners.iter_mut().filter(|c| c.vertex == v) {
            c.shift[0] += dn[0];
            c.shift[1] += dn[1];
        }
    }

    /// Shift all corners of vertices by per-vertex image offsets `dn[v]`.
    pub fn shift_vertices(&mut self, dn: &[[i32; 2]]) {
        for c in self.corners.iter_mut() {
            let d = dn[c.vertex as usize];
            c.shift[0] += d[0];
            c.shift[1] += d[1];
        }
    }

    /// Check that loops are proper (at least three corners, no corner
    /// listed twice) and that every junction is shared by
    /// exactly two cells traversing it in opposite directions with
    /// consistent image shifts, and that every vertex is used.
    pub fn validate(&self) -> Result<(), TopologyError> {
        let mut used = vec![false; self.n_vertices];
        let mut directed: HashMap<(u32, u32, [i32; 2]), usize> = HashMap::new();
        for (ci, cell) in self.cells().enumerate() {
            if cell.len() < 3 {
                return Err(TopologyError::DegenerateCell(ci, cell.len()));
            }
            for (k, a) in cell.iter().enumerate() {
                if cell[k + 1..].contains(a) {
                    return Err(TopologyError::RepeatedCorner {
                        cell: ci,
                        vertex: a.vertex,
                        shift: a.shift,
                    });
                }
            }
            for (k, a) in cell.iter().enumerate() {
                if a.vertex as usize >= self.n_vertices {
                    return Err(TopologyError::BadVertex {
                        cell: ci,
                        vertex: a.vertex,
                        n_vertices: self.n_vertices,
                    });
                }
                used[a.vertex as usize] = true;
                let b = cell[(k + 1) % cell.len()];
                let key = (a.vertex, b.vertex, rel(a.shift, b.shift));
                if directed.insert(key, ci).is_some() {
                    return Err(TopologyError::BadJunction {
                        a: key.0,
                        b: key.1,
                        shift: key.2,
                        problem: "is traversed twice in the same direction",
                    });
                }
            }
        }
        for &(a, b, s) in directed.keys() {
            if !directed.contains_key(&(b, a, [-s[0], -s[1]])) {
                return Err(TopologyError::BadJunction {
                    a,
                    b,
                    shift: s,
                    problem: "borders only one cell",
                });
            }
        }
        if let Some(v) = used.iter().position(|u| !u) {
            return Err(TopologyError::OrphanVertex(v as u32));
        }
        Ok(())
    }

    /// The junctions, each listed once.
    pub fn junctions(&self) -> Vec<Junction> {
        let mut directed: HashMap<(u32, u32, [i32; 2]), u32> = HashMap::new();
        for (ci, cell) in self.cells().enumerate() {
            for (k, a) in cell.iter().enumerate() {
                let b = cell[(k + 1) % cell.len()];
                directed.insert((a.vertex, b.vertex, rel(a.shift, b.shift)), ci as u32);
            }
        }
        let mut out = Vec::with_capacity(directed.len() / 2);
        for (ci, cell) in self.cells().enumerate() {
            for (k, a) in cell.iter().enumerate() {
                let b = cell[(k + 1) % cell.len()];
                let s = rel(a.shift, b.shift);
                let other = directed[&(b.vertex, a.vertex, [-s[0], -s[1]])];
                // list each junction once: from the cell with the smaller index
                // (ties, i.e. a cell bordering itself, broken by direction)
                let first = (ci as u32) < other
                    || ((ci as u32) == other && (a.vertex, s) < (b.vertex, [-s[0], -s[1]]));
                if first {
                    out.push(Junction {
                        a: a.vertex,
                        b: b.vertex,
                        shift: s,
                        cells: [ci as u32, other],
                    });
                }
            }
        }
        out
    }

    /// For every vertex, the cells it belongs to (with multiplicity when a
    /// small periodic cell touches a vertex twice).
    pub fn vertex_cells(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.n_vertices];
        for (ci, cell) in self.cells().enumerate() {
            for c in cell {
                out[c.vertex as usize].push(ci as u32);
            }
        }
        out
    }

    /// For every vertex, its neighbour vertices along junctions.
    pub fn vertex_neighbours(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.n_vertices];
        for j in self.junctions() {
            out[j.a as usize].push(j.b);
            out[j.b as usize].push(j.a);
        }
        out
    }

    /// Number of sides of every cell (equal to its number of neighbours in a
    /// tiling with three-fold vertices).
    pub fn sides(&self) -> Vec<usize> {
        self.cells().map(|c| c.len()).collect()
    }

    /// Euler characteristic `V - E + F` (0 for a tiling of the torus).
    pub fn euler_characteristic(&self) -> i64 {
        self.n_vertices as i64 - self.junctions().len() as i64 + self.n_cells() as i64
    }
}
