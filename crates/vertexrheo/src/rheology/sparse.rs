//! Sparse path of the exact linear response: one complex LU of
//! `H + z I` per frequency (`z = i omega gamma`, or the discrete-Euler `z`),
//! with the symbolic factorisation (fill-reducing ordering, elimination
//! structure) computed once and shared.
//!
//! `H + i omega gamma I` is complex *symmetric*, not Hermitian, hence LU
//! rather than Cholesky. Translations are removed by projecting `Xi` and
//! `dsigma/dr` onto the complement of uniform translations before and after
//! the solve (exact, because `H` annihilates translations and is symmetric):
//! any translation component of the solution produced by round-off then
//! drops out. Zero modes of a fluid with zero coupling drop out the same
//! way (the right-hand side has no component along them); the sparse path
//! does not identify them, use [`super::Spectrum`] to check their coupling.

use super::{remove_translations, RheologyError, C64};
use crate::model::SecondDerivatives;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, NumericLu, SymbolicLu};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Conj, Par};
use std::sync::Arc;

/// Reusable sparse linear-response solver. Each factorisation runs on one
/// thread (`Par::Seq`); callers parallelise over frequencies.
#[derive(Debug, Clone)]
pub struct SparseResponse {
    n: usize,
    symbolic: Arc<SymbolicLu<usize>>,
    pattern: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    diag: Vec<usize>,
    xi: Vec<f64>,
    dsigma: Vec<f64>,
    affine: f64,
    friction: f64,
}

impl SparseResponse {
    /// Build the solver (symbolic factorisation) from second derivatives.
    pub fn new(sd: &SecondDerivatives, friction: f64) -> Result<Self, RheologyError> {
        if !(friction.is_finite() && friction > 0.0) {
            return Err(RheologyError::BadParameter(format!(
                "friction {friction} must be finite and > 0"
            )));
        }
        let h = &sd.hessian;
        let n = h.n;
        let mut diag = Vec::with_capacity(n);
        for c in 0..n {
            let rows = &h.row_idx[h.col_ptr[c]..h.col_ptr[c + 1]];
            let k = rows.binary_search(&c).map_err(|_| {
                RheologyError::Factorisation(format!("no stored diagonal entry in column {c}"))
            })?;
            diag.push(h.col_ptr[c] + k);
        }
        let pattern =
            SymbolicSparseColMat::new_checked(n, n, h.col_ptr.clone(), None, h.row_idx.clone());
        let symbolic = Arc::new(
            factorize_symbolic_lu(pattern.as_ref(), Default::default())
                .map_err(|e| RheologyError::Factorisation(format!("{e:?}")))?,
        );
        let mut xi = sd.xi.clone();
        let mut dsigma = sd.dsigma_dr.clone();
        remove_translations(&mut xi);
        remove_translations(&mut dsigma);
        Ok(SparseResponse {
            n,
            symbolic,
            pattern,
            values: h.values.clone(),
            diag,
            xi,
            dsigma,
            affine: sd.affine_modulus,
            friction,
        })
    }

    /// Friction `gamma`.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// `A + p dsigma . (H + z I)^{-1} Xi`.
    pub fn response(&self, z: C64, prefactor: C64) -> Result<C64, RheologyError> {
        let mut vals: Vec<C64> = self.values.iter().map(|&v| C64::new(v, 0.0)).collect();
        for &d in &self.diag {
            vals[d] += z;
        }
        let a = SparseColMat::new(self.pattern.clone(), vals);
        let par = Par::Seq;
        let sym = &*self.symbolic;
        let mut numeric = NumericLu::<usize, C64>::new();
        let mut buf = MemBuffer::try_new(
            sym.factorize_numeric_lu_scratch::<C64>(par, Default::default())
                .or(sym.solve_in_place_scratch::<C64>(1, par)),
        )
        .map_err(|e| RheologyError::Factorisation(format!("{e:?}")))?;
        let lu = sym
            .factorize_numeric_lu(
                &mut numeric,
                a.as_ref(),
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|e| RheologyError::Factorisation(format!("{e:?}")))?;
        let mut rhs = faer::Mat::<C64>::zeros(self.n, 1);
        for (i, x) in self.xi.iter().enumerate() {
            rhs[(i, 0)] = C64::new(*x, 0.0);
        }
        lu.solve_in_place_with_conj(Conj::No, rhs.as_mut(), par, MemStack::new(&mut buf));
        let mut s = C64::new(0.0, 0.0);
        for (i, d) in self.dsigma.iter().enumerate() {
            s += rhs[(i, 0)] * *d;
        }
        if !(s.re.is_finite() && s.im.is_finite()) {
            return Err(RheologyError::Factorisation(
                "the solve produced a non-finite value (singular H + z I?)".into(),
            ));
        }
        Ok(C64::new(self.affine, 0.0) + prefactor * s)
    }

    /// Continuous-time `G*(omega)` (`K A0`).
    pub fn modulus(&self, omega: f64) -> Result<C64, RheologyError> {
        self.response(C64::new(0.0, omega * self.friction), C64::new(1.0, 0.0))
    }

    /// Discrete-Euler `G*_dt(omega)`.
    pub fn modulus_dt(&self, omega: f64, dt: f64) -> Result<C64, RheologyError> {
        let (z, p) = super::linear::discrete_euler_factors(omega, dt, self.friction);
        self.response(z, p)
    }
}
