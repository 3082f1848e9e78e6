//! Summary measurements of a tissue (the `measure` command).

use crate::geometry::StrainMode;
use crate::model::{affine_modulus, evaluate, CellMeasures};
use crate::tissue::Tissue;
use serde::Serialize;
use std::collections::BTreeMap;

/// A symmetric 2x2 stress tensor (units `K A0`, tension positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stress {
    /// `sigma_xx`.
    pub xx: f64,
    /// `sigma_xy`.
    pub xy: f64,
    /// `sigma_yy`.
    pub yy: f64,
}

/// Measurements of a tissue. Lengths in `sqrt(A0)`, energies in `K A0^2`,
/// stresses and moduli in `K A0`, forces in `K A0^{3/2}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measurements {
    /// Number of cells.
    pub cells: usize,
    /// Number of vertices.
    pub vertices: usize,
    /// Box area.
    pub box_area: f64,
    /// Total energy.
    pub energy: f64,
    /// Mean cell area.
    pub area_mean: f64,
    /// Mean cell perimeter.
    pub perimeter_mean: f64,
    /// Mean cell shape index `P/sqrt(A)`.
    pub shape_index_mean: f64,
    /// Average (virial) stress.
    pub stress: Stress,
    /// Pressure `-(sigma_xx + sigma_yy)/2`.
    pub pressure: f64,
    /// Largest vertex force.
    pub max_force: f64,
    /// Histogram: number of sides -> number of cells.
    pub neighbour_counts: BTreeMap<usize, usize>,
    /// `d sigma_xy / de` for simple shear along the affine path.
    pub shear_modulus_affine: f64,
    /// `d[(sigma_xx + sigma_yy)/2] / de` for biaxial strain along the affine path.
    pub bulk_modulus_affine: f64,
}

impl Measurements {
    /// Measure a tissue.
    pub fn of(t: &Tissue) -> Self {
        let m = CellMeasures::of(t);
        let n = t.n_cells() as f64;
        let (energy, forces, s) = evaluate(t);
        let mut neighbour_counts = BTreeMap::new();
        for k in t.topology.sides() {
            *neighbour_counts.entry(k).or_insert(0) += 1;
        }
        Measurements {
            cells: t.n_cells(),
            vertices: t.n_vertices(),
            box_area: t.pbox.area(),
            energy,
            area_mean: m.area.iter().sum::<f64>() / n,
            perimeter_mean: m.perimeter.iter().sum::<f64>() / n,
            shape_index_mean: m.shape_index().iter().sum::<f64>() / n,
            stress: Stress {
                xx: s[0][0],
                xy: s[0][1],
                yy: s[1][1],
            },
            pressure: -0.5 * (s[0][0] + s[1][1]),
            max_force: forces
                .iter()
                .map(|f| (f[0] * f[0] + f[1] * f[1]).sqrt())
                .fold(0.0, f64::max),
            neighbour_counts,
            shear_modulus_affine: affine_modulus(t, StrainMode::Shear),
            bulk_modulus_affine: affine_modulus(t, StrainMode::Bulk),
        }
    }

    /// The first quantity that is not finite (NaN or infinite), by name.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("box area", self.box_area),
            ("energy", self.energy),
            ("mean area", self.area_mean),
            ("mean perimeter", self.perimeter_mean),
            ("mean shape index", self.shape_index_mean),
            ("stress xx", self.stress.xx),
            ("stress xy", self.stress.xy),
            ("stress yy", self.stress.yy),
            ("pressure", self.pressure),
            ("max force", self.max_force),
            ("affine shear modulus", self.shear_modulus_affine),
            ("affine bulk modulus", self.bulk_modulus_affine),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}
