//! One module per subcommand.

pub mod measure;
pub mod relax;
pub mod render;
pub mod run;
pub mod tissue;
