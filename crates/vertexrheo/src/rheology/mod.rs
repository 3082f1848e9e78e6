//! Linear rheology: oscillatory strain in the time domain, and the exact
//! linear response from the Hessian.
//!
//! # Conventions
//!
//! * Strain `e(t)` of a [`StrainMode`]: simple shear `F = [[1, e], [0, 1]]`
//!   (conjugate stress `sigma_xy`) or biaxial `F = (1 + e) I` (conjugate
//!   stress `(sigma_xx + sigma_yy)/2`). The substrate follows the affine
//!   deformation; friction acts on the velocity relative to it.
//! * Units: moduli in `K A0`, frequency `omega` in `K A0 / gamma`, time in
//!   `gamma / (K A0)`, friction `gamma` (default 1).
//! * Complex modulus `G* = G' + i G''` with the stress response to
//!   `e = e0 sin(omega t)` equal to `e0 (G' sin(omega t) + G'' cos(omega t))`
//!   = `tau0 sin(omega t + delta)`: `G' = (tau0/e0) cos delta`,
//!   `G'' = (tau0/e0) sin delta`, and `G'' >= 0` for a dissipative system.
//!   Equivalently `stress = Re[G* e0 e^{i omega t}]` for `e = Re[e0 e^{i omega t}]`.
//!   Fourier transforms use `e^{-i omega t}` (see `docs/paper-notes.md, "Rheology"`
//!   for why the paper's printed `e^{+i omega t}` gives the complex conjugate).
//!
//! # Linear response
//!
//! With vertices at `r = F(e) (R + u)` (non-affine displacement `u` in the
//! reference frame), the linearised dynamics is
//! `gamma du/dt = -H u + Xi e(t)`, and the conjugate stress is
//! `sigma = sigma_0 + A e + dsigma/dr . u`. Hence
//! `G*(omega) = A + dsigma/dr . (H + i omega gamma)^{-1} Xi`, which at force
//! balance (`dsigma/dr = -Xi/(c V)`) is
//! `A - (1/(c V)) sum_n (Xi . v_n)^2 / (lambda_n + i omega gamma)`.
//!
//! # Structure
//!
//! [`shift`] holds the factors of one frequency ([`Shift`]) that every back
//! end evaluates; [`mod@backend`] puts the three back ends (dense modes in
//! [`spectrum`], sparse LU in [`sparse`], Krylov in [`krylov`]) behind
//! [`ResponseBackend`] and picks one by size ([`resolve`]); [`linear`]
//! runs a sweep on top of them, [`mod@stability`] checks a state with the same
//! rule. The back ends import only [`shift`], so adding one touches
//! [`mod@backend`] and nothing else.
//!
//! # Dissipation
//!
//! With internal dissipation ([`crate::model::dissipation`]) the friction
//! `gamma` becomes the dissipation matrix `D`, the strain rate couples to
//! the dynamics through `beta` and to the stress through the dissipative
//! stress: `D du/dt = -H u + Xi e - beta de/dt`,
//! `sigma = A e + dsigma/dr . u + d . du/dt + eta_a de/dt`, hence
//! `G* = A + i omega eta_a + (dsigma/dr + i omega d)^T (H + i omega D)^{-1}
//! (Xi - i omega beta)` (every back end evaluates it through a
//! [`linear::Shift`]). With total rates `d = beta/(c V)` and the form is
//! symmetric, so `G'' >= 0`; each mode of `H v = lambda (D/gamma) v` is a
//! spring and dashpot in series, and a dashpot `eta_inf` in parallel
//! carries the high-frequency viscosity ([`Spectrum::elements`]).

pub mod backend;
pub mod blocks;
pub mod creep;
pub mod engine;
pub mod flow;
pub mod kpm;
pub mod krylov;
pub mod laos;
pub mod linear;
pub mod lowest_modes;
pub mod quasistatic;
pub mod retardation;
pub mod shift;
pub mod sparse;
pub mod spectrum;
pub mod stability;
pub mod step_strain;
pub mod time_domain;
pub mod viscous;

