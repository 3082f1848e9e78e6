//! Junction line tension (Farhadifar et al. 2007): `E = sum_j Lambda_j l_j`
//! over junctions `j` of length `l_j`; `Lambda` may be negative.
//!
//! Written per cell: cell `C` contributes `e_C = Lambda_C/2 P_C`, so a
//! junction between cells `C` and `C'` has the line tension
//! `Lambda_j = (Lambda_C + Lambda_C')/2`, and uniform `Lambda` gives exactly
//! `Lambda sum_j l_j` (every junction borders two cells). Its only
//! derivative is `de/dP = Lambda_C/2`: with uniform `Lambda` and `Gamma > 0`
//! the perimeter and line-tension terms together are
//! `Gamma/2 (P - P0 + Lambda/(2 Gamma))^2 + const`, the perimeter term
//! with the shape index `p0 - Lambda/(2 Gamma sqrt(A0))` (see
//! `docs/paper-notes.md`, "Line tension").

use super::{Curvature, Derivatives, EnergyTerm, Measures};
use crate::model::CellParams;

/// Line tension with per-cell values `Lambda_C` ([`CellParams::line_tension`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LineTension;

impl EnergyTerm for LineTension {
    fn name(&self) -> &'static str {
        "line tension"
    }

    #[inline(always)]
    fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives {
        let half = 0.5 * p.line_tension[c];
        Derivatives {
            energy: half * m.perimeter,
            d_area: 0.0,
            d_perimeter: half,
        }
    }

    #[inline(always)]
    fn curvature(&self, _p: &CellParams, _c: usize, _m: Measures) -> Curvature {
        Curvature::default()
    }
}
