//! Analytic second derivatives: the Hessian `d2E/dr_i dr_j`, the
//! force-strain coupling `Xi = dF/de` and the stress gradient `d sigma/dr`.
//!
//! Every cell's energy depends only on its corner positions, so all second
//! derivatives are assembled from per-cell dense blocks
//! ([`CellCorners::energy_hessian`]). Under a strain `e` with generator `G`
//! (`F = I + e G`) every unwrapped corner moves by `G q_k`, hence
//! `Xi_v = -sum_C sum_k H^C_{v k} G q_k`, `d2E/de2 = sum_C (Gq)^T H^C (Gq)`.
//! Degrees of freedom are ordered `[x_0, y_0, x_1, y_1, ...]`.

use super::cell::CellCorners;
use super::energy::{energy_forces_stress_of, Workspace};
use super::terms::{EnergyTerm, MODEL};
use super::MAX_SIDES;
use crate::geometry::{mat_vec, Mat2, StrainMode};
use crate::tissue::Tissue;

/// Sparse symmetric Hessian with summed entries, in compressed-column form
/// (both triangles stored).
#[derive(Debug, Clone, PartialEq)]
pub struct Hessian {
    /// Number of degrees of freedom (`2 * vertices`).
    pub n: usize,
    /// Column pointers (`n + 1`).
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column.
    pub row_idx: Vec<usize>,
    /// Values.
    pub values: Vec<f64>,
}

