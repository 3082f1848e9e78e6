//! 60-point linear sweep (`omega = 1e-5..1e3`, shear) of a regular
//! hexagonal solid (`p0 = 3.6`) with the Krylov path, optionally compared
//! with the sparse LU path.
//!
//! `cargo run --release -p vertexrheo --example krylov_bench -- NX [sparse|-] [P0] [SIGMA] [voronoi]`
//! (`SIGMA > 0`: vertices perturbed by `SIGMA` and relaxed with FIRE; `SIGMA < 0`: perturbed by `|SIGMA|`, not relaxed
//! (not force-free: the bilinear form `dsigma/dr . (H + z)^{-1} Xi` is still
//! evaluated, a solid-like stress test with a full Krylov space);
//! `voronoi`: a disordered Voronoi tiling with the same number of cells).

use std::time::Instant;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::{second_derivatives, ModelParams};
use vertexrheo::rheology::{
    log_frequencies, sweep_linear, KrylovOptions, KrylovResponse, LinearMethod, LinearOptions,
};
use vertexrheo::tiling::{hexagonal, HexOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let nx: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(15);
    let compare = args.get(2).is_some_and(|s| s == "sparse");
    let p0: f64 = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(3.6);
    let sigma: f64 = args.get(4).map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let mut t = hexagonal(&HexOptions {
        nx,
        model: ModelParams::default().with_p0(p0),
        perturb: sigma.abs(),
        ..HexOptions::default()
    })?;
    if args.get(5).is_some_and(|s| s == "voronoi") {
        // disordered Voronoi tiling with as many cells as the hexagonal one
        t = vertexrheo::tiling::disordered::disordered(
            &vertexrheo::tiling::disordered::DisorderedOptions {
                cells: t.n_cells(),
                side: (t.n_cells() as f64).sqrt(),
                model: ModelParams::default().with_p0(p0),
                ..Default::default()
            },
        )?;
    }
    if sigma > 0.0 {
        // perturbed vertices, relaxed to a disordered energy minimum
        let start = Instant::now();
        vertexrheo::solvers::fire::minimize(
            &vertexrheo::solvers::FireParams::default(),
            &mut t,
            &mut (),
        )?;
        println!("relaxed in {:.1} s", start.elapsed().as_secs_f64());
    }
    let omegas = log_frequencies(1e-5, 1e3, 60)?;
    let opts = |method| LinearOptions {
        method,
        ..LinearOptions::default()
    };
    let start = Instant::now();
    let k = sweep_linear(&t, StrainMode::Shear, &omegas, &opts(LinearMethod::Krylov))?;
    let tk = start.elapsed().as_secs_f64();
    let sd = second_derivatives(&t, StrainMode::Shear);
    let solver = KrylovResponse::new(&sd, &KrylovOptions::default())?;
    let shifts: Vec<_> = omegas
        .iter()
        .map(|&w| vertexrheo::rheology::Shift::continuous(w))
        .collect();
    let sol = solver.responses(&shifts)?;
    println!(
        "nx {nx} cells {} dofs {} krylov {tk:.3} s iterations {} (first converged at {})",
        t.n_cells(),
        2 * t.n_vertices(),
        sol.iterations,
        sol.converged_at.iter().min().unwrap_or(&0)
    );
    if compare {
        let start = Instant::now();
        let s = sweep_linear(&t, StrainMode::Shear, &omegas, &opts(LinearMethod::Sparse))?;
        let ts = start.elapsed().as_secs_f64();
        let mut worst: f64 = 0.0;
        let mut worst_relax: f64 = 0.0;
        let a = sd.affine_modulus;
        for (p, q) in k.points.iter().zip(&s.points) {
            let d = ((p.storage - q.storage).powi(2) + (p.loss - q.loss).powi(2)).sqrt();
            let g = (q.storage.powi(2) + q.loss.powi(2)).sqrt();
            let r = ((q.storage - a).powi(2) + q.loss.powi(2)).sqrt();
            worst = worst.max(d / g);
            worst_relax = worst_relax.max(d / r);
        }
        println!(
            "sparse {ts:.3} s; max |G_krylov - G_sparse|/|G_sparse| = {worst:.3e}, /|G_sparse - A| = {worst_relax:.3e}"
        );
    }
    Ok(())
}
