//! The cumulative density of states of a large Hessian by the kernel
//! polynomial method (KPM): the number of non-trivial eigenvalues
//! `N(lambda)` below `lambda` without any eigendecomposition, in
//! `O(moments x vectors x nnz)` operations.
//!
//! # Method
//!
//! `H` is mapped onto `[-1, 1]` by `x = (lambda - c)/a` with the interval
//! `[lo, hi]` = `[-lower_margin g, g]`, `g` the Gershgorin bound of
//! `lambda_max`, `c = (hi + lo)/2`, `a = 1.01 (hi - lo)/2`. The Chebyshev
//! moments `mu_n = r^T T_n(H~) r` of `vectors` random vectors `r`
//! (Rademacher entries `+-1` from ChaCha8 seeded with `seed` and the
//! vector's index, projected onto the complement of the two uniform
//! translations, so that `E[mu_n] = Tr' T_n(H~)` over the `2 Nv - 2`
//! non-trivial modes) come from the three-term recurrence, two moments per
//! product (`mu_{2k} = 2 t_k.t_k - mu_0`, `mu_{2k+1} = 2 t_{k+1}.t_k -
//! mu_1`). With the Jackson kernel `g_n` the integrated density is
//! `N(x) = (1/pi) [mu_0 (pi - theta) - 2 sum_{n>=1} g_n mu_n sin(n theta)/n]`,
//! `theta = acos x`, i.e. the exact count convolved with a positive kernel
//! of width about `pi a sqrt(1 - x^2)/moments` in the bulk and
//! `a (pi/moments)^2/2` at the lower edge.
//!
//! # Errors of the estimate
//!
//! [`KpmCounts::stderr`] is the standard error of the mean over the random
//! vectors (the statistical error of the trace estimate, about
//! `sqrt(2 N/vectors)`). The kernel's smoothing is a bias on top of it,
//! zero where the exact count is flat over a few kernel widths; modes of
//! a state below `lo` (a saddle) lie outside the expansion and make the
//! result meaningless, so the interval's lower end is reported.

use super::lowest_modes::gershgorin_bound;
use super::{remove_translations, RheologyError};
use crate::model::Hessian;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Parameters of [`kpm_counts`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KpmOptions {
    /// Chebyshev moments (default 2000, at least 2, at most 10^6).
    pub moments: usize,
    /// Random vectors (default 20, at least 2, at most 10^5).
    pub vectors: usize,
    /// Seed of the random vectors (default 1).
    pub seed: u64,
    /// Lower end of the expansion interval below 0, relative to the
    /// Gershgorin bound (default 1e-6; finite, `>= 0`, `< 1`).
    pub lower_margin: f64,
}

impl Default for KpmOptions {
    fn default() -> Self {
        KpmOptions {
            moments: 2000,
            vectors: 20,
            seed: 1,
            lower_margin: 1e-6,
        }
    }
}

/// The KPM estimate of the cumulative count of non-trivial eigenvalues.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KpmCounts {
    /// Where the count is evaluated (`K A0`).
    pub lambda: Vec<f64>,
    /// Estimated number of non-trivial eigenvalues `<= lambda`.
    pub count: Vec<f64>,
    /// Standard error of each count over the random vectors.
    pub stderr: Vec<f64>,
    /// Non-trivial modes (`2 Nv - 2`).
    pub modes: usize,
    /// The expansion interval `[lo, hi]` (`K A0`).
    pub interval: [f64; 2],
    /// Moments used.
    pub moments: usize,
    /// Random vectors used.
    pub vectors: usize,
}

fn check(opts: &KpmOptions, n: usize, lambda: &[f64]) -> Result<(), RheologyError> {
    if n < 4 {
        return Err(RheologyError::BadParameter(
            "need at least two vertices".into(),
        ));
    }
    if !(2..=1_000_000).contains(&opts.moments) {
        return Err(RheologyError::BadParameter(format!(
            "KPM moments {} must be in 2..=1000000",
            opts.moments
        )));
    }
    if !(2..=100_000).contains(&opts.vectors) {
        return Err(RheologyError::BadParameter(format!(
            "KPM random vectors {} must be in 2..=100000",
            opts.vectors
        )));
    }
    if !(opts.lower_margin.is_finite() && (0.0..1.0).contains(&opts.lower_margin)) {
        return Err(RheologyError::BadParameter(format!(
            "KPM lower margin {} must be in [0, 1)",
            opts.lower_margin
        )));
    }
    if let Some(l) = lambda.iter().find(|l| !l.is_finite()) {
        return Err(RheologyError::BadParameter(format!(
            "KPM evaluation point {l} must be finite"
        )));
    }
    Ok(())
}

