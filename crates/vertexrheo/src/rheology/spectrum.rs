//! Normal modes of the Hessian and the exact discrete relaxation spectrum
//! (SI "Spectrum of the normal modes").
//!
//! # Translations
//!
//! The two uniform translations are exact null vectors of the Hessian (the
//! forces of every cell sum to zero for any configuration). They are removed
//! exactly: the Hessian is restricted to the orthogonal complement of the
//! translations through an explicit orthonormal (Helmert) basis, applied in
//! `O(n)` per vector, and only the reduced `(2 Nv - 2)`-dimensional matrix
//! is diagonalised. `eigenvalues` lists the reduced spectrum plus two exact
//! zeros for the translations.
//!
//! # Zero modes and phase
//!
//! A non-trivial eigenvalue is a zero mode when `|lambda| <= tol *
//! lambda_max` with relative tolerance `tol` (default `1e-8`): eigen-solver
//! round-off is `~1e-13 lambda_max`, and at a FIRE minimum relaxed to forces
//! `1e-12` the residual tensions shift exact zero modes by `~1e-12`. Genuine
//! soft modes of the hexagonal solid vanish linearly at `p_c`
//! (`lambda_min ~ 0.1 (p_c - p0)`: `4e-5` at `p0 = 3.722`), so the
//! classification is unambiguous except within `~1e-6` of `p_c`; the
//! tolerance is an option (`--zero-tolerance` of `vertexrheo spectrum`).
//! Phase: `fluid` when there are non-trivial zero modes, `unstable` when an
//! eigenvalue is below `-tol lambda_max` (a saddle, e.g. the regular
//! hexagon above `p_c`), else `solid`.
//!
//! A zero mode with a non-zero coupling `(Xi . v)^2` would make the response
//! diverge as `1/omega`. The zero-mode space's total coupling
//! `|P_0 Xi|^2 / |Xi|^2` is reported; when it is below the coupling
//! tolerance (default `1e-16`, round-off of the eigenvectors and of the
//! residual forces) the zero modes are dropped from the modal sums,
//! otherwise they are kept with their actual eigenvalues and
//! `zero_modes_coupled` is set.
//!
//! # Relaxation spectrum
//!
//! `G*(omega) = A - sum_n g_n / (1 + i omega tau_n)` with `tau_n =
//! gamma / lambda_n` (time `gamma/(K A0)`) and weights
//! `g_n = -(dsigma/dr . v_n)(Xi . v_n) / lambda_n` (`K A0`), which at force
//! balance is `(Xi . v_n)^2 / (c V lambda_n) >= 0`. The equilibrium
//! modulus is `G(0) = A - sum_n g_n`.

use super::shift::Shift;
use super::{RheologyError, C64};
use crate::geometry::StrainMode;
use crate::model::{second_derivatives, Hessian, SecondDerivatives};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Options of the mode analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpectrumOptions {
    /// Zero-mode tolerance relative to the largest eigenvalue (default 1e-8).
    pub zero_tolerance: f64,
    /// Largest `|P_0 Xi|^2 / |Xi|^2` for which zero modes count as
    /// decoupled (default 1e-16).
    pub coupling_tolerance: f64,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        SpectrumOptions {
            zero_tolerance: 1e-8,
            coupling_tolerance: 1e-16,
        }
    }
}

/// Mechanical phase read off the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// No zero modes besides translations, no negative eigenvalues.
    Solid,
    /// Non-trivial zero modes.
    Fluid,
    /// A negative eigenvalue (saddle point).
    Unstable,
}

/// One normal mode (translations excluded): `H v = lambda (D/gamma) v`,
/// `v^T (D/gamma) v = 1` (with substrate friction alone an eigenvector of
/// `H`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Eigenvalue `lambda` (`K A0`); relaxation rate `lambda/gamma`.
    pub lambda: f64,
    /// `Xi . v` (`K A0^{3/2}`).
    pub xi: f64,
    /// `dsigma/dr . v` (`K A0 / sqrt(A0)`).
    pub dsigma: f64,
    /// `beta . v`, the strain-rate coupling of the internal dissipation
    /// (0 for substrate friction alone).
    pub beta: f64,
    /// `d . v`, the dissipative stress of the mode's velocity.
    pub rate_stress: f64,
    /// Classified as a zero mode.
    pub zero: bool,
}

