//! Benchmarks of the rheology: a 60-point linear sweep `1e-5..1e3` and one
//! step of the time-domain engine, on regular hexagonal solids (`p0 = 3.6`).
//!
//! `cargo bench -p vertexrheo --bench rheology`. Targets: sweep < 0.3 s for
//! 240 cells (Nx = 15), < 5 s for 2652 cells (Nx = 51). The ~23 000-cell
//! case (Nx = 151) takes minutes and is run once with
//! `vertexrheo bench --nx 151 --no-time` instead. The per-step breakdown of
//! the time-domain engine (force, stress, update; one thread and all
//! threads) is reported by `vertexrheo bench --no-linear`.
//!
//! Measured (release, shared 2-core machine, load 3-5, 2026-12-12):
//! 240 cells dense 0.19-0.21 s (sparse 0.6 s); 2652 cells sparse 19-26 s;
//! 22 952 cells (Nx = 151) sparse 2148 s; time-domain engine 43-61 million
//! vertex-steps per second (single thread). The sparse targets (< 5 s,
//! < 60 s) are not met: one complex LU of `H + i omega gamma I` with faer's
//! column ordering takes ~0.4 s at 10 608 degrees of freedom.
//!
//! Time-domain step after the per-junction edge measures (same machine,
//! load 2.8-3.8, the other core busy with other work): one thread 24-25 ns
//! per vertex-step at 240 and 2652 cells (fastest samples; before 29 ns);
//! two threads at 2652 cells 22-25 ns fastest but 37-40 ns median, the
//! parallel passes waiting for the shared core. The targets (12 ns
//! one thread, 8 ns two threads) are not met.

use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{
    log_frequencies, sweep_linear, LinearMethod, LinearOptions, OscillatoryEngine,
};
use vertexrheo::tiling::{hexagonal, HexOptions};
use vertexrheo::tissue::Tissue;

fn main() {
    divan::main();
}

fn tissue(nx: usize) -> Tissue {
    hexagonal(&HexOptions {
        nx,
        model: ModelParams::default().with_p0(3.6),
        ..HexOptions::default()
    })
    .unwrap()
}

fn sweep(t: &Tissue, method: LinearMethod) {
    let omegas = log_frequencies(1e-5, 1e3, 60).unwrap();
    let opts = LinearOptions {
        method,
        ..LinearOptions::default()
    };
    divan::black_box(sweep_linear(t, StrainMode::Shear, &omegas, &opts).unwrap());
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn linear_sweep_240_cells_dense(bencher: divan::Bencher) {
    let t = tissue(15);
    bencher.bench_local(|| sweep(&t, LinearMethod::Dense));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn linear_sweep_240_cells_sparse(bencher: divan::Bencher) {
    let t = tissue(15);
    bencher.bench_local(|| sweep(&t, LinearMethod::Sparse));
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn linear_sweep_2652_cells_sparse(bencher: divan::Bencher) {
    let t = tissue(51);
    bencher.bench_local(|| sweep(&t, LinearMethod::Sparse));
}

/// Engine steps of the oscillatory protocol on `t` (strain amplitude 1e-7),
/// on the global rayon pool (all threads; the force passes run in parallel
/// from `PARALLEL_MIN_CELLS` cells).
fn bench_steps(bencher: divan::Bencher, t: &vertexrheo::tissue::Tissue) {
    let mut eng = OscillatoryEngine::new(t, StrainMode::Shear).expect("valid dissipation");
    let mut k = 0u64;
    bencher
        .counter(divan::counter::ItemsCount::new(t.n_vertices()))
        .bench_local(|| {
            k += 1;
            eng.step(1e-7 * (0.01 * k as f64).sin(), 0.00866);
        });
}

#[divan::bench(args = [15, 51])]
fn time_domain_step(bencher: divan::Bencher, nx: usize) {
    bench_steps(bencher, &tissue(nx));
}

/// The same step on a pool of one thread, 100 steps an iteration (one
/// `install` for all of them).
#[divan::bench(args = [15, 51])]
fn time_domain_step_single_thread(bencher: divan::Bencher, nx: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let t = tissue(nx);
    let mut eng = OscillatoryEngine::new(&t, StrainMode::Shear).expect("valid dissipation");
    let mut k = 0u64;
    bencher
        .counter(divan::counter::ItemsCount::new(100 * t.n_vertices()))
        .bench_local(|| {
            pool.install(|| {
                for _ in 0..100 {
                    k += 1;
                    eng.step(1e-7 * (0.01 * k as f64).sin(), 0.00866);
                }
            })
        });
}

/// A step sampling the stress before the update (force and stress in one
/// pass), on the global pool.
#[divan::bench(args = [15, 51])]
fn time_domain_step_sampling_stress(bencher: divan::Bencher, nx: usize) {
    let t = tissue(nx);
    let mut eng = OscillatoryEngine::new(&t, StrainMode::Shear).expect("valid dissipation");
    let mut k = 0u64;
    bencher
        .counter(divan::counter::ItemsCount::new(t.n_vertices()))
        .bench_local(|| {
            k += 1;
            divan::black_box(eng.step_sampling_before(1e-7 * (0.01 * k as f64).sin(), 0.00866));
        });
}

/// The time-domain step with internal dissipation (junction viscosity 1
/// and cell friction 1): the velocity solve `D(r) V = F - beta de/dt` by
/// CG preconditioned with the reference factor of `D`.
#[divan::bench(args = [15, 51])]
fn time_domain_step_internal_dissipation(bencher: divan::Bencher, nx: usize) {
    let d = vertexrheo::model::Dissipation {
        junction_viscosity: 1.0,
        cell_friction: 1.0,
        ..vertexrheo::model::Dissipation::default()
    };
    bench_steps(
        bencher,
        &tissue(nx).with_dissipation(d).expect("valid dissipation"),
    );
}
