//! Where a legend or an inset goes: the candidate positions inside a
//! plotting area and how much of the drawn data each would cover.
//!
//! Everything is in pixels of the plotting area, `y` pointing down. What is
//! drawn is recorded as sample points ([`Occupancy`]): every marker, and
//! points every [`SAMPLE_SPACING`] pixels along every line, error bar and
//! polygon edge; boxes already taken (an inset, when the legend is placed)
//! are blocked outright.

/// Spacing in pixels of the samples along a drawn segment.
pub(crate) const SAMPLE_SPACING: f64 = 4.0;

/// What a blocked box counts, against single samples: more than any data.
const BLOCKED: usize = 1 << 40;

/// A corner of a panel's frame (for [`Inset`](super::Inset)s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Corner {
    /// Upper right.
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
}

/// A candidate position of a box inside a plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Spot {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    UpperMiddle,
    LowerMiddle,
    MiddleRight,
    MiddleLeft,
}

impl Spot {
    /// Corners, then edge midpoints, in the order they are tried.
    pub const ALL: [Spot; 8] = [
        Spot::UpperRight,
        Spot::UpperLeft,
        Spot::LowerRight,
        Spot::LowerLeft,
        Spot::UpperMiddle,
        Spot::LowerMiddle,
        Spot::MiddleRight,
        Spot::MiddleLeft,
    ];

    /// The box of `size` at this spot of an area of `area` pixels, `gap`
    /// pixels from the edges it touches.
    pub fn rect(self, area: (f64, f64), size: (f64, f64), gap: f64) -> Rect {
        let (w, h) = area;
        let (bw, bh) = size;
        let left = gap;
        let right = w - bw - gap;
        let centre_x = 0.5 * (w - bw);
        let top = gap;
        let bottom = h - bh - gap;
        let centre_y = 0.5 * (h - bh);
        let (x0, y0) = match self {
            Spot::UpperRight => (right, top),
            Spot::UpperLeft => (left, top),
            Spot::LowerRight => (right, bottom),
            Spot::LowerLeft => (left, bottom),
            Spot::UpperMiddle => (centre_x, top),
            Spot::LowerMiddle => (centre_x, bottom),
            Spot::MiddleRight => (right, centre_y),
            Spot::MiddleLeft => (left, centre_y),
        };
        Rect {
            x0,
            y0,
            x1: x0 + bw,
            y1: y0 + bh,
        }
    }
}

impl From<Corner> for Spot {
    fn from(c: Corner) -> Spot {
        match c {
            Corner::UpperRight => Spot::UpperRight,
            Corner::UpperLeft => Spot::UpperLeft,
            Corner::LowerRight => Spot::LowerRight,
            Corner::LowerLeft => Spot::LowerLeft,
        }
    }
}

/// A rectangle in pixels, `y` down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }

    fn intersects(&self, o: &Rect) -> bool {
        self.x0 <= o.x1 && o.x0 <= self.x1 && self.y0 <= o.y1 && o.y0 <= self.y1
    }

    /// The rectangle grown by `d` on every side.
    pub fn grown(self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
}

/// What is drawn in a plotting area.
#[derive(Debug, Clone, Default)]
pub(crate) struct Occupancy {
    samples: Vec<(f64, f64)>,
    blocked: Vec<Rect>,
}

impl Occupancy {
    /// A drawn point (a marker, a text's anchor).
    pub fn point(&mut self, p: (f64, f64)) {
        if p.0.is_finite() && p.1.is_finite() {
            self.samples.push(p);
        }
    }

    /// A drawn line from `a` to `b`: its ends and points every
    /// [`SAMPLE_SPACING`] pixels between them (at most 1000).
    pub fn segment(&mut self, a: (f64, f64), b: (f64, f64)) {
        self.point(a);
        self.point(b);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        if !len.is_finite() {
            return;
        }
        let n = (len / SAMPLE_SPACING).ceil().min(1000.0) as usize;
        for i in 1..n {
            let t = i as f64 / n as f64;
            self.samples.push((a.0 + t * dx, a.1 + t * dy));
        }
    }

    /// A drawn polyline.
    pub fn path(&mut self, points: &[(f64, f64)]) {
        match points {
            [p] => self.point(*p),
            _ => points.windows(2).for_each(|w| self.segment(w[0], w[1])),
        }
    }

    /// A box taken by something opaque (an inset): a box meeting it counts
    /// more than any amount of data.
    pub fn block(&mut self, r: Rect) {
        self.blocked.push(r);
    }

    /// How much of what is drawn `r` covers: the samples inside it, plus
    /// [`BLOCKED`] for each blocked box it meets.
    pub fn count(&self, r: &Rect) -> usize {
        let blocked = self.blocked.iter().filter(|b| b.intersects(r)).count();
        let samples = self.samples.iter().filter(|&&p| r.contains(p)).count();
        blocked.saturating_mul(BLOCKED).saturating_add(samples)
    }

