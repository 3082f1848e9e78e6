//! The vertex model: energy, forces, stress, and second derivatives.
//!
//! `E = sum_C [K_C/2 (A_C - A_C0)^2 + Gamma_C/2 (P_C - P_C0)^2] + sum_j Lambda_j l_j`
//! (one file per term in [`terms`]).
//! Forces `F_i = -dE/dr_i`. Stress is tension-positive and equals the virial
//! `(1/V) dE/d(strain)`; see [`stress`] for the per-cell reading of the
//! paper's formula.

pub mod cell;
pub mod dissipation;
pub mod energy;
pub mod hessian;
pub(crate) mod kernel;
mod params;
pub mod stress;
pub mod terms;

pub use dissipation::{
    Dissipation, DissipationDerivatives, DissipationError, DissipationOverrides, RateReading,
};
pub use energy::{
    energy, energy_and_forces, energy_and_forces_of, energy_forces_stress, energy_forces_stress_of,
    evaluate, force_unit, Workspace,
};
pub use hessian::{
    affine_modulus, hessian, remove_translations, second_derivatives, second_derivatives_of,
    Hessian, SecondDerivatives,
};
pub use params::{
    ranges as param_ranges, require_positive, short_number, CellParams, ModelParams, ParamError,
    DEFAULT_GAMMA,
};
pub use stress::{
    average_stress, average_stress_of, cell_stresses, cell_stresses_of, CellMeasures,
};
pub use terms::{EnergyTerm, MODEL};

/// Largest number of sides a cell may have (the kernels use fixed-size
/// stack buffers).
pub const MAX_SIDES: usize = 32;
