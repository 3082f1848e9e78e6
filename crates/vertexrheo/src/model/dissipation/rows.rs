//! Rate rows: every internal dissipation term as a list of scalar rates
//! `q_r`, each with its gradient `J_r = dq_r/dr` (sparse over the vertex
//! degrees of freedom), its affine strain derivative `a_r = dq_r/de` and its
//! weight `g_r`, so that the internal Rayleigh function is
//! `R_int = 1/2 sum_r g_r (J_r . v + a_r de/dt)^2`.
//!
//! One builder ([`build_rows`]) serves the tissue (linear response) and the
//! time-domain engine (its current, strained state); both pass the unwrapped
//! corners of every cell relative to any origin of that cell.
//!
//! Each term writes its rows in its own file: [`super::junction`],
//! [`super::perimeter`], [`super::area`], [`super::cell_friction`].

use super::Dissipation;
use crate::geometry::{mat_vec, Mat2, Vec2};
use crate::model::cell::CellCorners;
use crate::model::MAX_SIDES;
use crate::topology::Topology;
use std::collections::HashMap;

/// A junction seen from both sides: cell `cells[0]` has the junction's first
/// vertex at flat corner index `corner[0]`, cell `cells[1]` has the same
/// vertex at flat corner index `corner[1]` (flat indices into the topology's
/// corner array).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NeighbourPair {
    /// The two cells.
    pub cells: [u32; 2],
    /// Flat corner index of the shared vertex in each cell.
    pub corner: [u32; 2],
}

/// Every junction once, as a [`NeighbourPair`] (the pairs of the cell
/// friction; two cells sharing two junctions count twice, one per contact).
pub fn neighbour_pairs(topology: &Topology) -> Vec<NeighbourPair> {
    let (offsets, corners) = topology.raw();
    let rel = |a: [i32; 2], b: [i32; 2]| [b[0] - a[0], b[1] - a[1]];
    let n_cells = offsets.len() - 1;
    let mut directed: HashMap<(u32, u32, [i32; 2]), (u32, u32)> = HashMap::new();
    for c in 0..n_cells {
        let (lo, hi) = (offsets[c] as usize, offsets[c + 1] as usize);
        for k in lo..hi {
            let next = if k + 1 == hi { lo } else { k + 1 };
            let (a, b) = (corners[k], corners[next]);
            directed.insert(
                (a.vertex, b.vertex, rel(a.shift, b.shift)),
                (c as u32, next as u32),
            );
        }
    }
    let mut out = Vec::with_capacity(directed.len() / 2);
    for c in 0..n_cells {
        let (lo, hi) = (offsets[c] as usize, offsets[c + 1] as usize);
        for k in lo..hi {
            let next = if k + 1 == hi { lo } else { k + 1 };
            let (a, b) = (corners[k], corners[next]);
            let s = rel(a.shift, b.shift);
            // the twin edge b -> a; its end corner is vertex a in the other cell
            let Some(&(other, a_there)) = directed.get(&(b.vertex, a.vertex, [-s[0], -s[1]]))
            else {
                continue;
            };
            let first = (c as u32) < other || ((c as u32) == other && (k as u32) < a_there);
            if first {
                out.push(NeighbourPair {
                    cells: [c as u32, other],
                    corner: [k as u32, a_there],
                });
            }
        }
    }
    out
}

/// The rate rows of one state (module docs), stored flat.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RateRows {
    ends: Vec<usize>,
    dof: Vec<u32>,
    coeff: Vec<f64>,
    weight: Vec<f64>,
    affine: Vec<f64>,
}