    /// The first of `spots` whose box of `size` (`gap` pixels from the edges
    /// of an `area`, grown by `pad` for the count) covers least of what is
    /// drawn, with that count.
    pub fn emptiest(
        &self,
        spots: &[Spot],
        area: (f64, f64),
        size: (f64, f64),
        gap: f64,
        pad: f64,
    ) -> Option<(Spot, usize)> {
        let mut best: Option<(Spot, usize)> = None;
        for &s in spots {
            let c = self.count(&s.rect(area, size, gap).grown(pad));
            if best.is_none_or(|(_, b)| c < b) {
                best = Some((s, c));
            }
        }
        best
    }
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LegendSpot {
    /// Inside the frame, covering nothing that is drawn.
    Inside(Spot),
    /// Right of the frame (every spot inside would cover something).
    Outside,
}

/// The legend's place: the first spot of [`Spot::ALL`] whose box covers
/// nothing drawn, else outside the frame.
pub(crate) fn legend_spot(
    occupancy: &Occupancy,
    area: (f64, f64),
    size: (f64, f64),
    gap: f64,
    pad: f64,
) -> LegendSpot {
    // a legend larger than the area cannot sit inside it
    let fits = size.0 + 2.0 * gap <= area.0 && size.1 + 2.0 * gap <= area.1;
    match occupancy.emptiest(&Spot::ALL, area, size, gap, pad) {
        Some((s, 0)) if fits => LegendSpot::Inside(s),
        _ => LegendSpot::Outside,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AREA: (f64, f64) = (600.0, 400.0);
    const LEGEND: (f64, f64) = (150.0, 80.0);

    /// Points filling the rectangle `x0..x1, y0..y1` every 10 pixels.
    fn fill(o: &mut Occupancy, x: (f64, f64), y: (f64, f64)) {
        let mut py = y.0;
        while py <= y.1 {
            o.segment((x.0, py), (x.1, py));
            py += 10.0;
        }
    }

    /// The legend's place in `AREA` (gap and pad 5 px).
    fn spot(o: &Occupancy, size: (f64, f64)) -> LegendSpot {
        legend_spot(o, AREA, size, 5.0, 5.0)
    }

    #[test]
    fn data_filling_one_corner_sends_the_legend_to_another() {
        // the upper right (the first choice) is full
        let mut o = Occupancy::default();
        fill(&mut o, (300.0, 600.0), (0.0, 150.0));
        assert_eq!(spot(&o, LEGEND), LegendSpot::Inside(Spot::UpperLeft));
        // the upper half full: a lower corner
        fill(&mut o, (0.0, 300.0), (0.0, 150.0));
        assert_eq!(spot(&o, LEGEND), LegendSpot::Inside(Spot::LowerRight));
        // a line along the bottom too: the middle of the right edge is
        // still free
        o.segment((0.0, 390.0), (600.0, 390.0));
        assert_eq!(spot(&o, LEGEND), LegendSpot::Inside(Spot::MiddleRight));
    }

    #[test]
    fn data_everywhere_puts_the_legend_outside() {
        let mut o = Occupancy::default();
        // two diagonals, a horizontal and a vertical line through the
        // middle touch every candidate box
        for (a, b) in [
            ((0.0, 0.0), (600.0, 400.0)),
            ((0.0, 400.0), (600.0, 0.0)),
            ((0.0, 200.0), (600.0, 200.0)),
            ((300.0, 0.0), (300.0, 400.0)),
        ] {
            o.segment(a, b);
        }
        assert_eq!(spot(&o, LEGEND), LegendSpot::Outside);
        // a legend larger than the area goes outside even without data
        let empty = Occupancy::default();
        assert_eq!(spot(&empty, (700.0, 50.0)), LegendSpot::Outside);
        assert_eq!(spot(&empty, LEGEND), LegendSpot::Inside(Spot::UpperRight));
    }

    #[test]
    fn a_blocked_box_is_avoided_even_over_data() {
        let mut o = Occupancy::default();
        // an inset in the upper right, a few points in the upper left
        o.block(Spot::UpperRight.rect(AREA, (250.0, 180.0), 5.0));
        o.point((50.0, 40.0));
        let best = o.emptiest(&[Spot::UpperRight, Spot::UpperLeft], AREA, LEGEND, 5.0, 5.0);
        assert_eq!(best, Some((Spot::UpperLeft, 1)));
        assert_eq!(spot(&o, LEGEND), LegendSpot::Inside(Spot::LowerRight));
    }

    #[test]
    fn long_segments_are_sampled_densely_and_non_finite_ends_ignored() {
        let mut o = Occupancy::default();
        o.segment((0.0, 100.0), (600.0, 100.0));
        // a box straddling the line between its ends catches samples
        let r = Rect {
            x0: 290.0,
            y0: 95.0,
            x1: 296.0,
            y1: 105.0,
        };
        assert!(o.count(&r) >= 1);
        o.segment((f64::NAN, 0.0), (1.0, 1.0));
        o.segment((0.0, 0.0), (f64::INFINITY, 1.0));
    }
}
