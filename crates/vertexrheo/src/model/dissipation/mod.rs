//! Dissipation: substrate friction and the internal (cell-cell) viscosities.
//!
//! The overdamped dynamics is `dR/dv_i = -dE/dr_i` with the Rayleigh
//! function
//! `R = 1/2 gamma sum_i |v_i - u(r_i)|^2 + 1/2 gJ sum_j (dl_j/dt)^2
//!    + 1/2 gP sum_C (dP_C/dt)^2 + 1/2 gA sum_C (dA_C/dt)^2
//!    + 1/2 zeta sum_<C,C'> |v_C' - v_C|^2`,
//! `u(r)` the affine velocity of the imposed strain, `v_C` the mean velocity
//! of a cell's corners. The rates are total time derivatives, the box moving
//! with the strain ([`RateReading::Total`], default); with
//! [`RateReading::Nonaffine`] the internal terms see only the velocity
//! relative to the affine flow, as the paper's code applies its frictions
//! (`docs/paper-notes.md`, "Internal dissipation").
//!
//! In the velocity `V = v - u` relative to the affine flow this is
//! `D V = F - beta de/dt` with the symmetric positive definite dissipation
//! matrix `D = gamma I + sum_r g_r J_r J_r^T` and the strain-rate coupling
//! `beta = sum_r g_r a_r J_r` (zero for the non-affine reading) of the rate
//! rows of [`rows`]. The dissipative stress is the virial of the dissipative
//! tensions and pressures, `sigma_d = (1/(c V)) sum_r g_r a_r dq_r/dt`;
//! substrate friction does not enter it.
//!
//! # Units
//! Lengths in `sqrt(A0)`, time in `gamma0/(K A0)` with `gamma0` the unit of
//! friction: `gamma`, `gJ`, `gP` and `zeta` in units of `gamma0`, `gA` in
//! `gamma0/A0`.

mod area;
mod cell_friction;
mod junction;
mod perimeter;
pub mod rows;

pub use rows::{build_rows, neighbour_pairs, NeighbourPair, RateRows};

use crate::geometry::StrainMode;
use crate::model::cell::CellCorners;
use crate::model::hessian::Hessian;
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Which velocities the internal terms dissipate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RateReading {
    /// Total time derivatives, the affine part of the flow included
    /// (default).
    #[default]
    Total,
    /// Only the velocity relative to the affine flow (the paper's code).
    Nonaffine,
}

impl RateReading {
    /// Parse `total` or `nonaffine`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "total" => Ok(RateReading::Total),
            "nonaffine" | "non-affine" => Ok(RateReading::Nonaffine),
            _ => Err(format!(
                "unknown dissipation rates '{s}' (expected total or nonaffine)"
            )),
        }
    }

    /// Name as parsed.
    pub fn name(self) -> &'static str {
        match self {
            RateReading::Total => "total",
            RateReading::Nonaffine => "nonaffine",
        }
    }
}

/// Dissipation parameters (module docs; also the TOML/JSON schema, every
/// field has a default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dissipation {
    /// Substrate friction `gamma` (default 1, `gamma0`); must be > 0.
    pub friction: f64,
    /// Junction viscosity `gJ` (default 0, `gamma0`).
    pub junction_viscosity: f64,
    /// Perimeter viscosity `gP` (default 0, `gamma0`).
    pub perimeter_viscosity: f64,
    /// Area viscosity `gA` (default 0, `gamma0/A0`).
    pub area_viscosity: f64,
    /// Friction between neighbouring cell centres `zeta` (default 0,
    /// `gamma0`).
    pub cell_friction: f64,
    /// Total or non-affine rates (default total).
    pub rates: RateReading,
}

impl Default for Dissipation {
    fn default() -> Self {
        Dissipation {
            friction: 1.0,
            junction_viscosity: 0.0,
            perimeter_viscosity: 0.0,
            area_viscosity: 0.0,
            cell_friction: 0.0,
            rates: RateReading::Total,
        }
    }
}

/// Invalid dissipation parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DissipationError {
    /// Substrate friction zero or negative.
    #[error("friction {0} is not supported: it must be > 0, because without substrate friction a uniform translation, and every motion that changes no junction length, perimeter, area or cell-centre distance, dissipates nothing and would relax instantaneously")]
    Friction(f64),
    /// A viscosity negative or non-finite.
    #[error("{name} {value} must be finite and >= 0")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl Dissipation {
    /// Substrate friction `gamma` alone (no internal terms).
    pub fn substrate(friction: f64) -> Self {
        Dissipation {
            friction,
            ..Dissipation::default()
        }
    }

    /// The parameters with their names (CLI and study spelling).
    pub fn viscosities(&self) -> [(&'static str, f64); 4] {
        [
            ("junction viscosity", self.junction_viscosity),
            ("perimeter viscosity", self.perimeter_viscosity),
            ("area viscosity", self.area_viscosity),
            ("cell friction", self.cell_friction),
        ]
    }

    /// Check the ranges.
    pub fn validate(&self) -> Result<(), DissipationError> {
        if !(self.friction.is_finite() && self.friction > 0.0) {
            return Err(DissipationError::Friction(self.friction));
        }
        for (name, value) in self.viscosities() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DissipationError::Negative { name, value });
            }
        }
        Ok(())
    }

    /// No internal term: `D = gamma I`.
    pub fn is_substrate_only(&self) -> bool {
        self.viscosities().iter().all(|&(_, v)| v == 0.0)
    }
}

