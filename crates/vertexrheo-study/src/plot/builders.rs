//! Builders for the paper's kinds of panels.

use super::style::{Colour, Line, Marker, SeriesStyle};
use super::{Panel, Scale, Series};

/// Storage and loss moduli of one curve (one `p0`, one tiling …) for
/// [`moduli_panel`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModuliCurve {
    /// Legend label of the curve, e.g. `"p0 = 3.80"`.
    pub label: String,
    /// Angular frequencies.
    pub omega: Vec<f64>,
    /// Storage modulus `G'(omega)` (or `B'`).
    pub storage: Vec<f64>,
    /// Loss modulus `G''(omega)` (or `B''`).
    pub loss: Vec<f64>,
    /// Error bars of the storage modulus.
    pub storage_err: Option<Vec<f64>>,
    /// Error bars of the loss modulus.
    pub loss_err: Option<Vec<f64>>,
    /// A fitted model evaluated on its own frequency grid:
    /// `(omega, storage, loss)`, drawn as dashed lines.
    pub fit: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

/// Moduli at most this fraction of a panel's largest are zeros to
/// round-off and not drawn on its log axes ([`moduli_panel`]).
pub const ROUND_OFF: f64 = 1e-12;

/// `v` with every value of magnitude at most [`ROUND_OFF`] times `largest`
/// set to zero (which a log axis does not draw): moduli that are zero to
/// round-off.
pub fn round_off_to_zero(v: &[f64], largest: f64) -> Vec<f64> {
    let floor = ROUND_OFF * largest.abs();
    v.iter()
        .map(|&x| if x.abs() <= floor { 0.0 } else { x })
        .collect()
}

/// A log–log panel of storage and loss moduli against frequency.
///
/// Curve `i` uses palette colour `i`: storage as filled circles, loss as
/// open circles of the same colour, error bars when given, and the fit (if
/// any) as dashed lines of the same colour, drawn under the markers. The
/// legend is compact: one entry per non-empty curve label in its colour
/// (a filled circle), then black key entries `G′` (filled), `G″` (open)
/// and `fit` (dashed, if any curve has a fit). Moduli
/// that are zero or negative (e.g. `G'' = 0` of a purely elastic solid)
/// cannot appear on a log axis and are skipped, and so are values at most
/// [`ROUND_OFF`] times the panel's largest modulus: zeros computed to
/// round-off (the `B'' ~ 1e-30` of an exactly elastic bulk response), which
/// would otherwise stretch the axis over thirty decades and squash the
/// data into a line. Axis labels are
/// `"ω [K A0/γ]"` and `"G′, G″ [K A0]"`; [`moduli_panel_for`] makes the same
/// panel for another modulus symbol (bulk moduli `B′`, `B″`).
pub fn moduli_panel(title: &str, curves: &[ModuliCurve]) -> Panel {
    moduli_panel_for(title, curves, "G")
}

/// [`moduli_panel`] for the modulus called `symbol` (e.g. `"B"` for the
/// bulk moduli `B′`, `B″`): the ordinate label and legend key use it.
pub fn moduli_panel_for(title: &str, curves: &[ModuliCurve], symbol: &str) -> Panel {
    let (storage_name, loss_name) = (format!("{symbol}′"), format!("{symbol}″"));
    let largest = curves
        .iter()
        .flat_map(|c| c.storage.iter().chain(&c.loss))
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let drawn = |v: &[f64]| round_off_to_zero(v, largest);
    let mut panel = Panel::new(
        title,
        "ω [K A0/γ]",
        format!("{storage_name}, {loss_name} [K A0]"),
    )
    .with_scales(Scale::Log, Scale::Log);
    let style = |colour, marker| SeriesStyle {
        colour,
        line: Line::None,
        marker,
    };
    for (i, c) in curves.iter().enumerate() {
        let colour = Colour::palette(i);
        if let Some((w, gs, gl)) = &c.fit {
            let dashed = SeriesStyle::dashed(i).with_colour(colour);
            panel
                .series
                .push(Series::new("", w.clone(), drawn(gs), dashed));
            panel
                .series
                .push(Series::new("", w.clone(), drawn(gl), dashed));
        }
        panel.series.push(Series {
            label: c.label.clone(),
            x: c.omega.clone(),
            y: drawn(&c.storage),
            y_err: c.storage_err.clone(),
            style: style(colour, Marker::Circle),
        });
        panel.series.push(Series {
            label: String::new(),
            x: c.omega.clone(),
            y: drawn(&c.loss),
            y_err: c.loss_err.clone(),
            style: style(colour, Marker::OpenCircle),
        });
    }
    // legend key: data-free series that only add legend entries
    let key = |label: &str, style| Series::new(label, Vec::new(), Vec::new(), style);
    panel
        .series
        .push(key(&storage_name, style(Colour::BLACK, Marker::Circle)));
    panel
        .series
        .push(key(&loss_name, style(Colour::BLACK, Marker::OpenCircle)));
    if curves.iter().any(|c| c.fit.is_some()) {
        panel.series.push(key(
            "fit",
            SeriesStyle::dashed(0).with_colour(Colour::BLACK),
        ));
    }
    panel
}

/// A generic panel of the given series, with a legend if any series has a
/// label and no shaded ranges.
pub fn xy_panel(
    title: &str,
    x_label: &str,
    y_label: &str,
    x_scale: Scale,
    y_scale: Scale,
    series: Vec<Series>,
) -> Panel {
    let legend = series.iter().any(|s| !s.label.is_empty());
    let mut panel = Panel::new(title, x_label, y_label).with_scales(x_scale, y_scale);
    panel.series = series;
    panel.legend = legend;
    panel
}
