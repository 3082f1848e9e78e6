//! Diagnostics of a (possibly stalling) relaxation of a disordered tiling
//! (issue 4): FIRE force history, T1 events, shortest junctions, vertex
//! degrees and the Hessian spectrum at the stalled state.
//!
//! `cargo run --release --example relax_diag -- [p0] [seed] [N] [L] [max_iter]`
//!
//! Runs FIRE with T1s (`max_iter`, default 300 000) and, if it stalls, the
//! Newton polish alone (`MIN_SHIFT`, `NEWTON_ITER` override its parameters);
//! `PROBE=1` adds a finite-difference check of the Hessian and the energy
//! along Newton steps with three zero-mode cutoffs. With `RELAX=1` it runs
//! `solvers::relax` as `study::compute::build_tissue` does and prints one
//! line (time, energy, max force, shortest junction, report).

use std::ops::ControlFlow;
use vertexrheo::model::{energy_and_forces, force_unit, hessian, ModelParams, Workspace};
use vertexrheo::solvers::{fire, polish, FireParams, NewtonParams};
use vertexrheo::t1::{T1Event, T1Params};
use vertexrheo::tiling::{disordered, DisorderedOptions};
use vertexrheo::tissue::Tissue;

struct Log {
    snap: Option<Tissue>,
    every: usize,
    t1: Vec<(usize, T1Event)>,
}

impl fire::FireObserver for Log {
    fn observe(&mut self, t: &Tissue, s: &fire::FireStatus) -> ControlFlow<()> {
        if s.iteration == 300_000 {
            self.snap = Some(t.clone());
        }
        if s.iteration.is_multiple_of(self.every) {
            println!(
                "it {:>7}  E {:.15e}  fmax {:.3e}  dt {:.3e}",
                s.iteration, s.energy, s.max_force, s.dt
            );
        }
        ControlFlow::Continue(())
    }
    fn t1_events(&mut self, it: usize, events: &[T1Event]) {
        for e in events {
            self.t1.push((it, *e));
        }
    }
}

fn junction_lengths(t: &Tissue) -> Vec<(f64, u32, u32, [u32; 2])> {
    let mut out = Vec::new();
    for j in t.topology.junctions() {
        let cell = t.topology.cell(j.cells[0] as usize);
        let k = cell.iter().position(|c| c.vertex == j.a).unwrap();
        let p = t.corner_position(cell[k]);
        let q = t.corner_position(cell[(k + 1) % cell.len()]);
        out.push((((q[0] - p[0]).hypot(q[1] - p[1])), j.a, j.b, j.cells));
    }
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    out
}

fn report(t: &Tissue) {
    let n = t.n_vertices();
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; n];
    let e = energy_and_forces(t, &mut ws, &mut f);
    let unit = force_unit(t);
    let fm: Vec<f64> = f.iter().map(|v| v[0].hypot(v[1]) / unit).collect();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| fm[b].partial_cmp(&fm[a]).unwrap());
    println!("E = {e:.15e}; vertices {n}, cells {}", t.n_cells());
    let vc = t.topology.vertex_cells();
    let mut deg = std::collections::BTreeMap::new();
    for c in &vc {
        *deg.entry(c.len()).or_insert(0usize) += 1;
    }
    println!("vertex degrees: {deg:?}");
    let mut sides = std::collections::BTreeMap::new();
    for s in t.topology.sides() {
        *sides.entry(s).or_insert(0usize) += 1;
    }
    println!("cell sides: {sides:?}");
    let jl = junction_lengths(t);
    println!("shortest junctions:");
    for (l, a, b, cells) in jl.iter().take(8) {
        println!(
            "  {a:>4}-{b:<4} len {l:.4e}  cells {cells:?}  |F_a| {:.2e} |F_b| {:.2e}",
            fm[*a as usize], fm[*b as usize]
        );
    }
    println!("largest forces:");
    for &v in idx.iter().take(8) {
        let js: Vec<String> = jl
            .iter()
            .filter(|x| x.1 as usize == v || x.2 as usize == v)
            .map(|x| format!("{:.3e}", x.0))
            .collect();
        println!(
            "  v {v:>4} |F| {:.3e} cells {:?} junctions {js:?}",
            fm[v], vc[v]
        );
    }
    // Hessian spectrum
    let h = hessian(t).to_dense();
    let evd = h.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let (s, u) = (evd.S(), evd.U());
    let m = 2 * n;
    let lmax = (0..m).map(|k| s[k].abs()).fold(0.0, f64::max);
    let mut ev: Vec<(f64, usize)> = (0..m).map(|k| (s[k], k)).collect();
    ev.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    println!("lambda_max {lmax:.3e}; lowest eigenvalues and force projections:");
    let fnorm = f
        .iter()
        .map(|v| v[0] * v[0] + v[1] * v[1])
        .sum::<f64>()
        .sqrt();
    for &(lam, k) in ev.iter().take(12) {
        let c: f64 = (0..m).map(|i| u[(i, k)] * f[i / 2][i % 2]).sum();
        println!("  {lam:+.4e}  F.v/|F| = {:+.3e}", c / fnorm);
    }
    for tol in [1e-12, 1e-10, 1e-8, 1e-7, 1e-6, 1e-4] {
        let below = ev.iter().filter(|x| x.0.abs() <= tol * lmax).count();
        let neg = ev.iter().filter(|x| x.0 < -tol * lmax).count();
        println!("  |lambda| <= {tol:.0e} lmax: {below}   lambda < -{tol:.0e} lmax: {neg}");
    }
}

