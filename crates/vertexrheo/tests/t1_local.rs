//! Local topology updates at T1 transitions (issue 15, section 3): a T1
//! updates the cells of its vertices, the corner array and the junction
//! look-ups locally and validates locally, and the relaxation with T1s gives
//! the same tissue as the previous implementation, which rebuilt and
//! validated the whole topology (with hash maps) at every T1.

use proptest::prelude::*;
use std::collections::HashMap;
use vertexrheo::model::{energy, ModelParams};
use vertexrheo::solvers::{relax, RelaxParams, RelaxReport, TilingClass};
use vertexrheo::t1::{t1_transition, t1_transition_indexed};
use vertexrheo::tiling::{disordered, DisorderedOptions};
use vertexrheo::tissue::Tissue;
use vertexrheo::topology::{Corner, Junction, Topology, VertexCells};

/// blake3 of the vertex positions (bits) and the cells' corner loops.
fn state_hash(t: &Tissue) -> String {
    let mut h = blake3::Hasher::new();
    for r in &t.positions {
        h.update(&r[0].to_bits().to_le_bytes());
        h.update(&r[1].to_bits().to_le_bytes());
    }
    for cell in t.topology.cells() {
        h.update(&(cell.len() as u32).to_le_bytes());
        for c in cell {
            h.update(&c.vertex.to_le_bytes());
            h.update(&c.shift[0].to_le_bytes());
            h.update(&c.shift[1].to_le_bytes());
        }
    }
    h.finalize().to_hex().to_string()
}

fn relaxed(cells: usize, seed: u64, p0: f64) -> (Tissue, RelaxReport) {
    let opts = DisorderedOptions {
        cells,
        side: 15.0,
        seed,
        model: ModelParams::default().with_p0(p0),
        ..Default::default()
    };
    let mut t = disordered(&opts).unwrap();
    // FIRE alone, as when the references were computed: the pins are of the
    // topology updates, not of when the relaxation hands over to Newton
    let params = RelaxParams {
        newton_after: usize::MAX,
        ..RelaxParams::for_tiling(TilingClass::Disordered)
    };
    let report = relax(&params, &mut t).unwrap();
    (t, report)
}

/// Relaxed disordered tissues (L = 15, p0 = 3.85, FIRE with T1s) are the
/// same, bit for bit, as with the previous implementation of the topology
/// updates: energies, T1 counts, iterations and the blake3 of the final
/// positions and loops below were computed by the previous implementation
/// (commit 9940d94), with this test's code.
#[test]
fn relaxation_with_t1s_is_unchanged_by_the_local_updates() {
    // (cells, seed, energy bits, T1s, skipped, FIRE iterations, state hash)
    let reference = [
        (
            300,
            1,
            0x3fb15d08db08ac82u64,
            46,
            0,
            8235,
            "046fd44ded884906307544ac79fdcdb263e09438955b8e02f2a3326670c5e993",
        ),
        (
            300,
            2,
            0x3fbcffb884a8da2d,
            50,
            0,
            8216,
            "6a3f4b3faeb6e1fda404f868aac450a549a97c17195f7d0806150c967e5948df",
        ),
        (
            400,
            3,
            0x3fb064811f08e8b2,
            51,
            0,
            13200,
            "0fb7ea903e2224c955631c442ea41000ac70b5454ee2b8fd01c23e30f3c92094",
        ),
        (
            600,
            4,
            0x3fb03355fe0c1407,
            104,
            1,
            17858,
            "5dc2af707fcd9cd33ad9f427ce4da27b9952c376e5f077e41efb6122db42fc07",
        ),
    ];
    for (cells, seed, bits, t1s, skipped, iterations, hash) in reference {
        let (t, r) = relaxed(cells, seed, 3.85);
        let fire = r.fire.as_ref().expect("FIRE converges");
        let e = energy(&t);
        assert_eq!(
            e.to_bits(),
            bits,
            "{cells} cells, seed {seed}: energy {e:e}, previously {:e}",
            f64::from_bits(bits)
        );
        assert_eq!(fire.t1_transitions, t1s, "{cells} cells, seed {seed}");
        assert_eq!(fire.t1_skipped, skipped, "{cells} cells, seed {seed}");
        assert_eq!(r.fire_iterations, iterations, "{cells} cells, seed {seed}");
        assert_eq!(state_hash(&t), hash, "{cells} cells, seed {seed}");
    }
}

