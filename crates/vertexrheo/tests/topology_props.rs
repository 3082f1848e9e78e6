//! Property tests of the topology of hexagonal tilings.

mod common;
use common::*;
use proptest::prelude::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{energy, CellMeasures};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn hexagonal_tilings_are_valid_tori(nx in 2usize..9, sigma in 0.0f64..0.05, seed in 0u64..1000) {
        let t = hex(nx, 3.7, sigma, seed);
        t.topology.validate().unwrap();
        prop_assert_eq!(t.topology.euler_characteristic(), 0);
        prop_assert!(t.topology.vertex_cells().iter().all(|c| c.len() == 3));
        let m = CellMeasures::of(&t);
        let total: f64 = m.area.iter().sum();
        prop_assert!((total - t.pbox.area()).abs() <= 1e-12 * total);
        prop_assert!(m.area.iter().all(|a| *a > 0.0));
    }

    #[test]
    fn wrapping_and_shearing_keep_geometry(nx in 2usize..7, seed in 0u64..1000, e in -0.3f64..0.3) {
        let mut t = strained(&hex(nx, 3.7, 0.02, seed), StrainMode::Shear, e);
        let before = CellMeasures::of(&t);
        let e0 = energy(&t);
        // move vertices far outside the box, then wrap back
        for (i, r) in t.positions.iter_mut().enumerate() {
            let o = t.pbox.image([(i % 3) as i32 - 1, (i % 5) as i32 - 2]);
            r[0] += o[0];
            r[1] += o[1];
            t.topology.shift_vertex(i as u32, [1 - (i % 3) as i32, 2 - (i % 5) as i32]);
        }
        t.wrap_vertices();
        let after = CellMeasures::of(&t);
        for c in 0..t.n_cells() {
            prop_assert!((before.area[c] - after.area[c]).abs() < 1e-12);
            prop_assert!((before.perimeter[c] - after.perimeter[c]).abs() < 1e-12);
        }
        prop_assert!((energy(&t) - e0).abs() < 1e-11);
        for r in &t.positions {
            let s = t.pbox.fractional(*r);
            prop_assert!(s[0] >= -1e-12 && s[0] < 1.0 + 1e-12 && s[1] >= -1e-12 && s[1] < 1.0 + 1e-12);
        }
    }
}

#[test]
fn paper_system_sizes() {
    for (nx, cells) in [(15, 240), (37, 1406), (51, 2652)] {
        let t = hex(nx, 3.6, 0.0, 0);
        assert_eq!(t.n_cells(), cells);
        assert_eq!(t.n_vertices(), 2 * cells);
        let (a1, a2) = t.pbox.vectors();
        let ratio = a2[1] / a1[0];
        assert!((0.85..1.0).contains(&ratio), "box aspect {ratio}");
    }
}
