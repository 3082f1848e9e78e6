//! Junction viscosity `1/2 gJ sum_j (dl_j/dt)^2`: one row per edge of every
//! cell with weight `gJ/2` (each junction borders two cells), `J = -u_k` at
//! corner `k` and `+u_k` at corner `k + 1` (`u_k` the unit vector of the
//! edge `e_k = q_{k+1} - q_k`), `a = u_k . G e_k`.

use super::rows::{CellView, RateRows};
use crate::geometry::{mat_vec, Mat2};

/// The rows of one cell (none for `gj = 0`).
pub(super) fn cell_rows(gj: f64, g: &Mat2, cell: CellView<'_>, rows: &mut RateRows) {
    if gj == 0.0 {
        return;
    }
    let m = cell.q.len();
    for k in 0..m {
        let next = if k + 1 == m { 0 } else { k + 1 };
        let (a, b) = (cell.q[k], cell.q[next]);
        let e = [b[0] - a[0], b[1] - a[1]];
        let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
        let u = [e[0] / l, e[1] / l];
        let ge = mat_vec(g, e);
        rows.push_entries(0.5 * gj, u[0] * ge[0] + u[1] * ge[1], |r| {
            let (va, vb) = (2 * cell.vertex[k] as usize, 2 * cell.vertex[next] as usize);
            r.entry(va, -u[0]);
            r.entry(va + 1, -u[1]);
            r.entry(vb, u[0]);
            r.entry(vb + 1, u[1]);
        });
    }
}
