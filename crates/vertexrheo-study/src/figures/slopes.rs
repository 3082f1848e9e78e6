//! Local exponent of the loss modulus, `d ln G''/d ln omega`, of ensemble
//! means (paper Fig. S12: the anomalous exponent of `G''` at intermediate
//! frequency, about 0.73, and how its onset moves with system size).
//!
//! The exponent is [`vertexrheo::fit::local_slopes`] of each selected ensemble
//! mean. Two numbers per ensemble go into the report:
//! - the **plateau slope**: the mean local exponent over the five adjacent
//!   frequencies where it varies least (smallest max - min) among the
//!   windows whose exponents all lie in `(0, 0.95)`: the anomalous
//!   intermediate-frequency regime, not the terminal `G'' ~ omega`
//!   (exponent 1) nor the high-frequency decay (negative);
//! - the **crossover frequency**: below the plateau, where the exponent has
//!   risen half-way from the plateau value to the low-frequency value of
//!   `G'' ~ omega` (exponent 1), interpolated in `ln omega` (none if the
//!   exponent never gets there within the data).

use super::{selected, Built, FigureInput};
use crate::ensemble::phase_name;
use crate::plot::{xy_panel, Figure, Marker, Scale, Series, SeriesStyle};
use crate::schema::PlotSpec;
use vertexrheo::fit::{local_slopes, ModuliData};
use vertexrheo::geometry::StrainMode;

/// Frequencies in the plateau window.
const WINDOW: usize = 5;

/// Exponents a plateau window must lie within (exclusive).
const ANOMALOUS: (f64, f64) = (0.0, 0.95);

/// Plateau slope, its frequency range, and the crossover frequency.
pub fn plateau_and_crossover(
    omega: &[f64],
    slope: &[f64],
) -> Option<(f64, (f64, f64), Option<f64>)> {
    if slope.len() < WINDOW {
        return None;
    }
    let (start, _) = (0..=slope.len() - WINDOW)
        .filter(|&i| {
            slope[i..i + WINDOW]
                .iter()
                .all(|&x| x > ANOMALOUS.0 && x < ANOMALOUS.1)
        })
        .map(|i| {
            let w = &slope[i..i + WINDOW];
            let hi = w.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let lo = w.iter().cloned().fold(f64::INFINITY, f64::min);
            (i, hi - lo)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let plateau = slope[start..start + WINDOW].iter().sum::<f64>() / WINDOW as f64;
    let level = 0.5 * (1.0 + plateau);
    // walk down in frequency from the plateau to where the slope reaches
    // `level`
    let mut crossover = None;
    for i in (1..=start).rev() {
        let (a, b) = (slope[i], slope[i - 1]);
        if (a - level) * (b - level) <= 0.0 && a != b {
            let t = (level - a) / (b - a);
            let u = omega[i].ln() + t * (omega[i - 1].ln() - omega[i].ln());
            crossover = Some(u.exp());
            break;
        }
    }
    Some((
        plateau,
        (omega[start], omega[start + WINDOW - 1]),
        crossover,
    ))
}

/// The figure: one curve per selected ensemble.
pub(super) fn slopes(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let mode = spec.mode.unwrap_or(StrainMode::Shear);
    let sym = if mode == StrainMode::Bulk { "B" } else { "G" };
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for (i, f) in input
        .fits
        .iter()
        .filter(|f| f.ensemble.mode == mode && selected(spec, &f.ensemble.family))
        .filter(|f| spec.phase.is_none() || f.ensemble.phase == spec.phase)
        .enumerate()
    {
        let e = &f.ensemble;
        // the phase of the ensemble's members (Hessian zero modes; none
        // above the size of the phase test)
        let phase = match e.phase {
            Some(p) => phase_name(p).to_string(),
            None => format!(
                "phase not computed (above {} degrees of freedom)",
                crate::compute::PHASE_MAX_DOFS
            ),
        };
        let data = ModuliData {
            omega: e.omega().to_vec(),
            storage: f.storage.clone(),
            loss: f.loss.clone(),
        };
        let s = match local_slopes(&data) {
            Ok(s) => s,
            Err(err) => {
                notes.push(format!(
                    "`{}` {}: no local exponent ({err})",
                    e.family,
                    e.label()
                ));
                continue;
            }
        };
        match plateau_and_crossover(&s.omega, &s.loss) {
            Some((p, (w0, w1), c)) => notes.push(format!(
                "`{}` {} ({} members, {phase}): plateau slope d ln {sym}''/d ln w = {p:.3} over w = {w0:.3e} .. {w1:.3e}; crossover (slope half-way between the plateau and 1) at w = {}",
                e.family,
                e.label(),
                e.members.len(),
                c.map(|c| format!("{c:.3e}"))
                    .unwrap_or_else(|| "none within the data".into())
            )),
            None => notes.push(format!(
                "`{}` {} ({phase}): no plateau of d ln {sym}''/d ln w ({WINDOW} adjacent frequencies with exponents in ({}, {}))",
                e.family,
                e.label(),
                ANOMALOUS.0,
                ANOMALOUS.1
            )),
        }
        series.push(Series::new(
            if e.members.len() < e.group_size {
                // a mixed ensemble's label names its phase already
                format!("{} {}", e.family, e.label())
            } else {
                format!(
                    "{} {}, {}",
                    e.family,
                    e.label(),
                    e.phase.map_or("phase unknown", phase_name)
                )
            },
            s.omega,
            s.loss,
            SeriesStyle::line_markers(i, Marker::Circle),
        ));
    }
    if series.is_empty() {
        return Ok(None);
    }
    let panel = xy_panel(
        "",
        "ω [K A0/γ]",
        &format!("d ln {sym}″ / d ln ω"),
        Scale::Log,
        Scale::Linear,
        series,
    );
    Ok(Some((Figure::single(panel), notes)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plateau_and_crossover_of_a_known_exponent_profile() {
        // slope 1 at low frequency, 0.73 from w = 1 on, a linear ramp in
        // ln w between 1e-2 and 1: half-way (0.865) at w = 0.1
        let omega: Vec<f64> = (0..61).map(|i| 10f64.powf(-4.0 + 0.1 * i as f64)).collect();
        let slope: Vec<f64> = omega
            .iter()
            .map(|w| {
                let u = w.log10();
                if u <= -2.0 {
                    1.0
                } else if u >= 0.0 {
                    0.73
                } else {
                    1.0 - 0.27 * (u + 2.0) / 2.0
                }
            })
            .collect();
        // the terminal regime (exponent 1) is as flat but not anomalous
        let (p, (w0, _), c) = plateau_and_crossover(&omega, &slope).unwrap();
        assert!((p - 0.73).abs() < 1e-12, "{p}");
        assert!(w0 >= 0.999, "{w0}");
        let c = c.unwrap();
        assert!((c.log10() + 1.0).abs() < 1e-9, "{c}");
    }
}
