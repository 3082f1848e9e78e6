//! Disordered tilings as in the paper (Model and Methods, "Simulation
//! setup", and SI section 1): random sequential addition (RSA) of `N` seed
//! points in an `L x L` periodic box, periodic Voronoi tessellation of the
//! seeds ([`super::voronoi`]), preferred area `A0 = L^2 / N`.
//!
//! # Units
//!
//! `L` and the exclusion distance are given in the paper's input units. The
//! tissue is returned in the crate's units: all lengths are divided by
//! `sqrt(A0) = L / sqrt(N)`, so the box side is `sqrt(N)` and `A0 = 1` in
//! the file (the given `ModelParams::a0` is ignored and set to 1).
//!
//! # Random sequential addition
//!
//! Candidates are drawn uniformly on a dyadic grid of fractional
//! coordinates `k / 2^32` (ChaCha8 seeded with `seed`; the grid makes every
//! periodic image an exact translate, see [`super::voronoi`]) and accepted
//! when their periodic (minimum-image) distance to every accepted point is
//! at least the exclusion distance `d`. Default
//! `d = 0.5 L / sqrt(N)` (half the mean spacing; covered fraction
//! `pi d^2 N / (4 L^2) ≈ 0.20`, well below the RSA jamming limit 0.547,
//! reached near `d ≈ 0.83 L / sqrt(N)`). After `max_attempts` rejected
//! candidates in total the construction fails with a clear error.

use super::voronoi::{periodic_voronoi, VoronoiError};
use super::TilingError;
use crate::geometry::PeriodicBox;
use crate::model::{CellParams, ModelParams};
use crate::tissue::Tissue;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// Options of the disordered tiling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisorderedOptions {
    /// Number of cells (seeds) `N` (default 200, at least 3).
    pub cells: usize,
    /// Box side `L` in input units (default 15; `A0 = L^2/N`).
    pub side: f64,
    /// RSA exclusion distance in input units (default `None`, meaning
    /// `0.5 L / sqrt(N)`; 0 gives a Poisson point set).
    pub exclusion: Option<f64>,
    /// Limit on the total number of rejected RSA candidates (default
    /// 1 000 000).
    pub max_attempts: u64,
    /// Seed of the ChaCha8 generator (default 0).
    pub seed: u64,
    /// Model parameters; `a0` is ignored (lengths are output in `sqrt(A0)`).
    pub model: ModelParams,
}

/// Most cells of a disordered tiling.
pub const MAX_CELLS: usize = 10_000_000;

/// Smallest and largest box side `L` accepted (input units).
pub const MIN_SIDE: f64 = 1e-3;
/// See [`MIN_SIDE`].
pub const MAX_SIDE: f64 = 1e6;
/// Largest exclusion distance, in `L/sqrt(N)`, at which random sequential
/// addition of `N` discs can place them all: `sqrt(4 * 0.547 / pi)`, from the
/// jamming coverage 0.547 of random sequential addition of discs.
pub const RSA_JAMMING_DISTANCE: f64 = 0.834_5;

impl Default for DisorderedOptions {
    fn default() -> Self {
        DisorderedOptions {
            cells: 200,
            side: 15.0,
            exclusion: None,
            max_attempts: 1_000_000,
            seed: 0,
            model: ModelParams::default(),
        }
    }
}

impl DisorderedOptions {
    /// The exclusion distance used, in input units.
    pub fn exclusion_distance(&self) -> f64 {
        self.exclusion
            .unwrap_or(0.5 * self.side / (self.cells.max(1) as f64).sqrt())
    }

    /// Check the options (before anything is allocated).
    pub fn validate(&self) -> Result<(), TilingError> {
        self.model.validate()?;
        if self.cells < 3 {
            return Err(TilingError::BadOption(format!(
                "cells = {}: a periodic Voronoi tiling needs at least 3 cells",
                self.cells
            )));
        }
        if self.cells > MAX_CELLS {
            return Err(TilingError::BadOption(format!(
                "cells = {} is more than the {MAX_CELLS} a disordered tiling takes",
                self.cells
            )));
        }
        if !(self.side.is_finite() && (MIN_SIDE..=MAX_SIDE).contains(&self.side)) {
            return Err(TilingError::BadOption(format!(
                "box side L = {} must be finite and in [{MIN_SIDE}, {MAX_SIDE}] (input units)",
                crate::model::short_number(self.side)
            )));
        }
        let d = self.exclusion_distance();
        if !(d.is_finite() && d >= 0.0) {
            return Err(TilingError::BadOption(format!(
                "exclusion distance {d} must be finite and >= 0"
            )));
        }
        let jam = RSA_JAMMING_DISTANCE * self.side / (self.cells as f64).sqrt();
        if d > jam {
            return Err(TilingError::BadOption(format!(
                "exclusion distance {} exceeds {jam:.4} = {RSA_JAMMING_DISTANCE:.4} L/sqrt(N): random sequential addition jams (disc coverage 0.547) before {} seeds fit",
                crate::model::short_number(d),
                self.cells
            )));
        }
        if d >= 0.5 * self.side {
            return Err(TilingError::BadOption(format!(
                "exclusion distance {d} must be smaller than half the box side {}",
                self.side
            )));
        }
        Ok(())
    }
}

