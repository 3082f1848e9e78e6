//! The two-stage T1 rule of the paper's code (issue 14): short junctions
//! collapse into four-fold vertices, which split when the force test says
//! they are unstable.

mod common;

use std::collections::BTreeSet;
use vertexrheo::fourfold::{
    four_fold_vertices, separation_tendency, separation_tendency_global, split_vertex,
};
use vertexrheo::model::{energy, ModelParams};
use vertexrheo::solvers::{relax, RelaxParams, TilingClass};
use vertexrheo::t1::{merge_junction, T1Params, T1Rule};
use vertexrheo::tiling::{disordered, DisorderedOptions};
use vertexrheo::tissue::Tissue;

/// Cell-neighbour pairs (cells sharing a junction).
fn contacts(t: &Tissue) -> BTreeSet<(u32, u32)> {
    t.topology
        .junctions()
        .iter()
        .map(|j| (j.cells[0].min(j.cells[1]), j.cells[0].max(j.cells[1])))
        .collect()
}

/// A honeycomb (24 cells, p0 = 3.6, relaxed: force-free as built) with one
/// junction merged into a four-fold vertex; the junction's cells.
fn merged_honeycomb() -> (Tissue, Tissue, u32, [u32; 2]) {
    let t = common::hex(4, 3.6, 0.0, 0);
    let j = t.topology.junctions()[5];
    let mut m = t.clone();
    merge_junction(&mut m, j.a, j.b).unwrap();
    let v = four_fold_vertices(&m);
    assert_eq!(v.len(), 1, "{v:?}");
    (t, m, v[0], j.cells)
}

#[test]
fn splitting_a_merged_junction_one_way_restores_it_and_the_other_way_is_a_t1() {
    let (t, m, v, [c1, c2]) = merged_honeycomb();
    let before = contacts(&t);
    let mut seen = Vec::new();
    for pairing in 0..2 {
        let mut s = m.clone();
        split_vertex(&mut s, v, pairing, 0.05).unwrap();
        s.topology.validate().unwrap();
        assert_eq!(s.n_vertices(), t.n_vertices());
        assert_eq!(s.topology.euler_characteristic(), 0);
        assert!(four_fold_vertices(&s).is_empty());
        seen.push(contacts(&s) == before);
        if contacts(&s) != before {
            // a T1: c1, c2 lost contact, two other cells gained it
            let after = contacts(&s);
            assert!(!after.contains(&(c1.min(c2), c1.max(c2))));
            assert_eq!(before.difference(&after).count(), 1);
            assert_eq!(after.difference(&before).count(), 1);
        }
    }
    seen.sort();
    assert_eq!(seen, [false, true], "one split restores, the other flips");
}

#[test]
fn force_test_of_a_solid_honeycomb_restores_the_junction_and_refuses_the_t1() {
    // below p_c the honeycomb is a stable solid: the collapsed junction is
    // pulled apart again (tau > 0) in the original orientation, while the
    // T1 orientation is pushed together (tau < 0)
    let (t, m, v, _) = merged_honeycomb();
    let before = contacts(&t);
    for pairing in 0..2 {
        let tau = separation_tendency(&m, v, pairing, 0.05).unwrap();
        let global = separation_tendency_global(&m, v, pairing, 0.05).unwrap();
        assert!((tau - global).abs() < 1e-12, "{tau} vs {global}");
        let mut s = m.clone();
        split_vertex(&mut s, v, pairing, 0.05).unwrap();
        if contacts(&s) == before {
            assert!(tau > 0.0, "restoring split: tau = {tau}");
        } else {
            assert!(tau < 0.0, "T1 split: tau = {tau}");
        }
    }
    // a relaxation with the two-stage rule splits it back to the honeycomb
    let mut r = m.clone();
    let mut p = RelaxParams::for_tiling(TilingClass::Disordered);
    p.fire.t1 = Some(T1Params {
        rule: T1Rule::TwoStage,
        ..T1Params::default()
    });
    relax(&p, &mut r).unwrap();
    assert!(four_fold_vertices(&r).is_empty());
    assert_eq!(contacts(&r), before);
    assert!(common::rel_err(energy(&r), energy(&t), 1e-12) < 1e-9);
}

#[test]
fn two_stage_relaxation_at_the_paper_codes_lengths_reaches_a_valid_minimum() {
    // RheoVM's run scripts: min_edge_len 0.2, new_edge_len 0.22 with
    // A0 = sqrt(3)/2, i.e. 0.2149 and 0.2364 sqrt(A0)
    let l = (3f64.sqrt() / 2.0).sqrt();
    let mut t = disordered(&DisorderedOptions {
        cells: 60,
        side: 60f64.sqrt(),
        seed: 4,
        model: ModelParams::default().with_p0(3.85),
        ..Default::default()
    })
    .unwrap();
    let mut p = RelaxParams::for_tiling(TilingClass::Disordered);
    p.fire.t1 = Some(T1Params {
        threshold: 0.2 / l,
        new_length_factor: 0.22 / 0.2,
        rule: T1Rule::TwoStage,
        ..T1Params::default()
    });
    let report = relax(&p, &mut t).unwrap();
    t.topology.validate().unwrap();
    assert_eq!(t.topology.euler_characteristic(), 0);
    // the minimum's junctions are all at least the threshold long, except
    // the ones collapsed into stable four-fold vertices
    assert!(vertexrheo::t1::shortest_junction(&t) >= 0.2 / l - 1e-12);
    assert!(
        report.fire.is_some() || report.newton.is_some(),
        "converged: {report:?}"
    );
    // the rule acted: junctions collapsed (and split) on the way
    let changes = report.fire.as_ref().map_or(0, |f| f.t1_transitions);
    eprintln!(
        "topology changes {changes}, four-fold vertices left {}, rounds {}",
        four_fold_vertices(&t).len(),
        report.rounds
    );
    assert!(changes > 0, "{report:?}");
    // the force test's local evaluation (four cells) equals the tendency
    // from the forces of the whole split tissue, at every four-fold vertex
    let length = 0.22 / l;
    let mut tested = 0;
    for v in four_fold_vertices(&t) {
        for k in 0..2 {
            let local = separation_tendency(&t, v, k, length).unwrap();
            if let Some(global) = separation_tendency_global(&t, v, k, length) {
                assert!(
                    (local - global).abs() <= 1e-10 * global.abs().max(1e-3),
                    "vertex {v} pairing {k}: {local} vs {global}"
                );
                tested += 1;
                // a relaxed minimum keeps only stable four-fold vertices
                assert!(local <= 0.0, "vertex {v} pairing {k}: tau = {local}");
            }
        }
    }
    assert!(tested > 0);
}
