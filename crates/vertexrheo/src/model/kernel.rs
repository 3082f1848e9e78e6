//! The per-cell force kernel shared by every force loop
//! ([`super::energy`] over a tissue, [`crate::rheology::OscillatoryEngine`]
//! over its reference-frame state): measures, term derivatives, forces and
//! the virial of one cell from its unwrapped corners and the measures of
//! its edges.
//!
//! Per cell with corners `q_k` (counter-clockwise, unwrapped):
//! `dA/dq_k = 1/2 (y_{k+1} - y_{k-1}, x_{k-1} - x_{k+1})` and
//! `dP/dq_k = u_{k-1} - u_k` with `u_k` the unit vector of edge
//! `q_{k+1} - q_k`; the force on the corner's vertex is
//! `-de/dA dA/dq_k - de/dP dP/dq_k`, and the cell's virial is
//! `de/dA A I + de/dP sum_e l_e (x) l_e / |l_e|`.
//!
//! The edge measures (length, unit vector, `l_e (x) l_e / |l_e|`) are
//! [`edge_measures`] of the edge vector, supplied through [`CellEdges`]:
//! the tissue's force loop evaluates them per cell, the oscillatory engine
//! once per junction for both of its cells.

use super::terms::{EnergyTerm, Measures};
use super::CellParams;
use crate::geometry::Vec2;

/// Length, unit vector and `e (x) e / |e|` (`[xx, xy, yy]`) of one edge
/// vector `e`; the tensor only with `STRESS` (else zero).
#[inline(always)]
pub(crate) fn edge_measures<const STRESS: bool>(e: Vec2) -> (f64, Vec2, [f64; 3]) {
    let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
    let inv = 1.0 / l;
    let u = [e[0] * inv, e[1] * inv];
    let t = if STRESS {
        [e[0] * e[0] * inv, e[0] * e[1] * inv, e[1] * e[1] * inv]
    } else {
        [0.0; 3]
    };
    (l, u, t)
}

/// The measures of the edges of one cell, edge `k` running from corner `k`
/// to corner `k + 1` ([`edge_measures`] of its vector).
pub(crate) trait CellEdges {
    /// Length and unit vector of edge `k`.
    fn edge(&self, k: usize) -> (f64, Vec2);

    /// `e (x) e / |e|` of edge `k` (`[xx, xy, yy]`, called with `STRESS`
    /// only).
    fn tensor(&self, k: usize) -> [f64; 3];
}

/// One cell's contribution: hands the force on corner `k` to
/// `subtract(k, g)` as the negated force `g = de/dA dA/dq_k + de/dP
/// dP/dq_k` (the caller subtracts it from the corner's vertex), and with
/// `STRESS` adds its virial `[xx, xy, yy]` into `virial`; returns its
/// energy. `q` holds the unwrapped corners, `edges` the measures of its
/// edges, `u` is scratch of the same length.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn cell_pass<const STRESS: bool, T: EnergyTerm, E: CellEdges>(
    terms: &T,
    params: &CellParams,
    c: usize,
    q: &[Vec2],
    edges: &E,
    u: &mut [Vec2],
    mut subtract: impl FnMut(usize, Vec2),
    virial: &mut [f64; 3],
) -> f64 {
    let m = q.len();
    let mut area2 = 0.0;
    let mut perim = 0.0;
    let (mut txx, mut txy, mut tyy) = (0.0, 0.0, 0.0);
    for k in 0..m {
        let a = q[k];
        let b = q[if k + 1 == m { 0 } else { k + 1 }];
        area2 += a[0] * b[1] - a[1] * b[0];
        let (l, uk) = edges.edge(k);
        perim += l;
        u[k] = uk;
        if STRESS {
            let t = edges.tensor(k);
            txx += t[0];
            txy += t[1];
            tyy += t[2];
        }
    }
    let area = 0.5 * area2;
    let d = terms.derivatives(
        params,
        c,
        Measures {
            area,
            perimeter: perim,
        },
    );
    let ta = 0.5 * d.d_area; // includes the 1/2 of dA/dq
    let tp = d.d_perimeter;
    if STRESS {
        let pa = d.d_area * area;
        virial[0] += pa + tp * txx;
        virial[1] += tp * txy;
        virial[2] += pa + tp * tyy;
    }
    let mut prev = m - 1;
    for k in 0..m {
        let next = if k + 1 == m { 0 } else { k + 1 };
        let (qp, qn) = (q[prev], q[next]);
        let (up, uk) = (u[prev], u[k]);
        subtract(
            k,
            [
                ta * (qn[1] - qp[1]) + tp * (up[0] - uk[0]),
                ta * (qp[0] - qn[0]) + tp * (up[1] - uk[1]),
            ],
        );
        prev = k;
    }
    d.energy
}
