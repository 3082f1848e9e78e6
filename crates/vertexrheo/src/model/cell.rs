//! Geometry of one cell: gathering its corners and the derivatives of its
//! area and perimeter with respect to them.

use super::terms::{EnergyTerm, Measures};
use super::{CellParams, MAX_SIDES};
use crate::geometry::{cross, sub, Vec2};
use crate::tissue::Tissue;

/// Corner positions of one cell relative to its first corner, unwrapped.
pub struct CellCorners {
    /// Number of corners.
    pub m: usize,
    /// Vertex index of each corner.
    pub vertex: [u32; MAX_SIDES],
    /// Position of each corner relative to corner 0.
    pub q: [Vec2; MAX_SIDES],
}

impl CellCorners {
    /// Gather cell `c` of the tissue.
    #[inline(always)]
    pub fn gather(t: &Tissue, c: usize) -> Self {
        let corners = t.topology.cell(c);
        let m = corners.len();
        let mut out = CellCorners {
            m,
            vertex: [0; MAX_SIDES],
            q: [[0.0; 2]; MAX_SIDES],
        };
        let c0 = corners[0];
        let r0 = t.positions[c0.vertex as usize];
        for (k, ck) in corners.iter().enumerate() {
            let r = t.positions[ck.vertex as usize];
            let o = t
                .pbox
                .image([ck.shift[0] - c0.shift[0], ck.shift[1] - c0.shift[1]]);
            out.vertex[k] = ck.vertex;
            out.q[k] = [r[0] - r0[0] + o[0], r[1] - r0[1] + o[1]];
        }
        out
    }

    /// Edge vector `q_{k+1} - q_k`.
    #[inline(always)]
    pub fn edge(&self, k: usize) -> Vec2 {
        let next = if k + 1 == self.m { 0 } else { k + 1 };
        sub(self.q[next], self.q[k])
    }

    /// Signed area (positive for counter-clockwise loops).
    #[inline(always)]
    pub fn area(&self) -> f64 {
        let mut a = 0.0;
        for k in 1..self.m - 1 {
            a += cross(self.q[k], self.q[k + 1]);
        }
        0.5 * a
    }

    /// Perimeter.
    #[inline(always)]
    pub fn perimeter(&self) -> f64 {
        (0..self.m)
            .map(|k| {
                let e = self.edge(k);
                (e[0] * e[0] + e[1] * e[1]).sqrt()
            })
            .sum()
    }

    /// Gradients of area and perimeter with respect to the corner positions,
    /// flattened `[x0, y0, x1, y1, ...]`.
    pub fn gradients(&self, g_a: &mut [f64], g_p: &mut [f64]) {
        let m = self.m;
        for k in 0..m {
            let prev = self.q[(k + m - 1) % m];
            let next = self.q[(k + 1) % m];
            g_a[2 * k] = 0.5 * (next[1] - prev[1]);
            g_a[2 * k + 1] = 0.5 * (prev[0] - next[0]);
            let ep = self.edge((k + m - 1) % m);
            let en = self.edge(k);
            let (lp, ln) = (crate::geometry::norm(ep), crate::geometry::norm(en));
            g_p[2 * k] = ep[0] / lp - en[0] / ln;
            g_p[2 * k + 1] = ep[1] / lp - en[1] / ln;
        }
    }

    /// Local Hessian of the cell energy of the terms `terms` (cell `c`,
    /// parameters `p`) with respect to the corner positions, dense
    /// row-major `2m x 2m` into `h`; returns the gradient of the energy into
    /// `g`. Chain rule through the measures:
    /// `h = e_AA gA gA^T + e_AP (gA gP^T + gP gA^T) + e_PP gP gP^T
    /// + e_A d2A + e_P d2P`.
    pub fn energy_hessian<T: EnergyTerm>(
        &self,
        terms: &T,
        p: &CellParams,
        c: usize,
        g: &mut [f64],
        h: &mut [f64],
    ) {
        let m = self.m;
        let n = 2 * m;
        let mut g_a = [0.0; 2 * MAX_SIDES];
        let mut g_p = [0.0; 2 * MAX_SIDES];
        self.gradients(&mut g_a, &mut g_p);
        let measures = Measures {
            area: self.area(),
            perimeter: self.perimeter(),
        };
        let d = terms.derivatives(p, c, measures);
        let k = terms.curvature(p, c, measures);
        let (ta, tp) = (d.d_area, d.d_perimeter);
        for i in 0..n {
            g[i] = ta * g_a[i] + tp * g_p[i];
            for j in 0..n {
                h[i * n + j] = k.aa * g_a[i] * g_a[j]
                    + k.ap * (g_a[i] * g_p[j] + g_p[i] * g_a[j])
                    + k.pp * g_p[i] * g_p[j];
            }
        }
        // area: d2A/dx_j dy_{j+1} = 1/2, d2A/dx_j dy_{j-1} = -1/2
        for j in 0..m {
            let next = (j + 1) % m;
            let prev = (j + m - 1) % m;
            let (xj, yn, yp) = (2 * j, 2 * next + 1, 2 * prev + 1);
            h[xj * n + yn] += 0.5 * ta;
            h[yn * n + xj] += 0.5 * ta;
            h[xj * n + yp] -= 0.5 * ta;
            h[yp * n + xj] -= 0.5 * ta;
        }
        // perimeter: each edge contributes (I - u u^T)/L in the block pattern
        // [[M, -M], [-M, M]] over its two corners
        for e in 0..m {
            let d = self.edge(e);
            let l = crate::geometry::norm(d);
            let u = [d[0] / l, d[1] / l];
            let mm = [
                [(1.0 - u[0] * u[0]) / l, -u[0] * u[1] / l],
                [-u[0] * u[1] / l, (1.0 - u[1] * u[1]) / l],
            ];
            let (a, b) = (e, (e + 1) % m);
            for (p, q, s) in [(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)] {
                for al in 0..2 {
                    for be in 0..2 {
                        h[(2 * p + al) * n + 2 * q + be] += s * tp * mm[al][be];
                    }
                }
            }
        }
    }
}
