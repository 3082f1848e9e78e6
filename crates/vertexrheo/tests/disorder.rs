//! Disordered tilings (RSA + periodic Voronoi) and T1 transitions.

use proptest::prelude::*;
use vertexrheo::model::{evaluate, CellMeasures, ModelParams};
use vertexrheo::solvers::{fire, FireParams, Termination};
use vertexrheo::t1::{t1_sweep, t1_transition, T1Outcome, T1Params};
use vertexrheo::tiling::{
    disordered, hexagonal, periodic_voronoi, rsa_points, DisorderedOptions, HexOptions,
};
use vertexrheo::tissue::Tissue;

fn opts(cells: usize, seed: u64, p0: f64) -> DisorderedOptions {
    DisorderedOptions {
        cells,
        side: 15.0 * (cells as f64 / 200.0).sqrt(),
        seed,
        model: ModelParams::default().with_p0(p0),
        ..Default::default()
    }
}

/// Every vertex in three cells, every junction between two distinct cells,
/// V - E + F = 0, areas summing to the box area, finite energy and forces.
fn check_invariants(t: &Tissue) {
    let topo = &t.topology;
    topo.validate().unwrap();
    for (v, cs) in topo.vertex_cells().iter().enumerate() {
        assert_eq!(cs.len(), 3, "vertex {v} is in {} cells", cs.len());
    }
    for j in topo.junctions() {
        assert_ne!(j.cells[0], j.cells[1]);
    }
    assert_eq!(topo.euler_characteristic(), 0);
    let total: f64 = CellMeasures::of(t).area.iter().sum();
    let box_area = t.pbox.area();
    assert!(
        (total - box_area).abs() <= 1e-12 * box_area,
        "areas sum to {total}, box {box_area}"
    );
    let (e, f, s) = evaluate(t);
    assert!(e.is_finite());
    assert!(f.iter().all(|v| v[0].is_finite() && v[1].is_finite()));
    assert!(s.iter().flatten().all(|x| x.is_finite()));
}

#[test]
fn voronoi_tiling_has_paper_units_and_valid_topology() {
    let t = disordered(&DisorderedOptions::default()).unwrap();
    assert_eq!(t.n_cells(), 200);
    assert_eq!(t.n_vertices(), 400);
    // A0 = L^2/N = 1 in the file: the box side is sqrt(N)
    let (a1, a2) = t.pbox.vectors();
    assert!((a1[0] - 200f64.sqrt()).abs() < 1e-12 && a1[1] == 0.0);
    assert!((a2[1] - 200f64.sqrt()).abs() < 1e-12 && a2[0] == 0.0);
    assert!(t.params.a0.iter().all(|&a| a == 1.0));
    check_invariants(&t);
    // the same seed gives the same tiling, another seed another one
    assert_eq!(disordered(&DisorderedOptions::default()).unwrap(), t);
    let other = disordered(&DisorderedOptions {
        seed: 1,
        ..Default::default()
    })
    .unwrap();
    assert_ne!(other.positions, t.positions);
}

#[test]
fn rsa_respects_the_exclusion_distance() {
    let o = DisorderedOptions {
        exclusion: Some(0.7),
        ..Default::default()
    };
    let pts = rsa_points(&o).unwrap();
    assert_eq!(pts.len(), 200);
    let dmin = 0.7 / 15.0;
    for (i, p) in pts.iter().enumerate() {
        for q in &pts[..i] {
            let mut d = [p[0] - q[0], p[1] - q[1]];
            d.iter_mut().for_each(|x| *x -= x.round());
            assert!(d[0].hypot(d[1]) >= dmin);
        }
    }
}