pub use backend::{backend, ResponseBackend};
pub use blocks::{BlockEstimate, BlockFourier};
pub use creep::{
    creep, creep_compliance_discrete, creep_stoppable, CreepEnd, CreepParams, CreepResult,
};
pub use engine::{OscillatoryEngine, StepProfile, PARALLEL_MIN_CELLS};
pub use flow::{
    flow, reduce_shear_box, startup_stress, steady_shear, zero_rate_viscosity, FlowParams,
    FlowPoint, FlowSample,
};
pub use kpm::{integrated, jackson, kpm_counts, KpmCounts, KpmOptions};
pub use krylov::{KrylovOptions, KrylovResponse, KrylovSolution};
pub use laos::{laos, onset_amplitude, LaosParams, LaosResult, LaosRow, SignalPoint};
pub use linear::{
    resolve, sweep_linear, sweep_linear_discrete, sweep_linear_discrete_stoppable,
    sweep_linear_stoppable, LinearMethod, LinearOptions, LinearPoint, LinearSweep, Shift, Stop,
    AUTO_DENSE_MAX_DOFS_INTERNAL, DENSE_MAX_DOFS,
};
pub use lowest_modes::{gershgorin_bound, lowest_modes, LowestModes, LowestModesOptions};
pub use quasistatic::{
    analyse_quasistatic, net_t1_transitions, quasistatic, QuasistaticAnalysis, QuasistaticParams,
    QuasistaticStep, StressDrop,
};
pub use retardation::Retardation;
pub use sparse::SparseResponse;
pub use spectrum::{hessian_phase, HessianPhase, Phase, Spectrum, SpectrumOptions};
pub use stability::{require_stable, stability, Stability, StabilityMethod, StabilityOptions};
pub use step_strain::{
    relaxation_modulus, relaxation_modulus_discrete, step_strain, step_strain_stoppable,
    StepStrainParams, StepStrainResult,
};
pub use time_domain::{
    oscillate, oscillate_interruptible, oscillate_observed, schedule, settling_time, Sample,
    SampleOrder, Schedule, TimeDomainParams, TimeDomainResult,
};

use crate::model::{energy_and_forces, Workspace};
use crate::tissue::Tissue;

/// Complex number type of the frequency-domain results (`faer::c64`).
pub type C64 = faer::c64;

/// Default force-balance tolerance of the rheology commands: the largest
/// vertex force must not exceed `1e-9 K A0^{3/2}` (mean `K_C A_C0^{3/2}`
/// over cells). The linear response assumes `dsigma/dr = -Xi/(c V)`, which
/// holds to this accuracy, and a residual force `f` drives a drift of
/// `u ~ H^{-1} f` that must stay well below the strain amplitude `1e-7`.
pub const FORCE_TOLERANCE: f64 = 1e-9;

