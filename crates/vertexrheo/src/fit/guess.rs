//! Data-derived initial guesses for the fits.
//!
//! Ingredients, the limits the data fix: the low- and high-frequency
//! plateaus of `G'` (first and last positive storage values, `G'(0)` and
//! `G'(inf)` of the model), the positions and heights of the loss peaks
//! (interior local maxima of `G''`; a Maxwell element of time `tau` peaks at
//! `omega = 1/tau` with height `E/2`), the frequency where `G'` is half-way
//! between its plateaus, the low-frequency slope `G''/omega` (the total
//! viscosity of a fluid, `eta1` of an SLS), and, for several sets of trial
//! relaxation times, the spring constants from the linear least-squares
//! problem that remains once the times are fixed (`G*` is linear in the
//! `E`), weighted as the objective of [`super::lm`] (residuals over `|G*|`).
//!
//! Multi-start: the SLS starts from the plateaus with the time of the loss
//! peak and of the half-way point of `G'`, and from `G'(0)` with the
//! element's `E1` set by the peak height (`2 G''_max`); the Burgers from
//! `G'(inf)` split so that the fast element carries the loss peak, the slow
//! one the low-frequency viscosity; every model from the three sets of
//! trial times. [`super::lm`] also perturbs each start.
//!
//! Jeffreys models (a base model with a parallel dashpot `eta_inf`): the
//! dashpot is what the data fix at high frequency, where `G''/omega ->
//! eta_inf`. Starts for `eta_inf` (`dashpot_starts`): through the two
//! highest frequencies with positive loss, `G'' = a/omega + eta_inf omega`
//! (the `1/omega` tail of the elements plus the dashpot); `G''/omega` at the
//! highest of them (the upper estimate, tail included); and `eta_inf`
//! negligible (`1e-4 G_max/omega_max`, for data without one). For each, the
//! base model's starts are taken from the data with `i omega eta_inf`
//! subtracted from `G*`.

use super::csv::ModuliData;
use super::models::Model;
use nalgebra::{DMatrix, DVector};

/// Summary statistics of a data set used by the guesses.
struct Features {
    w_min: f64,
    w_max: f64,
    gp_lo: Option<f64>,
    gp_hi: f64,
    /// Frequencies of interior loss maxima, by decreasing height.
    peaks: Vec<f64>,
    /// Height of the highest interior loss maximum.
    peak_height: Option<f64>,
    /// Frequency at which `G'` crosses the mean of its plateaus.
    w_half: Option<f64>,
    /// `G''/omega` at the lowest frequency with positive loss.
    eta_lo: Option<f64>,
    /// `(omega, G'')` of the two lowest positive loss points.
    low_loss: Vec<(f64, f64)>,
    floor: f64,
}

fn features(d: &ModuliData) -> Features {
    let n = d.len();
    let gp_pos: Vec<f64> = d.storage.iter().copied().filter(|&g| g > 0.0).collect();
    let gmax = d
        .storage
        .iter()
        .chain(&d.loss)
        .fold(0.0f64, |a, &b| a.max(b))
        .max(f64::MIN_POSITIVE);
    let mut peaks: Vec<(f64, f64)> = (1..n.saturating_sub(1))
        .filter(|&i| d.loss[i] > 0.0 && d.loss[i] > d.loss[i - 1] && d.loss[i] >= d.loss[i + 1])
        .map(|i| (d.loss[i], d.omega[i]))
        .collect();
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let low_loss: Vec<(f64, f64)> = (0..n)
        .filter(|&i| d.loss[i] > 0.0)
        .take(2)
        .map(|i| (d.omega[i], d.loss[i]))
        .collect();
    let gp_lo = gp_pos.first().copied();
    let gp_hi = gp_pos.last().copied().unwrap_or(gmax);
    let w_half = gp_lo.and_then(|lo| {
        let mid = 0.5 * (lo + gp_hi);
        (1..n)
            .find(|&i| d.storage[i - 1] < mid && d.storage[i] >= mid)
            .map(|i| (d.omega[i - 1] * d.omega[i]).sqrt())
    });
    Features {
        w_min: d.omega[0],
        w_max: d.omega[n - 1],
        gp_lo,
        gp_hi,
        peak_height: peaks.first().map(|p| p.0),
        w_half,
        peaks: peaks.into_iter().map(|p| p.1).collect(),
        eta_lo: low_loss.first().map(|&(w, g)| g / w),
        low_loss,
        floor: 1e-4 * gmax,
    }
}

