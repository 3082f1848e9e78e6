//! One module per subcommand.

pub mod bench;
pub mod measure;
pub mod relax;
pub mod run;
pub mod spectrum;
pub mod sweep;
pub mod tissue;
