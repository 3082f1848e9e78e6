//! Perimeter elasticity `e_C = Gamma_C/2 (P_C - P_C0)^2`.

use super::{Curvature, Derivatives, EnergyTerm, Measures};
use crate::model::CellParams;

/// Perimeter elasticity with per-cell modulus `Gamma_C`
/// ([`CellParams::gamma`]) and preferred perimeter `P_C0`
/// ([`CellParams::p0`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PerimeterElasticity;

impl EnergyTerm for PerimeterElasticity {
    fn name(&self) -> &'static str {
        "perimeter elasticity"
    }

    #[inline(always)]
    fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives {
        let dp = m.perimeter - p.p0[c];
        Derivatives {
            energy: 0.5 * p.gamma[c] * dp * dp,
            d_area: 0.0,
            d_perimeter: p.gamma[c] * dp,
        }
    }

    #[inline(always)]
    fn curvature(&self, p: &CellParams, c: usize, _m: Measures) -> Curvature {
        Curvature {
            pp: p.gamma[c],
            ..Curvature::default()
        }
    }
}