/// `n` log-uniform times `1/omega` over `[w_lo, w_hi]`, slowest first.
fn log_uniform_taus(w_lo: f64, w_hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (w_lo.ln(), w_hi.ln());
    (0..n)
        .map(|k| 1.0 / (a + (k as f64 + 0.5) / n as f64 * (b - a)).exp())
        .collect()
}

/// Peak times first, completed greedily from a log-uniform grid.
fn peak_taus(f: &Features, n: usize) -> Vec<f64> {
    let mut taus: Vec<f64> = f.peaks.iter().take(n).map(|w| 1.0 / w).collect();
    let grid = log_uniform_taus(f.w_min, f.w_max, 2 * n + 1);
    while taus.len() < n {
        let dist = |t: f64| {
            taus.iter()
                .map(|s| (t / s).ln().abs())
                .fold(f64::INFINITY, f64::min)
        };
        let best = grid
            .iter()
            .copied()
            .max_by(|a, b| dist(*a).total_cmp(&dist(*b)))
            .expect("grid is non-empty");
        taus.push(best);
    }
    taus
}

/// Spring constants for fixed times by linear least squares with the
/// residuals of the objective (over `|G*|` of each frequency).
fn springs_for_taus(
    d: &ModuliData,
    taus: &[f64],
    spring: bool,
    floor: f64,
) -> (Option<f64>, Vec<f64>) {
    let o = usize::from(spring);
    let ncol = taus.len() + o;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rhs = Vec::new();
    for i in 0..d.len() {
        let w = d.omega[i];
        let scale = d.storage[i].hypot(d.loss[i]);
        if scale.is_nan() || scale <= 0.0 {
            continue;
        }
        if d.storage[i] > 0.0 {
            let mut r = vec![0.0; ncol];
            if spring {
                r[0] = 1.0;
            }
            for (k, t) in taus.iter().enumerate() {
                r[o + k] = super::models::maxwell_element(1.0, *t, w).0;
            }
            rows.push(r.into_iter().map(|v| v / scale).collect());
            rhs.push(d.storage[i] / scale);
        }
        if d.loss[i] > 0.0 {
            let mut r = vec![0.0; ncol];
            for (k, t) in taus.iter().enumerate() {
                r[o + k] = super::models::maxwell_element(1.0, *t, w).1;
            }
            rows.push(r.into_iter().map(|v| v / scale).collect());
            rhs.push(d.loss[i] / scale);
        }
    }
    let a = DMatrix::from_fn(rows.len(), ncol, |i, j| rows[i][j]);
    let b = DVector::from_vec(rhs);
    let x = a
        .svd(true, true)
        .solve(&b, 1e-12)
        .map(|v| v.iter().copied().collect::<Vec<f64>>())
        .unwrap_or_else(|_| vec![floor; ncol]);
    let clamp = |v: f64| if v.is_finite() && v > floor { v } else { floor };
    let e: Vec<f64> = x.iter().skip(o).map(|&v| clamp(v)).collect();
    (spring.then(|| clamp(x[0])), e)
}

/// Assemble a spring–dashpot parameter vector in the model's order.
fn assemble(model: &Model, spring: Option<f64>, e: &[f64], taus: &[f64]) -> Vec<f64> {
    let lay = model.layout().expect("spring-dashpot model");
    let mut p = vec![0.0; model.n_params()];
    if let (Some(i), Some(v)) = (lay.spring, spring) {
        p[i] = v;
    }
    for (k, &(ie, ieta)) in lay.elements.iter().enumerate() {
        p[ie] = e[k];
        p[ieta] = e[k] * taus[k];
    }
    p
}

/// Starts of the parallel dashpot `eta_inf` (see module docs).
fn dashpot_starts(d: &ModuliData, floor: f64) -> Vec<f64> {
    let w_max = d.omega[d.len() - 1];
    let mut out = Vec::new();
    let hi: Vec<(f64, f64)> = (0..d.len())
        .rev()
        .filter(|&i| d.loss[i] > 0.0)
        .take(2)
        .map(|i| (d.omega[i], d.loss[i]))
        .collect();
    if let [(w2, g2), (w1, g1)] = hi[..] {
        let eta = (g2 * w2 - g1 * w1) / (w2 * w2 - w1 * w1);
        if eta.is_finite() && eta > 0.0 {
            out.push(eta);
        }
    }
    if let Some(&(w, g)) = hi.first() {
        out.push(g / w);
    }
    out.push(floor / w_max);
    out
}

