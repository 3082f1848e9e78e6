//! Four-fold vertices and the two-stage T1 rule of the paper's code.
//!
//! # The rule ([`crate::t1::T1Rule::TwoStage`])
//!
//! The paper's code (RheoVM) changes topology in two stages instead of
//! flipping a short junction at once ([`crate::t1::t1_transition`]):
//! 1. **collapse**: a junction shorter than the threshold is merged into one
//!    four-fold vertex at its midpoint ([`crate::t1::merge_junction`]);
//! 2. **split**, at a later check: a four-fold vertex is split into two
//!    three-fold vertices joined by a new junction of length
//!    `new_length_factor * threshold` when a force test says it is
//!    unstable, else it stays.
//!
//! A four-fold vertex `v` at `p` has four cells around it, `Q0..Q3`
//! counter-clockwise. It can split two ways: pairing `k` (0 or 1) makes
//! `Q_k` and `Q_{k+2}` neighbours across the new junction, `Q_{k+1}` keeps
//! `v` and `Q_{k+3}` gets the new vertex `v'`. The trial places `v` at
//! `p - (l/2) e` and `v'` at `p + (l/2) e`, `e` the unit vector from the
//! centroid of `Q_{k+1}` to that of `Q_{k+3}`, and computes the forces. The
//! **separation tendency** is `tau = (F_v' - F_v) . e`: positive, the forces
//! pull the two vertices apart and the new junction would grow, so the
//! vertex is unstable to that split. The split with the larger positive
//! tendency is carried out; with none positive the vertex is stable and
//! stays four-fold. (The same force test as Spencer, Jabeen and Lubensky,
//! Eur. Phys. J. E 40, 2 (2017), on which the paper's code's rule rests.)
//!
//! A vertex merged in a sweep is tested from the next sweep on ("later"),
//! so that FIRE relaxes its neighbourhood first. A junction whose end is
//! not three-fold is not merged (no five-fold vertices); a split that would
//! leave one of the four cells non-simple is not carried out.
//!
//! # Limitations
//!
//! At the paper code's lengths (threshold `0.215 sqrt(A0)`) a relaxation can
//! fail: a junction between a three-fold and a four-fold vertex is not
//! merged and may shrink to zero (FIRE then stops with a non-finite force),
//! and a split junction only `1.1` times the threshold long can merge again
//! (a cycle that is not detected). Both need vertices of any order and the
//! general split test; see `docs/paper-notes.md` (where the transition
//! lies).

use crate::geometry::{sub, Vec2};
use crate::model::cell::CellCorners;
use crate::model::terms::Measures;
use crate::model::{energy_and_forces, EnergyTerm, Workspace, MAX_SIDES, MODEL};
use crate::t1::{is_simple_ccw, merge_junction, short_edges, T1Event, T1Outcome, T1Params};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};

/// The cells around a four-fold vertex, counter-clockwise: `(cell, index
/// of the vertex's corner in the cell's loop)`.
type Ring = [(u32, usize); 4];

/// Vertices shared by exactly four distinct cells (each holding it once).
pub fn four_fold_vertices(t: &Tissue) -> Vec<u32> {
    rings(t).into_iter().map(|(v, _)| v).collect()
}

/// The four-fold vertices with their rings (one pass over the corners).
fn rings(t: &Tissue) -> Vec<(u32, Ring)> {
    let vc = t.topology.vertex_cells();
    (0..t.n_vertices() as u32)
        .filter_map(|v| ring_of(t, v, &vc[v as usize]).map(|r| (v, r)))
        .collect()
}

/// Centroid of cell `c` (vertex mean) in the frame of its corner `k`.
fn centroid_from(t: &Tissue, c: u32, k: usize) -> Vec2 {
    let cell = t.topology.cell(c as usize);
    let origin = t.corner_position(cell[k]);
    let mut s = [0.0; 2];
    for &ck in cell {
        let d = sub(t.corner_position(ck), origin);
        s[0] += d[0];
        s[1] += d[1];
    }
    [s[0] / cell.len() as f64, s[1] / cell.len() as f64]
}

