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
//! in general (any terms, [`super::terms`]) with `-de/dA` of the cell for
//! the pressure and the sum of `de/dP` of the two cells for the junction
//! tension (with line tension, `Lambda_j = (Lambda_C + Lambda_C')/2` is part
//! of that sum),
//!
//! whose area-weighted average equals the virial stress exactly (test
//! `average_of_cell_stresses_is_virial` and the finite-difference tests in
//! `tests/model_derivatives.rs`). See `docs/paper-notes.md`.
//!
//! Sign convention: tension positive; the pressure is `-(sxx + syy)/2`.

use super::cell::CellCorners;
use super::energy::{energy_forces_stress_of, Workspace};
use super::terms::{Derivatives, EnergyTerm, Measures, MODEL};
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

    /// Cell pressures `Pi_C = -de/dA` (`-K_C (A_C - A_C0)`).
    pub fn pressure(&self, t: &Tissue) -> Vec<f64> {
        (0..self.area.len())
            .map(|c| -self.derivatives(&MODEL, t, c).d_area)
            .collect()
    }

    /// The derivatives of the terms `terms` for cell `c`.
    pub fn derivatives<T: EnergyTerm>(&self, terms: &T, t: &Tissue, c: usize) -> Derivatives {
        let m = Measures {
            area: self.area[c],
            perimeter: self.perimeter[c],
        };
        terms.derivatives(&t.params, c, m)
    }
}

/// Area-weighted average stress, equal to the virial `(1/V) dE/d(strain)`
/// (units `K A0`, tension positive).
pub fn average_stress(t: &Tissue) -> Mat2 {
    average_stress_of(&MODEL, t)
}

/// Per-cell stress tensors, in the reading documented in the module docs.
pub fn cell_stresses(t: &Tissue) -> Vec<Mat2> {
    cell_stresses_of(&MODEL, t)
}

/// [`average_stress`] of the terms `terms` alone.
pub fn average_stress_of<T: EnergyTerm>(terms: &T, t: &Tissue) -> Mat2 {
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_forces_stress_of(terms, t, &mut ws, &mut f).1
}

/// [`cell_stresses`] of the terms `terms` alone.
pub fn cell_stresses_of<T: EnergyTerm>(terms: &T, t: &Tissue) -> Vec<Mat2> {
    let m = CellMeasures::of(t);
    let d: Vec<Derivatives> = (0..t.n_cells())
        .map(|c| m.derivatives(terms, t, c))
        .collect();
    let tension: Vec<f64> = d.iter().map(|d| d.d_perimeter).collect();
    let mut s: Vec<Mat2> = d
        .iter()
        .map(|d| {
            let pa = d.d_area;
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
