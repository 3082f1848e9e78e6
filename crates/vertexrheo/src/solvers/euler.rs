//! Explicit (forward) Euler integration of the overdamped dynamics
//! `gamma dr/dt = F`.

use crate::geometry::Vec2;
use crate::model::{energy_and_forces, Workspace};
use crate::tissue::Tissue;
use serde::{Deserialize, Serialize};

/// Euler parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EulerParams {
    /// Time step in `gamma/(K A0)` (default 0.00866, the paper's step for
    /// `omega < 29.02`).
    pub dt: f64,
    /// Friction coefficient `gamma` (default 1; sets the time unit).
    pub friction: f64,
}

impl Default for EulerParams {
    fn default() -> Self {
        EulerParams {
            dt: 0.00866,
            friction: 1.0,
        }
    }
}

/// State of an Euler integration: the tissue, the time, the last forces and
/// scratch space.
#[derive(Debug, Clone)]
pub struct EulerState {
    /// The tissue being integrated.
    pub tissue: Tissue,
    /// Time in `gamma/(K A0)`.
    pub time: f64,
    /// Forces at the start of the last step.
    pub forces: Vec<Vec2>,
    /// Energy at the start of the last step.
    pub energy: f64,
    ws: Workspace,
}

impl EulerState {
    /// Start at time 0.
    pub fn new(tissue: Tissue) -> Self {
        let n = tissue.n_vertices();
        EulerState {
            tissue,
            time: 0.0,
            forces: vec![[0.0; 2]; n],
            energy: 0.0,
            ws: Workspace::new(),
        }
    }
}

/// One step `r <- r + dt/gamma F(r)`.
#[inline]
pub fn step(params: &EulerParams, state: &mut EulerState) {
    state.energy = energy_and_forces(&state.tissue, &mut state.ws, &mut state.forces);
    let c = params.dt / params.friction;
    for (r, f) in state.tissue.positions.iter_mut().zip(&state.forces) {
        r[0] += c * f[0];
        r[1] += c * f[1];
    }
    state.time += params.dt;
}
