//! T1 transitions (neighbour exchanges).
//!
//! # Rule
//!
//! A junction `a -> b` shorter than [`T1Params::threshold`] (default
//! `0.01 sqrt(A0)`) between cells `C1` (traversing `a -> b`) and `C2`
//! (traversing `b -> a`) is replaced by a junction rotated by 90 degrees
//! about its midpoint, of length `new_length_factor * threshold` (default
//! factor 3, so the new junction starts at three times the threshold: a
//! freshly created junction is never itself a T1 candidate, and it flips
//! back only if the mechanics drives it below the threshold again; with the
//! smaller margin 1.5, FIRE at p0 = 3.95 flip-flopped on 5 of 10 tilings of
//! 200 cells, with 3 on 1 of 10).
//!
//! A junction whose four cells keep exchanging neighbours (a stable
//! four-fold vertex) would make a minimiser cycle for ever; once the same
//! four cells have undergone more than [`T1Params::max_repeats`] T1s, FIRE
//! merges the junction into one four-fold vertex ([`merge_junction`]; the
//! paper notes such vertices in disordered tilings), which T1s then leave
//! alone, and stops with [`crate::solvers::FireError::T1Cycling`] only if
//! the merge is impossible. After
//! the transition `C1` and `C2` are no longer neighbours and the other two
//! cells at the junction's ends, `C3` (at `a`) and `C4` (at `b`), are.
//! Vertex `a` keeps its index and moves to the `C1` side, `b` to the `C2`
//! side. If the perpendicular placement would leave one of the four cells
//! non-simple (this happens when the junction's neighbourhood is strongly
//! asymmetric), the new junction is instead oriented along the line from the
//! mean of the two outer vertices of `C2` to the mean of those of `C1`
//! (same length, same midpoint); only if that fails too is the T1 skipped.
//!
//! Across periodic boundaries nothing special happens: both new vertex
//! positions are computed in the frame of `a`'s stored image, and every
//! corner of `a` and `b` in the four cells gets the image shift of that frame
//! as seen from its cell (cells holding `b` but not `a` use `b`'s corner
//! shift minus the junction's relative image).
//!
//! # Safety checks (the T1 is skipped and reported, never half applied)
//!
//! * `C1` or `C2` has only three sides (it would become a 2-gon):
//!   [`T1Outcome::SkippedTwoGon`];
//! * `a` or `b` is not three-fold, or the four cells are not distinct
//!   (tiny periodic systems): [`T1Outcome::SkippedNotThreeFold`];
//! * after the move one of the four cells has non-positive area or is not a
//!   simple polygon: [`T1Outcome::SkippedInverted`] (the tissue is restored).
//!
//! [`t1_sweep`] scans all junction lengths in one pass over the corner array
//! (no allocation when nothing is short), so it is cheap to call often.
//! When something is short, it builds the cells of every vertex
//! ([`VertexCells`], one more pass) and each T1 after that is local: the
//! junction, its four cells and the validation of the new loops are found
//! from the cells around its two vertices
//! ([`crate::topology::Topology::replace_cells_indexed`]), so the cost of a
//! T1 does not grow with the tissue.

use crate::geometry::{cross, sub, Vec2};
use crate::tissue::Tissue;
use crate::topology::{Corner, Junction, Topology, VertexCells};
use serde::{Deserialize, Serialize};

/// Parameters of the T1 rule (TOML table `[fire.t1]` when used in FIRE).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct T1Params {
    /// Junctions shorter than this (in `sqrt(A0)`) are flipped (default 0.01).
    pub threshold: f64,
    /// Length of the new junction in units of `threshold` (default 3; must
    /// be > 1 so that a new junction is not immediately a candidate again).
    pub new_length_factor: f64,
    /// In FIRE: run a T1 sweep every this many iterations (default 10), and
    /// always before accepting convergence.
    pub every: usize,
    /// In FIRE: largest number of T1s among the same four cells in one
    /// minimisation before it fails as cycling (default 50).
    pub max_repeats: usize,
    /// How a short junction changes topology (default [`T1Rule::Flip`]).
    pub rule: T1Rule,
}

/// How a short junction changes topology.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum T1Rule {
    /// Flip it at once into the rotated junction ([`t1_transition`]).
    #[default]
    Flip,
    /// The paper's code's rule: collapse it into a four-fold vertex, which
    /// splits later when a force test says it is unstable
    /// ([`crate::fourfold`]).
    TwoStage,
}

