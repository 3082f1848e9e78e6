//! Periodic Voronoi tessellation of seeds in a square box, via the Delaunay
//! triangulation (crate `spade`) of the seeds and their eight periodic
//! images (the 3x3 patch).
//!
//! # Method and conventions
//!
//! * Seeds are given in *fractional* coordinates `u in [0,1)^2` of a square
//!   box of side `L` (Cartesian `x = L u`). A uniform scaling does not change
//!   a Delaunay triangulation, so the triangulation is built in fractional
//!   coordinates. Seed coordinates must be dyadic rationals `k / 2^32` (the
//!   random sequential addition of [`mod@super::disordered`] draws them so): then
//!   every image `u + n` is an *exact* floating-point translate and spade's
//!   exact (adaptive-precision) predicates decide every image of a
//!   configuration in the same way. This is what makes the periodic
//!   triangulation consistent between copies even for nearly cocircular
//!   seeds (near-four-fold Voronoi vertices): such a vertex becomes two
//!   three-fold vertices joined by a very short junction, which the T1 rule
//!   resolves during relaxation. An *exactly* cocircular quadruple (measure
//!   zero) may be split differently in different copies; that is detected by
//!   the topology validation and reported as [`VoronoiError::Degenerate`].
//! * A Voronoi vertex is the circumcentre of a Delaunay triangle. Triangles
//!   are identified modulo the lattice by their three `(seed, image)` pairs,
//!   translated so that one pair has image `(0, 0)` and cyclically rotated to
//!   the lexicographically smallest form (orientation is kept).
//! * The cell of seed `s` is the counter-clockwise ring of Delaunay
//!   triangles around the primary copy of `s`, found combinatorially (the
//!   triangle `(s, a, b)` is followed by the triangle `(s, b, c)`), so no
//!   angle sorting of nearly coincident circumcentres is needed. The corner
//!   image shift is the integer lattice offset between the circumcentre as
//!   seen from this copy and the stored (wrapped) vertex position.
//! * Every triangle used must have its circumdisk inside the 3x3 patch,
//!   which guarantees that it is a triangle of the infinite periodic
//!   Delaunay triangulation; otherwise (very few seeds)
//!   [`VoronoiError::TooFewSeeds`] is returned.
//!
//! The output is in Cartesian units of the input box (`x = L u`).

use crate::geometry::Vec2;
use crate::topology::{Corner, Topology, TopologyError};
use spade::{DelaunayTriangulation, HierarchyHintGenerator, Point2, Triangulation};
use std::collections::HashMap;

/// Errors of the periodic Voronoi construction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VoronoiError {
    /// Bad input.
    #[error("{0}")]
    BadInput(String),
    /// A Delaunay triangle's circumdisk leaves the 3x3 image patch.
    #[error("too few seeds for a periodic Voronoi tessellation from 3x3 images ({0})")]
    TooFewSeeds(String),
    /// The triangulation could not be built.
    #[error("Delaunay triangulation failed: {0}")]
    Delaunay(String),
    /// The tessellation is not a valid three-fold tiling of the torus
    /// (exactly cocircular seeds).
    #[error("degenerate seed configuration (exactly cocircular seeds?): {0}")]
    Degenerate(String),
}

/// A periodic Voronoi tessellation.
#[derive(Debug, Clone, PartialEq)]
pub struct Voronoi {
    /// Box side `L`.
    pub side: f64,
    /// Seeds in Cartesian coordinates inside `[0, L)^2`.
    pub seeds: Vec<Vec2>,
    /// Voronoi vertices (circumcentres), wrapped into `[0, L)^2`.
    pub vertices: Vec<Vec2>,
    /// For each vertex, its three seeds as `(seed, image shift)`, such that
    /// `seeds[s] + L shift` are the three Delaunay triangle corners around
    /// `vertices[v]` (counter-clockwise).
    pub vertex_seeds: Vec<[(u32, [i32; 2]); 3]>,
    /// One counter-clockwise loop of corners per seed (cell `i` belongs to
    /// seed `i`); corner positions are `vertices[v] + L shift`.
    pub cells: Vec<Vec<Corner>>,
}

impl Voronoi {
    /// The topology of the tessellation (validated).
    pub fn topology(&self) -> Result<Topology, TopologyError> {
        Topology::from_cells(self.vertices.len(), &self.cells)
    }
}

type Key = [(u32, [i32; 2]); 3];

