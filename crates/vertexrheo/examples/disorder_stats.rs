//! Neighbour-number histogram of RSA + periodic Voronoi tilings and FIRE
//! relaxation with T1s (statistics for issue 4).
//!
//! `cargo run --release --example disorder_stats -- [N] [L] [p0] [seeds]`

use std::time::Instant;
use vertexrheo::model::ModelParams;
use vertexrheo::solvers::{fire, FireParams};
use vertexrheo::t1::{T1Event, T1Outcome, T1Params};

/// Counts T1 outcomes; skipped candidates are counted once per junction.
#[derive(Default)]
struct Count {
    performed: usize,
    skipped: std::collections::BTreeMap<String, std::collections::BTreeSet<[u32; 2]>>,
}

impl fire::FireObserver for Count {
    fn t1_events(&mut self, _iteration: usize, events: &[T1Event]) {
        for e in events {
            if e.outcome == T1Outcome::Performed {
                self.performed += 1;
            } else {
                self.skipped
                    .entry(format!("{:?}", e.outcome))
                    .or_default()
                    .insert(e.vertices);
            }
        }
    }
}
use vertexrheo::tiling::{disordered, DisorderedOptions};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map_or(200, |s| s.parse().unwrap());
    let l: f64 = a.get(2).map_or(15.0, |s| s.parse().unwrap());
    let p0: f64 = a.get(3).map_or(3.8, |s| s.parse().unwrap());
    let seeds: u64 = a.get(4).map_or(10, |s| s.parse().unwrap());
    let mut total = [0usize; 16];
    for seed in 0..seeds {
        let opts = DisorderedOptions {
            cells: n,
            side: l,
            seed,
            model: ModelParams::default().with_p0(p0),
            ..Default::default()
        };
        let t0 = Instant::now();
        let mut t = disordered(&opts).expect("tiling");
        let build = t0.elapsed().as_secs_f64();
        let mut hist = [0usize; 16];
        for s in t.topology.sides() {
            hist[s.min(15)] += 1;
        }
        for (k, h) in hist.iter().enumerate() {
            total[k] += h;
        }
        let params = FireParams {
            t1: Some(T1Params::default()),
            ..FireParams::default()
        };
        let t1 = Instant::now();
        let mut count = Count::default();
        let r = fire::minimize(&params, &mut t, &mut count);
        let skipped: Vec<String> = count
            .skipped
            .iter()
            .map(|(k, v)| format!("{k}: {} junctions", v.len()))
            .collect();
        let relax = t1.elapsed().as_secs_f64();
        let hs: Vec<String> = (3..=10).map(|k| format!("{k}:{}", hist[k])).collect();
        match r {
            Ok(r) => println!(
                "seed {seed}: sides [{}] build {:.3}s | FIRE {} it, {} T1 ({} skipped candidates: {}), E = {:.6e}, fmax = {:.1e}, {:.3}s",
                hs.join(" "), build, r.iterations, r.t1_transitions, r.t1_skipped, skipped.join(", "), r.energy, r.max_force, relax
            ),
            Err(e) => println!("seed {seed}: sides [{}] FIRE failed: {e} ({relax:.2}s)", hs.join(" ")),
        }
    }
    let tot: usize = total.iter().sum();
    let hs: Vec<String> = (3..=10)
        .map(|k| format!("{k}:{} ({:.3})", total[k], total[k] as f64 / tot as f64))
        .collect();
    println!("total sides histogram: {}", hs.join(" "));
}