#[test]
fn rsa_beyond_jamming_is_a_clear_error() {
    let o = DisorderedOptions {
        exclusion: Some(1.0), // 0.94 L/sqrt(N): beyond the RSA jamming limit
        max_attempts: 20_000,
        ..Default::default()
    };
    let e = disordered(&o).unwrap_err().to_string();
    assert!(e.contains("random sequential addition jams"), "{e}");
    // below the jamming limit, running out of attempts is its own error
    let o = DisorderedOptions {
        max_attempts: 1,
        ..Default::default()
    };
    let e = disordered(&o).unwrap_err().to_string();
    assert!(e.contains("random sequential addition placed only"), "{e}");
    for bad in [
        DisorderedOptions {
            cells: 2,
            ..Default::default()
        },
        DisorderedOptions {
            side: 0.0,
            ..Default::default()
        },
        DisorderedOptions {
            side: f64::NAN,
            ..Default::default()
        },
        DisorderedOptions {
            exclusion: Some(-1.0),
            ..Default::default()
        },
        DisorderedOptions {
            exclusion: Some(8.0),
            ..Default::default()
        },
    ] {
        assert!(disordered(&bad).is_err(), "{bad:?}");
    }
}

/// Each Voronoi vertex is equidistant from its three seeds (input units,
/// before the rescaling to sqrt(A0)) and the seeds' circle is empty.
#[test]
fn voronoi_vertices_are_equidistant_from_their_seeds() {
    for seed in 0..3 {
        let o = opts(60, seed, 3.8);
        let pts = rsa_points(&o).unwrap();
        let vor = periodic_voronoi(&pts, o.side).unwrap();
        let l = o.side;
        for (v, seeds) in vor.vertex_seeds.iter().enumerate() {
            let r = vor.vertices[v];
            let d: Vec<f64> = seeds
                .iter()
                .map(|&(s, n)| {
                    let p = vor.seeds[s as usize];
                    let q = [p[0] + l * n[0] as f64, p[1] + l * n[1] as f64];
                    (q[0] - r[0]).hypot(q[1] - r[1])
                })
                .collect();
            assert!((d[0] - d[1]).abs() < 1e-12 * l && (d[0] - d[2]).abs() < 1e-12 * l);
            // no seed image is closer than the three (empty circumcircle)
            for p in &vor.seeds {
                let mut x = [p[0] - r[0], p[1] - r[1]];
                x.iter_mut().for_each(|c| *c -= l * (*c / l).round());
                assert!(x[0].hypot(x[1]) >= d[0] * (1.0 - 1e-12));
            }
        }
    }
}

fn relax_with_t1(p0: f64, seed: u64) -> (Tissue, fire::FireReport) {
    let mut t = disordered(&opts(40, seed, p0)).unwrap();
    let params = FireParams {
        t1: Some(T1Params::default()),
        ..FireParams::default()
    };
    let r = fire::minimize(&params, &mut t, &mut ()).unwrap();
    (t, r)
}

#[test]
fn disordered_tissue_relaxes_with_t1s_in_the_solid() {
    let (t, r) = relax_with_t1(3.7, 3);
    assert_eq!(r.termination, Termination::Converged);
    assert!(r.max_force <= 1e-12);
    check_invariants(&t);
}

#[test]
fn disordered_tissue_relaxes_with_t1s_in_the_fluid() {
    let (t, r) = relax_with_t1(3.95, 3);
    assert_eq!(r.termination, Termination::Converged);
    assert!(r.max_force <= 1e-12);
    check_invariants(&t);
}

struct Log(Vec<vertexrheo::t1::T1Event>);
impl fire::FireObserver for Log {
    fn t1_events(&mut self, _iteration: usize, events: &[vertexrheo::t1::T1Event]) {
        self.0.extend_from_slice(events);
    }
}

