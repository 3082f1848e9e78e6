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
//! Rows per term (corners `q_k` counter-clockwise, edge `e_k = q_{k+1} - q_k`,
//! `u_k = e_k/|e_k|`, strain generator `G`):
//! * junction viscosity: one row per edge of every cell with weight `gJ/2`
//!   (each junction borders two cells), `J = -u_k` at corner `k` and `+u_k`
//!   at corner `k+1`, `a = u_k . G e_k`;
//! * perimeter viscosity: one row per cell, `J = dP/dq_k`, `a = sum_k
//!   dP/dq_k . G q_k`, weight `gP`;
//! * area viscosity: the same with the area, weight `gA`;
//! * cell friction: two rows (x, y) per junction, the difference of the mean
//!   corner velocities of the two cells it separates (`+1/n` on the corners
//!   of the cell across, `-1/n` on its own), `a = (G r)_x` or `(G r)_y` with
//!   `r` the vector between the two cell centres, weight `zeta`.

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

    fn entry(&mut self, dof: usize, c: f64) {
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

/// Build the rate rows of `p` into `rows` from the corners of every cell:
/// cell `c` has flat corners `offsets[c]..offsets[c + 1]` with vertices
/// `vertex` and unwrapped positions `q` (relative to any origin of the
/// cell); `g` is the strain generator of the affine derivatives.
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
    let n_cells = offsets.len() - 1;
    let (gj, gp, ga, zeta) = (
        p.junction_viscosity,
        p.perimeter_viscosity,
        p.area_viscosity,
        p.cell_friction,
    );
    let dot = |a: Vec2, b: Vec2| a[0] * b[0] + a[1] * b[1];
    let mut g_a = [0.0; 2 * MAX_SIDES];
    let mut g_p = [0.0; 2 * MAX_SIDES];
    for c in 0..n_cells {
        let (lo, hi) = (offsets[c], offsets[c + 1]);
        let m = hi - lo;
        let vs = &vertex[lo..hi];
        if gj > 0.0 {
            for k in 0..m {
                let next = if k + 1 == m { 0 } else { k + 1 };
                let (a, b) = (q[lo + k], q[lo + next]);
                let e = [b[0] - a[0], b[1] - a[1]];
                let l = dot(e, e).sqrt();
                let u = [e[0] / l, e[1] / l];
                rows.push_entries(0.5 * gj, dot(u, mat_vec(g, e)), |r| {
                    let (va, vb) = (2 * vs[k] as usize, 2 * vs[next] as usize);
                    r.entry(va, -u[0]);
                    r.entry(va + 1, -u[1]);
                    r.entry(vb, u[0]);
                    r.entry(vb + 1, u[1]);
                });
            }
        }
        if gp > 0.0 || ga > 0.0 {
            let mut cc = CellCorners {
                m,
                vertex: [0; MAX_SIDES],
                q: [[0.0; 2]; MAX_SIDES],
            };
            cc.vertex[..m].copy_from_slice(vs);
            cc.q[..m].copy_from_slice(&q[lo..hi]);
            cc.gradients(&mut g_a, &mut g_p);
            for (w, grad) in [(gp, &g_p), (ga, &g_a)] {
                if w > 0.0 {
                    let affine: f64 = (0..m)
                        .map(|k| dot([grad[2 * k], grad[2 * k + 1]], mat_vec(g, q[lo + k])))
                        .sum();
                    rows.push_entries(w, affine, |r| {
                        for k in 0..m {
                            let v = 2 * vs[k] as usize;
                            r.entry(v, grad[2 * k]);
                            r.entry(v + 1, grad[2 * k + 1]);
                        }
                    });
                }
            }
        }
    }
    if zeta > 0.0 {
        let mean = |c: usize| {
            let (lo, hi) = (offsets[c], offsets[c + 1]);
            let n = (hi - lo) as f64;
            let s = q[lo..hi]
                .iter()
                .fold([0.0; 2], |s, x| [s[0] + x[0], s[1] + x[1]]);
            [s[0] / n, s[1] / n]
        };
        for pair in pairs {
            let [c0, c1] = pair.cells.map(|c| c as usize);
            let [k0, k1] = pair.corner.map(|k| k as usize);
            let (m0, m1) = (mean(c0), mean(c1));
            // centre of c1 minus centre of c0, both measured from the shared vertex
            let r = [
                (m1[0] - q[k1][0]) - (m0[0] - q[k0][0]),
                (m1[1] - q[k1][1]) - (m0[1] - q[k0][1]),
            ];
            let gr = mat_vec(g, r);
            for (axis, &a) in gr.iter().enumerate() {
                rows.push_entries(zeta, a, |rr| {
                    for (c, sign) in [(c1, 1.0), (c0, -1.0)] {
                        let (lo, hi) = (offsets[c], offsets[c + 1]);
                        let w = sign / (hi - lo) as f64;
                        for &v in &vertex[lo..hi] {
                            rr.entry(2 * v as usize + axis, w);
                        }
                    }
                });
            }
        }
    }
}

impl RateRows {
    fn push_entries(&mut self, weight: f64, affine: f64, fill: impl FnOnce(&mut Self)) {
        fill(self);
        self.push(weight, affine);
    }
}