fn canonical(tri: &Key) -> Key {
    let mut best: Option<Key> = None;
    for k in 0..3 {
        let o = tri[k].1;
        let mut r = [(0u32, [0i32; 2]); 3];
        for (j, slot) in r.iter_mut().enumerate() {
            let (s, n) = tri[(k + j) % 3];
            *slot = (s, [n[0] - o[0], n[1] - o[1]]);
        }
        best = match best {
            Some(b) if b <= r => Some(b),
            _ => Some(r),
        };
    }
    best.expect("three rotations")
}

/// Circumcentre and squared radius of three points.
fn circumcircle(a: Vec2, b: Vec2, c: Vec2) -> (Vec2, f64) {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    ([a[0] + ux, a[1] + uy], ux * ux + uy * uy)
}

/// Periodic Voronoi tessellation of `seeds` (fractional coordinates in
/// `[0,1)^2`, dyadic `k/2^32` for exact image translation; see the module
/// documentation) in a square box of side `side`.
pub fn periodic_voronoi(seeds_frac: &[Vec2], side: f64) -> Result<Voronoi, VoronoiError> {
    let n = seeds_frac.len();
    if n < 3 {
        return Err(VoronoiError::BadInput(format!(
            "{n} seeds: at least 3 are needed"
        )));
    }
    if !(side.is_finite() && side > 0.0) {
        return Err(VoronoiError::BadInput(format!(
            "box side {side} must be finite and > 0"
        )));
    }
    if let Some(u) = seeds_frac
        .iter()
        .find(|u| !(u[0] >= 0.0 && u[0] < 1.0 && u[1] >= 0.0 && u[1] < 1.0))
    {
        return Err(VoronoiError::BadInput(format!(
            "seed {u:?} is outside the unit cell [0,1)^2"
        )));
    }
    // point location from a hierarchy: O(log n) per insertion, where the
    // default walk from the last vertex is O(sqrt n) for points that are not
    // inserted in spatial order (the triangulation is the same)
    let mut dt: DelaunayTriangulation<Point2<f64>, (), (), (), HierarchyHintGenerator<f64>> =
        DelaunayTriangulation::new();
    // handle index -> (seed, image)
    let mut label: Vec<(u32, [i32; 2])> = Vec::with_capacity(9 * n);
    let mut primary = vec![usize::MAX; n];
    let mut images = vec![[0, 0]];
    for i in -1..=1 {
        for j in -1..=1 {
            if (i, j) != (0, 0) {
                images.push([i, j]);
            }
        }
    }
    for img in images {
        for (s, u) in seeds_frac.iter().enumerate() {
            let p = Point2::new(u[0] + img[0] as f64, u[1] + img[1] as f64);
            let h = dt
                .insert(p)
                .map_err(|e| VoronoiError::Delaunay(format!("{e:?}")))?;
            let idx = h.index();
            if idx != label.len() {
                return Err(VoronoiError::BadInput(format!(
                    "seed {s} coincides with another seed"
                )));
            }
            label.push((s as u32, img));
            if img == [0, 0] {
                primary[s] = idx;
            }
        }
    }
    // For every primary seed, the triangles around it: map a -> (b, face).
    let mut keys: HashMap<Key, u32> = HashMap::new();
    let mut vertices: Vec<Vec2> = Vec::new();
    let mut vertex_seeds: Vec<Key> = Vec::new();
    let mut around: Vec<Vec<(usize, usize, Vec2)>> = vec![Vec::new(); n]; // (a, b, centre)
    let pos = |idx: usize| -> Vec2 {
        let (s, img) = label[idx];
        let u = seeds_frac[s as usize];
        [u[0] + img[0] as f64, u[1] + img[1] as f64]
    };
    for f in dt.inner_faces() {
        let vs = f.vertices();
        let ids = [vs[0].index(), vs[1].index(), vs[2].index()];
        let mut owners = Vec::new();
        for (k, &id) in ids.iter().enumerate() {
            if label[id].1 == [0, 0] {
                owners.push(k);
            }
        }
        if owners.is_empty() {
            continue;
        }
        let (c, r2) = circumcircle(pos(ids[0]), pos(ids[1]), pos(ids[2]));
        let r = r2.sqrt();
        if !(c[0] - r > -1.0 && c[0] + r < 2.0 && c[1] - r > -1.0 && c[1] + r < 2.0) {
            return Err(VoronoiError::TooFewSeeds(format!(
                "a Delaunay circumradius is {:.3} box sides",
                r
            )));
        }
        let tri: Key = [label[ids[0]], label[ids[1]], label[ids[2]]];
        let key = canonical(&tri);
        if let std::collections::hash_map::Entry::Vacant(slot) = keys.entry(key) {
            slot.insert(vertices.len() as u32);
            let w = [c[0].floor(), c[1].floor()];
            vertices.push([c[0] - w[0], c[1] - w[1]]);
            // store the seeds relative to the wrapped vertex
            let wi = [w[0] as i32, w[1] as i32];
            let mut vs3 = tri;
            for e in vs3.iter_mut() {
                e.1 = [e.1[0] - wi[0], e.1[1] - wi[1]];
            }
            vertex_seeds.push(vs3);
        }
        for k in owners {
            let s = label[ids[k]].0 as usize;
            around[s].push((ids[(k + 1) % 3], ids[(k + 2) % 3], c));
        }
    }
    let mut cells = Vec::with_capacity(n);
    for (s, ring) in around.iter().enumerate() {
        if ring.len() < 3 {
            return Err(VoronoiError::Degenerate(format!(
                "seed {s} has {} Delaunay triangles",
                ring.len()
            )));
        }
        let next: HashMap<usize, usize> = ring.iter().enumerate().map(|(k, t)| (t.0, k)).collect();
        if next.len() != ring.len() {
            return Err(VoronoiError::Degenerate(format!(
                "the triangles around seed {s} do not form a ring"
            )));
        }
        let mut loop_ = Vec::with_capacity(ring.len());
        let mut k = 0usize;
        for _ in 0..ring.len() {
            let (a, b, c) = ring[k];
            let tri: Key = [label[primary[s]], label[a], label[b]];
            let v = keys[&canonical(&tri)];
            let r = vertices[v as usize];
            let shift = [(c[0] - r[0]).round() as i32, (c[1] - r[1]).round() as i32];
            loop_.push(Corner::new(v, shift));
            k = *next.get(&b).ok_or_else(|| {
                VoronoiError::Degenerate(format!("the ring around seed {s} is open"))
            })?;
        }
        if k != 0 {
            return Err(VoronoiError::Degenerate(format!(
                "the ring around seed {s} does not close"
            )));
        }
        cells.push(loop_);
    }
    let v = Voronoi {
        side,
        seeds: seeds_frac
            .iter()
            .map(|u| [u[0] * side, u[1] * side])
            .collect(),
        vertices: vertices
            .iter()
            .map(|u| [u[0] * side, u[1] * side])
            .collect(),
        vertex_seeds,
        cells,
    };
    v.topology()
        .map_err(|e| VoronoiError::Degenerate(e.to_string()))?;
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn lattice(m: usize, amp: f64, seed: u64) -> Vec<Vec2> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let q = |x: f64| (x * 2f64.powi(32)).floor() / 2f64.powi(32);
        let mut seeds = Vec::new();
        for i in 0..m {
            for j in 0..m {
                let u = (i as f64 + 0.5) / m as f64 + amp * rng.gen::<f64>();
                let v = (j as f64 + 0.5) / m as f64 + amp * rng.gen::<f64>();
                seeds.push([q(u), q(v)]);
            }
        }
        seeds
    }

    /// A square lattice perturbed by 1e-8 box sides: every Voronoi vertex
    /// is nearly four-fold, yet all images are triangulated consistently.
    #[test]
    fn near_four_fold_square_lattice_is_valid() {
        for seed in 0..5 {
            let vor = periodic_voronoi(&lattice(6, 1e-8, seed), 6.0).unwrap();
            let t = vor.topology().unwrap();
            assert_eq!(t.euler_characteristic(), 0);
            assert_eq!(t.n_vertices(), 72);
            assert!(t.sides().iter().all(|&s| s >= 3));
        }
    }

    /// The exact square lattice (exactly cocircular seeds) gives a valid
    /// tiling or a clear `Degenerate` error, never a panic or a bad tiling.
    #[test]
    fn exact_square_lattice_is_valid_or_reported() {
        match periodic_voronoi(&lattice(4, 0.0, 0), 4.0) {
            Ok(v) => assert_eq!(v.topology().unwrap().euler_characteristic(), 0),
            Err(e) => assert!(matches!(e, VoronoiError::Degenerate(_)), "{e}"),
        }
    }

    #[test]
    fn too_few_seeds_and_bad_input_are_errors() {
        assert!(matches!(
            periodic_voronoi(&[[0.1, 0.1], [0.5, 0.5]], 1.0),
            Err(VoronoiError::BadInput(_))
        ));
        assert!(matches!(
            periodic_voronoi(&[[0.1, 0.1], [0.5, 0.5], [1.5, 0.2]], 1.0),
            Err(VoronoiError::BadInput(_))
        ));
        assert!(matches!(
            periodic_voronoi(&[[0.1, 0.1], [0.5, 0.5], [0.2, 0.7]], -1.0),
            Err(VoronoiError::BadInput(_))
        ));
    }
}