/// Jackson kernel coefficients `g_0 .. g_{m-1}`.
pub fn jackson(m: usize) -> Vec<f64> {
    let q = std::f64::consts::PI / (m as f64 + 1.0);
    (0..m)
        .map(|n| {
            let nf = n as f64;
            ((m as f64 - nf + 1.0) * (q * nf).cos() + (q * nf).sin() / q.tan()) / (m as f64 + 1.0)
        })
        .collect()
}

/// The integrated density `N(x)` of damped moments `g_n mu_n` at `x` in
/// `[-1, 1]` (module docs).
pub fn integrated(damped: &[f64], x: f64) -> f64 {
    let theta = x.clamp(-1.0, 1.0).acos();
    let mut s = damped[0] * (std::f64::consts::PI - theta);
    for (n, m) in damped.iter().enumerate().skip(1) {
        s -= 2.0 * m * (n as f64 * theta).sin() / n as f64;
    }
    s / std::f64::consts::PI
}

/// Chebyshev moments `r^T T_n(H~) r` of one vector, `H~ = (H - c)/a`.
fn moments_of(h: &Hessian, r: &[f64], c: f64, a: f64, m: usize) -> Vec<f64> {
    let scaled = |v: &[f64]| -> Vec<f64> {
        let mut y = h.mul_vec(v);
        y.iter_mut().zip(v).for_each(|(y, x)| *y = (*y - c * x) / a);
        // round-off must not bring the translations back
        remove_translations(&mut y);
        y
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut mu = vec![0.0; m];
    let mut prev = r.to_vec();
    let mut cur = scaled(r);
    mu[0] = dot(r, r);
    if m > 1 {
        mu[1] = dot(&cur, r);
    }
    // t_k = prev, t_{k+1} = cur, for k = 0, 1, ...
    let mut k = 0;
    loop {
        // mu_{2k} = 2 t_k.t_k - mu_0 (k >= 1), mu_{2k+1} = 2 t_{k+1}.t_k - mu_1
        if k >= 1 && 2 * k < m {
            mu[2 * k] = 2.0 * dot(&prev, &prev) - mu[0];
        }
        if k >= 1 && 2 * k + 1 < m {
            mu[2 * k + 1] = 2.0 * dot(&cur, &prev) - mu[1];
        }
        if 2 * k + 2 >= m {
            break;
        }
        let mut next = scaled(&cur);
        next.iter_mut()
            .zip(&prev)
            .for_each(|(n, p)| *n = 2.0 * *n - p);
        prev = cur;
        cur = next;
        k += 1;
    }
    mu
}

/// The KPM estimate of the number of non-trivial eigenvalues of `h` at or
/// below each of `lambda` (`K A0`; module docs).
pub fn kpm_counts(
    h: &Hessian,
    lambda: &[f64],
    opts: &KpmOptions,
) -> Result<KpmCounts, RheologyError> {
    let n = h.n;
    check(opts, n, lambda)?;
    let hi = gershgorin_bound(h);
    if !(hi.is_finite() && hi > 0.0) {
        return Err(RheologyError::BadParameter(format!(
            "the Hessian has no finite non-zero entries (Gershgorin bound {hi})"
        )));
    }
    let lo = -opts.lower_margin * hi;
    let c = 0.5 * (hi + lo);
    let a = 1.01 * 0.5 * (hi - lo);
    let m = opts.moments;
    let g = jackson(m);
    let per_vector: Vec<Vec<f64>> = (0..opts.vectors)
        .into_par_iter()
        .map(|v| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed);
            rng.set_stream(v as u64);
            let mut r: Vec<f64> = (0..n)
                .map(|_| if rng.gen::<bool>() { 1.0 } else { -1.0 })
                .collect();
            remove_translations(&mut r);
            let mu = moments_of(h, &r, c, a, m);
            let damped: Vec<f64> = mu.iter().zip(&g).map(|(x, g)| x * g).collect();
            lambda
                .iter()
                .map(|&l| integrated(&damped, (l - c) / a))
                .collect()
        })
        .collect();
    let rn = opts.vectors as f64;
    let mut count = Vec::with_capacity(lambda.len());
    let mut stderr = Vec::with_capacity(lambda.len());
    for i in 0..lambda.len() {
        let mean = per_vector.iter().map(|v| v[i]).sum::<f64>() / rn;
        let var = per_vector
            .iter()
            .map(|v| (v[i] - mean).powi(2))
            .sum::<f64>()
            / (rn - 1.0);
        count.push(mean);
        stderr.push((var / rn).sqrt());
    }
    if count.iter().chain(&stderr).any(|x| !x.is_finite()) {
        return Err(RheologyError::BadParameter(
            "the KPM estimate is not finite (non-finite Hessian entries?)".into(),
        ));
    }
    Ok(KpmCounts {
        lambda: lambda.to_vec(),
        count,
        stderr,
        modes: n - 2,
        interval: [lo, hi],
        moments: m,
        vectors: opts.vectors,
    })
}
