//! Rescaled moduli of the paper's collapse figures.
//!
//! With a reference element of spring constant `E` and relaxation time `tau`
//! the collapse is `x = omega tau`, `G'/E`, `G''/E`:
//! * `sls`: the Maxwell element, `x = omega eta1/E1`, `G/E1` (Fig. 2e).
//! * `burgers`: [`CollapseElement::Slow`] uses element 1
//!   (`omega eta1/E1`, `G/E1`, low-frequency collapse, Fig. 2f);
//!   [`CollapseElement::Fast`] element 2 (`omega eta2/E2`, `G/E2`,
//!   high-frequency collapse, SI Fig. S-rescale_fluid_highF).
//! * `maxwell:N`: the slowest element (element 1) or, with `Fast`, element N.
//! * `fractional`: `x = omega tau1`, `G/E1`.
//! * `jeffreys` as `sls`, `burgers-jeffreys` as `burgers`: the scales are
//!   the base model's elements; the loss column keeps the parallel
//!   dashpot's share `omega eta_inf/E = x eta_inf/eta` (reference element's
//!   `eta`), so curves of different `eta_inf/eta` part at high `x`.
//!
//! Variant [`CollapseOptions::subtract_spring`]: the storage column becomes
//! `(G' - E_spring)/E` (`E2` of the SLS, Jeffreys and fractional models, `E0` of
//! `maxwell:N`). For the SLS this puts every `p0` on the single Maxwell
//! master curve `x^2/(1+x^2)`, `x/(1+x^2)` even when `E2/E1` varies, while
//! the plain `G'/E1` curves still differ by their plateau `E2/E1`.

use super::{FitError, FitResult, Model, ModuliData};
use std::io::Write;

/// Which element sets the scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CollapseElement {
    /// The slowest element (element 1): low-frequency collapse.
    #[default]
    Slow,
    /// The fastest element (last element): high-frequency collapse.
    Fast,
}

/// Options of [`collapse`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CollapseOptions {
    pub element: CollapseElement,
    pub subtract_spring: bool,
}

/// One rescaled data point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CollapsePoint {
    pub omega: f64,
    pub x: f64,
    pub storage_scaled: f64,
    pub loss_scaled: f64,
}

/// Rescale `data` with the parameters of `fit` (see module docs).
pub fn collapse(
    fit: &FitResult,
    data: &ModuliData,
    opts: CollapseOptions,
) -> Result<Vec<CollapsePoint>, FitError> {
    let model = fit.fitted_model;
    let get = |name: &str| {
        fit.parameters
            .get(name)
            .ok_or_else(|| FitError::MissingParameter {
                model: fit.model.clone(),
                name: name.to_string(),
            })
    };
    let n_el = match model {
        Model::Sls | Model::Jeffreys | Model::Fractional => 1,
        Model::Burgers | Model::BurgersJeffreys => 2,
        Model::Maxwell { n, .. } => n,
    };
    let k = match opts.element {
        CollapseElement::Slow => 1,
        CollapseElement::Fast => n_el,
    };
    let e = get(&format!("E{k}"))?;
    let tau = match model {
        Model::Fractional => {
            fit.timescales
                .get("tau1")
                .ok_or_else(|| FitError::MissingParameter {
                    model: fit.model.clone(),
                    name: "tau1".to_string(),
                })?
        }
        _ => get(&format!("eta{k}"))? / e,
    };
    let spring = if opts.subtract_spring {
        match model {
            Model::Sls | Model::Jeffreys | Model::Fractional => get("E2")?,
            Model::Maxwell { spring: true, .. } => get("E0")?,
            _ => return Err(FitError::NoSpring(fit.model.clone())),
        }
    } else {
        0.0
    };
    Ok((0..data.len())
        .map(|i| CollapsePoint {
            omega: data.omega[i],
            x: data.omega[i] * tau,
            storage_scaled: (data.storage[i] - spring) / e,
            loss_scaled: data.loss[i] / e,
        })
        .collect())
}

/// Write a collapse as CSV with header `omega,x,storage_scaled,loss_scaled`
/// (the fields of [`CollapsePoint`], one row each).
pub fn write_collapse_csv(points: &[CollapsePoint], out: impl Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    for p in points {
        w.serialize(p)?;
    }
    w.flush()
}