/// Optional replacements of [`Dissipation`] fields (the CLI options and the
/// study family fields of the same names): `None` keeps the value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DissipationOverrides {
    /// Substrate friction.
    pub friction: Option<f64>,
    /// Junction viscosity.
    pub junction_viscosity: Option<f64>,
    /// Perimeter viscosity.
    pub perimeter_viscosity: Option<f64>,
    /// Area viscosity.
    pub area_viscosity: Option<f64>,
    /// Cell friction.
    pub cell_friction: Option<f64>,
    /// Rate reading.
    pub rates: Option<RateReading>,
}

impl DissipationOverrides {
    /// `d` with every given field replaced.
    pub fn apply(&self, d: Dissipation) -> Dissipation {
        Dissipation {
            friction: self.friction.unwrap_or(d.friction),
            junction_viscosity: self.junction_viscosity.unwrap_or(d.junction_viscosity),
            perimeter_viscosity: self.perimeter_viscosity.unwrap_or(d.perimeter_viscosity),
            area_viscosity: self.area_viscosity.unwrap_or(d.area_viscosity),
            cell_friction: self.cell_friction.unwrap_or(d.cell_friction),
            rates: self.rates.unwrap_or(d.rates),
        }
    }

    /// Whether a given internal viscosity is > 0.
    pub fn internal(&self) -> bool {
        [
            self.junction_viscosity,
            self.perimeter_viscosity,
            self.area_viscosity,
            self.cell_friction,
        ]
        .iter()
        .any(|v| v.is_some_and(|x| x > 0.0))
    }
}

/// The linear-response quantities of the dissipation of a tissue for one
/// strain mode (module docs), at its current state.
#[derive(Debug, Clone)]
pub struct DissipationDerivatives {
    /// Parameters.
    pub params: Dissipation,
    /// Internal part `sum_r g_r J_r J_r^T` of `D` (empty for substrate
    /// friction alone), `2 Nv` degrees of freedom.
    pub internal: Hessian,
    /// Strain-rate coupling of the dynamics `beta` (`D V = F - beta
    /// de/dt`); zero for the non-affine reading.
    pub beta: Vec<f64>,
    /// `d sigma_d / dV = sum_r g_r a_r J_r / (c V)`.
    pub stress_rate: Vec<f64>,
    /// Affine viscosity `sum_r g_r a_r^2 / (c V)` (`d sigma_d/d(de/dt)` at
    /// `V = 0`); zero for the non-affine reading.
    pub affine_viscosity: f64,
    /// Gershgorin bound on the largest eigenvalue of `D`.
    pub d_max: f64,
}

impl DissipationDerivatives {
    /// Substrate friction alone.
    pub fn is_substrate_only(&self) -> bool {
        self.params.is_substrate_only()
    }
}

/// The rate rows of tissue `t` at its current state for strain generator
/// of `mode`.
pub fn tissue_rows(t: &Tissue, mode: StrainMode, rows: &mut RateRows) {
    let (offsets, corners) = t.topology.raw();
    let offsets: Vec<usize> = offsets.iter().map(|&o| o as usize).collect();
    let vertex: Vec<u32> = corners.iter().map(|c| c.vertex).collect();
    let mut q = Vec::with_capacity(corners.len());
    for c in 0..t.n_cells() {
        let cc = CellCorners::gather(t, c);
        q.extend_from_slice(&cc.q[..cc.m]);
    }
    let pairs = if t.dissipation.cell_friction > 0.0 {
        neighbour_pairs(&t.topology)
    } else {
        Vec::new()
    };
    build_rows(
        &t.dissipation,
        &mode.generator(),
        &offsets,
        &vertex,
        &q,
        &pairs,
        rows,
    );
}

/// [`DissipationDerivatives`] of `t` for `mode`.
pub fn dissipation_derivatives(t: &Tissue, mode: StrainMode) -> DissipationDerivatives {
    let p = t.dissipation;
    let n = 2 * t.n_vertices();
    let mut rows = RateRows::default();
    // substrate friction alone has no rows: skip gathering the corners
    if !p.is_substrate_only() {
        tissue_rows(t, mode, &mut rows);
    }
    let cv = mode.virial_factor() * t.pbox.area();
    let mut stress_rate = vec![0.0; n];
    rows.add_coupling(1.0 / cv, &mut stress_rate);
    let (beta, affine_viscosity) = match p.rates {
        RateReading::Total => {
            let mut b = vec![0.0; n];
            rows.add_coupling(1.0, &mut b);
            (b, rows.affine_dissipation() / cv)
        }
        RateReading::Nonaffine => (vec![0.0; n], 0.0),
    };
    DissipationDerivatives {
        params: p,
        internal: Hessian::from_triplets(n, rows.triplets()),
        beta,
        stress_rate,
        affine_viscosity,
        d_max: rows.gershgorin(n, p.friction),
    }
}