impl RateRows {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.weight.len()
    }

    /// No rows (substrate friction alone).
    pub fn is_empty(&self) -> bool {
        self.weight.is_empty()
    }

    fn clear(&mut self) {
        self.ends.clear();
        self.dof.clear();
        self.coeff.clear();
        self.weight.clear();
        self.affine.clear();
    }

    fn push(&mut self, weight: f64, affine: f64) {
        self.weight.push(weight);
        self.affine.push(affine);
        self.ends.push(self.dof.len());
    }

    /// Add entry `c` at degree of freedom `dof` to the row being built.
    pub(super) fn entry(&mut self, dof: usize, c: f64) {
        self.dof.push(dof as u32);
        self.coeff.push(c);
    }

    /// `(weight, affine derivative, entries)` of every row.
    pub fn rows(
        &self,
    ) -> impl Iterator<Item = (f64, f64, impl Iterator<Item = (usize, f64)> + '_)> {
        (0..self.len()).map(move |r| {
            let lo = if r == 0 { 0 } else { self.ends[r - 1] };
            let hi = self.ends[r];
            let entries = (lo..hi).map(move |k| (self.dof[k] as usize, self.coeff[k]));
            (self.weight[r], self.affine[r], entries)
        })
    }

    /// `J_r . x` of row `r`.
    #[inline]
    fn dot(&self, lo: usize, hi: usize, x: &[f64]) -> f64 {
        (lo..hi)
            .map(|k| self.coeff[k] * x[self.dof[k] as usize])
            .sum()
    }

    /// `y += sum_r g_r J_r (J_r . x)` (the internal part of `D x`).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        let mut lo = 0;
        for r in 0..self.len() {
            let hi = self.ends[r];
            let s = self.weight[r] * self.dot(lo, hi, x);
            for k in lo..hi {
                y[self.dof[k] as usize] += s * self.coeff[k];
            }
            lo = hi;
        }
    }

    /// `y += scale sum_r g_r a_r J_r`.
    pub fn add_coupling(&self, scale: f64, y: &mut [f64]) {
        let mut lo = 0;
        for r in 0..self.len() {
            let hi = self.ends[r];
            let s = scale * self.weight[r] * self.affine[r];
            for k in lo..hi {
                y[self.dof[k] as usize] += s * self.coeff[k];
            }
            lo = hi;
        }
    }

    /// `sum_r g_r a_r (J_r . v + rate a_r)`: `c V` times the dissipative
    /// stress of velocity `v` and strain rate `rate`.
    pub fn rate_virial(&self, v: &[f64], rate: f64) -> f64 {
        let mut lo = 0;
        let mut s = 0.0;
        for r in 0..self.len() {
            let hi = self.ends[r];
            let a = self.affine[r];
            s += self.weight[r] * a * (self.dot(lo, hi, v) + rate * a);
            lo = hi;
        }
        s
    }

    /// `sum_r g_r a_r^2`.
    pub fn affine_dissipation(&self) -> f64 {
        self.weight
            .iter()
            .zip(&self.affine)
            .map(|(g, a)| g * a * a)
            .sum()
    }

    /// Triplets `(i, j, sum_r g_r J_ri J_rj)` (duplicates to be summed).
    pub fn triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for (g, _, entries) in self.rows() {
            let e: Vec<(usize, f64)> = entries.collect();
            for &(i, ci) in &e {
                for &(j, cj) in &e {
                    out.push((i, j, g * ci * cj));
                }
            }
        }
        out
    }

    /// Largest absolute row sum of the internal matrix plus `friction`: an
    /// upper bound on the largest eigenvalue of `D` (Gershgorin).
    pub fn gershgorin(&self, n: usize, friction: f64) -> f64 {
        let mut rows = vec![0.0f64; n];
        for (g, _, entries) in self.rows() {
            let e: Vec<(usize, f64)> = entries.collect();
            let l1: f64 = e.iter().map(|(_, c)| c.abs()).sum();
            for &(i, ci) in &e {
                rows[i] += g * ci.abs() * l1;
            }
        }
        friction + rows.into_iter().fold(0.0, f64::max)
    }
}

/// The corners of one cell as the builders see them: vertices and
/// unwrapped positions relative to any origin of the cell.
#[derive(Debug, Clone, Copy)]
pub struct CellView<'a> {
    /// Vertex of each corner.
    pub vertex: &'a [u32],
    /// Unwrapped position of each corner.
    pub q: &'a [Vec2],
}