/// The junctions as the implementation with hash maps of directed edges
/// listed them (the reference for the index arrays).
fn reference_junctions(t: &Topology) -> Vec<Junction> {
    let rel = |a: [i32; 2], b: [i32; 2]| [b[0] - a[0], b[1] - a[1]];
    let mut directed: HashMap<(u32, u32, [i32; 2]), u32> = HashMap::new();
    for (ci, cell) in t.cells().enumerate() {
        for (k, a) in cell.iter().enumerate() {
            let b = cell[(k + 1) % cell.len()];
            directed.insert((a.vertex, b.vertex, rel(a.shift, b.shift)), ci as u32);
        }
    }
    let mut out = Vec::new();
    for (ci, cell) in t.cells().enumerate() {
        for (k, a) in cell.iter().enumerate() {
            let b = cell[(k + 1) % cell.len()];
            let s = rel(a.shift, b.shift);
            let other = directed[&(b.vertex, a.vertex, [-s[0], -s[1]])];
            let first = (ci as u32) < other
                || ((ci as u32) == other && (a.vertex, s) < (b.vertex, [-s[0], -s[1]]));
            if first {
                out.push(Junction {
                    a: a.vertex,
                    b: b.vertex,
                    shift: s,
                    cells: [ci as u32, other],
                });
            }
        }
    }
    out
}

/// Whether the loops are a valid topology, as the implementation with hash
/// maps decided it.
fn reference_valid(n_vertices: usize, loops: &[Vec<Corner>]) -> bool {
    let rel = |a: [i32; 2], b: [i32; 2]| [b[0] - a[0], b[1] - a[1]];
    let mut used = vec![false; n_vertices];
    let mut directed: HashMap<(u32, u32, [i32; 2]), usize> = HashMap::new();
    for (ci, cell) in loops.iter().enumerate() {
        if cell.len() < 3 || (0..cell.len()).any(|k| cell[k + 1..].contains(&cell[k])) {
            return false;
        }
        for (k, a) in cell.iter().enumerate() {
            if a.vertex as usize >= n_vertices {
                return false;
            }
            used[a.vertex as usize] = true;
            let b = cell[(k + 1) % cell.len()];
            if directed
                .insert((a.vertex, b.vertex, rel(a.shift, b.shift)), ci)
                .is_some()
            {
                return false;
            }
        }
    }
    directed
        .keys()
        .all(|&(a, b, s)| directed.contains_key(&(b, a, [-s[0], -s[1]])))
        && used.iter().all(|u| *u)
}

/// An unrelaxed disordered tiling (p0 = 3.85).
fn tiling(cells: usize, seed: u64) -> Tissue {
    disordered(&DisorderedOptions {
        cells,
        side: 15.0,
        seed,
        model: ModelParams::default().with_p0(3.85),
        ..Default::default()
    })
    .unwrap()
}

