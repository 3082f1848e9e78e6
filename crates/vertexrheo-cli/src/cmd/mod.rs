//! Subcommands.

pub mod atomic;
pub mod fit;
pub mod slopes;
