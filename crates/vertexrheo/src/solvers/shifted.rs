//! Sparse Cholesky factorisations of a shifted Hessian `H + mu I`, with the
//! symbolic factorisation (fill-reducing ordering and elimination tree)
//! computed once per sparsity pattern and reused for every shift and every
//! Hessian of the same topology.

use crate::model::Hessian;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::linalg::LltError;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::Side;

/// No entry of the Hessian (an inserted diagonal entry).
const NONE: usize = usize::MAX;

/// The lower triangle of a Hessian's pattern and its symbolic Cholesky
/// factorisation.
pub struct ShiftedHessian {
    /// Pattern of the Hessian it was made for (to detect a changed one).
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Lower triangle (diagonal first in each column): for each stored
    /// entry, its index in the Hessian, or [`NONE`].
    from: Vec<usize>,
    /// Position of each diagonal entry in the lower triangle.
    diagonal: Vec<usize>,
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicLlt<usize>,
    values: Vec<f64>,
}

/// A failed factorisation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShiftError {
    /// The symbolic factorisation failed (out of memory).
    #[error("symbolic Cholesky factorisation failed: {0}")]
    Symbolic(String),
}

impl ShiftedHessian {
    /// Analyse the pattern of `h`.
    pub fn new(h: &Hessian) -> Result<Self, ShiftError> {
        let n = h.n;
        let (mut col_ptr, mut row_idx, mut from) = (vec![0usize], Vec::new(), Vec::new());
        let mut diagonal = Vec::with_capacity(n);
        for c in 0..n {
            let start = row_idx.len();
            // the diagonal first (an explicit zero when the Hessian has none)
            row_idx.push(c);
            from.push(NONE);
            for k in h.col_ptr[c]..h.col_ptr[c + 1] {
                if h.row_idx[k] == c {
                    from[start] = k;
                } else if h.row_idx[k] > c {
                    row_idx.push(h.row_idx[k]);
                    from.push(k);
                }
            }
            diagonal.push(start);
            col_ptr.push(row_idx.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let symbolic = SymbolicLlt::try_new(pattern.as_ref(), Side::Lower)
            .map_err(|e| ShiftError::Symbolic(format!("{e:?}")))?;
        Ok(ShiftedHessian {
            col_ptr: h.col_ptr.clone(),
            row_idx: h.row_idx.clone(),
            values: vec![0.0; from.len()],
            from,
            diagonal,
            pattern,
            symbolic,
        })
    }

    /// Whether `h` has the pattern this was made for.
    pub fn fits(&self, h: &Hessian) -> bool {
        h.col_ptr == self.col_ptr && h.row_idx == self.row_idx
    }

    /// The Cholesky factor of `h + mu I`, or `None` when that matrix is not
    /// numerically positive definite. `h` must [fit](Self::fits).
    pub fn factor(&mut self, h: &Hessian, mu: f64) -> Option<Factor> {
        debug_assert!(self.fits(h));
        for (v, &k) in self.values.iter_mut().zip(&self.from) {
            *v = if k == NONE { 0.0 } else { h.values[k] };
        }
        for &d in &self.diagonal {
            self.values[d] += mu;
        }
        let m = SparseColMatRef::new(self.pattern.as_ref(), &self.values);
        match Llt::try_new_with_symbolic(self.symbolic.clone(), m, Side::Lower) {
            Ok(llt) => Some(Factor { llt }),
            Err(LltError::Numeric(_)) => None,
            Err(LltError::Generic(_)) => None,
        }
    }
}

/// A Cholesky factor of `H + mu I`.
pub struct Factor {
    llt: Llt<usize, f64>,
}

impl Factor {
    /// `(H + mu I)^{-1} b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = faer::Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
        self.llt.solve_in_place(x.as_mut());
        (0..b.len()).map(|i| x[(i, 0)]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laplacian(n: usize) -> Hessian {
        // 1D Laplacian with a zero row sum (singular, like a Hessian with a
        // translation)
        let mut t = Vec::new();
        for i in 0..n {
            let deg = (i > 0) as usize + (i + 1 < n) as usize;
            t.push((i, i, deg as f64));
            if i > 0 {
                t.push((i, i - 1, -1.0));
                t.push((i - 1, i, -1.0));
            }
        }
        Hessian::from_triplets(n, t)
    }

    #[test]
    fn shifted_solve_matches_the_dense_solve() {
        let h = laplacian(7);
        let mut s = ShiftedHessian::new(&h).unwrap();
        let b: Vec<f64> = (0..7).map(|i| (i as f64 * 0.7).sin()).collect();
        let x = s.factor(&h, 0.3).unwrap().solve(&b);
        // residual of (H + 0.3 I) x = b
        let hx = h.mul_vec(&x);
        for i in 0..7 {
            assert!((hx[i] + 0.3 * x[i] - b[i]).abs() < 1e-13);
        }
        // indefinite: H - 0.5 I is refused, not factored
        assert!(s.factor(&h, -0.5).is_none());
        assert!(s.fits(&h));
        assert!(!s.fits(&laplacian(6)));
    }

    #[test]
    fn a_missing_diagonal_entry_is_a_zero() {
        // [[0, 1], [1, 0]] (eigenvalues -1, 1): + 2 I is positive definite,
        // + 0.5 I is not
        let h = Hessian::from_triplets(2, vec![(0, 1, 1.0), (1, 0, 1.0)]);
        let mut s = ShiftedHessian::new(&h).unwrap();
        let x = s.factor(&h, 2.0).unwrap().solve(&[1.0, 0.0]);
        // (H + 2 I)^{-1} e_0 = [2, -1] / 3
        assert!((x[0] - 2.0 / 3.0).abs() < 1e-15 && (x[1] + 1.0 / 3.0).abs() < 1e-15);
        assert!(s.factor(&h, 0.5).is_none());
    }
}