/// The ring of `v`, if `v` is in exactly four distinct cells, once each.
fn ring(t: &Tissue, v: u32) -> Option<Ring> {
    let cells: Vec<u32> = (0..t.n_cells() as u32)
        .filter(|&c| t.topology.cell(c as usize).iter().any(|ck| ck.vertex == v))
        .collect();
    ring_of(t, v, &cells)
}

/// The ring of `v` from the cells holding it (`cells`, as listed by
/// `Topology::vertex_cells`, with multiplicity).
fn ring_of(t: &Tissue, v: u32, cells: &[u32]) -> Option<Ring> {
    if cells.len() != 4 {
        return None;
    }
    let mut found: Vec<(u32, usize)> = Vec::with_capacity(4);
    for &c in cells {
        if found.iter().any(|f| f.0 == c) {
            // a small periodic cell holding v twice
            return None;
        }
        let k = t
            .topology
            .cell(c as usize)
            .iter()
            .position(|ck| ck.vertex == v)?;
        found.push((c, k));
    }
    // counter-clockwise by the direction of each cell's centroid from v
    let mut keyed: Vec<(f64, (u32, usize))> = found
        .into_iter()
        .map(|(c, k)| {
            let d = centroid_from(t, c, k);
            (d[1].atan2(d[0]), (c, k))
        })
        .collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
    Some([keyed[0].1, keyed[1].1, keyed[2].1, keyed[3].1])
}

/// Whether the edge of cell `x` from its corner `k` to its neighbour
/// `toward` (`-1` previous, `+1` next) is also an edge of `y` at `y`'s
/// corner `ky` (same neighbour vertex, same relative image).
fn shares_edge(t: &Tissue, x: u32, k: usize, toward: isize, y: u32, ky: usize) -> bool {
    let lx = t.topology.cell(x as usize);
    let m = lx.len() as isize;
    let o = lx[((k as isize + toward).rem_euclid(m)) as usize];
    let rel = [o.shift[0] - lx[k].shift[0], o.shift[1] - lx[k].shift[1]];
    let ly = t.topology.cell(y as usize);
    let my = ly.len();
    [ly[(ky + my - 1) % my], ly[(ky + 1) % my]].iter().any(|n| {
        n.vertex == o.vertex && [n.shift[0] - ly[ky].shift[0], n.shift[1] - ly[ky].shift[1]] == rel
    })
}

/// Split four-fold vertex `v` with `pairing` (0 or 1) and new junction
/// length `length`; returns the new vertex's index and the split direction
/// `e` (from `v` to the new vertex). The tissue is unchanged on error.
pub fn split_vertex(
    t: &mut Tissue,
    v: u32,
    pairing: usize,
    length: f64,
) -> Result<(u32, Vec2), String> {
    let q = ring(t, v).ok_or_else(|| format!("vertex {v} is not four-fold"))?;
    let pick = |i: usize| q[(pairing + i) % 4];
    let (keep, give) = (pick(1), pick(3));
    let ck = centroid_from(t, keep.0, keep.1);
    let cg = centroid_from(t, give.0, give.1);
    let d = sub(cg, ck);
    let norm = d[0].hypot(d[1]);
    if norm.is_nan() || norm <= 0.0 {
        return Err(format!("vertex {v}: degenerate ring"));
    }
    let e = [d[0] / norm, d[1] / norm];
    let w = t.n_vertices() as u32;
    let mut loops: Vec<Vec<Corner>> = t.topology.cells().map(|c| c.to_vec()).collect();
    // Q_{k+3} gets the new vertex, stored in v's frame
    loops[give.0 as usize][give.1].vertex = w;
    for paired in [pick(0), pick(2)] {
        let (c, k) = paired;
        let corner = loops[c as usize][k];
        let new = Corner::new(w, corner.shift);
        // the edge into v comes from the cell that gets the new vertex:
        // ..., prev, v', v, next, ...; otherwise ..., prev, v, v', next, ...
        let pair = if shares_edge(t, c, k, -1, give.0, give.1) {
            [new, corner]
        } else {
            [corner, new]
        };
        loops[c as usize].splice(k..=k, pair);
    }
    let topology = Topology::from_cells(t.n_vertices() + 1, &loops).map_err(|e| e.to_string())?;
    let p = t.positions[v as usize];
    let h = 0.5 * length;
    let mut trial = t.clone();
    trial.topology = topology;
    trial.positions[v as usize] = [p[0] - h * e[0], p[1] - h * e[1]];
    trial.positions.push([p[0] + h * e[0], p[1] + h * e[1]]);
    for (c, _) in q {
        let poly: Vec<Vec2> = trial
            .topology
            .cell(c as usize)
            .iter()
            .map(|&ck| trial.corner_position(ck))
            .collect();
        if !is_simple_ccw(&poly) {
            return Err(format!("splitting vertex {v} would invert cell {c}"));
        }
    }
    *t = trial;
    Ok((w, e))
}

