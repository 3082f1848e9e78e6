//! Solvers: FIRE energy minimisation and explicit Euler overdamped dynamics.
//!
//! Each solver has one parameter struct (its fields document defaults and
//! units; it is also the TOML schema), takes its state explicitly, reports a
//! named termination reason, and accepts an observer from outside instead of
//! printing.

pub mod euler;
pub mod fire;
pub mod newton;
pub mod relax;

pub use euler::{EulerParams, EulerState};
pub use fire::{
    minimize, FireError, FireObserver, FireParams, FireReport, FireStatus, Termination,
};
pub use newton::{polish, NewtonError, NewtonParams, NewtonReport};
pub use relax::{relax, relax_observed, RelaxError, RelaxParams, RelaxReport, TilingClass};
