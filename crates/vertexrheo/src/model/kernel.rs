//! The per-cell force kernel shared by every force loop
//! ([`super::energy`] over a tissue, [`crate::rheology::OscillatoryEngine`]
//! over its reference-frame state): measures, term derivatives, forces and
//! the virial of one cell from its unwrapped corners.
//!
//! Per cell with corners `q_k` (counter-clockwise, unwrapped):
//! `dA/dq_k = 1/2 (y_{k+1} - y_{k-1}, x_{k-1} - x_{k+1})` and
//! `dP/dq_k = u_{k-1} - u_k` with `u_k` the unit vector of edge
//! `q_{k+1} - q_k`; the force on the corner's vertex is
//! `-de/dA dA/dq_k - de/dP dP/dq_k`, and the cell's virial is
//! `de/dA A I + de/dP sum_e l_e (x) l_e / |l_e|`.

use super::terms::{EnergyTerm, Measures};
use super::CellParams;
use crate::geometry::Vec2;

/// One cell's contribution: adds its forces into `forces` (corner `k` is
/// vertex `vertex(k)`), and with `STRESS` its virial `[xx, xy, yy]` into
/// `virial`; returns its energy. `q` holds the unwrapped corners, `u` is
/// scratch of the same length.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn cell_pass<const STRESS: bool, T: EnergyTerm>(
    terms: &T,
    params: &CellParams,
    c: usize,
    q: &[Vec2],
    u: &mut [Vec2],
    vertex: impl Fn(usize) -> usize,
    forces: &mut [Vec2],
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
        let e = [b[0] - a[0], b[1] - a[1]];
        let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
        perim += l;
        let inv = 1.0 / l;
        u[k] = [e[0] * inv, e[1] * inv];
        if STRESS {
            txx += e[0] * e[0] * inv;
            txy += e[0] * e[1] * inv;
            tyy += e[1] * e[1] * inv;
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
        let f = &mut forces[vertex(k)];
        f[0] -= ta * (qn[1] - qp[1]) + tp * (up[0] - uk[0]);
        f[1] -= ta * (qp[0] - qn[0]) + tp * (up[1] - uk[1]);
        prev = k;
    }
    d.energy
}
