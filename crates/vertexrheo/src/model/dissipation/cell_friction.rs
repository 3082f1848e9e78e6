//! Friction between neighbouring cell centres
//! `1/2 zeta sum_<C,C'> |v_C' - v_C|^2` (`v_C` the mean velocity of a
//! cell's corners): two rows (x, y) per junction, the difference of the
//! mean corner velocities of the two cells it separates (`+1/n` on the
//! corners of the cell across, `-1/n` on its own), `a = (G r)_x` or
//! `(G r)_y` with `r` the vector between the two cell centres, weight
//! `zeta`.

use super::rows::{Corners, NeighbourPair, RateRows};
use crate::geometry::{mat_vec, Mat2};

/// The rows of every neighbour pair (none for `zeta = 0`).
pub(super) fn pair_rows(
    zeta: f64,
    g: &Mat2,
    corners: &Corners<'_>,
    pairs: &[NeighbourPair],
    rows: &mut RateRows,
) {
    if zeta == 0.0 {
        return;
    }
    let q = corners.q;
    let mean = |c: usize| {
        let cell = corners.cell(c);
        let n = cell.q.len() as f64;
        let s = cell
            .q
            .iter()
            .fold([0.0; 2], |s, x| [s[0] + x[0], s[1] + x[1]]);
        [s[0] / n, s[1] / n]
    };
    for pair in pairs {
        let [c0, c1] = pair.cells.map(|c| c as usize);
        let [k0, k1] = pair.corner.map(|k| k as usize);
        let (m0, m1) = (mean(c0), mean(c1));
        // centre of c1 minus centre of c0, both measured from the shared vertex
        let r = [
            (m1[0] - q[k1][0]) - (m0[0] - q[k0][0]),
            (m1[1] - q[k1][1]) - (m0[1] - q[k0][1]),
        ];
        let gr = mat_vec(g, r);
        for (axis, &a) in gr.iter().enumerate() {
            rows.push_entries(zeta, a, |rr| {
                for (c, sign) in [(c1, 1.0), (c0, -1.0)] {
                    let vs = corners.cell(c).vertex;
                    let w = sign / vs.len() as f64;
                    for &v in vs {
                        rr.entry(2 * v as usize + axis, w);
                    }
                }
            });
        }
    }
}