fn forces(t: &Tissue) -> (f64, Vec<f64>) {
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    let e = energy_and_forces(t, &mut ws, &mut f);
    (e, f.iter().flat_map(|v| [v[0], v[1]]).collect())
}

fn maxf(f: &[f64], unit: f64) -> f64 {
    (0..f.len() / 2)
        .map(|v| f[2 * v].hypot(f[2 * v + 1]))
        .fold(0.0, f64::max)
        / unit
}

/// Newton direction on the full positive spectrum; energy/force along it,
/// and a finite-difference check of the Hessian.
fn probe(t: &mut Tissue) {
    let unit = force_unit(t);
    let m = 2 * t.n_vertices();
    let h = hessian(t);
    let (e0, f0) = forces(t);
    let start = t.positions.clone();
    // FD check along a random-ish direction
    let dir: Vec<f64> = (0..m)
        .map(|i| ((i * 7919 % 13) as f64 - 6.0) / 6.0)
        .collect();
    for eps in [1e-4, 1e-5, 1e-6] {
        for (v, r) in t.positions.iter_mut().enumerate() {
            r[0] = start[v][0] + eps * dir[2 * v];
            r[1] = start[v][1] + eps * dir[2 * v + 1];
        }
        let (_, f1) = forces(t);
        let hd = h.mul_vec(&dir);
        let err: f64 = (0..m)
            .map(|i| ((f0[i] - f1[i]) / eps - hd[i]).abs())
            .fold(0.0, f64::max);
        let sc: f64 = hd.iter().map(|x| x.abs()).fold(0.0, f64::max);
        println!("FD Hessian check eps {eps:.0e}: max err {err:.3e} (|Hd| {sc:.3e})");
    }
    t.positions = start.clone();
    let evd = h.to_dense().self_adjoint_eigen(faer::Side::Lower).unwrap();
    let (s, u) = (evd.S(), evd.U());
    let lmax = (0..m).map(|k| s[k].abs()).fold(0.0, f64::max);
    for tol in [1e-7, 1e-9, 1e-12] {
        let mut d = vec![0.0; m];
        let mut pred = 0.0;
        for k in 0..m {
            if s[k] <= tol * lmax {
                continue;
            }
            let c: f64 = (0..m).map(|i| u[(i, k)] * f0[i]).sum::<f64>() / s[k];
            pred += 0.5 * c * c * s[k];
            for (i, di) in d.iter_mut().enumerate() {
                *di += c * u[(i, k)];
            }
        }
        let dmax = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
        println!(
            "tol {tol:.0e}: |d|max {dmax:.3e}, predicted dE {:.3e}",
            -pred
        );
        for step in [1.0, 0.5, 0.25, 0.1, 0.01] {
            for (v, r) in t.positions.iter_mut().enumerate() {
                r[0] = start[v][0] + step * d[2 * v];
                r[1] = start[v][1] + step * d[2 * v + 1];
            }
            let (e1, f1) = forces(t);
            println!(
                "   step {step}: dE {:.3e}  fmax {:.3e} (from {:.3e})",
                e1 - e0,
                maxf(&f1, unit),
                maxf(&f0, unit)
            );
        }
        t.positions = start.clone();
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let p0: f64 = a.get(1).map_or(3.9, |s| s.parse().unwrap());
    let seed: u64 = a.get(2).map_or(10, |s| s.parse().unwrap());
    let n: usize = a.get(3).map_or(200, |s| s.parse().unwrap());
    let l: f64 = a.get(4).map_or(15.0, |s| s.parse().unwrap());
    let max_iter: usize = a.get(5).map_or(300_000, |s| s.parse().unwrap());
    let opts = DisorderedOptions {
        cells: n,
        side: l,
        seed,
        model: ModelParams::default().with_p0(p0),
        ..Default::default()
    };
    let mut t = disordered(&opts).expect("tiling");
    if std::env::var("RELAX").is_ok() {
        let mut rp = vertexrheo::solvers::RelaxParams::default();
        rp.fire.t1 = Some(T1Params::default());
        let t0 = std::time::Instant::now();
        let r = vertexrheo::solvers::relax(&rp, &mut t);
        let unit = force_unit(&t);
        let mut ws = Workspace::new();
        let mut f = vec![[0.0; 2]; t.n_vertices()];
        let e = energy_and_forces(&t, &mut ws, &mut f);
        let fm = f.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max) / unit;
        println!(
            "p0 {p0} seed {seed}: {:.1} s  E {e:.15e} fmax {fm:.3e} shortest {:.3e}  {r:?}",
            t0.elapsed().as_secs_f64(),
            vertexrheo::t1::shortest_junction(&t)
        );
        return;
    }
    let params = FireParams {
        t1: Some(T1Params::default()),
        max_iter,
        ..FireParams::default()
    };
    let mut log = Log {
        snap: None,
        every: (max_iter / 30).max(1),
        t1: Vec::new(),
    };
    let r = fire::minimize(&params, &mut t, &mut log);
    println!("FIRE: {r:?}");
    println!("T1 events ({}):", log.t1.len());
    for (it, e) in log.t1.iter().rev().take(25).rev() {
        println!(
            "  it {it:>7} {:?} v {:?} cells {:?} len {:.3e} -> {:.3e}",
            e.outcome, e.vertices, e.cells, e.old_length, e.new_length
        );
    }
    report(&t);
    if let (Some(s), true) = (&log.snap, r.is_ok()) {
        if s.n_vertices() == t.n_vertices() {
            let mut ds = Vec::new();
            for (a, b) in s.positions.iter().zip(&t.positions) {
                let mut d = [b[0] - a[0], b[1] - a[1]];
                // minimum image
                let inv = vertexrheo::geometry::inverse(&t.pbox.matrix).unwrap();
                let f = vertexrheo::geometry::mat_vec(&inv, d);
                let fr = [f[0] - f[0].round(), f[1] - f[1].round()];
                d = vertexrheo::geometry::mat_vec(&t.pbox.matrix, fr);
                ds.push(d[0].hypot(d[1]));
            }
            let rms = (ds.iter().map(|x| x * x).sum::<f64>() / ds.len() as f64).sqrt();
            let mx = ds.iter().cloned().fold(0.0, f64::max);
            println!("displacement from it 300000 to the minimum: max {mx:.3e} rms {rms:.3e}");
        } else {
            println!("topology changed after it 300000");
        }
    }
    if std::env::var("PROBE").is_ok() {
        probe(&mut t);
    }
    if r.is_err() {
        let mut np = NewtonParams::default();
        if let Ok(v) = std::env::var("MIN_SHIFT") {
            np.min_shift = v.parse().unwrap();
        }
        if let Ok(v) = std::env::var("NEWTON_ITER") {
            np.max_iter = v.parse().unwrap();
        }
        let res = polish(&np, &mut t);
        println!("Newton: {res:?}");
        report(&t);
    }
}
