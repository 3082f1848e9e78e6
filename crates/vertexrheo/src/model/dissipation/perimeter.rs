//! Perimeter viscosity `1/2 gP sum_C (dP_C/dt)^2`: one row per cell,
//! `J = dP/dq_k`, `a = sum_k dP/dq_k . G q_k`, weight `gP`.

use super::rows::{gradient_row, measure_gradients, CellView, RateRows};
use crate::geometry::Mat2;

/// The row of one cell (none for `gp = 0`).
pub(super) fn cell_rows(gp: f64, g: &Mat2, cell: CellView<'_>, rows: &mut RateRows) {
    if gp == 0.0 {
        return;
    }
    let (_, g_p) = measure_gradients(cell);
    gradient_row(gp, g, cell, &g_p, rows);
}