/// Normal-mode analysis of a tissue for one strain mode.
#[derive(Debug, Clone, Serialize)]
pub struct Spectrum {
    /// Strain mode of the couplings.
    pub mode: StrainMode,
    /// All `2 Nv` eigenvalues in ascending order (`K A0`), translations as
    /// exact zeros: of the Hessian with substrate friction alone, of
    /// `H v = lambda (D/gamma) v` with internal dissipation (same signs and
    /// zeros, by Sylvester's law of inertia; [`Spectrum::dos`] then counts
    /// these).
    pub eigenvalues: Vec<f64>,
    /// Number of translation modes removed (2).
    pub translation_modes: usize,
    /// `max |H t| / max|H_ij|` over the unit translations `t` (round-off check).
    pub translation_residual: f64,
    /// Number of non-trivial zero modes.
    pub zero_modes: usize,
    /// Absolute zero-mode tolerance `tol * lambda_max` (`K A0`).
    pub zero_mode_tolerance: f64,
    /// Relative zero-mode tolerance used.
    pub zero_mode_relative_tolerance: f64,
    /// Smallest eigenvalue that is neither a translation nor a zero mode.
    pub lambda_min_nontrivial: Option<f64>,
    /// Phase.
    pub phase: Phase,
    /// `|P_0 Xi|^2 / |Xi|^2`: coupling of the zero-mode space to the strain
    /// (0 without zero modes or when `Xi = 0`).
    pub zero_mode_coupling: f64,
    /// Whether that coupling exceeds the coupling tolerance (then the
    /// response diverges as `1/omega`).
    pub zero_modes_coupled: bool,
    /// Affine modulus `A` (`K A0`).
    pub affine_modulus: f64,
    /// Friction `gamma`.
    pub friction: f64,
    /// The dissipation the modes refer to.
    pub dissipation: crate::model::Dissipation,
    /// Affine viscosity `eta_a` of the internal dissipation (`gamma0`).
    pub affine_viscosity: f64,
    /// The modes (translations excluded), ascending in `lambda`.
    #[serde(skip)]
    pub modes: Vec<Mode>,
}

/// Apply `Q^T` of the Helmert basis to a vector of `m` values: `m - 1`
/// coefficients, orthonormal basis of the complement of `(1, ..., 1)`.
pub(crate) fn helmert_t(x: &[f64], out: &mut [f64]) {
    let mut s = 0.0;
    for k in 1..x.len() {
        s += x[k - 1];
        let kf = k as f64;
        out[k - 1] = (s - kf * x[k]) / (kf * (kf + 1.0)).sqrt();
    }
}

/// `Q^T v` for a dof vector `[x0, y0, x1, y1, ...]`: x coefficients, then y.
fn reduce(v: &[f64]) -> Vec<f64> {
    let m = v.len() / 2;
    let xs: Vec<f64> = v.iter().step_by(2).copied().collect();
    let ys: Vec<f64> = v.iter().skip(1).step_by(2).copied().collect();
    let mut out = vec![0.0; 2 * (m - 1)];
    helmert_t(&xs, &mut out[..m - 1]);
    helmert_t(&ys, &mut out[m - 1..]);
    out
}

/// `Q^T H Q` (dense, size `2 Nv - 2`).
fn reduced_hessian(h: &Hessian) -> faer::Mat<f64> {
    let n = h.n;
    let r = n - 2;
    // M = Q^T H (rows of H Q^T...): column c of H reduced, stored as row c of m1
    let mut m1 = faer::Mat::<f64>::zeros(n, r);
    let mut col = vec![0.0; n];
    for c in 0..n {
        col.iter_mut().for_each(|x| *x = 0.0);
        for k in h.col_ptr[c]..h.col_ptr[c + 1] {
            col[h.row_idx[k]] = h.values[k];
        }
        let red = reduce(&col);
        for (j, v) in red.iter().enumerate() {
            m1[(c, j)] = *v; // (Q^T H)^T = H Q, row c
        }
    }
    // m1 = H Q (n x r); now Q^T m1
    let mut out = faer::Mat::<f64>::zeros(r, r);
    for j in 0..r {
        for (i, c) in col.iter_mut().enumerate() {
            *c = m1[(i, j)];
        }
        let red = reduce(&col);
        for (i, v) in red.iter().enumerate() {
            out[(i, j)] = *v;
        }
    }
    out
}