const GRID: f64 = 4_294_967_296.0; // 2^32

/// Random sequential addition of `opts.cells` points; fractional
/// coordinates on the dyadic grid `k / 2^32`.
pub fn rsa_points(opts: &DisorderedOptions) -> Result<Vec<[f64; 2]>, TilingError> {
    opts.validate()?;
    let n = opts.cells;
    let dfrac = opts.exclusion_distance() / opts.side;
    let d2 = dfrac * dfrac;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed);
    // cell list with cells at least dfrac wide
    let m = if dfrac > 0.0 {
        ((1.0 / dfrac).floor() as usize).clamp(1, 4096)
    } else {
        1
    };
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); m * m];
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(n);
    let mut rejected = 0u64;
    let bin = |x: f64| ((x * m as f64) as usize).min(m - 1);
    while pts.len() < n {
        let u = [
            rng.gen::<u32>() as f64 / GRID,
            rng.gen::<u32>() as f64 / GRID,
        ];
        let (bi, bj) = (bin(u[0]), bin(u[1]));
        let mut ok = true;
        if d2 > 0.0 {
            let span: Vec<usize> = if m >= 3 {
                vec![m - 1, 0, 1]
            } else {
                (0..m).collect()
            };
            'search: for &di in &span {
                for &dj in &span {
                    let cell = &grid[((bi + di) % m) * m + (bj + dj) % m];
                    for &p in cell {
                        let q = pts[p as usize];
                        let mut dx = u[0] - q[0];
                        let mut dy = u[1] - q[1];
                        dx -= dx.round();
                        dy -= dy.round();
                        if dx * dx + dy * dy < d2 {
                            ok = false;
                            break 'search;
                        }
                    }
                }
            }
        }
        if ok {
            grid[bi * m + bj].push(pts.len() as u32);
            pts.push(u);
        } else {
            rejected += 1;
            if rejected > opts.max_attempts {
                return Err(TilingError::BadOption(format!(
                    "random sequential addition placed only {} of {} points with exclusion \
                     distance {} after {} rejected attempts: use a smaller exclusion distance \
                     (jamming near {:.3})",
                    pts.len(),
                    n,
                    opts.exclusion_distance(),
                    opts.max_attempts,
                    0.83 * opts.side / (n as f64).sqrt()
                )));
            }
        }
    }
    Ok(pts)
}

/// Build a disordered tiling: RSA seeds, periodic Voronoi, `A0 = L^2/N`,
/// lengths rescaled to `sqrt(A0)` (box side `sqrt(N)`). Not relaxed.
pub fn disordered(opts: &DisorderedOptions) -> Result<Tissue, TilingError> {
    let pts = rsa_points(opts)?;
    let vor = periodic_voronoi(&pts, opts.side).map_err(|e| match e {
        VoronoiError::BadInput(m) => TilingError::BadOption(m),
        e => TilingError::BadOption(e.to_string()),
    })?;
    let n = opts.cells;
    let a0 = opts.side * opts.side / n as f64;
    let scale = 1.0 / a0.sqrt();
    let topology = vor.topology().map_err(crate::tissue::TissueError::from)?;
    let positions = vor
        .vertices
        .iter()
        .map(|r| [r[0] * scale, r[1] * scale])
        .collect();
    let side = opts.side * scale;
    let pbox = PeriodicBox::rectangular(side, side)
        .ok_or_else(|| TilingError::BadOption("degenerate box".into()))?;
    let model = ModelParams {
        a0: 1.0,
        ..opts.model
    };
    let params = CellParams::uniform(n, &model);
    let mut t = Tissue::new(pbox, positions, topology, params)?;
    t.wrap_vertices();
    Ok(t)
}
