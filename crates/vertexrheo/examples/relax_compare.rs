//! Relaxation methods compared on disordered tilings (issue 15, section 2):
//! one line per tissue with the time, FIRE iterations, Newton steps, T1s
//! and the final energy, so that methods can be compared on the same
//! tissues (same minima where the energies agree).
//!
//! `cargo run --release --example relax_compare -- METHOD [N] [L] [p0,p0,..] [seeds]`
//!
//! `METHOD` is `classic` (the default relaxation) or `fire2`; `seeds` is a
//! count (seeds 1..=count). Defaults: N = 200, L = 15, the p0 of the
//! transition ensemble near p_c, 5 seeds. `NEWTON_AFTER` and
//! `POLISH_BELOW` override `RelaxParams::newton_after` and `polish_below`.

use vertexrheo::model::ModelParams;
use vertexrheo::solvers::{relax, RelaxParams, TilingClass};
use vertexrheo::tiling::{disordered, DisorderedOptions};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let method = a.get(1).map_or("classic", |s| s.as_str());
    let n: usize = a.get(2).map_or(200, |s| s.parse().expect("N"));
    let l: f64 = a.get(3).map_or(15.0, |s| s.parse().expect("L"));
    let p0s: Vec<f64> = a
        .get(4)
        .map_or(vec![3.80, 3.86, 3.90, 3.92, 3.94, 3.96, 4.00], |s| {
            s.split(',').map(|x| x.parse().expect("p0")).collect()
        });
    let seeds: u64 = a.get(5).map_or(5, |s| s.parse().expect("seeds"));
    let mut params = RelaxParams::for_tiling(TilingClass::Disordered);
    if let Ok(v) = std::env::var("POLISH_BELOW") {
        params.polish_below = v.parse().expect("POLISH_BELOW");
    }
    if let Ok(v) = std::env::var("NEWTON_AFTER") {
        params.newton_after = v.parse().expect("NEWTON_AFTER");
    }
    match method {
        "classic" => {}
        "fire2" => params.fire = params.fire.fire2(),
        other => panic!("unknown method {other}"),
    }
    let (mut total, mut iters, mut steps) = (0.0, 0usize, 0usize);
    for &p0 in &p0s {
        for seed in 1..=seeds {
            let opts = DisorderedOptions {
                cells: n,
                side: l,
                seed,
                model: ModelParams::default().with_p0(p0),
                ..Default::default()
            };
            let mut t = disordered(&opts).expect("tiling");
            let t0 = std::time::Instant::now();
            let r = relax(&params, &mut t);
            let dt = t0.elapsed().as_secs_f64();
            total += dt;
            match r {
                Ok(r) => {
                    let e = r
                        .newton
                        .map(|n| n.energy)
                        .or(r.fire.as_ref().map(|f| f.energy))
                        .unwrap_or(f64::NAN);
                    let t1 = r.fire_t1_transitions;
                    iters += r.fire_iterations;
                    steps += r.newton_steps;
                    println!(
                        "{method} p0 {p0:.2} seed {seed:>2}: {dt:7.2} s  fire {:>7}  newton {:>4}  rounds {:>2}  t1 {t1:>4}+{:<3}  E {e:.15e}",
                        r.fire_iterations, r.newton_steps, r.rounds, r.polish_t1_transitions
                    );
                }
                Err(e) => println!("{method} p0 {p0:.2} seed {seed:>2}: {dt:7.2} s  FAILED {e}"),
            }
        }
    }
    println!("{method} total {total:.1} s, FIRE iterations {iters}, Newton steps {steps}");
}
