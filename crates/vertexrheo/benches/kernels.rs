//! Benchmarks of the hot kernels: one force evaluation and one Euler step
//! for the paper's smallest and largest hexagonal systems.
//!
//! `cargo bench -p vertexrheo --bench kernels`. Vertex-steps per second is
//! `vertices / time per step` (240 cells = 480 vertices, 2652 cells = 5304).

use vertexrheo::model::{energy_and_forces, ModelParams, Workspace};
use vertexrheo::solvers::euler::{self, EulerParams, EulerState};
use vertexrheo::tiling::{hexagonal, HexOptions};

fn tissue(nx: usize) -> vertexrheo::tissue::Tissue {
    hexagonal(&HexOptions {
        nx,
        model: ModelParams::default().with_p0(3.6),
        perturb: 1e-3,
        seed: 1,
        ..HexOptions::default()
    })
    .unwrap()
}

#[divan::bench(args = [15, 51])]
fn force_evaluation(bencher: divan::Bencher, nx: usize) {
    let t = tissue(nx);
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    bencher
        .counter(divan::counter::ItemsCount::new(t.n_vertices()))
        .bench_local(|| energy_and_forces(divan::black_box(&t), &mut ws, &mut f));
}

#[divan::bench(args = [15, 51])]
fn euler_step(bencher: divan::Bencher, nx: usize) {
    let t = tissue(nx);
    let n = t.n_vertices();
    let mut state = EulerState::new(t);
    let params = EulerParams::default();
    bencher
        .counter(divan::counter::ItemsCount::new(n))
        .bench_local(|| euler::step(&params, &mut state));
}

fn main() {
    divan::main();
}
