//! # vertexrheo
//!
//! Mechanics and linear rheology of epithelial tissues in the two-dimensional
//! vertex model (Tong, Singh, Sknepnek, Košmrlj, *Linear viscoelastic
//! properties of the vertex model for epithelial tissues*).
//!
//! Units throughout: lengths in `sqrt(A0)`, energies in `K A0^2`, stresses and
//! moduli in `K A0`, time in `gamma / (K A0)` (friction `gamma = 1`).
//! Stress is tension-positive: `sigma = (1/V) dE/d(strain)`.
//!
//! Modules follow the data flow: box and topology → tilings → model →
//! solvers → rheology → analysis and fits → I/O. Studies, figures and
//! rendering live in the `vertexrheo-study` crate, the command line in
//! `vertexrheo-cli`, the Python module in `vertexrheo-py`.

pub mod fit;
pub mod fourfold;
pub mod geometry;
pub mod io;
pub mod measure;
pub mod model;
pub mod resources;
pub mod rheology;
pub mod solvers;
pub mod t1;
pub mod theory;
pub mod tiling;
pub mod tissue;
pub mod topology;
