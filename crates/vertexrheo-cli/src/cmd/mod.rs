//! One module per subcommand.

pub mod fit;
pub mod measure;
pub mod relax;
pub mod render;
pub mod run;
pub mod slopes;
pub mod theory;
pub mod tissue;
