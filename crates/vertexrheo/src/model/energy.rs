//! Energy and analytic forces: the hot loop of every solver.
//!
//! Per cell with corners `q_k` (counter-clockwise, unwrapped):
//! `dA/dq_k = 1/2 (y_{k+1} - y_{k-1}, x_{k-1} - x_{k+1})` and
//! `dP/dq_k = u_{k-1} - u_k` with `u_k` the unit vector of edge
//! `q_{k+1} - q_k`; the force on the corner's vertex is
//! `-K (A - A0) dA/dq_k - Gamma (P - P0) dP/dq_k`.

use crate::geometry::{Mat2, Vec2};
use crate::tissue::Tissue;

/// Scratch buffers reused across force evaluations (no allocation in the
/// loop).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    q: Vec<Vec2>,
    u: Vec<Vec2>,
}

impl Workspace {
    /// Empty workspace; buffers grow on first use.
    pub fn new() -> Self {
        Self::default()
    }
}

/// Total energy (units `K A0^2`).
pub fn energy(t: &Tissue) -> f64 {
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces(t, &mut ws, &mut f)
}

/// Energy, and forces `-dE/dr` written into `forces` (units `K A0^{3/2}`).
pub fn energy_and_forces(t: &Tissue, ws: &mut Workspace, forces: &mut [Vec2]) -> f64 {
    kernel::<false>(t, ws, forces).0
}

/// Energy, forces, and the average (virial) stress tensor
/// `(1/V) sum_C [K(A-A0) A I + Gamma (P-P0) sum_e l_e (x) l_e / |l_e|]`
/// in one pass (units `K A0`).
pub fn energy_forces_stress(t: &Tissue, ws: &mut Workspace, forces: &mut [Vec2]) -> (f64, Mat2) {
    kernel::<true>(t, ws, forces)
}

#[inline(always)]
fn kernel<const STRESS: bool>(t: &Tissue, ws: &mut Workspace, forces: &mut [Vec2]) -> (f64, Mat2) {
    debug_assert_eq!(forces.len(), t.n_vertices());
    for f in forces.iter_mut() {
        *f = [0.0; 2];
    }
    let (offsets, corners) = t.topology.raw();
    let b = t.pbox.matrix;
    let pos = &t.positions[..];
    let p = &t.params;
    let mut energy = 0.0;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for c in 0..offsets.len() - 1 {
        let cs = &corners[offsets[c] as usize..offsets[c + 1] as usize];
        let m = cs.len();
        if ws.q.len() < m {
            ws.q.resize(m, [0.0; 2]);
            ws.u.resize(m, [0.0; 2]);
        }
        let q = &mut ws.q[..m];
        let u = &mut ws.u[..m];
        let c0 = cs[0];
        let r0 = pos[c0.vertex as usize];
        for (qk, ck) in q.iter_mut().zip(cs) {
            let r = pos[ck.vertex as usize];
            let dx = (ck.shift[0] - c0.shift[0]) as f64;
            let dy = (ck.shift[1] - c0.shift[1]) as f64;
            *qk = [
                r[0] - r0[0] + b[0][0] * dx + b[0][1] * dy,
                r[1] - r0[1] + b[1][0] * dx + b[1][1] * dy,
            ];
        }
        let mut area2 = 0.0;
        let mut perim = 0.0;
        let mut txx = 0.0;
        let mut txy = 0.0;
        let mut tyy = 0.0;
        for k in 0..m {
            let a = q[k];
            let bq = q[if k + 1 == m { 0 } else { k + 1 }];
            area2 += a[0] * bq[1] - a[1] * bq[0];
            let e = [bq[0] - a[0], bq[1] - a[1]];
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
        let da = area - p.a0[c];
        let dp = perim - p.p0[c];
        energy += 0.5 * p.k[c] * da * da + 0.5 * p.gamma[c] * dp * dp;
        let ta = 0.5 * p.k[c] * da; // includes the 1/2 of dA/dq
        let tp = p.gamma[c] * dp;
        if STRESS {
            let pa = p.k[c] * da * area;
            sxx += pa + tp * txx;
            syy += pa + tp * tyy;
            sxy += tp * txy;
        }
        let mut prev = m - 1;
        for k in 0..m {
            let next = if k + 1 == m { 0 } else { k + 1 };
            let (qp, qn) = (q[prev], q[next]);
            let (up, uk) = (u[prev], u[k]);
            let f = &mut forces[cs[k].vertex as usize];
            f[0] -= ta * (qn[1] - qp[1]) + tp * (up[0] - uk[0]);
            f[1] -= ta * (qp[0] - qn[0]) + tp * (up[1] - uk[1]);
            prev = k;
        }
    }
    let stress = if STRESS {
        let v = t.pbox.area();
        [[sxx / v, sxy / v], [sxy / v, syy / v]]
    } else {
        [[0.0; 2]; 2]
    };
    (energy, stress)
}

/// Convenience: energy, forces and average stress with fresh buffers.
pub fn evaluate(t: &Tissue) -> (f64, Vec<Vec2>, Mat2) {
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    let (e, s) = energy_forces_stress(t, &mut ws, &mut f);
    (e, f, s)
}

/// Force unit `K A0^{3/2}`, averaged over cells (the scale of the relative
/// force criteria of the solvers).
pub fn force_unit(t: &Tissue) -> f64 {
    let p = &t.params;
    let n = p.len().max(1) as f64;
    p.k.iter()
        .zip(&p.a0)
        .map(|(k, a)| k * a.powf(1.5))
        .sum::<f64>()
        / n
}
