//! Axis scales, data ranges, tick positions and tick labels.
//!
//! Everything is drawn in *plot space*: the value itself on a linear axis,
//! `log10(value)` on a logarithmic one. Ticks are computed here (decades on
//! log axes, 1–2–5 steps on linear ones) and handed to plotters as fixed key
//! points, so both axis kinds share one coordinate type.

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scale {
    /// Linear axis.
    Linear,
    /// Base-10 logarithmic axis. Non-positive values cannot be shown and are
    /// skipped.
    Log,
}

impl Scale {
    /// Map a data value to plot space, or `None` if it cannot be shown
    /// (non-finite, or non-positive on a log axis).
    pub(crate) fn to_plot(self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        match self {
            Scale::Linear => Some(v),
            Scale::Log if v > 0.0 => Some(v.log10()),
            Scale::Log => None,
        }
    }
}

/// A laid-out axis: range and ticks in plot space.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    pub scale: Scale,
    /// Lower end of the axis, plot space.
    pub lo: f64,
    /// Upper end of the axis, plot space.
    pub hi: f64,
    /// Labelled ticks (with bold grid lines), plot space.
    pub major: Vec<f64>,
    /// Unlabelled minor ticks (light grid lines), plot space.
    pub minor: Vec<f64>,
    /// On a log axis spanning less than a factor of about two: the linear
    /// tick step in data space the ticks were placed at (labels then use
    /// linear formatting).
    linear_step: Option<f64>,
}

/// Relative margin added on each side of the data range.
const MARGIN: f64 = 0.05;

impl Axis {
    /// Lay out an axis covering plot-space values `min..=max` (`None` when
    /// there are no data: a default range is used).
    pub fn from_extent(scale: Scale, extent: Option<(f64, f64)>) -> Self {
        let (lo, hi) = match extent {
            // no data: 0..1 on a linear axis, 1..10 on a log one
            None => (0.0, 1.0),
            Some((min, max)) => {
                let span = max - min;
                // a span at round-off level (values equal but for the last
                // digits, e.g. B'/E = 1 +- 4e-16) is one value: no ticks
                // at steps of 1e-16
                let resolvable = match scale {
                    Scale::Log => 1e-9,
                    Scale::Linear => 1e-12 * min.abs().max(max.abs()),
                };
                if span > resolvable {
                    (min - MARGIN * span, max + MARGIN * span)
                } else {
                    let pad = match scale {
                        Scale::Log => 0.5,
                        Scale::Linear if min != 0.0 => 0.1 * min.abs(),
                        Scale::Linear => 1.0,
                    };
                    let centre = 0.5 * (min + max);
                    (centre - pad, centre + pad)
                }
            }
        };
        Self::with_range(scale, lo, hi)
    }

    /// Lay out an axis from `lo` to `hi` exactly (plot space, `lo < hi`).
    pub fn with_range(scale: Scale, lo: f64, hi: f64) -> Self {
        let (major, minor, linear_step) = match scale {
            Scale::Linear => {
                let (major, minor) = linear_ticks(lo, hi);
                (major, minor, None)
            }
            Scale::Log => match log_ticks(lo, hi) {
                Some((major, minor)) => (major, minor, None),
                None => {
                    // too narrow for k × 10^n ticks: linear ticks in data space
                    let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
                    let (major, minor) = linear_ticks(a, b);
                    let step = nice_step(b - a, 6.0).0;
                    let log =
                        |v: Vec<f64>| v.into_iter().filter(|&x| x > 0.0).map(f64::log10).collect();
                    (log(major), log(minor), Some(step))
                }
            },
        };
        Self {
            scale,
            lo,
            hi,
            major,
            minor,
            linear_step,
        }
    }

    /// Clamp a plot-space value into the axis range.
    pub fn clamp(&self, v: f64) -> f64 {
        v.clamp(self.lo, self.hi)
    }

    /// Fractional position (0 at `lo`, 1 at `hi`) of a plot-space value.
    pub fn fraction(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }

    /// The label of a major tick at plot-space value `v`.
    pub fn label(&self, v: f64) -> String {
        match self.scale {
            Scale::Linear => format_linear(v, self.step()),
            Scale::Log => match self.linear_step {
                Some(step) => format_linear(10f64.powf(v), step),
                None => format_log(v),
            },
        }
    }

    /// Spacing of the major ticks (linear axes), used for label precision.
    fn step(&self) -> f64 {
        match self.major.as_slice() {
            [a, b, ..] => b - a,
            _ => (self.hi - self.lo).abs().max(f64::MIN_POSITIVE),
        }
    }
}

/// Extend an optional `(min, max)` extent by a value.
pub(crate) fn extend(extent: &mut Option<(f64, f64)>, v: f64) {
    *extent = Some(match *extent {
        None => (v, v),
        Some((a, b)) => (a.min(v), b.max(v)),
    });
}

/// A "nice" step (1, 2 or 5 times a power of ten) giving about `target`
/// intervals over `span`, and the number of minor subdivisions per step.
fn nice_step(span: f64, target: f64) -> (f64, usize) {
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let (mult, sub) = if norm <= 1.0 {
        (1.0, 5)
    } else if norm <= 2.0 {
        (2.0, 4)
    } else if norm <= 5.0 {
        (5.0, 5)
    } else {
        (10.0, 5)
    };
    (mult * mag, sub)
}

/// Major and minor ticks of a linear axis over `lo..=hi`.
fn linear_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (step, sub) = nice_step(hi - lo, 6.0);
    let count = (hi - lo) / step;
    if !(count.is_finite() && step > 0.0 && count < 100.0) {
        // absurd range (overflowing span): label the ends only
        return (vec![lo, hi], Vec::new());
    }
    let tol = 1e-9 * step;
    let first = ((lo - tol) / step).ceil() as i64;
    let last = ((hi + tol) / step).floor() as i64;
    let major: Vec<f64> = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // avoid "-0" and round-off like 0.30000000000000004
            if v.abs() < tol {
                0.0
            } else {
                v
            }
        })
        .collect();
    let minor_step = step / sub as f64;
    let mfirst = ((lo - tol) / minor_step).ceil() as i64;
    let mlast = ((hi + tol) / minor_step).floor() as i64;
    let minor = (mfirst..=mlast)
        .filter(|k| k % sub as i64 != 0)
        .map(|k| k as f64 * minor_step)
        .collect();
    (major, minor)
}

/// Major and minor ticks of a log axis over plot-space `lo..=hi` (decades).
///
/// Majors are whole decades, thinned to at most about eight labels; when the
/// range holds fewer than two decades, 2× and 5× (then all k×) ticks are
/// labelled too so that every axis carries at least two labels; `None` when
/// even that gives fewer than two.
fn log_ticks(lo: f64, hi: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let tol = 1e-9;
    let d0 = (lo - tol).floor() as i64;
    let d1 = (hi + tol).ceil() as i64;
    let inside = |v: f64| v >= lo - tol && v <= hi + tol;
    let decades: Vec<i64> = (d0..=d1).filter(|&d| inside(d as f64)).collect();
    let at = |d: i64, k: u32| d as f64 + f64::from(k).log10();
    if decades.len() >= 2 {
        let every = decades.len().div_ceil(8) as i64;
        let major: Vec<f64> = decades
            .iter()
            .filter(|&&d| d.rem_euclid(every) == 0)
            .map(|&d| d as f64)
            .collect();
        let minor: Vec<f64> = if every == 1 {
            (d0..=d1)
                .flat_map(|d| (2..=9).map(move |k| at(d, k)))
                .filter(|&v| inside(v))
                .collect()
        } else {
            decades
                .iter()
                .filter(|&&d| d.rem_euclid(every) != 0)
                .map(|&d| d as f64)
                .collect()
        };
        return Some((major, minor));
    }
    for ks in [&[1u32, 2, 5][..], &[1, 2, 3, 4, 5, 6, 7, 8, 9][..]] {
        let major: Vec<f64> = (d0..=d1)
            .flat_map(|d| ks.iter().map(move |&k| at(d, k)))
            .filter(|&v| inside(v))
            .collect();
        if major.len() >= 2 {
            let minor = (d0..=d1)
                .flat_map(|d| (2..=9).map(move |k| at(d, k)))
                .filter(|&v| inside(v) && !major.iter().any(|m| (m - v).abs() < tol))
                .collect();
            return Some((major, minor));
        }
    }
    None
}