impl Spectrum {
    /// Normal modes of `t` with couplings to strain `mode`.
    pub fn compute(
        t: &Tissue,
        mode: StrainMode,
        opts: &SpectrumOptions,
    ) -> Result<Self, RheologyError> {
        let sd = second_derivatives(t, mode);
        Self::from_second_derivatives(&sd, opts)
    }

    /// Normal modes from precomputed second derivatives.
    pub fn from_second_derivatives(
        sd: &SecondDerivatives,
        opts: &SpectrumOptions,
    ) -> Result<Self, RheologyError> {
        let diss = &sd.dissipation;
        let friction = diss.params.friction;
        diss.params
            .validate()
            .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
        for (name, v) in [
            ("zero-mode tolerance", opts.zero_tolerance),
            ("coupling tolerance", opts.coupling_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(RheologyError::BadParameter(format!(
                    "{name} {v} must be finite and >= 0"
                )));
            }
        }
        let h = &sd.hessian;
        if h.n < 4 {
            return Err(RheologyError::BadParameter(
                "need at least two vertices".into(),
            ));
        }
        let hmax = h.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut tres: f64 = 0.0;
        for a in 0..2 {
            let tv: Vec<f64> = (0..h.n)
                .map(|i| if i % 2 == a { 1.0 } else { 0.0 })
                .collect();
            let ht = h.mul_vec(&tv);
            tres = tres.max(ht.iter().fold(0.0f64, |m, v| m.max(v.abs())));
        }
        let mut hr = reduced_hessian(h);
        let mut xr = reduce(&sd.xi);
        let mut dr = reduce(&sd.dsigma_dr);
        let mut br = reduce(&diss.beta);
        let mut sr = reduce(&diss.stress_rate);
        if !diss.is_substrate_only() {
            // H v = lambda (D/gamma) v with D/gamma = L L^T: the symmetric
            // problem L^-1 H L^-T y = lambda y, v = L^-T y, and every
            // projection c . v = (L^-1 c) . y
            let l = scaled_dissipation_factor(&diss.internal, friction)?;
            let lv = l.as_ref();
            use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
            solve_lower_triangular_in_place(lv, hr.as_mut(), faer::Par::Seq);
            let mut m = hr.transpose().to_owned();
            solve_lower_triangular_in_place(lv, m.as_mut(), faer::Par::Seq);
            hr = m;
            for v in [&mut xr, &mut dr, &mut br, &mut sr] {
                let mut col = faer::Mat::<f64>::from_fn(v.len(), 1, |i, _| v[i]);
                solve_lower_triangular_in_place(lv, col.as_mut(), faer::Par::Seq);
                for (i, x) in v.iter_mut().enumerate() {
                    *x = col[(i, 0)];
                }
            }
        }
        let evd = hr
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|e| RheologyError::Eigen(format!("{e:?}")))?;
        let s = evd.S().column_vector();
        let u = evd.U();
        let r = h.n - 2;
        let lambda_max = (0..r).map(|i| s[i].abs()).fold(0.0f64, f64::max);
        let tol = opts.zero_tolerance * lambda_max;
        let mut modes = Vec::with_capacity(r);
        for i in 0..r {
            let (mut xv, mut dv, mut bv, mut sv) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..r {
                xv += u[(k, i)] * xr[k];
                dv += u[(k, i)] * dr[k];
                bv += u[(k, i)] * br[k];
                sv += u[(k, i)] * sr[k];
            }
            modes.push(Mode {
                lambda: s[i],
                xi: xv,
                dsigma: dv,
                beta: bv,
                rate_stress: sv,
                zero: s[i].abs() <= tol,
            });
        }
        modes.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
        let zero_modes = modes.iter().filter(|m| m.zero).count();
        // |Xi|^2 in the metric of the modes (the plain |Xi|^2 with
        // substrate friction alone)
        let xi2: f64 = if diss.is_substrate_only() {
            sd.xi.iter().map(|x| x * x).sum()
        } else {
            xr.iter().map(|x| x * x).sum()
        };
        let p0xi: f64 = modes.iter().filter(|m| m.zero).map(|m| m.xi * m.xi).sum();
        let zero_mode_coupling = if xi2 > 0.0 { p0xi / xi2 } else { 0.0 };
        let zero_modes_coupled = zero_mode_coupling > opts.coupling_tolerance;
        let lambda_min_nontrivial = modes.iter().find(|m| !m.zero).map(|m| m.lambda);
        let phase = classify(modes.iter().map(|m| m.lambda), tol);
        let mut eigenvalues: Vec<f64> = modes.iter().map(|m| m.lambda).collect();
        eigenvalues.extend([0.0, 0.0]);
        eigenvalues.sort_by(f64::total_cmp);
        Ok(Spectrum {
            mode: sd.mode,
            eigenvalues,
            translation_modes: 2,
            translation_residual: if hmax > 0.0 { tres / hmax } else { 0.0 },
            zero_modes,
            zero_mode_tolerance: tol,
            zero_mode_relative_tolerance: opts.zero_tolerance,
            lambda_min_nontrivial,
            phase,
            zero_mode_coupling,
            zero_modes_coupled,
            affine_modulus: sd.affine_modulus,
            friction,
            dissipation: diss.params,
            affine_viscosity: diss.affine_viscosity,
            modes,
        })
    }

    /// Modes entering the response: all but zero modes that are decoupled.
    fn active(&self) -> impl Iterator<Item = &Mode> + '_ {
        let keep_zero = self.zero_modes_coupled;
        self.modes.iter().filter(move |m| keep_zero || !m.zero)
    }

    /// Decoupled zero modes: they relax no stress but, with internal
    /// dissipation, carry the strain-rate coupling (`lambda = Xi . v = 0`).
    fn floppy(&self) -> impl Iterator<Item = &Mode> + '_ {
        let keep_zero = self.zero_modes_coupled;
        self.modes.iter().filter(move |m| !keep_zero && m.zero)
    }

    /// `A + eta_a s + sum_n (p dsigma_n + zeta d_n)(Xi_n - s beta_n) /
    /// (lambda_n + gamma zeta)` (see [`super::shift::Shift`]).
    pub fn response(&self, shift: &Shift) -> C64 {
        let Shift {
            zeta,
            rate,
            prefactor,
        } = *shift;
        let gz = zeta * self.friction;
        let mut sum = C64::new(0.0, 0.0);
        for m in self.active() {
            let left = prefactor * m.dsigma + zeta * m.rate_stress;
            let right = C64::new(m.xi, 0.0) - rate * m.beta;
            sum += left * right / (C64::new(m.lambda, 0.0) + gz);
        }
        for m in self.floppy() {
            sum -= rate * (m.rate_stress * m.beta / self.friction);
        }
        C64::new(self.affine_modulus, 0.0) + rate * self.affine_viscosity + sum
    }

    /// Continuous-time complex modulus `G*(omega)` (`K A0`).
    pub fn modulus(&self, omega: f64) -> C64 {
        self.response(&Shift::continuous(omega))
    }

    /// Exact steady-state modulus of the discrete protocol with time step
    /// `dt`, sampled after the step ([`Shift::discrete`]).
    pub fn modulus_dt(&self, omega: f64, dt: f64) -> C64 {
        self.modulus_discrete(omega, dt, super::SampleOrder::After)
    }

    /// Exact steady-state modulus of the discrete protocol with time step
    /// `dt` and sampling order `order` ([`Shift::discrete`]).
    pub fn modulus_discrete(&self, omega: f64, dt: f64, order: super::SampleOrder) -> C64 {
        self.response(&Shift::discrete(omega, dt, order))
    }

    /// Discrete relaxation spectrum `(tau_n, g_n)` of the modes entering the
    /// response (zero modes only when coupled; their `tau` is then huge or
    /// of either sign): `G* = G_eq + i omega eta_inf + sum_n g_n i omega
    /// tau_n / (1 + i omega tau_n)`, each mode a spring `g_n` in series
    /// with a dashpot `g_n tau_n` ([`Spectrum::elements`]). With
    /// `r = lambda/gamma`,
    /// `g_n = -(dsigma_n - r d_n)(Xi_n + r beta_n) / lambda_n`, which is
    /// `-dsigma_n Xi_n / lambda_n = (Xi_n)^2/(c V lambda_n)` for substrate
    /// friction alone.
    pub fn relaxation_spectrum(&self) -> Vec<(f64, f64)> {
        self.active()
            .map(|m| {
                let r = m.lambda / self.friction;
                let g = -(m.dsigma - r * m.rate_stress) * (m.xi + r * m.beta) / m.lambda;
                (self.friction / m.lambda, g)
            })
            .collect()
    }

    /// The modes as the discrete schemes of the step-strain and creep
    /// protocols use them: `(lambda, Xi_n, dsigma_n, beta_n, d_n)` of every
    /// mode, with the eigenvalue and both elastic couplings of a decoupled
    /// zero mode set to exactly 0 (no restoring force, no elastic coupling).
    pub fn discrete_modes(&self) -> Vec<[f64; 5]> {
        self.modes
            .iter()
            .map(|m| {
                if m.zero && !self.zero_modes_coupled {
                    [0.0, 0.0, 0.0, m.beta, m.rate_stress]
                } else {
                    [m.lambda, m.xi, m.dsigma, m.beta, m.rate_stress]
                }
            })
            .collect()
    }

    /// High-frequency viscosity `eta_inf = lim G''/omega` (`gamma0`):
    /// `eta_a - sum_n d_n beta_n / gamma` over all modes (0 for substrate
    /// friction alone, `>= 0` in general: the Schur complement of `D` in
    /// the dissipation form of `(de/dt, V)`).
    pub fn high_frequency_viscosity(&self) -> f64 {
        self.affine_viscosity
            - self
                .active()
                .chain(self.floppy())
                .map(|m| m.rate_stress * m.beta)
                .sum::<f64>()
                / self.friction
    }

    /// Each mode's element: `(tau_n, spring g_n, series dashpot g_n tau_n,
    /// parallel dashpot eta_n = -d_n beta_n / gamma)` (`gamma/(K A0)`,
    /// `K A0`, `gamma0`, `gamma0`). The parallel dashpots are the modes'
    /// corrections to the affine viscosity `eta_a`; only their sum with it,
    /// [`Spectrum::high_frequency_viscosity`], is a physical (non-negative)
    /// dashpot. `G*` is rebuilt exactly by [`Spectrum::modulus_from_relaxation`].
    pub fn elements(&self) -> Vec<[f64; 4]> {
        self.active()
            .zip(self.relaxation_spectrum())
            .map(|(m, (tau, g))| [tau, g, g * tau, -m.rate_stress * m.beta / self.friction])
            .collect()
    }

    /// The slowest relaxation time `gamma / lambda_n` (`gamma/(K A0)`) among
    /// the modes entering the response with a positive eigenvalue and a
    /// weight `g_n` of at least [`super::krylov::COUPLED_WEIGHT_FLOOR`] of
    /// the total or of the affine modulus, whichever is larger (weights at
    /// round-off level, as in the affine bulk response of the hexagonal
    /// solid, count as uncoupled): the time scale of the slowest transient of the
    /// time-domain protocol (`None` when no mode is coupled, e.g. the
    /// affine bulk response of the hexagonal solid).
    pub fn slowest_coupled_relaxation_time(&self) -> Option<f64> {
        let rs: Vec<(f64, f64)> = self
            .relaxation_spectrum()
            .into_iter()
            .filter(|&(tau, _)| tau.is_finite() && tau > 0.0)
            .collect();
        let total: f64 = rs
            .iter()
            .map(|&(_, g)| g.abs())
            .sum::<f64>()
            .max(self.affine_modulus.abs());
        rs.iter()
            .filter(|&&(_, g)| g.abs() > super::krylov::COUPLED_WEIGHT_FLOOR * total)
            .map(|&(tau, _)| tau)
            .reduce(f64::max)
    }

    /// `G*(omega)` rebuilt from the relaxation spectrum,
    /// `G_eq + i omega eta_inf + sum_n g_n i omega tau_n / (1 + i omega
    /// tau_n)`.
    pub fn modulus_from_relaxation(&self, omega: f64) -> C64 {
        let mut g = C64::new(
            self.equilibrium_modulus(),
            omega * self.high_frequency_viscosity(),
        );
        for (tau, w) in self.relaxation_spectrum() {
            let x = C64::new(0.0, omega * tau);
            g += C64::new(w, 0.0) * x / (C64::new(1.0, 0.0) + x);
        }
        g
    }

    /// Equilibrium (zero-frequency) modulus `A + sum_n dsigma_n Xi_n /
    /// lambda_n` (`K A0`); meaningless when zero modes are coupled.
    pub fn equilibrium_modulus(&self) -> f64 {
        self.affine_modulus
            + self
                .active()
                .map(|m| m.dsigma * m.xi / m.lambda)
                .sum::<f64>()
    }

    /// Cumulative density of states `N(omega)`, `omega = sqrt(lambda)`, as
    /// the fraction of all `2 Nv` modes with eigenfrequency `<= omega`;
    /// translations and zero modes form the step at `omega = 0` (the first
    /// point); negative eigenvalues (unstable states) are not counted, so the
    /// curve then ends below 1.
    pub fn dos(&self) -> (Vec<f64>, Vec<f64>) {
        let total = self.eigenvalues.len() as f64;
        let n0 = self.translation_modes + self.zero_modes;
        let mut omega = vec![0.0];
        let mut cum = vec![n0 as f64 / total];
        let mut count = n0;
        for m in self.modes.iter().filter(|m| !m.zero && m.lambda > 0.0) {
            count += 1;
            omega.push(m.lambda.sqrt());
            cum.push(count as f64 / total);
        }
        (omega, cum)
    }
}

