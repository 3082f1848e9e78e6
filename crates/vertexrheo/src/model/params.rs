//! Vertex-model parameters.

use serde::{Deserialize, Serialize};

/// Default perimeter modulus `Gamma = 1/(2 sqrt 3) ≈ 0.2887 K A0`, the paper's
/// `Gamma/(K A0) ≈ 0.289`.
pub const DEFAULT_GAMMA: f64 = 0.288_675_134_594_812_9;

/// Uniform parameters of the energy
/// `E = sum_C [K/2 (A_C - A0)^2 + Gamma/2 (P_C - P0)^2] + sum_j Lambda l_j`,
/// `P0 = p0 sqrt(A0)`, `l_j` the junction lengths (see [`super::terms`]).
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
    /// Junction line tension `Lambda` in `K A0^{3/2}` (default 0; may be
    /// negative). Absent in version-1 tissue files, which means 0.
    pub line_tension: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            k: 1.0,
            a0: 1.0,
            gamma: DEFAULT_GAMMA,
            p0: 3.6,
            line_tension: 0.0,
        }
    }
}

/// Admitted ranges of the parameters (checked when a tissue is built or
/// loaded, for the `uniform` and the `per_cell` forms alike). The model is
/// scale free, so these bounds only keep values far from anything physical
/// (and from overflow of `K/2 (A - A0)^2` and its derivatives) out:
///
/// | parameter | admitted | unit |
/// |---|---|---|
/// | `K` | finite, `1e-6 <= K <= 1e6` | the file's stress unit |
/// | `A0` | finite, `1e-6 <= A0 <= 1e6` | the file's length squared |
/// | `Gamma` | finite, `0 <= Gamma <= 1e6` (`0`: no perimeter term) | `K A0` |
/// | `p0` | finite, `0 < p0 <= 100` | dimensionless, `P0 / sqrt(A0)` |
/// | `Lambda` | finite, `-1e6 <= Lambda <= 1e6` (`0`: no line tension) | `K A0^{3/2}` |
///
/// In the per-cell form `p0` holds preferred perimeters `P_C0`, checked as
/// `0 < P_C0 <= 100 sqrt(A_C0)`.
pub mod ranges {
    /// Smallest admitted `K` and `A0`.
    pub const MIN_MODULUS: f64 = 1e-6;
    /// Largest admitted `K`, `A0` and `Gamma`.
    pub const MAX_MODULUS: f64 = 1e6;
    /// Largest admitted shape index `p0`.
    pub const MAX_P0: f64 = 100.0;
    /// Largest admitted `|Lambda|` (line tension).
    pub const MAX_LINE_TENSION: f64 = 1e6;
}

/// A non-physical parameter value, or per-cell values that do not match
/// the cells.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A value outside its admitted range.
    #[error("{name} = {}{} is not physical: {requirement}", short_number(*value), cell.map(|c| format!(" (cell {c})")).unwrap_or_default())]
    Value {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The cell, for per-cell parameters.
        cell: Option<usize>,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A per-cell parameter list of the wrong length.
    #[error("per-cell {name} has {len} values for {cells} cells (one value per cell is needed)")]
    Length {
        /// Parameter name.
        name: &'static str,
        /// Values given.
        len: usize,
        /// Cells.
        cells: usize,
    },
}

/// `value` for messages: plain between `1e-4` and `1e6` (and 0), else in
/// exponent form (`1e300`, not three hundred digits).
pub fn short_number(value: f64) -> String {
    let a = value.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// Check that `value` is finite and strictly positive.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::Value {
            name,
            value,
            cell: None,
            requirement: "must be finite and > 0",
        })
    }
}

