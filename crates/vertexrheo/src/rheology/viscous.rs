//! The velocity solve of the time-domain engine with internal dissipation:
//! `D(r) V = F - beta(r) de/dt` at the current state
//! ([`crate::model::dissipation`]).
//!
//! `D(r)` is applied matrix-free from the rate rows of the current corners;
//! the system is solved by conjugate gradients preconditioned with the
//! sparse Cholesky factor of `D` at the engine's reference state (computed
//! once per topology). In the linear regime `D(r)` differs from it by
//! `O(strain)`, so one or two iterations reach the tolerance; should the
//! state drift far from the reference (more than [`REFACTOR_ITERATIONS`]
//! iterations), the preconditioner is refactorised at the current state.

use super::RheologyError;
use crate::geometry::{Mat2, Vec2};
use crate::model::dissipation::{build_rows, neighbour_pairs, NeighbourPair, RateRows};
use crate::model::{Dissipation, RateReading};
use crate::tissue::Tissue;
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut};
use std::sync::Arc;

/// Relative residual `|D V - b| / |b|` of the solve.
pub const SOLVE_TOLERANCE: f64 = 1e-13;
/// Iterations after which the preconditioner is refactorised at the
/// current state.
pub const REFACTOR_ITERATIONS: usize = 8;
/// Largest number of iterations (after a refactorisation).
pub const MAX_ITERATIONS: usize = 200;

/// Solver state (module docs).
#[derive(Clone)]
pub(crate) struct ViscousSolver {
    params: Dissipation,
    pairs: Vec<NeighbourPair>,
    rows: RateRows,
    precond: Arc<Llt<usize, f64>>,
    n: usize,
    v: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    ap: Vec<f64>,
    rate: f64,
    failed: bool,
    stats: SolveStats,
}

/// Counters of the velocity solves (for benchmarks and diagnostics).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolveStats {
    /// Solves done.
    pub solves: u64,
    /// CG iterations over all solves (0 when the preconditioned start
    /// already meets the tolerance).
    pub iterations: u64,
    /// Refactorisations of the preconditioner at the current state.
    pub refactorisations: u64,
}

impl std::fmt::Debug for ViscousSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ViscousSolver")
            .field("params", &self.params)
            .field("rows", &self.rows.len())
            .finish()
    }
}