/// Separation tendency `tau = (F_v' - F_v) . e` of splitting `v` with
/// `pairing` (`K A0^{3/2}`), `None` if `v` is not four-fold.
pub fn separation_tendency(t: &Tissue, v: u32, pairing: usize, length: f64) -> Option<f64> {
    Some(tendency(t, &ring(t, v)?, pairing, length))
}

/// The tendency from the four cells of the ring alone: the forces on `v`
/// and `v'` are sums over the cells holding them, which are these four, so
/// the trial split needs neither a copy of the tissue nor a new topology
/// (the force test runs at every T1 check, for every four-fold vertex).
/// Equal to the tendency from the forces of the whole split tissue
/// (`tendency_is_local`).
fn tendency(t: &Tissue, q: &Ring, pairing: usize, length: f64) -> f64 {
    let pick = |i: usize| q[(pairing + i) % 4];
    let (keep, give) = (pick(1), pick(3));
    let d = sub(
        centroid_from(t, give.0, give.1),
        centroid_from(t, keep.0, keep.1),
    );
    let norm = d[0].hypot(d[1]);
    if norm.is_nan() || norm <= 0.0 {
        return f64::NEG_INFINITY;
    }
    let e = [d[0] / norm, d[1] / norm];
    let h = 0.5 * length;
    let (pv, pw) = ([-h * e[0], -h * e[1]], [h * e[0], h * e[1]]);
    // which corners are v (0) and v' (1), per trial polygon
    let mut fv = [0.0; 2];
    let mut fw = [0.0; 2];
    for i in 0..4 {
        let (c, k) = pick(i);
        let cell = t.topology.cell(c as usize);
        let origin = t.corner_position(cell[k]);
        let mut poly: Vec<(Vec2, u8)> = Vec::with_capacity(cell.len() + 1);
        for (n, &ck) in cell.iter().enumerate() {
            if n != k {
                poly.push((sub(t.corner_position(ck), origin), 2));
                continue;
            }
            match i {
                1 => poly.push((pv, 0)),
                3 => poly.push((pw, 1)),
                _ if shares_edge(t, c, k, -1, give.0, give.1) => {
                    poly.push((pw, 1));
                    poly.push((pv, 0));
                }
                _ => {
                    poly.push((pv, 0));
                    poly.push((pw, 1));
                }
            }
        }
        // the trial polygon as a cell's corners (relative to its first
        // corner, as `CellCorners` keeps them): its area, perimeter and
        // their gradients are the model's own
        let m = poly.len();
        if m > MAX_SIDES {
            return f64::NEG_INFINITY;
        }
        let mut corners = CellCorners {
            m,
            vertex: [0; MAX_SIDES],
            q: [[0.0; 2]; MAX_SIDES],
        };
        for (a, &(r, _)) in poly.iter().enumerate() {
            corners.q[a] = sub(r, poly[0].0);
        }
        let measures = Measures {
            area: corners.area(),
            perimeter: corners.perimeter(),
        };
        let der = MODEL.derivatives(&t.params, c as usize, measures);
        let (mut ga, mut gp) = ([0.0; 2 * MAX_SIDES], [0.0; 2 * MAX_SIDES]);
        corners.gradients(&mut ga, &mut gp);
        for (a, &(_, which)) in poly.iter().enumerate() {
            let f = match which {
                0 => &mut fv,
                1 => &mut fw,
                _ => continue,
            };
            for d in 0..2 {
                f[d] -= der.d_area * ga[2 * a + d] + der.d_perimeter * gp[2 * a + d];
            }
        }
    }
    (fw[0] - fv[0]) * e[0] + (fw[1] - fv[1]) * e[1]
}