/// `10` with the exponent `e` in superscript digits (`10⁻³`, `10⁰`,
/// `10¹²`), as the embedded font has them.
pub(crate) fn power_of_ten(e: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::from("10");
    if e < 0 {
        out.push('⁻');
    }
    for d in e.unsigned_abs().to_string().bytes() {
        out.push(DIGITS[(d - b'0') as usize]);
    }
    out
}

/// Label of a log-axis tick at plot-space `v`: every decade as a power of
/// ten with a superscript exponent (`10⁻³`, `10⁻¹`, `10⁰`, `10²`), so that
/// one axis never mixes `1e-4` with `0.1`; sub-decade ticks as `2×10⁻³`
/// (`2`, `5` in the decade of one).
pub(crate) fn format_log(v: f64) -> String {
    let e = v.floor();
    let mantissa = 10f64.powf(v - e);
    let e = e as i32;
    let m = mantissa.round();
    if (mantissa - m).abs() > 1e-6 * mantissa || m >= 10.0 {
        // not a k × 10^e tick (narrow-range fallback): three significant digits
        return trim_float(&format!("{:.3e}", 10f64.powf(v)));
    }
    let m = m as i64;
    match (m, e) {
        (1, _) => power_of_ten(e),
        (_, 0) => format!("{m}"),
        _ => format!("{m}×{}", power_of_ten(e)),
    }
}

/// Label of a linear-axis tick at `v` with tick spacing `step`.
pub(crate) fn format_linear(v: f64, step: f64) -> String {
    let step = step.abs().max(f64::MIN_POSITIVE);
    if v == 0.0 {
        return "0".into();
    }
    let step_exp = step.log10().floor() as i32;
    if v.abs() >= 1e5 || step < 1e-3 {
        let v_exp = v.abs().log10().floor() as i32;
        let digits = (v_exp - step_exp).max(0) as usize;
        return trim_float(&format!("{v:.digits$e}"));
    }
    let decimals = (-step_exp).max(0) as usize;
    format!("{v:.decimals$}")
}

