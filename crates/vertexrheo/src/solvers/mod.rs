//! Solvers: FIRE energy minimisation, trust-region Newton on the sparse
//! Hessian, the relaxation that combines them, and explicit Euler overdamped
//! dynamics.
//!
//! Each solver has one parameter struct (its fields document defaults and
//! units; it is also the TOML schema), takes its state explicitly, reports a
//! named termination reason, and accepts an observer from outside instead of
//! printing.

pub mod euler;
pub mod fire;
pub mod newton;
pub mod relax;
pub mod shifted;

pub use euler::{EulerParams, EulerState};
pub use fire::{
    minimize, FireError, FireObserver, FireParams, FireReport, FireStatus, FireVariant, Handoff,
    Termination,
};
pub use newton::{polish, polish_observed, NewtonError, NewtonParams, NewtonReport, NewtonStatus};
pub use relax::{relax, relax_observed, RelaxError, RelaxParams, RelaxReport, TilingClass};
