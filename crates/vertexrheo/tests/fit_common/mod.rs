//! Synthetic moduli for the fit tests.
#![allow(dead_code)]

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use vertexrheo::fit::{Model, ModuliData};

/// `n` log-spaced frequencies from `1e-4` to `1e3` (7 decades).
pub fn omega_grid(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| 10f64.powf(-4.0 + 7.0 * k as f64 / (n - 1) as f64))
        .collect()
}

/// Exact moduli of `model` with parameters `p` on the standard grid.
pub fn synthetic(model: Model, p: &[f64]) -> ModuliData {
    let omega = omega_grid(40);
    let (storage, loss) = omega.iter().map(|&w| model.modulus(p, w)).unzip();
    ModuliData {
        omega,
        storage,
        loss,
    }
}

/// Same with 1% multiplicative Gaussian noise `G (1 + 0.01 xi)`.
pub fn noisy(model: Model, p: &[f64], seed: u64) -> ModuliData {
    let mut d = synthetic(model, p);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, 0.01).unwrap();
    for g in d.storage.iter_mut().chain(d.loss.iter_mut()) {
        *g *= 1.0 + normal.sample(&mut rng);
    }
    d
}

pub const SLS: [f64; 3] = [0.8, 0.3, 2.0]; // E1, E2, eta1 (tau1 = 2.5)
pub const BURGERS: [f64; 4] = [0.2, 1.0, 40.0, 0.5]; // E1, E2, eta1, eta2 (tau 200, 0.5)
/// E0, E1..E3, eta1..eta3 (tau 100, 1, 0.01).
pub const MAXWELL3: [f64; 7] = [0.1, 0.5, 0.3, 0.8, 50.0, 0.3, 0.008];
/// E1, E2, eta1, eta_inf: the SLS above with a parallel dashpot whose loss
/// `omega eta_inf` passes the element's at `omega ~ 10`.
pub const JEFFREYS: [f64; 4] = [0.8, 0.3, 2.0, 0.01];
/// E1, E2, eta1, eta2, eta_inf: the Burgers model above with a parallel
/// dashpot (its loss passes the fast element's at `omega ~ 10`).
pub const BURGERS_JEFFREYS: [f64; 5] = [0.2, 1.0, 40.0, 0.5, 0.02];