/// An edit of a cell's loop for the validation test: `kind` 0 drops a
/// corner, 1 repeats one, 2 swaps two neighbours, 3 renames a corner's
/// vertex, 4 shifts a corner's image, 5 rotates the loop (a valid edit), 6
/// reverses it.
fn edited(l: &[Corner], kind: u8, k: usize, v: u32) -> Vec<Corner> {
    let mut l = l.to_vec();
    let m = l.len();
    let k = k % m;
    match kind {
        0 => {
            l.remove(k);
        }
        1 => {
            let c = l[k];
            l.insert(k, c);
        }
        2 => l.swap(k, (k + 1) % m),
        3 => l[k].vertex = v,
        4 => l[k].shift[0] += 1,
        5 => l.rotate_left(k),
        _ => l.reverse(),
    }
    l
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// After random sequences of T1s (on any junction, with a new junction
    /// long enough that many of them are carried out), the locally updated
    /// cells of the vertices, corner array, junctions and junction look-ups
    /// equal a full rebuild, and the topology is a valid torus.
    #[test]
    fn local_t1_updates_equal_a_full_rebuild(
        cells in 8usize..48,
        seed in 0u64..10_000,
        picks in prop::collection::vec(any::<u32>(), 1..30),
        length in 0.005f64..0.2,
    ) {
        let mut t = tiling(cells, seed);
        let mut index = VertexCells::new(&t.topology);
        for p in picks {
            let js = t.topology.junctions();
            let j = js[p as usize % js.len()];
            let before = t.clone();
            let ev = t1_transition_indexed(&mut t, &j, length, &mut index);
            // the same as the transition with the cells built afresh
            let mut fresh = before.clone();
            prop_assert_eq!(t1_transition(&mut fresh, &j, length), ev);
            prop_assert_eq!(&fresh, &t);
            if !ev.performed() {
                prop_assert_eq!(&before, &t);
            }
            prop_assert_eq!(&index, &VertexCells::new(&t.topology));
            prop_assert_eq!(index.to_lists(), t.topology.vertex_cells());
            let loops: Vec<Vec<Corner>> = t.topology.cells().map(|c| c.to_vec()).collect();
            prop_assert!(reference_valid(t.n_vertices(), &loops));
            prop_assert_eq!(&Topology::from_cells(t.n_vertices(), &loops).unwrap(), &t.topology);
            let js = t.topology.junctions();
            prop_assert_eq!(&js, &reference_junctions(&t.topology));
            for j in &js {
                let expected: Vec<Junction> = js
                    .iter()
                    .filter(|k| (k.a, k.b) == (j.a, j.b) || (k.a, k.b) == (j.b, j.a))
                    .copied()
                    .collect();
                prop_assert_eq!(t.topology.junctions_between(&index, j.a, j.b), expected.clone());
                prop_assert_eq!(t.topology.junctions_between(&index, j.b, j.a), expected);
            }
            prop_assert_eq!(t.topology.euler_characteristic(), 0);
        }
    }

    /// The local validation of a replacement accepts exactly what the full
    /// validation accepts (and the implementation with hash maps), with the
    /// same error and the same resulting topology.
    #[test]
    fn local_validation_agrees_with_the_full_one(
        cells in 8usize..40,
        seed in 0u64..10_000,
        edits in prop::collection::vec((any::<u32>(), 0u8..7, any::<u32>(), any::<u32>()), 1..4),
    ) {
        let t = tiling(cells, seed).topology;
        let repl: Vec<(usize, Vec<Corner>)> = edits
            .iter()
            .map(|&(c, kind, k, v)| {
                let c = c as usize % t.n_cells();
                let v = v % t.n_vertices() as u32;
                (c, edited(t.cell(c), kind, k as usize, v))
            })
            .collect();
        let mut full = t.clone();
        let rf = full.replace_cells(&repl, t.n_vertices());
        let mut local = t.clone();
        let mut index = VertexCells::new(&local);
        let rl = local.replace_cells_indexed(&repl, &mut index);
        prop_assert_eq!(&rf, &rl);
        prop_assert_eq!(&full, &local);
        prop_assert_eq!(&index, &VertexCells::new(&local));
        let mut loops: Vec<Vec<Corner>> = t.cells().map(|c| c.to_vec()).collect();
        for (c, l) in &repl {
            loops[*c] = l.clone();
        }
        prop_assert_eq!(rf.is_ok(), reference_valid(t.n_vertices(), &loops));
        if rf.is_err() {
            prop_assert_eq!(&local, &t);
        }
    }
}

/// The property test above carries out T1s: on a 40-cell tiling, most of a
/// run of T1s on successive junctions are performed, and the cells of the
/// vertices stay those of a rebuild.
#[test]
fn successive_t1s_are_performed_locally() {
    let mut t = tiling(40, 1);
    let mut index = VertexCells::new(&t.topology);
    let mut performed = 0;
    for i in 0..30 {
        let js = t.topology.junctions();
        let j = js[(7 * i) % js.len()];
        performed += t1_transition_indexed(&mut t, &j, 0.05, &mut index).performed() as usize;
        assert_eq!(index, VertexCells::new(&t.topology));
    }
    assert!(performed >= 15, "{performed} of 30 T1s performed");
    t.topology.validate().unwrap();
}