impl Default for T1Params {
    fn default() -> Self {
        T1Params {
            threshold: 0.01,
            new_length_factor: 3.0,
            every: 10,
            max_repeats: 50,
            rule: T1Rule::Flip,
        }
    }
}

impl T1Params {
    /// Validate: `threshold > 0`, `new_length_factor > 1`, `every >= 1`.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.threshold.is_finite() && self.threshold > 0.0) {
            return Err(format!("T1 threshold {} must be > 0", self.threshold));
        }
        if !(self.new_length_factor.is_finite() && self.new_length_factor > 1.0) {
            return Err(format!(
                "T1 new_length_factor {} must be > 1",
                self.new_length_factor
            ));
        }
        if self.every == 0 {
            return Err("T1 check interval `every` must be >= 1".into());
        }
        Ok(())
    }

    /// Length given to a new junction, in `sqrt(A0)`.
    pub fn new_length(&self) -> f64 {
        self.threshold * self.new_length_factor
    }
}

/// What happened to a T1 candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum T1Outcome {
    /// The neighbour exchange was carried out.
    Performed,
    /// Skipped: `C1` or `C2` would drop below three sides.
    SkippedTwoGon,
    /// Skipped: a vertex is not three-fold or the cells are not distinct.
    SkippedNotThreeFold,
    /// Skipped: a cell would be inverted or self-intersecting.
    SkippedInverted,
    /// Two-stage rule: the junction was merged into a four-fold vertex.
    Merged,
    /// Two-stage rule: a four-fold vertex was split into two three-fold
    /// vertices (`vertices` = the kept and the new vertex).
    Split,
}

/// A T1 candidate and its outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct T1Event {
    /// The two vertices of the junction (indices are kept by the T1).
    pub vertices: [u32; 2],
    /// `[C1, C2, C3, C4]`: `C1`, `C2` shared the old junction (and lose
    /// contact), `C3`, `C4` share the new one. `C3 = C4 = u32::MAX` when the
    /// candidate was skipped before they were identified.
    pub cells: [u32; 4],
    /// Junction length before, in `sqrt(A0)`.
    pub old_length: f64,
    /// Junction length after (equal to `old_length` if skipped).
    pub new_length: f64,
    /// What happened.
    pub outcome: T1Outcome,
    /// Caller's clock: FIRE iteration or simulation time (set by the caller;
    /// `0` from [`t1_sweep`]).
    pub time: f64,
}

impl T1Event {
    /// True if the T1 (a flip) was carried out.
    pub fn performed(&self) -> bool {
        self.outcome == T1Outcome::Performed
    }

    /// True if the topology changed (a flip, a merge or a split).
    pub fn changed_topology(&self) -> bool {
        matches!(
            self.outcome,
            T1Outcome::Performed | T1Outcome::Merged | T1Outcome::Split
        )
    }
}

fn loop_index(loop_: &[Corner], v: u32) -> Option<usize> {
    loop_.iter().position(|c| c.vertex == v)
}

fn cell_polygon(t: &Tissue, loop_: &[Corner]) -> Vec<Vec2> {
    loop_.iter().map(|&c| t.corner_position(c)).collect()
}

fn signed_area(q: &[Vec2]) -> f64 {
    let m = q.len();
    (0..m).map(|k| cross(q[k], q[(k + 1) % m])).sum::<f64>() * 0.5
}

