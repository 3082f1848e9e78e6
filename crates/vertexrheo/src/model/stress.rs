//! Per-cell and average stress.
//!
//! # Reading of the paper's stress formula
//!
//! The paper prints `sigma_C = -Pi_C I + 1/(2 A_C) sum_{e in C} T_e (x) l_e`
//! with `Pi_C = -K (A_C - A0)` and `T_e = Gamma (P_C - P0) l_e/|l_e|`, the
//! tension of cell `C` alone. Taken literally, the area-weighted average of
//! that expression has only *half* of the perimeter term of the virial
//! `(1/V) dE/d(strain)` (each junction is counted once per cell with that
//! cell's own tension, then halved). The formalism the paper cites (Chiou et
//! al. 2012, Yang et al. 2017) uses for `T_e` the full tension of the
//! junction, i.e. the sum `Gamma (P_C - P0) + Gamma (P_C' - P0)` of the two
//! cells that share it. We implement that reading:
//!
//! `sigma_C = K (A_C - A0) I + 1/(2 A_C) sum_{e in C} [Gamma_C (P_C - P0C)
//! + Gamma_C' (P_C' - P0C')] l_e (x) l_e / |l_e|`,
//!
//! whose area-weighted average equals the virial stress exactly (test
//! `average_of_cell_stresses_is_virial` and the finite-difference tests in
//! `tests/model_derivatives.rs`). See `docs/paper-notes.md`.
//!
//! Sign convention: tension positive; the pressure is `-(sxx + syy)/2`.

use super::cell::CellCorners;
use super::energy::{energy_forces_stress, Workspace};
use crate::geometry::Mat2;
use crate::tissue::Tissue;

/// Area, perimeter and shape of every cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellMeasures {
    /// Areas `A_C`.
    pub area: Vec<f64>,
    /// Perimeters `P_C`.
    pub perimeter: Vec<f64>,
}

impl CellMeasures {
    /// Measure every cell.
    pub fn of(t: &Tissue) -> Self {
        let (mut area, mut perimeter) = (Vec::new(), Vec::new());
        for c in 0..t.n_cells() {
            let cc = CellCorners::gather(t, c);
            area.push(cc.area());
            perimeter.push(cc.perimeter());
        }
        CellMeasures { area, perimeter }
    }

    /// Shape index `P / sqrt(A)` of every cell.
    pub fn shape_index(&self) -> Vec<f64> {
        self.area
            .iter()
            .zip(&self.perimeter)
            .map(|(a, p)| p / a.sqrt())
            .collect()
    }

    /// Cell pressures `Pi_C = -K_C (A_C - A_C0)`.
    pub fn pressure(&self, t: &Tissue) -> Vec<f64> {
        self.area
            .iter()
            .enumerate()
            .map(|(c, a)| -t.params.k[c] * (a - t.params.a0[c]))
            .collect()
    }
}

/// Area-weighted average stress, equal to the virial `(1/V) dE/d(strain)`
/// (units `K A0`, tension positive).
pub fn average_stress(t: &Tissue) -> Mat2 {
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_forces_stress(t, &mut ws, &mut f).1
}

/// Per-cell stress tensors, in the reading documented in the module docs.
pub fn cell_stresses(t: &Tissue) -> Vec<Mat2> {
    let m = CellMeasures::of(t);
    let tension: Vec<f64> = (0..t.n_cells())
        .map(|c| t.params.gamma[c] * (m.perimeter[c] - t.params.p0[c]))
        .collect();
    let mut s: Vec<Mat2> = (0..t.n_cells())
        .map(|c| {
            let pa = t.params.k[c] * (m.area[c] - t.params.a0[c]);
            [[pa, 0.0], [0.0, pa]]
        })
        .collect();
    for j in t.topology.junctions() {
        let ra = t.positions[j.a as usize];
        let rb = t.positions[j.b as usize];
        let o = t.pbox.image(j.shift);
        let e = [rb[0] + o[0] - ra[0], rb[1] + o[1] - ra[1]];
        let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
        let tj = tension[j.cells[0] as usize] + tension[j.cells[1] as usize];
        for &c in &j.cells {
            let w = tj / (2.0 * m.area[c as usize] * l);
            let sc = &mut s[c as usize];
            sc[0][0] += w * e[0] * e[0];
            sc[0][1] += w * e[0] * e[1];
            sc[1][0] += w * e[0] * e[1];
            sc[1][1] += w * e[1] * e[1];
        }
    }
    s
}
