//! One module per subcommand.

pub mod bench;
pub mod ensemble;
pub mod fit;
pub mod measure;
pub mod relax;
pub mod render;
pub mod run;
pub mod slopes;
pub mod spectrum;
pub mod sweep;
pub mod theory;
pub mod tissue;