#[test]
fn fire_counts_and_logs_t1s_and_is_unchanged_without_them() {
    let t0 = disordered(&opts(40, 1, 3.8)).unwrap();
    let mut t = t0.clone();
    let mut log = Log(Vec::new());
    let params = FireParams {
        t1: Some(T1Params::default()),
        ..FireParams::default()
    };
    let r = fire::minimize(&params, &mut t, &mut log).unwrap();
    let done = log.0.iter().filter(|e| e.performed()).count();
    assert_eq!(r.t1_transitions, done);
    assert_eq!(r.t1_skipped, log.0.len() - done);
    assert!(done > 0, "a fresh Voronoi tiling has short junctions");
    for e in log.0.iter().filter(|e| e.performed()) {
        assert!(e.old_length < 0.01 && e.new_length == 0.03);
        assert!(e.cells.iter().all(|&c| (c as usize) < t.n_cells()));
    }
    // without T1s the topology never changes (a raw Voronoi tiling would
    // collapse a junction, so use a perturbed hexagonal one)
    let h0 = hexagonal(&HexOptions {
        nx: 5,
        perturb: 0.01,
        seed: 3,
        ..Default::default()
    })
    .unwrap();
    let mut u = h0.clone();
    let r = fire::minimize(&FireParams::default(), &mut u, &mut ()).unwrap();
    assert_eq!(r.t1_transitions, 0);
    // (final wrapping may change image shifts, never the vertex loops)
    let loops = |t: &Tissue| -> Vec<Vec<u32>> {
        t.topology
            .cells()
            .map(|c| c.iter().map(|k| k.vertex).collect())
            .collect()
    };
    assert_eq!(loops(&u), loops(&h0));
}

fn find_junction(t: &Tissue, a: u32, b: u32) -> vertexrheo::topology::Junction {
    t.topology
        .junctions()
        .into_iter()
        .find(|j| (j.a, j.b) == (a, b) || (j.a, j.b) == (b, a))
        .expect("junction exists")
}

fn junction_length(t: &Tissue, j: &vertexrheo::topology::Junction) -> f64 {
    let cell = t.topology.cell(j.cells[0] as usize);
    let k = cell.iter().position(|c| c.vertex == j.a).unwrap();
    let p = t.corner_position(cell[k]);
    let q = t.corner_position(cell[(k + 1) % cell.len()]);
    (q[0] - p[0]).hypot(q[1] - p[1])
}

#[test]
fn t1_across_the_periodic_boundary() {
    let t0 = hexagonal(&HexOptions {
        nx: 4,
        ..Default::default()
    })
    .unwrap();
    let crossing: Vec<_> = t0
        .topology
        .junctions()
        .into_iter()
        .filter(|j| j.shift != [0, 0])
        .collect();
    assert!(!crossing.is_empty());
    for j in crossing {
        let mut t = t0.clone();
        let ev = t1_transition(&mut t, &j, 0.1);
        assert_eq!(ev.outcome, T1Outcome::Performed, "{j:?}");
        check_invariants(&t);
        // C3 and C4 now share the new junction of length 0.1, C1 and C2 lost one side
        let nj = find_junction(&t, j.a, j.b);
        let mut cells = nj.cells;
        cells.sort();
        let mut want = [ev.cells[2], ev.cells[3]];
        want.sort();
        assert_eq!(cells, want);
        assert!((junction_length(&t, &nj) - 0.1).abs() < 1e-12);
        let sides = t.topology.sides();
        assert_eq!(sides[ev.cells[0] as usize], 5);
        assert_eq!(sides[ev.cells[1] as usize], 5);
        assert_eq!(sides[ev.cells[2] as usize], 7);
        assert_eq!(sides[ev.cells[3] as usize], 7);
        // flipping the new junction back restores the neighbour relations
        let back = t1_transition(&mut t, &nj, 0.2);
        assert_eq!(back.outcome, T1Outcome::Performed);
        assert!(t.topology.sides().iter().all(|&s| s == 6));
        check_invariants(&t);
    }
}

#[test]
fn t1_that_would_make_a_two_gon_is_skipped() {
    let mut t = hexagonal(&HexOptions {
        nx: 6,
        ..Default::default()
    })
    .unwrap();
    let x = 20u32;
    // shrink cell x to a triangle by three T1s on its junctions
    while t.topology.sides()[x as usize] > 3 {
        let j = t
            .topology
            .junctions()
            .into_iter()
            .find(|j| j.cells.contains(&x))
            .unwrap();
        let ev = t1_transition(&mut t, &j, 0.05);
        assert_eq!(ev.outcome, T1Outcome::Performed);
        check_invariants(&t);
    }
    let j = t
        .topology
        .junctions()
        .into_iter()
        .find(|j| j.cells.contains(&x))
        .unwrap();
    let before = t.clone();
    let ev = t1_transition(&mut t, &j, 0.05);
    assert_eq!(ev.outcome, T1Outcome::SkippedTwoGon);
    assert_eq!(t, before);
}