/// Errors of the rheology computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RheologyError {
    /// The input is not at force balance.
    #[error("the tissue is not force-free: max force {max_force:.3e} K A0^(3/2) > {tolerance:.1e}; relax it first with `vertexrheo relax`")]
    NotForceFree {
        /// Largest vertex force in units of `K A0^{3/2}`.
        max_force: f64,
        /// Tolerance used.
        tolerance: f64,
    },
    /// A parameter is out of range.
    #[error("{0}")]
    BadParameter(String),
    /// The sparse factorisation failed.
    #[error("sparse LU factorisation failed: {0}")]
    Factorisation(String),
    /// The Krylov recurrence did not reach its tolerance within the
    /// iteration limit.
    #[error("Krylov recurrence not converged: {unconverged} frequencies above relative tolerance {tolerance:.1e} after {iterations} iterations")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Number of frequencies not converged.
        unconverged: usize,
        /// Relative tolerance asked for.
        tolerance: f64,
    },
    /// The dense eigendecomposition failed.
    #[error("eigendecomposition failed: {0}")]
    Eigen(String),
    /// The dynamics left the linear regime or produced non-finite values.
    #[error("time-domain integration produced a non-finite stress at cycle {0}")]
    NonFinite(usize),
    /// The velocity solve of the internal dissipation did not converge.
    #[error("the velocity solve of the internal dissipation did not converge at cycle {0}")]
    DissipationSolve(usize),
    /// The stress control of the creep protocol did not reach its
    /// tolerance ([`engine::OscillatoryEngine::step_at_stress`]).
    #[error("the stress control did not converge: residual {residual:.3e} K A0 above the tolerance {tolerance:.1e} after {evaluations} stress evaluations (the imposed stress may exceed what the tissue can hold at this step)")]
    StressControl {
        /// Stress minus target after the last evaluation (`K A0`).
        residual: f64,
        /// Tolerance asked for (`K A0`).
        tolerance: f64,
        /// Stress evaluations done.
        evaluations: usize,
    },
    /// Shift-invert Lanczos did not converge ([`lowest_modes`]).
    #[error("shift-invert Lanczos: {converged} of the {wanted} lowest eigenvalues converged to relative residual {tolerance:.1e} after {steps} steps; raise max_steps")]
    LanczosNotConverged {
        /// Eigenvalues converged.
        converged: usize,
        /// Eigenvalues asked for.
        wanted: usize,
        /// Lanczos steps done.
        steps: usize,
        /// Relative tolerance asked for.
        tolerance: f64,
    },
    /// The caller asked to stop ([`linear::Stop`]).
    #[error("interrupted")]
    Interrupted,
    /// The state is a saddle point ([`mod@stability`]).
    #[error("the state is unstable: the Hessian has a negative eigenvalue {lambda_min:.6e} K A0 (below -{tolerance:.1e}), a saddle point, not a minimum")]
    Unstable {
        /// The most negative eigenvalue (estimate on the sparse path).
        lambda_min: f64,
        /// Absolute tolerance of the check.
        tolerance: f64,
    },
}

pub use crate::model::force_unit;

/// Largest vertex force in units of `K A0^{3/2}`.
pub fn max_force(t: &Tissue) -> f64 {
    let mut f = vec![[0.0; 2]; t.n_vertices()];
    energy_and_forces(t, &mut Workspace::new(), &mut f);
    f.iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
        .fold(0.0, f64::max)
        / force_unit(t)
}

/// `Ok(max force)` when the largest vertex force is at most `tolerance`
/// (units `K A0^{3/2}`), else [`RheologyError::NotForceFree`].
pub fn require_force_free(t: &Tissue, tolerance: f64) -> Result<f64, RheologyError> {
    let m = max_force(t);
    if m <= tolerance {
        Ok(m)
    } else {
        Err(RheologyError::NotForceFree {
            max_force: m,
            tolerance,
        })
    }
}

/// `n` log-spaced frequencies from `w_min` to `w_max` inclusive (one point
/// gives `w_min`).
pub fn log_frequencies(w_min: f64, w_max: f64, n: usize) -> Result<Vec<f64>, RheologyError> {
    if !(w_min.is_finite() && w_max.is_finite() && w_min > 0.0 && w_max >= w_min) {
        return Err(RheologyError::BadParameter(format!(
            "frequencies need 0 < omega_min <= omega_max (got {w_min}, {w_max})"
        )));
    }
    if n == 0 {
        return Err(RheologyError::BadParameter(
            "at least one frequency point is needed".into(),
        ));
    }
    if n == 1 {
        return Ok(vec![w_min]);
    }
    let (a, b) = (w_min.ln(), w_max.ln());
    Ok((0..n)
        .map(|k| {
            if k == 0 {
                w_min
            } else if k == n - 1 {
                w_max
            } else {
                (a + (b - a) * k as f64 / (n - 1) as f64).exp()
            }
        })
        .collect())
}

pub use crate::model::remove_translations;
