//! Filled or outlined polygons in data coordinates (tissue snapshots).

use super::style::Colour;

/// A closed polygon drawn in data coordinates, behind the series of its
/// panel. Polygons are only drawn on linear axes (on a log axis they are
/// skipped).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Vertices in data coordinates (closed implicitly; fewer than 3 points
    /// draw nothing).
    pub points: Vec<(f64, f64)>,
    /// Fill colour (`None`: not filled).
    pub fill: Option<Colour>,
    /// Fill opacity in `[0, 1]` (1 = opaque).
    pub fill_opacity: f64,
    /// Outline colour (`None`: no outline).
    pub stroke: Option<Colour>,
    /// Outline width in pixels at the default panel size.
    pub stroke_width: f64,
}

impl Polygon {
    /// An opaque filled polygon with a thin dark outline.
    pub fn filled(points: Vec<(f64, f64)>, fill: Colour) -> Self {
        Self {
            points,
            fill: Some(fill),
            fill_opacity: 1.0,
            stroke: Some(Colour::rgb(40, 40, 40)),
            stroke_width: 1.0,
        }
    }

    /// An outline only.
    pub fn outline(points: Vec<(f64, f64)>, stroke: Colour, width: f64) -> Self {
        Self {
            points,
            fill: None,
            fill_opacity: 1.0,
            stroke: Some(stroke),
            stroke_width: width,
        }
    }

    /// The same polygon with the given fill opacity.
    pub fn with_opacity(mut self, opacity: f64) -> Self {
        self.fill_opacity = opacity.clamp(0.0, 1.0);
        self
    }
}

/// Widen the shorter of two extents around its centre so that one data
/// unit has the same length in pixels on both axes of a plotting area of
/// `w_px` x `h_px` pixels.
pub(crate) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    w_px: f64,
    h_px: f64,
) -> ((f64, f64), (f64, f64)) {
    let (sx, sy) = ((x.1 - x.0).max(1e-300), (y.1 - y.0).max(1e-300));
    // data units per pixel
    let (ux, uy) = (sx / w_px.max(1.0), sy / h_px.max(1.0));
    let widen = |e: (f64, f64), span: f64| {
        let c = 0.5 * (e.0 + e.1);
        (c - 0.5 * span, c + 0.5 * span)
    };
    if ux > uy {
        (x, widen(y, ux * h_px))
    } else {
        (widen(x, uy * w_px), y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_widens_the_shorter_range() {
        // 2 x 1 data on a square area: y widened to 2 around its centre
        let (x, y) = equal_aspect((0.0, 2.0), (0.0, 1.0), 100.0, 100.0);
        assert_eq!(x, (0.0, 2.0));
        assert!((y.0 + 0.5).abs() < 1e-12 && (y.1 - 1.5).abs() < 1e-12);
        // square data on a wide area: x widened
        let (x, y) = equal_aspect((0.0, 1.0), (0.0, 1.0), 200.0, 100.0);
        assert_eq!(y, (0.0, 1.0));
        assert!((x.1 - x.0 - 2.0).abs() < 1e-12);
    }
}