/// Separation tendency from the forces of the whole split tissue (the
/// definition; [`separation_tendency`] is its local evaluation).
pub fn separation_tendency_global(t: &Tissue, v: u32, pairing: usize, length: f64) -> Option<f64> {
    let mut trial = t.clone();
    let (w, e) = split_vertex(&mut trial, v, pairing, length).ok()?;
    let mut f = vec![[0.0; 2]; trial.n_vertices()];
    let energy = energy_and_forces(&trial, &mut Workspace::new(), &mut f);
    if !energy.is_finite() {
        return None;
    }
    let (fv, fw) = (f[v as usize], f[w as usize]);
    Some((fw[0] - fv[0]) * e[0] + (fw[1] - fv[1]) * e[1])
}

/// One sweep of the two-stage rule: split the four-fold vertices that are
/// unstable (force test), then merge every junction shorter than
/// `params.threshold` into a four-fold vertex (tested from the next sweep
/// on). Returns the events ([`T1Outcome::Split`], [`T1Outcome::Merged`],
/// skips). With nothing short and no four-fold vertex this is one pass over
/// the corners.
pub fn two_stage_sweep(t: &mut Tissue, params: &T1Params) -> Vec<T1Event> {
    let mut events = Vec::new();
    let length = params.new_length();
    // stage 2 for the vertices merged in earlier sweeps. A split inserts a
    // corner into two cells (shifting the corner indices stored in other
    // rings) and appends a vertex (no renumbering): the rings are listed
    // again after each split, and the vertices found stable are skipped
    let mut stable: Vec<u32> = Vec::new();
    'split: loop {
        for (v, q) in rings(t) {
            if stable.contains(&v) {
                continue;
            }
            let best = (0..2)
                .map(|k| (tendency(t, &q, k, length), k))
                .filter(|&(tau, _)| tau > 0.0)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            let cells = q.map(|(c, _)| c);
            match best {
                Some((_, k)) => match split_vertex(t, v, k, length) {
                    Ok((w, _)) => {
                        events.push(T1Event {
                            vertices: [v, w],
                            cells,
                            old_length: 0.0,
                            new_length: length,
                            outcome: T1Outcome::Split,
                            time: 0.0,
                        });
                        continue 'split;
                    }
                    Err(_) => stable.push(v),
                },
                None => stable.push(v),
            }
        }
        break;
    }
    // stage 1: merges renumber a vertex, so the short junctions are listed
    // again after each; a candidate that cannot merge is remembered by its
    // position and left alone
    let mut refused: Vec<Vec2> = Vec::new();
    let th2 = params.threshold * params.threshold;
    loop {
        let vc = t.topology.vertex_cells();
        let next = short_edges(t, params.threshold)
            .into_iter()
            .find(|&(a, b)| {
                !refused
                    .iter()
                    .any(|r| sub(*r, t.positions[a as usize]) == [0.0, 0.0])
                    && vc[b as usize].len() == 3
                    && vc[a as usize].len() == 3
            });
        let Some((a, b)) = next else { break };
        let pa = t.positions[a as usize];
        let j = t
            .topology
            .junctions()
            .into_iter()
            .find(|j| (j.a, j.b) == (a, b) || (j.a, j.b) == (b, a));
        let old = j
            .map(|j| {
                let ob = t.pbox.image(j.shift);
                let pb = t.positions[j.b as usize];
                let pa = t.positions[j.a as usize];
                let d = [pb[0] + ob[0] - pa[0], pb[1] + ob[1] - pa[1]];
                d[0] * d[0] + d[1] * d[1]
            })
            .unwrap_or(th2)
            .sqrt();
        let cells = j
            .map(|j| [j.cells[0], j.cells[1], u32::MAX, u32::MAX])
            .unwrap_or([u32::MAX; 4]);
        match merge_junction(t, a, b) {
            Ok(()) => events.push(T1Event {
                vertices: [a, b],
                cells,
                old_length: old,
                new_length: 0.0,
                outcome: T1Outcome::Merged,
                time: 0.0,
            }),
            Err(_) => {
                refused.push(pa);
                events.push(T1Event {
                    vertices: [a, b],
                    cells,
                    old_length: old,
                    new_length: old,
                    outcome: T1Outcome::SkippedTwoGon,
                    time: 0.0,
                });
            }
        }
    }
    events
}
