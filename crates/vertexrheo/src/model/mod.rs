//! The vertex model: energy, forces, stress, and second derivatives.
//!
//! `E = sum_C K_C/2 (A_C - A_C0)^2 + Gamma_C/2 (P_C - P_C0)^2`.
//! Forces `F_i = -dE/dr_i`. Stress is tension-positive and equals the virial
//! `(1/V) dE/d(strain)`; see [`stress`] for the per-cell reading of the
//! paper's formula.

pub mod cell;
pub mod energy;
pub mod hessian;
mod params;
pub mod stress;

pub use energy::{
    energy, energy_and_forces, energy_forces_stress, evaluate, force_unit, Workspace,
};
pub use hessian::{affine_modulus, hessian, second_derivatives, Hessian, SecondDerivatives};
pub use params::{
    ranges as param_ranges, require_positive, short_number, CellParams, ModelParams, ParamError,
    DEFAULT_GAMMA,
};
pub use stress::{average_stress, cell_stresses, CellMeasures};

/// Largest number of sides a cell may have (the kernels use fixed-size
/// stack buffers).
pub const MAX_SIDES: usize = 32;