/// Initial guesses (physical parameters) for `model` on `data`.
pub(crate) fn initial_guesses(model: &Model, data: &ModuliData) -> Vec<Vec<f64>> {
    let f = features(data);
    let mut out = Vec::new();
    if let Some(base) = model.base() {
        for eta in dashpot_starts(data, f.floor) {
            let rest = ModuliData {
                omega: data.omega.clone(),
                storage: data.storage.clone(),
                loss: (0..data.len())
                    .map(|i| data.loss[i] - data.omega[i] * eta)
                    .collect(),
            };
            for mut g in initial_guesses(&base, &rest) {
                g.push(eta);
                out.push(g);
            }
        }
        return out;
    }
    if *model == Model::Fractional {
        let e2 = f.gp_lo.unwrap_or(f.floor).max(f.floor);
        let e1 = (f.gp_hi - e2).max(f.floor);
        let tau = f
            .peaks
            .first()
            .map_or(1.0 / (f.w_min * f.w_max).sqrt(), |w| 1.0 / w);
        let mut alphas = vec![0.5, 0.8];
        if let [(w0, g0), (w1, g1)] = f.low_loss[..] {
            alphas.insert(0, ((g1 / g0).ln() / (w1 / w0).ln()).clamp(0.2, 0.95));
        }
        for a in alphas {
            out.push(vec![e1, e2, e1 * tau.powf(a), a]);
        }
        return out;
    }
    let lay = model.layout().expect("spring-dashpot model");
    let n = lay.elements.len();
    let spring = lay.spring.is_some();
    let decade = 10.0;
    for taus in [
        peak_taus(&f, n),
        log_uniform_taus(f.w_min, f.w_max, n),
        log_uniform_taus(f.w_min / decade, f.w_max * decade, n),
    ] {
        let (e0, e) = springs_for_taus(data, &taus, spring, f.floor);
        out.push(assemble(model, e0, &e, &taus));
    }
    // Plateau guesses: SLS-like (solid) and Burgers-like (fluid).
    if spring && n == 1 {
        let e2 = f.gp_lo.unwrap_or(f.floor).max(f.floor);
        let e1 = (f.gp_hi - e2).max(f.floor);
        let eta1 = match f.peaks.first() {
            Some(w) => e1 / w,
            None => f.eta_lo.unwrap_or(e1 / f.w_min),
        };
        let tau = eta1 / e1;
        out.push(assemble(model, Some(e2), &[e1], &[tau]));
        if let Some(w) = f.w_half {
            out.push(assemble(model, Some(e2), &[e1], &[1.0 / w]));
        }
        if let Some(h) = f.peak_height {
            out.push(assemble(model, Some(e2), &[(2.0 * h).max(f.floor)], &[tau]));
        }
    }
    if !spring && n == 2 {
        if let (Some(eta), Some(&(w0, _))) = (f.eta_lo, f.low_loss.first()) {
            let gp0 = data
                .storage
                .iter()
                .copied()
                .find(|&g| g > 0.0)
                .unwrap_or(f.floor);
            let e1 = within(eta * eta * w0 * w0 / gp0, f.floor, f.gp_hi);
            let e2 = (f.gp_hi - e1).max(f.floor);
            let tau2 = f.peaks.iter().copied().fold(f.w_min, f64::max).recip();
            let tau1 = (eta / e1).max(tau2);
            out.push(assemble(model, None, &[e1, e2], &[tau1, tau2]));
            // the fast element carries the loss peak, the slow one the
            // rest of G'(inf) and of the viscosity
            if let (Some(h), Some(&wp)) = (f.peak_height, f.peaks.first()) {
                let e2 = within(2.0 * h, f.floor, 0.9 * f.gp_hi);
                let e1 = (f.gp_hi - e2).max(f.floor);
                let tau2 = 1.0 / wp;
                let tau1 = ((eta - e2 * tau2) / e1).max(10.0 * tau2);
                out.push(assemble(model, None, &[e1, e2], &[tau1, tau2]));
            }
        }
    }
    out
}

/// `v` limited to `[lo, hi]`, `lo` winning when `hi < lo` (the floor of
/// the springs, `1e-4 max |G*|`, exceeds `G'(inf)` when the loss dominates,
/// as with a large parallel dashpot; `f64::clamp` would panic).
fn within(v: f64, lo: f64, hi: f64) -> f64 {
    v.min(hi).max(lo)
}