impl Hessian {
    pub(crate) fn from_triplets(n: usize, mut t: Vec<(usize, usize, f64)>) -> Self {
        t.sort_unstable_by_key(|&(r, c, _)| (c, r));
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(t.len() / 2);
        let mut values: Vec<f64> = Vec::with_capacity(t.len() / 2);
        let mut last: Option<(usize, usize)> = None;
        for (r, c, v) in t {
            if last == Some((r, c)) {
                *values.last_mut().expect("an entry exists") += v;
            } else {
                row_idx.push(r);
                values.push(v);
                col_ptr[c + 1] += 1;
                last = Some((r, c));
            }
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        Hessian {
            n,
            col_ptr,
            row_idx,
            values,
        }
    }

    /// `y = H x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for (c, xc) in x.iter().enumerate().take(self.n) {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.row_idx[k]] += self.values[k] * xc;
            }
        }
        y
    }

    /// Dense copy (for small systems).
    pub fn to_dense(&self) -> faer::Mat<f64> {
        let mut m = faer::Mat::<f64>::zeros(self.n, self.n);
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                m[(self.row_idx[k], c)] = self.values[k];
            }
        }
        m
    }

    /// Entry `(r, c)` (zero when not stored).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let rows = &self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]];
        match rows.binary_search(&r) {
            Ok(k) => self.values[self.col_ptr[c] + k],
            Err(_) => 0.0,
        }
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Gershgorin bound of the largest eigenvalue magnitude: the largest
    /// absolute column sum (`K A0`).
    pub fn gershgorin_bound(&self) -> f64 {
        (0..self.n)
            .map(|c| {
                self.values[self.col_ptr[c]..self.col_ptr[c + 1]]
                    .iter()
                    .map(|v| v.abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }
}

/// Second-order quantities of a tissue for one strain mode.
#[derive(Debug, Clone)]
pub struct SecondDerivatives {
    /// Strain mode these refer to.
    pub mode: StrainMode,
    /// Hessian `d2E/dr dr` (units `K A0`).
    pub hessian: Hessian,
    /// Force-strain coupling `Xi = dF/de` at fixed reference positions
    /// (units `K A0^{3/2}`), length `2 n_vertices`.
    pub xi: Vec<f64>,
    /// Gradient of the conjugate stress with respect to the positions,
    /// `d sigma/dr = -(Xi + G^T F) / (c V)` with `c` the mode's virial factor
    /// (the `G^T F` term vanishes at force balance).
    pub dsigma_dr: Vec<f64>,
    /// Conjugate stress of the current state.
    pub stress: f64,
    /// `d sigma/de` along the affine path, where `sigma(e)` is the conjugate
    /// stress of the state strained by `F(e)`:
    /// `[d2E/de2 + sum_C sum_k g_k . G^2 q_k] / (c V) - tr(G) sigma`
    /// (`g` the cell energy gradients; the middle term is there because the
    /// strain increment at `e` acts on the deformed corners, `G F(e) q`; it
    /// vanishes for simple shear, `G^2 = 0`, and equals `sigma` for bulk).
    pub affine_modulus: f64,
    /// Box area `V`.
    pub volume: f64,
    /// The dissipation's linear-response quantities
    /// ([`super::dissipation`]).
    pub dissipation: super::dissipation::DissipationDerivatives,
}

/// Assemble the Hessian alone.
pub fn hessian(t: &Tissue) -> Hessian {
    assemble(&MODEL, t, None).0
}

/// Assemble Hessian, `Xi`, `d sigma/dr` and the affine modulus for `mode`.
pub fn second_derivatives(t: &Tissue, mode: StrainMode) -> SecondDerivatives {
    second_derivatives_of(&MODEL, t, mode)
}

/// [`second_derivatives`] of the terms `terms` alone (e.g. one term of the
/// model, see [`super::terms`]).
pub fn second_derivatives_of<T: EnergyTerm>(
    terms: &T,
    t: &Tissue,
    mode: StrainMode,
) -> SecondDerivatives {
    let (hessian, xi, d2e, g2) = assemble(terms, t, Some(mode));
    let g = mode.generator();
    let c = mode.virial_factor();
    let v = t.pbox.area();
    let mut ws = Workspace::new();
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    let (_, s) = energy_forces_stress_of(terms, t, &mut ws, &mut f);
    let stress = mode.conjugate_stress(&s);
    let mut dsigma_dr = vec![0.0; 2 * t.n_vertices()];
    for (vtx, fv) in f.iter().enumerate() {
        // G^T F
        let gtf = [
            g[0][0] * fv[0] + g[1][0] * fv[1],
            g[0][1] * fv[0] + g[1][1] * fv[1],
        ];
        for a in 0..2 {
            dsigma_dr[2 * vtx + a] = -(xi[2 * vtx + a] + gtf[a]) / (c * v);
        }
    }
    let trace_g = g[0][0] + g[1][1];
    SecondDerivatives {
        mode,
        hessian,
        xi,
        dsigma_dr,
        stress,
        affine_modulus: (d2e + g2) / (c * v) - trace_g * stress,
        volume: v,
        dissipation: super::dissipation::dissipation_derivatives(t, mode),
    }
}

/// The affine modulus `d sigma/de` of `mode` (see [`SecondDerivatives`]).
pub fn affine_modulus(t: &Tissue, mode: StrainMode) -> f64 {
    second_derivatives(t, mode).affine_modulus
}

fn assemble<T: EnergyTerm>(
    terms: &T,
    t: &Tissue,
    mode: Option<StrainMode>,
) -> (Hessian, Vec<f64>, f64, f64) {
    let n = 2 * t.n_vertices();
    let mut trip = Vec::new();
    let mut xi = vec![0.0; n];
    let mut d2e = 0.0;
    let mut g2 = 0.0;
    let g: Mat2 = mode.map(|m| m.generator()).unwrap_or([[0.0; 2]; 2]);
    let mut grad = [0.0; 2 * MAX_SIDES];
    let mut h = vec![0.0; 4 * MAX_SIDES * MAX_SIDES];
    let mut gq = [0.0; 2 * MAX_SIDES];
    for c in 0..t.n_cells() {
        let cc = CellCorners::gather(t, c);
        let m = cc.m;
        let nl = 2 * m;
        let p = &t.params;
        cc.energy_hessian(terms, p, c, &mut grad, &mut h);
        for i in 0..nl {
            let vi = 2 * cc.vertex[i / 2] as usize + i % 2;
            for j in 0..nl {
                let vj = 2 * cc.vertex[j / 2] as usize + j % 2;
                trip.push((vi, vj, h[i * nl + j]));
            }
        }
        if mode.is_some() {
            for k in 0..m {
                let d = mat_vec(&g, cc.q[k]);
                gq[2 * k] = d[0];
                gq[2 * k + 1] = d[1];
            }
            for i in 0..nl {
                let hg: f64 = (0..nl).map(|j| h[i * nl + j] * gq[j]).sum();
                xi[2 * cc.vertex[i / 2] as usize + i % 2] -= hg;
                d2e += gq[i] * hg;
            }
            let gg = crate::geometry::mat_mul(&g, &g);
            for k in 0..m {
                let d = mat_vec(&gg, cc.q[k]);
                g2 += grad[2 * k] * d[0] + grad[2 * k + 1] * d[1];
            }
        }
    }
    (Hessian::from_triplets(n, trip), xi, d2e, g2)
}

/// Orthonormal projection removing uniform translations: subtract the mean
/// x and mean y components of a vector of `2 n_vertices` degrees of freedom
/// (ordered `x0, y0, x1, y1, ...`).
pub fn remove_translations(v: &mut [f64]) {
    let n = (v.len() / 2).max(1) as f64;
    let mx = v.iter().step_by(2).sum::<f64>() / n;
    let my = v.iter().skip(1).step_by(2).sum::<f64>() / n;
    for (i, x) in v.iter_mut().enumerate() {
        *x -= [mx, my][i & 1];
    }
}
