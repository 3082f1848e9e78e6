//! Area elasticity `e_C = K_C/2 (A_C - A_C0)^2`.

use super::{Curvature, Derivatives, EnergyTerm, Measures};
use crate::model::CellParams;

/// Area elasticity with per-cell modulus `K_C` ([`CellParams::k`]) and
/// preferred area `A_C0` ([`CellParams::a0`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AreaElasticity;

impl EnergyTerm for AreaElasticity {
    fn name(&self) -> &'static str {
        "area elasticity"
    }

    #[inline(always)]
    fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives {
        let da = m.area - p.a0[c];
        Derivatives {
            energy: 0.5 * p.k[c] * da * da,
            d_area: p.k[c] * da,
            d_perimeter: 0.0,
        }
    }

    #[inline(always)]
    fn curvature(&self, p: &CellParams, c: usize, _m: Measures) -> Curvature {
        Curvature {
            aa: p.k[c],
            ..Curvature::default()
        }
    }
}