fn segments_cross(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2) -> bool {
    let d1 = cross(sub(p2, p1), sub(q1, p1));
    let d2 = cross(sub(p2, p1), sub(q2, p1));
    let d3 = cross(sub(q2, q1), sub(p1, q1));
    let d4 = cross(sub(q2, q1), sub(p2, q1));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// Positive area and no two non-adjacent edges crossing.
pub(crate) fn is_simple_ccw(q: &[Vec2]) -> bool {
    let m = q.len();
    if signed_area(q) <= 0.0 {
        return false;
    }
    for i in 0..m {
        for j in i + 2..m {
            if i == 0 && j == m - 1 {
                continue;
            }
            if segments_cross(q[i], q[(i + 1) % m], q[j], q[(j + 1) % m]) {
                return false;
            }
        }
    }
    true
}

/// Carry out (or refuse) a T1 on junction `j` (as listed by
/// [`crate::topology::Topology::junctions`]: `cells[0]` traverses `a -> b`),
/// giving the new junction length `new_length` (in `sqrt(A0)`). On any skip
/// the tissue is unchanged.
pub fn t1_transition(t: &mut Tissue, j: &Junction, new_length: f64) -> T1Event {
    let mut index = VertexCells::new(&t.topology);
    t1_transition_indexed(t, j, new_length, &mut index)
}

/// [`t1_transition`] with the tissue's [`VertexCells`], which it keeps up to
/// date: the work is local (the cells around the junction), however large
/// the tissue.
pub fn t1_transition_indexed(
    t: &mut Tissue,
    j: &Junction,
    new_length: f64,
    index: &mut VertexCells,
) -> T1Event {
    let (a, b) = (j.a, j.b);
    let [c1, c2] = j.cells;
    let mut ev = T1Event {
        vertices: [a, b],
        cells: [c1, c2, u32::MAX, u32::MAX],
        old_length: 0.0,
        new_length: 0.0,
        outcome: T1Outcome::SkippedNotThreeFold,
        time: 0.0,
    };
    let topo = &t.topology;
    let l1 = topo.cell(c1 as usize).to_vec();
    let l2 = topo.cell(c2 as usize).to_vec();
    // positions of a and b in C1
    let (Some(ia1), Some(ib2)) = (loop_index(&l1, a), loop_index(&l2, b)) else {
        return ev;
    };
    let ib1 = (ia1 + 1) % l1.len();
    let ia2 = (ib2 + 1) % l2.len();
    if l1[ib1].vertex != b || l2[ia2].vertex != a || c1 == c2 {
        return ev;
    }
    let pa = t.corner_position(l1[ia1]);
    let pb = t.corner_position(l1[ib1]);
    let d = sub(pb, pa);
    let len = d[0].hypot(d[1]);
    ev.old_length = len;
    ev.new_length = len;
    if l1.len() <= 3 || l2.len() <= 3 {
        ev.outcome = T1Outcome::SkippedTwoGon;
        return ev;
    }
    // the third cells at a and at b: C3 holds the edge a -> p (p = next of a
    // in C3 equals prev of a in C1), C4 holds the edge q -> b.
    // (the last corner of each in the order of the cells and their corners)
    let third = |v: u32| {
        let c = *index.of(v).iter().rev().find(|&&c| c != c1 && c != c2)?;
        let k = topo.cell(c as usize).iter().rposition(|k| k.vertex == v)?;
        Some((c as usize, k))
    };
    let (count_a, count_b) = (index.of(a).len(), index.of(b).len());
    let (Some((c3, ia3)), Some((c4, ib4))) = (third(a), third(b)) else {
        return ev;
    };
    if count_a != 3 || count_b != 3 || c3 == c4 {
        return ev;
    }
    ev.cells = [c1, c2, c3 as u32, c4 as u32];
    let l3 = topo.cell(c3).to_vec();
    let l4 = topo.cell(c4).to_vec();
    // relative image of b seen from a
    let delta = [
        l1[ib1].shift[0] - l1[ia1].shift[0],
        l1[ib1].shift[1] - l1[ia1].shift[1],
    ];
    // new positions in the frame of a's stored image
    let ra = t.positions[a as usize];
    let rb_in_a = [ra[0] + d[0], ra[1] + d[1]];
    let mid = [0.5 * (ra[0] + rb_in_a[0]), 0.5 * (ra[1] + rb_in_a[1])];
    let (ux, uy) = if len > 0.0 {
        (d[0] / len, d[1] / len)
    } else {
        (1.0, 0.0)
    };
    let nl = [-uy, ux]; // left normal: towards C1
    let h = 0.5 * new_length;
    let fa = |s: [i32; 2]| s; // frame shift of a cell holding a
    let fb = |s: [i32; 2]| [s[0] - delta[0], s[1] - delta[1]];
    // C1: ... p, a, b, q ... -> ... p, a, q ...
    let mut n1 = l1.clone();
    n1.remove(ib1);
    // C2: ... q', b, a, p' ... -> ... q', b, p' ... (b in a's frame)
    let f2 = fa(l2[ia2].shift);
    let mut n2 = l2.clone();
    n2[ib2] = Corner::new(b, f2);
    n2.remove(ia2);
    // C3: ... p', a, p ... -> ... p', b, a, p ...
    let f3 = fa(l3[ia3].shift);
    let mut n3 = l3.clone();
    n3[ia3] = Corner::new(a, f3);
    n3.insert(ia3, Corner::new(b, f3));
    // C4: ... q, b, q' ... -> ... q, a, b, q' ...
    let f4 = fb(l4[ib4].shift);
    let mut n4 = l4.clone();
    n4[ib4] = Corner::new(b, f4);
    n4.insert(ib4, Corner::new(a, f4));
    // fallback orientation: from the outer vertices of C2 (p', q') towards
    // those of C1 (p, q), all in a's frame
    let in_a = |c: Corner, cell_shift: [i32; 2]| {
        let p = t.corner_position(c);
        let o = t.pbox.image(cell_shift);
        [p[0] - o[0], p[1] - o[1]]
    };
    let m1 = l1.len();
    let m2 = l2.len();
    let p1 = in_a(l1[(ia1 + m1 - 1) % m1], l1[ia1].shift);
    let q1 = in_a(l1[(ib1 + 1) % m1], l1[ia1].shift);
    let p2 = in_a(l2[(ia2 + 1) % m2], l2[ia2].shift);
    let q2 = in_a(l2[(ib2 + m2 - 1) % m2], l2[ia2].shift);
    let alt = [
        0.5 * (p1[0] + q1[0] - p2[0] - q2[0]),
        0.5 * (p1[1] + q1[1] - p2[1] - q2[1]),
    ];
    let alt_len = alt[0].hypot(alt[1]);
    let mut dirs = vec![nl];
    if alt_len > 0.0 {
        dirs.push([alt[0] / alt_len, alt[1] / alt_len]);
    }
    let saved = (t.positions[a as usize], t.positions[b as usize]);
    let mut ok = false;
    for n in dirs {
        t.positions[a as usize] = [mid[0] + h * n[0], mid[1] + h * n[1]];
        t.positions[b as usize] = [mid[0] - h * n[0], mid[1] - h * n[1]];
        ok = [&n1, &n2, &n3, &n4]
            .iter()
            .all(|l| is_simple_ccw(&cell_polygon(t, l)));
        if ok {
            break;
        }
    }
    let replaced = ok
        && t.topology
            .replace_cells_indexed(
                &[(c1 as usize, n1), (c2 as usize, n2), (c3, n3), (c4, n4)],
                index,
            )
            .is_ok();
    if !replaced {
        t.positions[a as usize] = saved.0;
        t.positions[b as usize] = saved.1;
        ev.outcome = T1Outcome::SkippedInverted;
        return ev;
    }
    ev.new_length = new_length;
    ev.outcome = T1Outcome::Performed;
    ev
}

/// Short junctions: `(cell, k)` of corner `k` starting an edge shorter than
/// `threshold`, listed once per junction (from the cell traversing it with
/// the smaller start vertex). One pass over the corners, no allocation
/// unless something is short.
pub(crate) fn short_edges(t: &Tissue, threshold: f64) -> Vec<(u32, u32)> {
    let th2 = threshold * threshold;
    let mut out = Vec::new();
    for c in 0..t.n_cells() {
        let cell = t.topology.cell(c);
        let m = cell.len();
        for k in 0..m {
            let (p, q) = (cell[k], cell[(k + 1) % m]);
            if p.vertex > q.vertex {
                continue;
            }
            let d = sub(t.corner_position(q), t.corner_position(p));
            if d[0] * d[0] + d[1] * d[1] < th2 {
                out.push((p.vertex, q.vertex));
            }
        }
    }
    out
}

/// Length of the shortest junction, in `sqrt(A0)` (infinite without
/// junctions). One pass over the corners.
pub fn shortest_junction(t: &Tissue) -> f64 {
    let mut best = f64::INFINITY;
    for c in 0..t.n_cells() {
        let cell = t.topology.cell(c);
        let m = cell.len();
        for k in 0..m {
            let d = sub(
                t.corner_position(cell[(k + 1) % m]),
                t.corner_position(cell[k]),
            );
            best = best.min(d[0] * d[0] + d[1] * d[1]);
        }
    }
    best.sqrt()
}

/// Flip every junction shorter than `params.threshold`, one at a time (each
/// candidate is re-checked against the current topology, since an earlier
/// T1 may have changed it). Returns all candidates with their outcomes
/// (performed and skipped). When no junction is short this is one pass over
/// the corners and allocates nothing.
///
/// With [`T1Rule::TwoStage`] the sweep is [`crate::fourfold::two_stage_sweep`]
/// instead.
pub fn t1_sweep(t: &mut Tissue, params: &T1Params) -> Vec<T1Event> {
    if params.rule == T1Rule::TwoStage {
        return crate::fourfold::two_stage_sweep(t, params);
    }
    let cands = short_edges(t, params.threshold);
    if cands.is_empty() {
        return Vec::new();
    }
    let mut events = Vec::new();
    // the cells of every vertex, built once and updated by each T1
    let mut index = VertexCells::new(&t.topology);
    for (a, b) in cands {
        // find the junction a-b in the current topology, if still short
        let js = t.topology.junctions_between(&index, a, b);
        let Some(j) = js.into_iter().find(|j| {
            ((j.a, j.b) == (a, b) || (j.a, j.b) == (b, a)) && {
                let cell = t.topology.cell(j.cells[0] as usize);
                let k = loop_index(cell, j.a).expect("junction vertex in its cell");
                let p = t.corner_position(cell[k]);
                let q = t.corner_position(cell[(k + 1) % cell.len()]);
                let d = sub(q, p);
                d[0] * d[0] + d[1] * d[1] < params.threshold * params.threshold
            }
        }) else {
            continue;
        };
        events.push(t1_transition_indexed(
            t,
            &j,
            params.new_length(),
            &mut index,
        ));
    }
    events
}

/// Merge the junction `a`–`b` into one four-fold vertex at its midpoint
/// (vertex `b` disappears; the last vertex takes its index). Used when a
/// junction keeps flipping (a stable four-fold vertex, which the paper
/// notes occurs in disordered tilings). Fails, leaving the tissue
/// unchanged, if `a`–`b` is not a junction or a cell would drop below three
/// sides.
pub fn merge_junction(t: &mut Tissue, a: u32, b: u32) -> Result<(), String> {
    let topo = &t.topology;
    let j = topo
        .junctions()
        .into_iter()
        .find(|j| (j.a == a && j.b == b) || (j.a == b && j.b == a))
        .ok_or_else(|| format!("vertices {a} and {b} share no junction"))?;
    let (a, b) = (j.a, j.b);
    let s_ab = j.shift; // image of b relative to a
    let pa = t.positions[a as usize];
    let ob = t.pbox.image(s_ab);
    let pb = [
        t.positions[b as usize][0] + ob[0],
        t.positions[b as usize][1] + ob[1],
    ];
    let mut loops: Vec<Vec<Corner>> = Vec::with_capacity(t.n_cells());
    for c in 0..t.n_cells() {
        let cell = topo.cell(c);
        let m = cell.len();
        let mut out = Vec::with_capacity(m);
        for k in 0..m {
            let ck = cell[k];
            if ck.vertex != b {
                out.push(ck);
                continue;
            }
            // drop b where it is adjacent to a in the same image (the two
            // cells of the junction), otherwise rename it to a
            let prev = cell[(k + m - 1) % m];
            let next = cell[(k + 1) % m];
            let adjacent = |o: Corner| {
                o.vertex == a && [ck.shift[0] - o.shift[0], ck.shift[1] - o.shift[1]] == s_ab
            };
            if adjacent(prev) || adjacent(next) {
                continue;
            }
            out.push(Corner::new(
                a,
                [ck.shift[0] - s_ab[0], ck.shift[1] - s_ab[1]],
            ));
        }
        if out.len() < 3 {
            return Err(format!(
                "merging {a}-{b} would leave cell {c} with {} sides",
                out.len()
            ));
        }
        loops.push(out);
    }
    let last = (t.n_vertices() - 1) as u32;
    for l in loops.iter_mut() {
        for ck in l.iter_mut() {
            if ck.vertex == last {
                ck.vertex = b;
            }
        }
    }
    let topology = Topology::from_cells(t.n_vertices() - 1, &loops).map_err(|e| e.to_string())?;
    let mut positions = t.positions.clone();
    positions[a as usize] = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
    positions.swap_remove(b as usize);
    if a == last {
        // a was moved into b's slot
        let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
        positions[b as usize] = mid;
    }
    t.positions = positions;
    t.topology = topology;
    Ok(())
}