fn factorise(rows: &RateRows, n: usize, friction: f64) -> Result<Llt<usize, f64>, RheologyError> {
    let mut trip: Vec<Triplet<usize, usize, f64>> =
        (0..n).map(|i| Triplet::new(i, i, friction)).collect();
    trip.extend(
        rows.triplets()
            .into_iter()
            .filter(|&(i, j, _)| i >= j)
            .map(|(i, j, v)| Triplet::new(i, j, v)),
    );
    let m = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip)
        .map_err(|e| RheologyError::Factorisation(format!("{e:?}")))?;
    m.sp_cholesky(faer::Side::Lower).map_err(|e| {
        RheologyError::Factorisation(format!("dissipation matrix not positive definite: {e:?}"))
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl ViscousSolver {
    /// Solver for tissue `t` (its dissipation must have internal terms),
    /// with the flat corner layout of the engine.
    pub(crate) fn new(
        t: &Tissue,
        g: &Mat2,
        offsets: &[usize],
        vertex: &[u32],
        q: &[Vec2],
    ) -> Result<Self, RheologyError> {
        let params = t.dissipation;
        params
            .validate()
            .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
        let pairs = if params.cell_friction > 0.0 {
            neighbour_pairs(&t.topology)
        } else {
            Vec::new()
        };
        let n = 2 * t.n_vertices();
        let mut rows = RateRows::default();
        build_rows(&params, g, offsets, vertex, q, &pairs, &mut rows);
        let precond = Arc::new(factorise(&rows, n, params.friction)?);
        Ok(ViscousSolver {
            params,
            pairs,
            rows,
            precond,
            n,
            v: vec![0.0; n],
            b: vec![0.0; n],
            r: vec![0.0; n],
            z: vec![0.0; n],
            p: vec![0.0; n],
            ap: vec![0.0; n],
            rate: 0.0,
            failed: false,
            stats: SolveStats::default(),
        })
    }

    /// Counters of the solves so far.
    pub(crate) fn stats(&self) -> SolveStats {
        self.stats
    }

    /// Whether a solve failed to converge (the engine's state is then
    /// meaningless).
    pub(crate) fn failed(&self) -> bool {
        self.failed
    }

    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let g = self.params.friction;
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi = g * xi;
        }
        self.rows.apply(x, y);
    }

    fn precondition(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
        let m = MatMut::from_column_major_slice_mut(out, self.n, 1);
        self.precond.solve_in_place_with_conj(Conj::No, m);
    }

    /// Solve `D(r) V = F - beta de/dt` at the current corners `q` (strain
    /// generator at the current state `g`, strain rate `rate`); the
    /// velocity relative to the affine flow is then [`Self::velocity`].
    pub(crate) fn solve(
        &mut self,
        g: &Mat2,
        offsets: &[usize],
        vertex: &[u32],
        q: &[Vec2],
        forces: &[Vec2],
        rate: f64,
    ) {
        build_rows(
            &self.params,
            g,
            offsets,
            vertex,
            q,
            &self.pairs,
            &mut self.rows,
        );
        self.rate = rate;
        self.stats.solves += 1;
        for (i, f) in forces.iter().enumerate() {
            self.b[2 * i] = f[0];
            self.b[2 * i + 1] = f[1];
        }
        if self.params.rates == RateReading::Total {
            self.rows.add_coupling(-rate, &mut self.b);
        }
        let bnorm = dot(&self.b, &self.b).sqrt();
        if bnorm == 0.0 {
            self.v.iter_mut().for_each(|x| *x = 0.0);
            return;
        }
        let mut refactored = false;
        loop {
            if self.cg(
                bnorm,
                if refactored {
                    MAX_ITERATIONS
                } else {
                    REFACTOR_ITERATIONS
                },
            ) {
                return;
            }
            if refactored {
                self.failed = true;
                return;
            }
            self.stats.refactorisations += 1;
            match factorise(&self.rows, self.n, self.params.friction) {
                Ok(f) => self.precond = Arc::new(f),
                Err(_) => {
                    self.failed = true;
                    return;
                }
            }
            refactored = true;
        }
    }

    /// Preconditioned CG from `V = M^-1 b`; `true` when converged within
    /// `max_it` iterations.
    fn cg(&mut self, bnorm: f64, max_it: usize) -> bool {
        let mut v = std::mem::take(&mut self.v);
        let mut r = std::mem::take(&mut self.r);
        let mut z = std::mem::take(&mut self.z);
        let mut p = std::mem::take(&mut self.p);
        let mut ap = std::mem::take(&mut self.ap);
        self.precondition(&self.b, &mut v);
        self.apply(&v, &mut ap);
        for i in 0..self.n {
            r[i] = self.b[i] - ap[i];
        }
        let mut converged = dot(&r, &r).sqrt() <= SOLVE_TOLERANCE * bnorm;
        if !converged {
            self.precondition(&r, &mut z);
            p.copy_from_slice(&z);
            let mut rz = dot(&r, &z);
            for _ in 0..max_it {
                self.stats.iterations += 1;
                self.apply(&p, &mut ap);
                let pap = dot(&p, &ap);
                if !(pap.is_finite() && pap > 0.0) {
                    break;
                }
                let alpha = rz / pap;
                for i in 0..self.n {
                    v[i] += alpha * p[i];
                    r[i] -= alpha * ap[i];
                }
                if dot(&r, &r).sqrt() <= SOLVE_TOLERANCE * bnorm {
                    converged = true;
                    break;
                }
                self.precondition(&r, &mut z);
                let rz_new = dot(&r, &z);
                let beta = rz_new / rz;
                rz = rz_new;
                for i in 0..self.n {
                    p[i] = z[i] + beta * p[i];
                }
            }
        }
        self.v = v;
        self.r = r;
        self.z = z;
        self.p = p;
        self.ap = ap;
        converged
    }

    /// Velocity relative to the affine flow of the last solve, vertex `i`.
    #[inline]
    pub(crate) fn velocity(&self, i: usize) -> Vec2 {
        [self.v[2 * i], self.v[2 * i + 1]]
    }

    /// `c V` times the dissipative conjugate stress of the last solve:
    /// `sum_r g_r a_r dq_r/dt`, with the affine part of the rates only in
    /// the total reading.
    pub(crate) fn virial(&self) -> f64 {
        let rate = match self.params.rates {
            RateReading::Total => self.rate,
            RateReading::Nonaffine => 0.0,
        };
        self.rows.rate_virial(&self.v, rate)
    }
}
