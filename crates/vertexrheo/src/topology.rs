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
//! replace the loops of the few cells involved ([`Topology::replace_cells`],
//! [`Topology::replace_cells_indexed`]).
//!
//! # Local edits
//!
//! A relaxation of a large disordered tissue performs T1 transitions in
//! proportion to its size, so the work per T1 must not grow with the tissue.
//! [`VertexCells`] (for every vertex, the cells holding it, in index arrays)
//! finds the junctions between two vertices
//! ([`Topology::junctions_between`]) and the cells around a vertex without a
//! pass over the tissue, and [`Topology::replace_cells_indexed`] replaces a
//! few loops in place, validates only what the replacement can change (the
//! topology before is valid, so the new one is valid if and only if the new
//! loops fit their unchanged neighbours), and updates the [`VertexCells`].
//! Debug builds (and so the tests) validate the whole result as well. No
//! hash maps anywhere: [`Topology::validate`] and [`Topology::junctions`]
//! pair the two sides of a junction through the corners of its start vertex,
//! which also makes them deterministic (in order, and in which error is
//! reported).

use serde::{Deserialize, Serialize};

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

/// A directed edge: start vertex, end vertex, image of the end relative to
/// the start.
type Edge = (u32, u32, [i32; 2]);

fn reverse((a, b, s): Edge) -> Edge {
    (b, a, [-s[0], -s[1]])
}

/// Whether the loop `cell` traverses the directed edge `e`.
fn has_edge(cell: &[Corner], e: Edge) -> bool {
    let m = cell.len();
    (0..m).any(|k| {
        let (p, q) = (cell[k], cell[(k + 1) % m]);
        p.vertex == e.0 && q.vertex == e.1 && rel(p.shift, q.shift) == e.2
    })
}

fn push_edges(cell: &[Corner], out: &mut Vec<Edge>) {
    let m = cell.len();
    for k in 0..m {
        let (p, q) = (cell[k], cell[(k + 1) % m]);
        out.push((p.vertex, q.vertex, rel(p.shift, q.shift)));
    }
}

/// For every vertex, the cells holding it: index arrays (one flat list with
/// per-vertex offsets), each vertex's cells in increasing order with
/// multiplicity (a cell holding the vertex twice, as small periodic cells
/// can, is listed twice), as [`Topology::vertex_cells`].
///
/// Built in one pass over the corners ([`VertexCells::new`]) and kept up to
/// date by [`Topology::replace_cells_indexed`], which touches only the
/// vertices of the replaced loops.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VertexCells {
    start: Vec<u32>,
    cells: Vec<u32>,
}

