//! The force assembly of the oscillatory engine (junction pass, per-cell
//! kernel, gather per vertex): its forces and stress equal the model's in
//! states with non-affine displacement, on the serial and the parallel
//! path, and its results are bitwise identical across thread counts.

mod common;
use common::*;
use vertexrheo::geometry::{StrainMode, Vec2};
use vertexrheo::model::{energy_forces_stress, Dissipation, Workspace};
use vertexrheo::rheology::{OscillatoryEngine, PARALLEL_MIN_CELLS};
use vertexrheo::tissue::Tissue;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The current state `F(e) (R + w)` of the engine as a tissue.
fn current(reference: &Tissue, eng: &OscillatoryEngine, mode: StrainMode) -> Tissue {
    let mut t = reference.clone();
    for (r, d) in t.positions.iter_mut().zip(eng.nonaffine()) {
        r[0] += d[0];
        r[1] += d[1];
    }
    t.deform(&mode.gradient(eng.strain())).unwrap();
    t
}

/// `steps` steps of a strain oscillation of amplitude `e0`, sampling the
/// stress before every update.
fn run(eng: &mut OscillatoryEngine, e0: f64, steps: usize) -> Vec<f64> {
    (1..=steps)
        .map(|k| eng.step_sampling_before(e0 * (0.05 * k as f64).sin(), 0.00866))
        .collect()
}

fn check_against_model(t: &Tissue, threads: usize) {
    for mode in [StrainMode::Shear, StrainMode::Bulk] {
        let mut eng = OscillatoryEngine::new(t, mode).expect("substrate friction alone");
        pool(threads).install(|| {
            run(&mut eng, 1e-3, 40);
        });
        assert!(eng.nonaffine().iter().flatten().any(|x| x.abs() > 1e-6));
        let s = pool(threads).install(|| eng.elastic_stress());
        let u = current(t, &eng, mode);
        let mut f = vec![[0.0; 2]; u.n_vertices()];
        let (_, stress) = energy_forces_stress(&u, &mut Workspace::new(), &mut f);
        let s_model = mode.conjugate_stress(&stress);
        assert!((s - s_model).abs() < 1e-13, "{s} vs {s_model}");
        for (a, b) in eng.forces().iter().flatten().zip(f.iter().flatten()) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }
}

/// A small disordered tissue (serial path).
#[test]
fn engine_forces_match_the_model_away_from_the_reference() {
    let t = fluid(4, 3.8, 1e-2, 3);
    assert!(t.n_cells() < PARALLEL_MIN_CELLS);
    check_against_model(&t, 2);
}

/// A large perturbed tiling (parallel path with two threads).
#[test]
fn parallel_engine_forces_match_the_model() {
    let t = hex(32, 3.6, 0.05, 7);
    assert!(t.n_cells() >= PARALLEL_MIN_CELLS);
    check_against_model(&t, 2);
}

fn bits(v: &[Vec2]) -> Vec<u64> {
    v.iter().flatten().map(|x| x.to_bits()).collect()
}

/// Stress samples, non-affine displacements and forces after `steps` steps
/// with `threads` threads.
fn trajectory(t: &Tissue, threads: usize, steps: usize) -> (Vec<u64>, Vec<u64>, Vec<u64>) {
    let mut eng = OscillatoryEngine::new(t, StrainMode::Shear).expect("valid dissipation");
    let samples = pool(threads).install(|| run(&mut eng, 1e-7, steps));
    (
        samples.iter().map(|x| x.to_bits()).collect(),
        bits(eng.nonaffine()),
        bits(eng.forces()),
    )
}

#[test]
fn engine_is_bitwise_identical_across_thread_counts() {
    let t = hex(32, 3.6, 0.05, 11);
    assert!(t.n_cells() >= PARALLEL_MIN_CELLS);
    let one = trajectory(&t, 1, 60);
    assert!(one == trajectory(&t, 2, 60), "1 vs 2 threads");
    assert!(one == trajectory(&t, 3, 60), "1 vs 3 threads");
}

/// With internal dissipation the cell pass also keeps every cell's corners
/// for the velocity solve. The force passes are the same across thread
/// counts; the velocity solve (a sparse Cholesky factor of faer, run on
/// the current pool) is not bitwise, so the displacements agree to its
/// round-off.
#[test]
fn engine_with_internal_dissipation_agrees_across_thread_counts() {
    let d = Dissipation {
        junction_viscosity: 1.0,
        cell_friction: 1.0,
        ..Dissipation::default()
    };
    let t = hex(32, 3.6, 0.05, 13).with_dissipation(d).unwrap();
    let states: Vec<_> = [1, 2]
        .iter()
        .map(|&n| {
            pool(n).install(|| {
                let mut eng = OscillatoryEngine::new(&t, StrainMode::Shear).unwrap();
                run(&mut eng, 1e-3, 1);
                let first = bits(eng.forces());
                run(&mut eng, 1e-3, 5);
                (first, eng.nonaffine().to_vec())
            })
        })
        .collect();
    assert!(states[0].0 == states[1].0, "forces of the first step");
    let scale = states[0]
        .1
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-6);
    for (a, b) in states[0]
        .1
        .iter()
        .flatten()
        .zip(states[1].1.iter().flatten())
    {
        assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
    }
}
