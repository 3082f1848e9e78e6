//! Energy and analytic forces: the hot loop of every solver.
//!
//! The loop gathers each cell's unwrapped corners and hands them to the
//! shared per-cell kernel (`model/kernel.rs`), which evaluates the terms of
//! the model ([`super::terms::MODEL`]).

use super::kernel::{cell_pass, edge_measures, CellEdges};
use super::terms::{EnergyTerm, Model, MODEL};
use crate::geometry::{Mat2, Vec2};
use crate::tissue::Tissue;

/// Scratch buffers reused across force evaluations (no allocation in the
/// loop).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    q: Vec<Vec2>,
    u: Vec<Vec2>,
    edges: Vec<EdgeMeasures>,
}

/// [`edge_measures`] of one edge.
type EdgeMeasures = (f64, Vec2, [f64; 3]);

/// The edge measures of one cell, evaluated from its corners.
struct CornerEdges<'a>(&'a [EdgeMeasures]);

impl CellEdges for CornerEdges<'_> {
    #[inline(always)]
    fn edge(&self, k: usize) -> (f64, Vec2) {
        let (l, u, _) = self.0[k];
        (l, u)
    }

    #[inline(always)]
    fn tensor(&self, k: usize) -> [f64; 3] {
        self.0[k].2
    }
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
    kernel::<false, Model>(&MODEL, t, ws, forces).0
}

/// Energy, forces, and the average (virial) stress tensor
/// `(1/V) sum_C [de/dA A I + de/dP sum_e l_e (x) l_e / |l_e|]`
/// in one pass (units `K A0`).
pub fn energy_forces_stress(t: &Tissue, ws: &mut Workspace, forces: &mut [Vec2]) -> (f64, Mat2) {
    kernel::<true, Model>(&MODEL, t, ws, forces)
}

/// [`energy_and_forces`] of the terms `terms` alone (e.g. one term of the
/// model, see [`super::terms`]).
pub fn energy_and_forces_of<T: EnergyTerm>(
    terms: &T,
    t: &Tissue,
    ws: &mut Workspace,
    forces: &mut [Vec2],
) -> f64 {
    kernel::<false, T>(terms, t, ws, forces).0
}

/// [`energy_forces_stress`] of the terms `terms` alone.
pub fn energy_forces_stress_of<T: EnergyTerm>(
    terms: &T,
    t: &Tissue,
    ws: &mut Workspace,
    forces: &mut [Vec2],
) -> (f64, Mat2) {
    kernel::<true, T>(terms, t, ws, forces)
}

#[inline(always)]
fn kernel<const STRESS: bool, T: EnergyTerm>(
    terms: &T,
    t: &Tissue,
    ws: &mut Workspace,
    forces: &mut [Vec2],
) -> (f64, Mat2) {
    debug_assert_eq!(forces.len(), t.n_vertices());
    for f in forces.iter_mut() {
        *f = [0.0; 2];
    }
    let (offsets, corners) = t.topology.raw();
    let b = t.pbox.matrix;
    let pos = &t.positions[..];
    let mut energy = 0.0;
    let mut virial = [0.0; 3];
    for c in 0..offsets.len() - 1 {
        let cs = &corners[offsets[c] as usize..offsets[c + 1] as usize];
        let m = cs.len();
        if ws.q.len() < m {
            ws.q.resize(m, [0.0; 2]);
            ws.u.resize(m, [0.0; 2]);
            ws.edges.resize(m, (0.0, [0.0; 2], [0.0; 3]));
        }
        let q = &mut ws.q[..m];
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
        let edges = &mut ws.edges[..m];
        for k in 0..m {
            let (a, b) = (q[k], q[if k + 1 == m { 0 } else { k + 1 }]);
            edges[k] = edge_measures::<STRESS>([b[0] - a[0], b[1] - a[1]]);
        }
        energy += cell_pass::<STRESS, T, _>(
            terms,
            &t.params,
            c,
            q,
            &CornerEdges(edges),
            &mut ws.u[..m],
            |k, g| {
                let f = &mut forces[cs[k].vertex as usize];
                f[0] -= g[0];
                f[1] -= g[1];
            },
            &mut virial,
        );
    }
    let stress = if STRESS {
        let v = t.pbox.area();
        let [sxx, sxy, syy] = virial;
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
