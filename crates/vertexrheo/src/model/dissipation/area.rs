//! Area viscosity `1/2 gA sum_C (dA_C/dt)^2`: one row per cell,
//! `J = dA/dq_k`, `a = sum_k dA/dq_k . G q_k` (`A tr G`), weight `gA`.

use super::rows::{gradient_row, measure_gradients, CellView, RateRows};
use crate::geometry::Mat2;

/// The row of one cell (none for `ga = 0`).
pub(super) fn cell_rows(ga: f64, g: &Mat2, cell: CellView<'_>, rows: &mut RateRows) {
    if ga == 0.0 {
        return;
    }
    let (g_a, _) = measure_gradients(cell);
    gradient_row(ga, g, cell, &g_a, rows);
}