/// Remove trailing zeros of a mantissa: `"2.500e-3"` → `"2.5e-3"`.
fn trim_float(s: &str) -> String {
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        _ => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_labels() {
        assert_eq!(format_log(-3.0), "10⁻³");
        assert_eq!(format_log(-1.0), "10⁻¹");
        assert_eq!(format_log(0.0), "10⁰");
        assert_eq!(format_log(2.0), "10²");
        assert_eq!(format_log(12.0), "10¹²");
        assert_eq!(format_log(2f64.log10() - 3.0), "2×10⁻³");
        assert_eq!(format_log(5f64.log10() - 1.0), "5×10⁻¹");
        assert_eq!(format_log(5f64.log10()), "5");
    }

    #[test]
    fn log_ticks_over_seven_decades_are_decades() {
        let a = Axis::from_extent(Scale::Log, Some((-4.0, 3.0)));
        assert_eq!(a.major, vec![-4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
        assert!(a.minor.len() > 40);
        assert!(a.minor.iter().all(|&v| v >= a.lo && v <= a.hi));
    }

    #[test]
    fn many_decades_are_thinned() {
        let a = Axis::from_extent(Scale::Log, Some((-12.0, 6.0)));
        assert!(a.major.len() <= 9 && a.major.len() >= 5, "{:?}", a.major);
        assert!(a.major.contains(&0.0));
    }

    #[test]
    fn narrow_log_range_still_has_labels() {
        let a = Axis::from_extent(Scale::Log, Some((0.1, 0.5)));
        assert!(a.major.len() >= 2, "{:?}", a.major);
        let labels: Vec<String> = a.major.iter().map(|&v| a.label(v)).collect();
        assert!(labels.iter().all(|l| !l.is_empty()), "{labels:?}");
        // 1.1 .. 1.3: no k x 10^n inside, linear ticks in data space
        let b = Axis::from_extent(Scale::Log, Some((1.1f64.log10(), 1.3f64.log10())));
        let labels: Vec<String> = b.major.iter().map(|&v| b.label(v)).collect();
        assert!(labels.len() >= 3, "{labels:?}");
        assert!(
            labels.contains(&"1.20".to_string()) || labels.contains(&"1.2".to_string()),
            "{labels:?}"
        );
        assert!(b.major.iter().all(|&v| v >= b.lo && v <= b.hi));
    }

    #[test]
    fn linear_ticks_and_labels() {
        let a = Axis::from_extent(Scale::Linear, Some((3.6, 3.9)));
        let labels: Vec<String> = a.major.iter().map(|&v| a.label(v)).collect();
        assert!(labels.contains(&"3.70".to_string()) || labels.contains(&"3.7".to_string()));
        assert!(a.major.len() >= 3 && a.major.len() <= 10, "{labels:?}");
        let b = Axis::from_extent(Scale::Linear, Some((-1.0, 1.0)));
        let labels: Vec<String> = b.major.iter().map(|&v| b.label(v)).collect();
        assert!(labels.contains(&"0".to_string()), "{labels:?}");
        assert!(!labels.iter().any(|l| l == "-0"));
    }

    #[test]
    fn degenerate_extents_get_a_range() {
        let a = Axis::from_extent(Scale::Linear, Some((2.0, 2.0)));
        assert!(a.lo < 2.0 && a.hi > 2.0);
        let b = Axis::from_extent(Scale::Log, Some((1.0, 1.0)));
        assert!(b.lo < 1.0 && b.hi > 1.0 && b.major.len() >= 2);
        let c = Axis::from_extent(Scale::Linear, None);
        assert!(c.major.len() >= 2);
        // equal to round-off: as one value, with short labels
        let d = Axis::from_extent(Scale::Log, Some((0.0, 2e-16)));
        assert!(d.hi - d.lo > 0.5, "{d:?}");
        assert!(
            d.major.iter().all(|&v| d.label(v).chars().count() <= 6),
            "{d:?}"
        );
        let e = Axis::from_extent(Scale::Linear, Some((1.0, 1.0 + 4e-16)));
        assert!(e.hi - e.lo > 0.1 && e.major.iter().all(|&v| e.label(v).chars().count() <= 6));
    }

    #[test]
    fn extreme_ranges_do_not_hang() {
        let a = Axis::from_extent(Scale::Linear, Some((-1e308, 1e308)));
        assert!(a.major.len() <= 100);
        let b = Axis::from_extent(Scale::Linear, Some((1.0, 1.0 + 1e-15)));
        assert!(b.major.len() <= 100);
        let c = Axis::from_extent(Scale::Log, Some((-320.0, 308.0)));
        assert!(c.major.len() <= 9);
    }

    #[test]
    fn scientific_linear_labels() {
        assert_eq!(format_linear(2e-4, 1e-4), "2e-4");
        assert_eq!(format_linear(150000.0, 50000.0), "1.5e5");
        assert_eq!(format_linear(0.25, 0.05), "0.25");
    }

    #[test]
    fn log_scale_skips_non_positive() {
        assert_eq!(Scale::Log.to_plot(0.0), None);
        assert_eq!(Scale::Log.to_plot(-1.0), None);
        assert_eq!(Scale::Log.to_plot(f64::NAN), None);
        assert_eq!(Scale::Log.to_plot(100.0), Some(2.0));
        assert_eq!(Scale::Linear.to_plot(-1.0), Some(-1.0));
    }
}