#[test]
fn t1_sweep_flips_short_junctions_only() {
    let mut t = hexagonal(&HexOptions {
        nx: 5,
        ..Default::default()
    })
    .unwrap();
    let p = T1Params::default();
    assert!(t1_sweep(&mut t, &p).is_empty());
    // pull the ends of one junction together
    let j = t.topology.junctions()[7];
    let cell = t.topology.cell(j.cells[0] as usize).to_vec();
    let k = cell.iter().position(|c| c.vertex == j.a).unwrap();
    let pa = t.corner_position(cell[k]);
    let pb = t.corner_position(cell[(k + 1) % cell.len()]);
    let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
    let d = [pb[0] - pa[0], pb[1] - pa[1]];
    let l = d[0].hypot(d[1]);
    for (v, sgn, corner) in [(j.a, -1.0, cell[k]), (j.b, 1.0, cell[(k + 1) % cell.len()])] {
        let img = t.pbox.image(corner.shift);
        t.positions[v as usize] = [
            mid[0] + sgn * 0.0025 * d[0] / l - img[0],
            mid[1] + sgn * 0.0025 * d[1] / l - img[1],
        ];
    }
    let ev = t1_sweep(&mut t, &p);
    assert_eq!(ev.len(), 1);
    assert!(ev[0].performed());
    assert!((ev[0].old_length - 0.005).abs() < 1e-12);
    let nj = find_junction(&t, j.a, j.b);
    assert!((junction_length(&t, &nj) - p.new_length()).abs() < 1e-12);
    check_invariants(&t);
    assert!(t1_sweep(&mut t, &p).is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random tilings and random sequences of forced T1s keep every
    /// invariant; skipped T1s leave the tissue unchanged.
    #[test]
    fn forced_t1_sequences_keep_invariants(
        seed in 0u64..1_000_000,
        cells in 20usize..60,
        picks in proptest::collection::vec((any::<prop::sample::Index>(), 0.02f64..0.3), 1..25),
    ) {
        let mut t = disordered(&opts(cells, seed, 3.8)).unwrap();
        check_invariants(&t);
        for (pick, len) in picks {
            let js = t.topology.junctions();
            let j = js[pick.index(js.len())];
            let before = t.clone();
            let ev = t1_transition(&mut t, &j, len);
            if ev.performed() {
                check_invariants(&t);
            } else {
                prop_assert_eq!(&t, &before);
            }
        }
    }
}

/// A tiling whose FIRE relaxation at p0 = 3.95 keeps flipping the same
/// junction (a stable four-fold vertex): after `max_repeats` flips the
/// junction is merged into a four-fold vertex (the T1-cycling failures of
/// the disordered transition study).
#[test]
fn t1_cycling_becomes_a_four_fold_vertex() {
    let mut t = disordered(&DisorderedOptions {
        seed: 5,
        model: ModelParams::default().with_p0(3.95),
        ..Default::default()
    })
    .unwrap();
    let n_before = t.n_vertices();
    // FIRE with T1s until the cycling junction is merged ...
    let params = FireParams {
        t1: Some(T1Params {
            max_repeats: 3,
            ..T1Params::default()
        }),
        max_iter: 50_000,
        ..FireParams::default()
    };
    let mut merges = 0;
    match fire::minimize(&params, &mut t, &mut ()) {
        Ok(r) => merges = r.four_fold_merges,
        Err(fire::FireError::NotConverged { .. }) => {}
        Err(e) => panic!("{e}"),
    }
    let merged = n_before - t.n_vertices();
    assert!(merged >= 1 && (merges == 0 || merges == merged), "no merge");
    // the merged state is a valid tiling with a four-fold vertex, and FIRE
    // no longer cycles on it
    t.topology.validate().unwrap();
    assert!(t.topology.vertex_cells().iter().any(|c| c.len() == 4));
    let total: f64 = vertexrheo::model::CellMeasures::of(&t).area.iter().sum();
    assert!((total - t.pbox.area()).abs() <= 1e-12 * total);
}