/// Cholesky factor `L` of the reduced `Q^T (I + internal/gamma) Q`.
fn scaled_dissipation_factor(
    internal: &Hessian,
    friction: f64,
) -> Result<faer::Mat<f64>, RheologyError> {
    let mut d = reduced_hessian(internal);
    let r = d.nrows();
    for j in 0..r {
        for i in 0..r {
            d[(i, j)] /= friction;
        }
        d[(j, j)] += 1.0;
    }
    let llt = d.llt(faer::Side::Lower).map_err(|e| {
        RheologyError::Eigen(format!("dissipation matrix not positive definite: {e:?}"))
    })?;
    Ok(llt.L().to_owned())
}

/// The phase of sorted non-trivial eigenvalues with absolute zero-mode
/// tolerance `tol` (module docs, "Zero modes and phase").
fn classify(lambdas: impl Iterator<Item = f64> + Clone, tol: f64) -> Phase {
    if lambdas.clone().any(|l| l < -tol) {
        Phase::Unstable
    } else if lambdas.into_iter().any(|l| l.abs() <= tol) {
        Phase::Fluid
    } else {
        Phase::Solid
    }
}

/// The phase of a state from the eigenvalues of its Hessian alone, without
/// eigenvectors (about a third of the cost of [`Spectrum`], and no
/// couplings): for systems whose moduli come from the sparse back end but
/// whose phase is still wanted. The eigenvalues of the Hessian have the
/// signs and zeros of those of `H v = lambda D v` (Sylvester's law of
/// inertia), so the dissipation does not matter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HessianPhase {
    /// Phase.
    pub phase: Phase,
    /// Non-trivial zero modes.
    pub zero_modes: usize,
    /// Smallest eigenvalue that is neither a translation nor a zero mode
    /// (`K A0`).
    pub lambda_min_nontrivial: Option<f64>,
}

/// [`HessianPhase`] of `h` with the zero-mode tolerance `zero_tolerance`
/// relative to the largest eigenvalue.
pub fn hessian_phase(h: &Hessian, zero_tolerance: f64) -> Result<HessianPhase, RheologyError> {
    if h.n < 4 {
        return Err(RheologyError::BadParameter(
            "need at least two vertices".into(),
        ));
    }
    let mut ev = reduced_hessian(h)
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|e| RheologyError::Eigen(format!("{e:?}")))?;
    ev.sort_by(f64::total_cmp);
    let lambda_max = ev.iter().fold(0.0f64, |m, l| m.max(l.abs()));
    let tol = zero_tolerance * lambda_max;
    Ok(HessianPhase {
        phase: classify(ev.iter().copied(), tol),
        zero_modes: ev.iter().filter(|l| l.abs() <= tol).count(),
        lambda_min_nontrivial: ev.iter().copied().find(|l| l.abs() > tol),
    })
}