impl VertexCells {
    /// The cells of every vertex of `t`.
    pub fn new(t: &Topology) -> Self {
        let n = t.n_vertices;
        let mut start = vec![0u32; n + 1];
        for c in &t.corners {
            start[c.vertex as usize + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start[..n].to_vec();
        let mut cells = vec![0u32; t.corners.len()];
        for ci in 0..t.n_cells() {
            for c in t.cell(ci) {
                let f = &mut fill[c.vertex as usize];
                cells[*f as usize] = ci as u32;
                *f += 1;
            }
        }
        VertexCells { start, cells }
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.start.len() - 1
    }

    /// The cells holding vertex `v`, in increasing order, with multiplicity.
    #[inline]
    pub fn of(&self, v: u32) -> &[u32] {
        &self.cells[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    /// As nested lists (the layout of [`Topology::vertex_cells`]).
    pub fn to_lists(&self) -> Vec<Vec<u32>> {
        (0..self.n_vertices() as u32)
            .map(|v| self.of(v).to_vec())
            .collect()
    }

    /// The distinct cells holding `v`.
    fn distinct(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        let l = self.of(v);
        l.iter()
            .enumerate()
            .filter(move |&(i, c)| i == 0 || l[i - 1] != *c)
            .map(|(_, &c)| c)
    }

    /// Update for the replacement of the (sorted, distinct) cells `repl` of
    /// `old` (before the replacement): only the vertices of the old and new
    /// loops. `false` if a vertex's number of cells changes (the lists are
    /// then partly updated and must be rebuilt).
    fn update(&mut self, old: &Topology, repl: &[(usize, &[Corner])]) -> bool {
        let replaced = |c: u32| repl.iter().any(|&(r, _)| r == c as usize);
        let mut touched: Vec<u32> = Vec::new();
        for &(c, l) in repl {
            touched.extend(old.cell(c).iter().map(|k| k.vertex));
            touched.extend(l.iter().map(|k| k.vertex));
        }
        touched.sort_unstable();
        touched.dedup();
        let mut list: Vec<u32> = Vec::new();
        for v in touched {
            list.clear();
            list.extend(self.of(v).iter().copied().filter(|&c| !replaced(c)));
            for &(c, l) in repl {
                list.extend(l.iter().filter(|k| k.vertex == v).map(|_| c as u32));
            }
            list.sort_unstable();
            let range = self.start[v as usize] as usize..self.start[v as usize + 1] as usize;
            if range.len() != list.len() {
                return false;
            }
            self.cells[range].copy_from_slice(&list);
        }
        true
    }
}

/// For every vertex, its corners: `(cell, position in the flat corner
/// array)`, in the order of the corner array. Vertices out of range are left
/// out (validation reports them).
struct CornerIndex {
    start: Vec<u32>,
    at: Vec<(u32, u32)>,
}

impl CornerIndex {
    fn new(t: &Topology) -> Self {
        let n = t.n_vertices;
        let mut start = vec![0u32; n + 1];
        for c in t.corners.iter().filter(|c| (c.vertex as usize) < n) {
            start[c.vertex as usize + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start[..n].to_vec();
        let mut at = vec![(0u32, 0u32); start[n] as usize];
        for ci in 0..t.n_cells() {
            let o = t.offsets[ci];
            for (k, c) in t.cell(ci).iter().enumerate() {
                if (c.vertex as usize) < n {
                    let f = &mut fill[c.vertex as usize];
                    at[*f as usize] = (ci as u32, o + k as u32);
                    *f += 1;
                }
            }
        }
        CornerIndex { start, at }
    }

    fn of(&self, v: u32) -> &[(u32, u32)] {
        &self.at[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }
}

fn bad_shift(k: &Corner) -> bool {
    k.shift.iter().any(|s| s.unsigned_abs() > MAX_SHIFT as u32)
}

/// `replacements` sorted by cell, each cell once (the last replacement of a
/// cell listed twice wins, as when they are applied in order). Panics on a
/// cell out of range.
fn sorted(replacements: &[(usize, Vec<Corner>)], n_cells: usize) -> Vec<(usize, &[Corner])> {
    let mut all: Vec<(usize, &[Corner])> = replacements
        .iter()
        .map(|(c, l)| {
            assert!(*c < n_cells, "cell {c} out of range ({n_cells} cells)");
            (*c, l.as_slice())
        })
        .collect();
    // stable: the replacements of one cell stay in order, the last is kept
    all.sort_by_key(|&(c, _)| c);
    let mut out: Vec<(usize, &[Corner])> = Vec::with_capacity(all.len());
    for r in all {
        match out.last_mut() {
            Some(last) if last.0 == r.0 => *last = r,
            _ => out.push(r),
        }
    }
    out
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
            if let Some(k) = c.iter().find(|k| bad_shift(k)) {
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
    /// vertices, then validate the whole topology. On error the topology is
    /// left unchanged. (T1 transitions use [`Topology::replace_cells_indexed`],
    /// which validates locally.)
    pub fn replace_cells(
        &mut self,
        replacements: &[(usize, Vec<Corner>)],
        n_vertices: usize,
    ) -> Result<(), TopologyError> {
        let repl = sorted(replacements, self.n_cells());
        self.replace_cells_full(&repl, n_vertices)
    }

    /// [`Topology::replace_cells`] with `repl` sorted and distinct.
    fn replace_cells_full(
        &mut self,
        repl: &[(usize, &[Corner])],
        n_vertices: usize,
    ) -> Result<(), TopologyError> {
        // the other cells were valid, shifts included
        for &(cell, l) in repl {
            if let Some(k) = l.iter().find(|k| bad_shift(k)) {
                return Err(TopologyError::BadShift {
                    cell,
                    vertex: k.vertex,
                    shift: k.shift,
                });
            }
        }
        let mut t = self.clone();
        t.splice(repl);
        t.n_vertices = n_vertices;
        t.validate()?;
        *self = t;
        Ok(())
    }

    /// Replace the loops of some cells, keeping the number of vertices, and
    /// update `index` (the [`VertexCells`] of this topology) to match. The
    /// work is local: the new loops are checked against the old ones and the
    /// cells around their vertices only, which is a complete validation
    /// because the topology before was valid (debug builds validate the whole
    /// result as well). The corner array is edited in place, moving only the
    /// corners between the first and the last replaced cell. On error the
    /// topology and `index` are left unchanged, and the error is the one
    /// [`Topology::replace_cells`] reports.
    pub fn replace_cells_indexed(
        &mut self,
        replacements: &[(usize, Vec<Corner>)],
        index: &mut VertexCells,
    ) -> Result<(), TopologyError> {
        debug_assert_eq!(*index, VertexCells::new(self), "stale vertex cells");
        let repl = sorted(replacements, self.n_cells());
        if repl.is_empty() {
            return Ok(());
        }
        if !self.locally_valid(&repl, index) {
            // an invalid replacement: the full validation names the problem
            let n = self.n_vertices;
            let out = self.replace_cells_full(&repl, n);
            debug_assert!(out.is_err(), "local validation refused a valid topology");
            if out.is_ok() {
                *index = VertexCells::new(self);
            }
            return out;
        }
        #[cfg(debug_assertions)]
        {
            let mut full = self.clone();
            full.splice(&repl);
            if let Err(e) = full.validate() {
                panic!("local validation accepted an invalid topology: {e}");
            }
        }
        let in_place = index.update(self, &repl);
        self.splice(&repl);
        if !in_place {
            *index = VertexCells::new(self);
        }
        debug_assert_eq!(*index, VertexCells::new(self), "vertex cells not updated");
        Ok(())
    }

    /// Write the loops `repl` (sorted, distinct cells) into the corner array,
    /// moving only the corners from the first to the last replaced cell (and
    /// the offsets after it when the number of corners changes).
    fn splice(&mut self, repl: &[(usize, &[Corner])]) {
        let (Some(&(lo, _)), Some(&(hi, _))) = (repl.first(), repl.last()) else {
            return;
        };
        let start = self.offsets[lo] as usize;
        let end = self.offsets[hi + 1] as usize;
        let mut seg: Vec<Corner> = Vec::with_capacity(end - start + 2 * repl.len());
        // new offsets of cells lo + 1 ..= hi + 1
        let mut new_offsets: Vec<u32> = Vec::with_capacity(hi - lo + 1);
        let mut next = lo; // first cell not yet copied
        for &(c, l) in repl {
            // the unchanged cells next .. c in one piece
            let (a, b) = (self.offsets[next] as usize, self.offsets[c] as usize);
            let base = (start + seg.len()) as i64 - a as i64;
            new_offsets.extend(
                self.offsets[next + 1..=c]
                    .iter()
                    .map(|&o| (o as i64 + base) as u32),
            );
            seg.extend_from_slice(&self.corners[a..b]);
            seg.extend_from_slice(l);
            new_offsets.push((start + seg.len()) as u32);
            next = c + 1;
        }
        debug_assert_eq!(new_offsets.len(), hi - lo + 1);
        let delta = seg.len() as i64 - (end - start) as i64;
        if delta == 0 {
            self.corners[start..end].copy_from_slice(&seg);
        } else {
            self.corners.splice(start..end, seg);
            for o in &mut self.offsets[hi + 2..] {
                *o = (*o as i64 + delta) as u32;
            }
        }
        self.offsets[lo + 1..=hi + 1].copy_from_slice(&new_offsets);
    }

    /// Whether replacing the (sorted, distinct) cells `repl` gives a valid
    /// topology, from the replaced loops and the cells around their vertices
    /// alone; `index` is this topology's [`VertexCells`].
    ///
    /// This topology is valid, so with `O` the directed edges of the old
    /// loops, `N` those of the new loops and `U` those of the other cells,
    /// the result is valid if and only if the new loops are proper (at least
    /// three corners, none repeated, vertices in range, shifts bounded), no
    /// edge is twice in `N`, and
    /// * an edge of `O` whose reverse is not in `O` (it is in `U`) is in `N`;
    /// * an edge of `N` whose reverse is not in `N` is in `O` and its reverse
    ///   is not (its reverse is then in `U`, and it is not);
    /// * an edge of `N` not in `O` is not in `U` (looked up in the cells of
    ///   its start vertex);
    /// * a vertex of the old loops missing from the new ones is in another
    ///   cell.
    fn locally_valid(&self, repl: &[(usize, &[Corner])], index: &VertexCells) -> bool {
        let n = self.n_vertices;
        let replaced = |c: u32| repl.iter().any(|&(r, _)| r == c as usize);
        let mut old: Vec<Edge> = Vec::new();
        let mut new: Vec<Edge> = Vec::new();
        for &(c, l) in repl {
            if l.len() < 3 {
                return false;
            }
            for (k, a) in l.iter().enumerate() {
                if a.vertex as usize >= n || bad_shift(a) || l[k + 1..].contains(a) {
                    return false;
                }
            }
            push_edges(self.cell(c), &mut old);
            push_edges(l, &mut new);
        }
        for (i, e) in new.iter().enumerate() {
            if new[i + 1..].contains(e) {
                return false;
            }
        }
        for f in &old {
            if !old.contains(&reverse(*f)) && !new.contains(f) {
                return false;
            }
        }
        for &e in &new {
            let in_old = old.contains(&e);
            if !new.contains(&reverse(e)) {
                if !in_old || old.contains(&reverse(e)) {
                    return false;
                }
            } else if !in_old
                && index
                    .distinct(e.0)
                    .any(|c| !replaced(c) && has_edge(self.cell(c as usize), e))
            {
                return false;
            }
        }
        for &(a, _, _) in &old {
            if !new.iter().any(|e| e.0 == a) && index.distinct(a).all(replaced) {
                return false;
            }
        }
        true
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

    /// Flat position of the corner after the one at flat position `p` in
    /// cell `c`.
    #[inline]
    fn next_position(&self, c: u32, p: u32) -> u32 {
        if p + 1 == self.offsets[c as usize + 1] {
            self.offsets[c as usize]
        } else {
            p + 1
        }
    }

    /// The cell traversing the directed edge `e`, through the corners of its
    /// start vertex.
    fn edge_cell(&self, index: &CornerIndex, e: Edge) -> Option<u32> {
        index.of(e.0).iter().find_map(|&(c, p)| {
            let q = self.corners[self.next_position(c, p) as usize];
            (q.vertex == e.1 && rel(self.corners[p as usize].shift, q.shift) == e.2).then_some(c)
        })
    }

    /// Check that loops are proper (at least three corners, no corner
    /// listed twice) and that every junction is shared by
    /// exactly two cells traversing it in opposite directions with
    /// consistent image shifts, and that every vertex is used. The first
    /// problem in the order of the cells is reported.
    pub fn validate(&self) -> Result<(), TopologyError> {
        let index = CornerIndex::new(self);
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
            let o = self.offsets[ci];
            for (k, a) in cell.iter().enumerate() {
                if a.vertex as usize >= self.n_vertices {
                    return Err(TopologyError::BadVertex {
                        cell: ci,
                        vertex: a.vertex,
                        n_vertices: self.n_vertices,
                    });
                }
                let b = cell[(k + 1) % cell.len()];
                let s = rel(a.shift, b.shift);
                // the same edge started by an earlier corner of `a`
                let p = o + k as u32;
                let twice =
                    index
                        .of(a.vertex)
                        .iter()
                        .take_while(|&&(_, q)| q < p)
                        .any(|&(c, q)| {
                            let r = self.corners[self.next_position(c, q) as usize];
                            r.vertex == b.vertex
                                && rel(self.corners[q as usize].shift, r.shift) == s
                        });
                if twice {
                    return Err(TopologyError::BadJunction {
                        a: a.vertex,
                        b: b.vertex,
                        shift: s,
                        problem: "is traversed twice in the same direction",
                    });
                }
            }
        }
        for cell in self.cells() {
            for (k, a) in cell.iter().enumerate() {
                let b = cell[(k + 1) % cell.len()];
                let e = (a.vertex, b.vertex, rel(a.shift, b.shift));
                if self.edge_cell(&index, reverse(e)).is_none() {
                    return Err(TopologyError::BadJunction {
                        a: e.0,
                        b: e.1,
                        shift: e.2,
                        problem: "borders only one cell",
                    });
                }
            }
        }
        if let Some(v) = (0..self.n_vertices as u32).find(|&v| index.of(v).is_empty()) {
            return Err(TopologyError::OrphanVertex(v));
        }
        Ok(())
    }

    /// The junction of the directed edge `e` (traversed by cell `ci`), if it
    /// is listed from this side: from the cell with the smaller index (ties,
    /// i.e. a cell bordering itself, broken by direction).
    fn listed_junction(ci: u32, e: Edge, other: u32) -> Option<Junction> {
        let first = ci < other || (ci == other && (e.0, e.2) < (e.1, [-e.2[0], -e.2[1]]));
        first.then_some(Junction {
            a: e.0,
            b: e.1,
            shift: e.2,
            cells: [ci, other],
        })
    }

    /// The junctions, each listed once (from the cell with the smaller
    /// index, which traverses it `a -> b`), in the order of the cells and
    /// their corners.
    pub fn junctions(&self) -> Vec<Junction> {
        let index = CornerIndex::new(self);
        let mut out = Vec::with_capacity(self.corners.len() / 2);
        for (ci, cell) in self.cells().enumerate() {
            for (k, a) in cell.iter().enumerate() {
                let b = cell[(k + 1) % cell.len()];
                let e = (a.vertex, b.vertex, rel(a.shift, b.shift));
                let other = self
                    .edge_cell(&index, reverse(e))
                    .expect("a valid topology: every junction borders two cells");
                out.extend(Self::listed_junction(ci as u32, e, other));
            }
        }
        out
    }

    /// The junctions between vertices `a` and `b` (in either direction) as
    /// [`Topology::junctions`] lists them, in its order, found through the
    /// cells of `a` alone (`index`: this topology's [`VertexCells`]).
    pub fn junctions_between(&self, index: &VertexCells, a: u32, b: u32) -> Vec<Junction> {
        let mut out = Vec::new();
        for ci in index.distinct(a) {
            let cell = self.cell(ci as usize);
            let m = cell.len();
            for k in 0..m {
                let (p, q) = (cell[k], cell[(k + 1) % m]);
                if !((p.vertex, q.vertex) == (a, b) || (p.vertex, q.vertex) == (b, a)) {
                    continue;
                }
                let e = (p.vertex, q.vertex, rel(p.shift, q.shift));
                let r = reverse(e);
                let other = index
                    .distinct(r.0)
                    .find(|&c| has_edge(self.cell(c as usize), r))
                    .expect("a valid topology: every junction borders two cells");
                out.extend(Self::listed_junction(ci, e, other));
            }
        }
        out
    }

    /// For every vertex, the cells it belongs to (with multiplicity when a
    /// small periodic cell touches a vertex twice).
    pub fn vertex_cells(&self) -> Vec<Vec<u32>> {
        VertexCells::new(self).to_lists()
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
