//! Sparse path of the exact linear response: one complex LU of
//! `H + zeta D` per frequency (`zeta = i omega`, or the discrete-Euler
//! factor; `D = gamma I` plus the internal dissipation),
//! with the symbolic factorisation (fill-reducing ordering, elimination
//! structure) computed once and shared.
//!
//! `H + i omega D` is complex *symmetric*, not Hermitian, hence LU
//! rather than Cholesky. Translations are removed by projecting `Xi` and
//! `dsigma/dr` onto the complement of uniform translations before and after
//! the solve (exact, because `H` annihilates translations, `D` maps them to `gamma` times
//! themselves, and both are symmetric):
//! any translation component of the solution produced by round-off then
//! drops out. Zero modes of a fluid with zero coupling drop out the same
//! way (the right-hand side has no component along them); the sparse path
//! does not identify them, use [`super::Spectrum`] to check their coupling.

use super::shift::Shift;
use super::{remove_translations, RheologyError, C64};
use crate::model::{Hessian, SecondDerivatives};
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
    /// `H` on the pattern of `H + D`.
    h_values: Vec<f64>,
    /// `D = gamma I + internal` on the same pattern.
    d_values: Vec<f64>,
    xi: Vec<f64>,
    dsigma: Vec<f64>,
    beta: Vec<f64>,
    rate_stress: Vec<f64>,
    affine: f64,
    affine_viscosity: f64,
    friction: f64,
}

/// `H` and `D = gamma I + internal` on their common pattern (both
/// triangles, the diagonal always stored): `(col_ptr, row_idx, h, d)`.
fn union_pattern(h: &Hessian, internal: &Hessian, friction: f64) -> UnionPattern {
    let n = h.n;
    let mut col_ptr = vec![0usize; n + 1];
    let mut row_idx = Vec::with_capacity(h.nnz() + internal.nnz());
    let (mut hv, mut dv) = (Vec::new(), Vec::new());
    for c in 0..n {
        let a = &h.row_idx[h.col_ptr[c]..h.col_ptr[c + 1]];
        let av = &h.values[h.col_ptr[c]..h.col_ptr[c + 1]];
        let b = &internal.row_idx[internal.col_ptr[c]..internal.col_ptr[c + 1]];
        let bv = &internal.values[internal.col_ptr[c]..internal.col_ptr[c + 1]];
        let (mut i, mut j) = (0, 0);
        let mut diag_seen = false;
        loop {
            let ra = a.get(i).copied().unwrap_or(usize::MAX);
            let rb = b.get(j).copied().unwrap_or(usize::MAX);
            // the diagonal is always stored (it carries gamma)
            let rd = if diag_seen { usize::MAX } else { c };
            let r = ra.min(rb).min(rd);
            if r == usize::MAX {
                break;
            }
            let mut x = 0.0;
            let mut y = if r == c { friction } else { 0.0 };
            if ra == r {
                x = av[i];
                i += 1;
            }
            if rb == r {
                y += bv[j];
                j += 1;
            }
            if r == c {
                diag_seen = true;
            }
            row_idx.push(r);
            hv.push(x);
            dv.push(y);
        }
        col_ptr[c + 1] = row_idx.len();
    }
    (col_ptr, row_idx, hv, dv)
}

type UnionPattern = (Vec<usize>, Vec<usize>, Vec<f64>, Vec<f64>);

impl SparseResponse {
    /// Build the solver (symbolic factorisation) from second derivatives,
    /// with their dissipation.
    pub fn new(sd: &SecondDerivatives) -> Result<Self, RheologyError> {
        let diss = &sd.dissipation;
        diss.params
            .validate()
            .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
        let friction = diss.params.friction;
        let h = &sd.hessian;
        let n = h.n;
        let (col_ptr, row_idx, h_values, d_values) = union_pattern(h, &diss.internal, friction);
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let symbolic = Arc::new(
            factorize_symbolic_lu(pattern.as_ref(), Default::default())
                .map_err(|e| RheologyError::Factorisation(format!("{e:?}")))?,
        );
        let mut vs = [
            sd.xi.clone(),
            sd.dsigma_dr.clone(),
            diss.beta.clone(),
            diss.stress_rate.clone(),
        ];
        for v in vs.iter_mut() {
            remove_translations(v);
        }
        let [xi, dsigma, beta, rate_stress] = vs;
        Ok(SparseResponse {
            n,
            symbolic,
            pattern,
            h_values,
            d_values,
            xi,
            dsigma,
            beta,
            rate_stress,
            affine: sd.affine_modulus,
            affine_viscosity: diss.affine_viscosity,
            friction,
        })
    }

    /// Friction `gamma`.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// `A + eta_a s + (p dsigma + zeta d)^T (H + zeta D)^{-1} (Xi - s beta)`
    /// ([`Shift`]).
    pub fn response(&self, shift: &Shift) -> Result<C64, RheologyError> {
        let Shift {
            zeta,
            rate,
            prefactor,
        } = *shift;
        let vals: Vec<C64> = self
            .h_values
            .iter()
            .zip(&self.d_values)
            .map(|(&h, &d)| C64::new(h, 0.0) + zeta * d)
            .collect();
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
        for i in 0..self.n {
            rhs[(i, 0)] = C64::new(self.xi[i], 0.0) - rate * self.beta[i];
        }
        lu.solve_in_place_with_conj(Conj::No, rhs.as_mut(), par, MemStack::new(&mut buf));
        let mut s = C64::new(0.0, 0.0);
        for i in 0..self.n {
            s += rhs[(i, 0)] * (prefactor * self.dsigma[i] + zeta * self.rate_stress[i]);
        }
        if !(s.re.is_finite() && s.im.is_finite()) {
            return Err(RheologyError::Factorisation(
                "the solve produced a non-finite value (singular H + zeta D?)".into(),
            ));
        }
        Ok(C64::new(self.affine, 0.0) + rate * self.affine_viscosity + s)
    }

    /// Continuous-time `G*(omega)` (`K A0`).
    pub fn modulus(&self, omega: f64) -> Result<C64, RheologyError> {
        self.response(&Shift::continuous(omega))
    }

    /// Discrete-Euler `G*_dt(omega)` (sampled after the step).
    pub fn modulus_dt(&self, omega: f64, dt: f64) -> Result<C64, RheologyError> {
        self.response(&Shift::discrete(omega, dt, super::SampleOrder::After))
    }
}
