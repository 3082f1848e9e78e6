//! Vertex-model parameters.

use serde::{Deserialize, Serialize};

/// Default perimeter modulus `Gamma = 1/(2 sqrt 3) ≈ 0.2887 K A0`, the paper's
/// `Gamma/(K A0) ≈ 0.289`.
pub const DEFAULT_GAMMA: f64 = 0.288_675_134_594_812_9;

/// Uniform parameters of the energy
/// `E = sum_C K/2 (A_C - A0)^2 + Gamma/2 (P_C - P0)^2`, `P0 = p0 sqrt(A0)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Area modulus `K` (default 1; the unit of stress is `K A0`).
    pub k: f64,
    /// Preferred area `A0` (default 1; the unit of length is `sqrt(A0)`).
    pub a0: f64,
    /// Perimeter modulus `Gamma` in `K A0` (default `1/(2 sqrt 3)`).
    pub gamma: f64,
    /// Target shape index `p0 = P0 / sqrt(A0)` (dimensionless, default 3.6).
    pub p0: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            k: 1.0,
            a0: 1.0,
            gamma: DEFAULT_GAMMA,
            p0: 3.6,
        }
    }
}

/// A non-physical parameter value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value} is not physical: {requirement}")]
pub struct ParamError {
    /// Parameter name.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must satisfy.
    pub requirement: &'static str,
}

/// Check that `value` is finite and strictly positive.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError {
            name,
            value,
            requirement: "must be finite and > 0",
        })
    }
}

impl ModelParams {
    /// With a different `p0`.
    pub fn with_p0(self, p0: f64) -> Self {
        ModelParams { p0, ..self }
    }

    /// Validate: `K, A0, p0 > 0`, `Gamma >= 0`, all finite.
    pub fn validate(&self) -> Result<(), ParamError> {
        require_positive("K", self.k)?;
        require_positive("A0", self.a0)?;
        require_positive("p0", self.p0)?;
        if !(self.gamma.is_finite() && self.gamma >= 0.0) {
            return Err(ParamError {
                name: "Gamma",
                value: self.gamma,
                requirement: "must be finite and >= 0",
            });
        }
        Ok(())
    }

    /// Preferred perimeter `P0 = p0 sqrt(A0)`.
    pub fn preferred_perimeter(&self) -> f64 {
        self.p0 * self.a0.sqrt()
    }
}

/// Per-cell parameters (structure of arrays, one entry per cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellParams {
    /// Area moduli `K_C`.
    pub k: Vec<f64>,
    /// Preferred areas `A_C0`.
    pub a0: Vec<f64>,
    /// Perimeter moduli `Gamma_C`.
    pub gamma: Vec<f64>,
    /// Preferred perimeters `P_C0` (not shape indices).
    pub p0: Vec<f64>,
}

impl CellParams {
    /// All `n` cells with the same parameters.
    pub fn uniform(n: usize, m: &ModelParams) -> Self {
        CellParams {
            k: vec![m.k; n],
            a0: vec![m.a0; n],
            gamma: vec![m.gamma; n],
            p0: vec![m.preferred_perimeter(); n],
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.k.len()
    }

    /// True when there are no cells.
    pub fn is_empty(&self) -> bool {
        self.k.is_empty()
    }

    /// The uniform parameters, if all cells share them.
    pub fn as_uniform(&self) -> Option<ModelParams> {
        let first = |v: &[f64]| v.first().copied().filter(|x| v.iter().all(|y| y == x));
        let (k, a0, gamma, p0) = (
            first(&self.k)?,
            first(&self.a0)?,
            first(&self.gamma)?,
            first(&self.p0)?,
        );
        Some(ModelParams {
            k,
            a0,
            gamma,
            p0: p0 / a0.sqrt(),
        })
    }

    /// Set every cell's target shape index (`P_C0 = p0 sqrt(A_C0)`).
    pub fn set_p0(&mut self, p0: f64) {
        for (p, a) in self.p0.iter_mut().zip(&self.a0) {
            *p = p0 * a.sqrt();
        }
    }

    /// Validate lengths and values.
    pub fn validate(&self, n_cells: usize) -> Result<(), ParamError> {
        for (name, v) in [
            ("K", &self.k),
            ("A0", &self.a0),
            ("Gamma", &self.gamma),
            ("P0", &self.p0),
        ] {
            if v.len() != n_cells {
                return Err(ParamError {
                    name,
                    value: v.len() as f64,
                    requirement: "needs one value per cell",
                });
            }
            for &x in v.iter() {
                let ok = if name == "Gamma" {
                    x.is_finite() && x >= 0.0
                } else {
                    x.is_finite() && x > 0.0
                };
                if !ok {
                    return Err(ParamError {
                        name,
                        value: x,
                        requirement: "must be finite and > 0 (Gamma >= 0)",
                    });
                }
            }
        }
        Ok(())
    }
}