/// Check one parameter value against [`ranges`]; `p0` is a shape index.
fn check(name: &'static str, value: f64, cell: Option<usize>) -> Result<(), ParamError> {
    use ranges::*;
    let (ok, requirement) = match name {
        "K" | "A0" => (
            (MIN_MODULUS..=MAX_MODULUS).contains(&value),
            "must be finite and in [1e-6, 1e6]",
        ),
        "Gamma" => (
            (0.0..=MAX_MODULUS).contains(&value),
            "must be finite and in [0, 1e6]",
        ),
        "Lambda" => (
            (-MAX_LINE_TENSION..=MAX_LINE_TENSION).contains(&value),
            "must be finite and in [-1e6, 1e6]",
        ),
        _ => (
            value > 0.0 && value <= MAX_P0,
            "must be finite and in (0, 100]",
        ),
    };
    if ok {
        Ok(())
    } else {
        Err(ParamError::Value {
            name,
            value,
            cell,
            requirement,
        })
    }
}

impl ModelParams {
    /// With a different `p0`.
    pub fn with_p0(self, p0: f64) -> Self {
        ModelParams { p0, ..self }
    }

    /// Validate against the admitted [`ranges`].
    pub fn validate(&self) -> Result<(), ParamError> {
        check("K", self.k, None)?;
        check("A0", self.a0, None)?;
        check("Gamma", self.gamma, None)?;
        check("p0", self.p0, None)?;
        check("Lambda", self.line_tension, None)
    }

    /// With a different line tension `Lambda`.
    pub fn with_line_tension(self, line_tension: f64) -> Self {
        ModelParams {
            line_tension,
            ..self
        }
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
    /// Line tensions `Lambda_C` (`K A0^{3/2}`): a junction between cells `C`
    /// and `C'` has the tension `(Lambda_C + Lambda_C')/2`. Empty when read
    /// from a file without it (version 1), which
    /// [`CellParams::fill_defaults`] turns into zeros.
    #[serde(default)]
    pub line_tension: Vec<f64>,
}

impl CellParams {
    /// All `n` cells with the same parameters.
    pub fn uniform(n: usize, m: &ModelParams) -> Self {
        CellParams {
            k: vec![m.k; n],
            a0: vec![m.a0; n],
            gamma: vec![m.gamma; n],
            p0: vec![m.preferred_perimeter(); n],
            line_tension: vec![m.line_tension; n],
        }
    }

    /// Give parameters absent from older files (or left empty by a reader of
    /// a foreign format) their defaults for `n` cells (no line tension).
    pub fn fill_defaults(&mut self, n: usize) {
        if self.line_tension.is_empty() {
            self.line_tension = vec![0.0; n];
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
        let (k, a0, gamma, p0, line_tension) = (
            first(&self.k)?,
            first(&self.a0)?,
            first(&self.gamma)?,
            first(&self.p0)?,
            first(&self.line_tension)?,
        );
        Some(ModelParams {
            k,
            a0,
            gamma,
            p0: p0 / a0.sqrt(),
            line_tension,
        })
    }

    /// Set every cell's target shape index (`P_C0 = p0 sqrt(A_C0)`).
    pub fn set_p0(&mut self, p0: f64) {
        for (p, a) in self.p0.iter_mut().zip(&self.a0) {
            *p = p0 * a.sqrt();
        }
    }

    /// Validate lengths and values against the admitted [`ranges`] (the
    /// shape index of cell `C` is `P_C0 / sqrt(A_C0)`); errors name the cell.
    pub fn validate(&self, n_cells: usize) -> Result<(), ParamError> {
        for (name, v) in [
            ("K", &self.k),
            ("A0", &self.a0),
            ("Gamma", &self.gamma),
            ("P0", &self.p0),
            ("Lambda", &self.line_tension),
        ] {
            if v.len() != n_cells {
                return Err(ParamError::Length {
                    name,
                    len: v.len(),
                    cells: n_cells,
                });
            }
        }
        for c in 0..n_cells {
            check("K", self.k[c], Some(c))?;
            check("A0", self.a0[c], Some(c))?;
            check("Gamma", self.gamma[c], Some(c))?;
            check("Lambda", self.line_tension[c], Some(c))?;
            let p = self.p0[c];
            if !(p > 0.0 && p <= ranges::MAX_P0 * self.a0[c].sqrt()) {
                return Err(ParamError::Value {
                    name: "P0",
                    value: p,
                    cell: Some(c),
                    requirement: "must be finite and in (0, 100 sqrt(A0)]",
                });
            }
        }
        Ok(())
    }
}
