//! Regular hexagonal tilings.
//!
//! Pointy-top hexagons (a vertex straight up, vertical junctions at the left
//! and right sides) of area `A0` and side `s = sqrt(2 A0 / (3 sqrt 3))`, in
//! horizontal rows of `Nx` cells; alternate rows are offset by half a cell
//! width. There are `Nx + 1` rows for odd `Nx` (`Nx = 15, 37, 51` give the
//! paper's 240, 1406 and 2652 cells) and `Nx + 2` for even `Nx` (periodicity
//! needs an even number of rows). The box is `Nx sqrt(3) s` by
//! `rows * 1.5 s`, the closest to square that these rows allow.
//!
//! Vertices are built on an integer lattice (units `w/2` in x, `s/2` in y,
//! `w = sqrt(3) s`), so corner identification and image shifts are exact.

use super::{rescale, stress_free_scale, TilingError};
use crate::geometry::{PeriodicBox, Predeformation};
use crate::model::{CellParams, ModelParams};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Options of the hexagonal tiling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HexOptions {
    /// Cells per row `Nx` (>= 2; default 15, i.e. 240 cells).
    pub nx: usize,
    /// Model parameters (default `K = A0 = 1`, `Gamma = 1/(2 sqrt 3)`, `p0 = 3.6`).
    pub model: ModelParams,
    /// Standard deviation of the Gaussian perturbation of every vertex
    /// coordinate, in `sqrt(A0)` (default 0; the paper uses 1.5e-4).
    pub perturb: f64,
    /// Seed of the perturbation (ChaCha8; default 0).
    pub seed: u64,
    /// Affine pre-deformation applied to box and vertices (default none).
    /// Relaxation afterwards is a separate, explicit step.
    pub predeform: Option<Predeformation>,
    /// Rescale the box and vertices by the factor `alpha` that removes the
    /// residual hydrostatic stress (default false). Applied after the
    /// pre-deformation and before the perturbation.
    pub stress_free: bool,
}

impl Default for HexOptions {
    fn default() -> Self {
        HexOptions {
            nx: 15,
            model: ModelParams::default(),
            perturb: 0.0,
            seed: 0,
            predeform: None,
            stress_free: false,
        }
    }
}

/// Most cells of a tiling: two vertices per cell must fit `u32` indices.
pub const MAX_CELLS: u64 = (u32::MAX / 2) as u64;

/// Number of rows used for `nx` cells per row.
pub fn rows_for(nx: usize) -> usize {
    if nx % 2 == 1 {
        nx + 1
    } else {
        nx + 2
    }
}

/// Largest vertex perturbation accepted, in `sqrt(A0)`: beyond a tenth of
/// the cell size perturbed cells invert (the paper uses 1.5e-4).
pub const MAX_PERTURB: f64 = 0.1;

impl HexOptions {
    /// Check the options (before anything is allocated).
    pub fn validate(&self) -> Result<(), TilingError> {
        self.model.validate()?;
        if self.nx < 2 {
            return Err(TilingError::BadOption(format!(
                "Nx = {} is too small: a periodic hexagonal tiling needs Nx >= 2",
                self.nx
            )));
        }
        if !(self.perturb.is_finite() && (0.0..=MAX_PERTURB).contains(&self.perturb)) {
            return Err(TilingError::BadOption(format!(
                "perturbation sigma = {} must be finite and in [0, {MAX_PERTURB}] sqrt(A0)",
                crate::model::short_number(self.perturb)
            )));
        }
        // vertex indices are u32: refuse before allocating (the memory
        // budget of `crate::resources` is checked by the front ends)
        if crate::resources::hex_cells(self.nx) > MAX_CELLS {
            return Err(TilingError::BadOption(format!(
                "Nx = {} gives {} cells, more than the {MAX_CELLS} a tissue can index",
                self.nx,
                crate::resources::hex_cells(self.nx)
            )));
        }
        Ok(())
    }
}

/// Build a hexagonal tiling.
pub fn hexagonal(opts: &HexOptions) -> Result<Tissue, TilingError> {
    opts.validate()?;
    let nx = opts.nx;
    let ny = rows_for(nx);
    let s = (2.0 * opts.model.a0 / (3.0 * 3f64.sqrt())).sqrt();
    let w = 3f64.sqrt() * s;
    let (px, py) = (2 * nx as i64, 3 * ny as i64); // lattice periods
    let center = |i: usize, j: usize| (2 * i as i64 + (j % 2) as i64, 3 * j as i64);
    // each cell owns its corners at 30 and 90 degrees
    let mut ids: HashMap<(i64, i64), u32> = HashMap::new();
    let mut positions = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (cx, cy) = center(i, j);
            for (dx, dy) in [(1, 1), (0, 2)] {
                let key = ((cx + dx).rem_euclid(px), (cy + dy).rem_euclid(py));
                ids.insert(key, positions.len() as u32);
                positions.push([key.0 as f64 * 0.5 * w, key.1 as f64 * 0.5 * s]);
            }
        }
    }
    let offsets = [(1, 1), (0, 2), (-1, 1), (-1, -1), (0, -2), (1, -1)];
    let mut cells = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (cx, cy) = center(i, j);
            let lp: Vec<Corner> = offsets
                .iter()
                .map(|&(dx, dy)| {
                    let (x, y) = (cx + dx, cy + dy);
                    let key = (x.rem_euclid(px), y.rem_euclid(py));
                    let shift = [x.div_euclid(px) as i32, y.div_euclid(py) as i32];
                    Corner::new(ids[&key], shift)
                })
                .collect();
            cells.push(lp);
        }
    }
    let topology =
        Topology::from_cells(positions.len(), &cells).map_err(crate::tissue::TissueError::from)?;
    let pbox = PeriodicBox::rectangular(nx as f64 * w, ny as f64 * 1.5 * s)
        .ok_or_else(|| TilingError::BadOption("degenerate box".into()))?;
    let params = CellParams::uniform(cells.len(), &opts.model);
    let mut t = Tissue::new(pbox, positions, topology, params)?;
    if let Some(pd) = opts.predeform {
        t.deform(&pd.gradient())?;
    }
    if opts.stress_free {
        let alpha = stress_free_scale(&t)?;
        rescale(&mut t, alpha)?;
    }
    if opts.perturb > 0.0 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed);
        let normal = Normal::new(0.0, opts.perturb)
            .map_err(|e| TilingError::BadOption(format!("perturbation: {e}")))?;
        for r in t.positions.iter_mut() {
            r[0] += normal.sample(&mut rng);
            r[1] += normal.sample(&mut rng);
        }
        t.wrap_vertices();
    }
    Ok(t)
}