/// All cells' corners, flat: cell `c` is `offsets[c]..offsets[c + 1]`.
#[derive(Debug, Clone, Copy)]
pub struct Corners<'a> {
    /// Per-cell offsets into the flat arrays.
    pub offsets: &'a [usize],
    /// Vertex of each corner.
    pub vertex: &'a [u32],
    /// Unwrapped position of each corner (relative to any origin of its
    /// cell).
    pub q: &'a [Vec2],
}

impl<'a> Corners<'a> {
    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Cell `c`.
    pub fn cell(&self, c: usize) -> CellView<'a> {
        let (lo, hi) = (self.offsets[c], self.offsets[c + 1]);
        CellView {
            vertex: &self.vertex[lo..hi],
            q: &self.q[lo..hi],
        }
    }
}

/// Build the rate rows of `p` into `rows` from the corners of every cell
/// (`g`: the strain generator of the affine derivatives). Each term writes
/// its own rows ([`super::junction`], [`super::perimeter`],
/// [`super::area`], [`super::cell_friction`]); a new term adds its file and
/// one line here.
pub fn build_rows(
    p: &Dissipation,
    g: &Mat2,
    offsets: &[usize],
    vertex: &[u32],
    q: &[Vec2],
    pairs: &[NeighbourPair],
    rows: &mut RateRows,
) {
    rows.clear();
    let corners = Corners { offsets, vertex, q };
    for c in 0..corners.n_cells() {
        let cell = corners.cell(c);
        super::junction::cell_rows(p.junction_viscosity, g, cell, rows);
        super::perimeter::cell_rows(p.perimeter_viscosity, g, cell, rows);
        super::area::cell_rows(p.area_viscosity, g, cell, rows);
    }
    super::cell_friction::pair_rows(p.cell_friction, g, &corners, pairs, rows);
}

impl RateRows {
    /// Append a row of weight `weight` and affine derivative `affine` whose
    /// entries `fill` adds with [`RateRows::entry`].
    pub(super) fn push_entries(&mut self, weight: f64, affine: f64, fill: impl FnOnce(&mut Self)) {
        fill(self);
        self.push(weight, affine);
    }
}

/// The gradient `grad` (flat `[x0, y0, ...]` over the cell's corners) of a
/// homogeneous, translation-invariant cell measure as a row: `J` on the
/// corners' vertices and `a = sum_k grad_k . G q_k`.
pub(super) fn gradient_row(
    w: f64,
    g: &Mat2,
    cell: CellView<'_>,
    grad: &[f64],
    rows: &mut RateRows,
) {
    let m = cell.q.len();
    let affine: f64 = (0..m)
        .map(|k| {
            let d = mat_vec(g, cell.q[k]);
            grad[2 * k] * d[0] + grad[2 * k + 1] * d[1]
        })
        .sum();
    rows.push_entries(w, affine, |r| {
        for k in 0..m {
            let v = 2 * cell.vertex[k] as usize;
            r.entry(v, grad[2 * k]);
            r.entry(v + 1, grad[2 * k + 1]);
        }
    });
}

/// Gradients of the cell's area and perimeter (flat, `2 m` each).
pub(super) fn measure_gradients(
    cell: CellView<'_>,
) -> ([f64; 2 * MAX_SIDES], [f64; 2 * MAX_SIDES]) {
    let m = cell.q.len();
    let mut cc = CellCorners {
        m,
        vertex: [0; MAX_SIDES],
        q: [[0.0; 2]; MAX_SIDES],
    };
    cc.vertex[..m].copy_from_slice(cell.vertex);
    cc.q[..m].copy_from_slice(cell.q);
    let mut g_a = [0.0; 2 * MAX_SIDES];
    let mut g_p = [0.0; 2 * MAX_SIDES];
    cc.gradients(&mut g_a, &mut g_p);
    (g_a, g_p)
}
