//! Rendering a [`Figure`] with plotters, generic over the SVG and bitmap
//! backends.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::axis::{extend, Axis, Scale};
use super::polygon::equal_aspect;
use super::style::{Line, Marker, SeriesStyle};
use super::{Figure, Panel, FONT};

/// Height in pixels reserved for a figure title.
const TITLE_HEIGHT: u32 = 60;

/// Pixel size of the whole figure for a given panel size.
pub(crate) fn figure_size(fig: &Figure, panel: (u32, u32)) -> (u32, u32) {
    let (rows, cols) = fig.grid();
    let title = if fig.title.is_empty() {
        0
    } else {
        TITLE_HEIGHT
    };
    (cols as u32 * panel.0, rows as u32 * panel.1 + title)
}

fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Render to an SVG document.
pub(crate) fn render_svg(fig: &Figure, size: (u32, u32)) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw_figure(&root, fig)?;
        root.present().map_err(msg)?;
    }
    Ok(out)
}

/// Render to PNG-encoded bytes (8-bit RGB).
pub(crate) fn render_png(fig: &Figure, size: (u32, u32)) -> Result<Vec<u8>, String> {
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw_figure(&root, fig)?;
        root.present().map_err(msg)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(msg)?;
        writer.write_image_data(&rgb).map_err(msg)?;
        writer.finish().map_err(msg)?;
    }
    Ok(out)
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(msg)?;
    let area = if fig.title.is_empty() {
        root.clone()
    } else {
        let (top, rest) = root.split_vertically(TITLE_HEIGHT);
        top.draw(&Text::new(
            fig.title.as_str(),
            (top.dim_in_pixel().0 as i32 / 2, TITLE_HEIGHT as i32 / 2),
            TextStyle::from((FONT, 30.0).into_font()).pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(msg)?;
        rest
    };
    let cells = area.split_evenly(fig.grid());
    for (panel, cell) in fig.panels.iter().zip(cells.iter()) {
        draw_panel(cell, panel)?;
    }
    Ok(())
}

/// A series mapped to plot space.
struct Mapped {
    /// Points, `None` where a coordinate cannot be shown (breaks lines).
    points: Vec<Option<(f64, f64)>>,
    /// Error bars `(x, low, high)`; `None` ends lie below a log axis.
    bars: Vec<(f64, Option<f64>, Option<f64>)>,
}

fn map_series(panel: &Panel) -> Vec<Mapped> {
    panel
        .series
        .iter()
        .map(|s| {
            let mut points = Vec::with_capacity(s.x.len());
            let mut bars = Vec::new();
            for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
                let p = panel.x_scale.to_plot(x).zip(panel.y_scale.to_plot(y));
                points.push(p);
                let err = s.y_err.as_ref().map_or(f64::NAN, |e| e[i]);
                if let (Some((px, _)), true) = (p, err.is_finite() && err > 0.0) {
                    let lo = panel.y_scale.to_plot(y - err);
                    let hi = panel.y_scale.to_plot(y + err);
                    if hi.is_some() || lo.is_some() {
                        bars.push((px, lo, hi));
                    }
                }
            }
            Mapped { points, bars }
        })
        .collect()
}

/// Split a point list into runs of consecutive drawable points.
fn runs(points: &[Option<(f64, f64)>]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in points {
        match p {
            Some(p) => out.last_mut().expect("non-empty").push(*p),
            None if out.last().is_some_and(|r| !r.is_empty()) => out.push(Vec::new()),
            None => {}
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

type Coords = Cartesian2d<Axis, Axis>;

/// A laid-out axis is a plotters coordinate with fixed key points: the major
/// ticks (labelled, bold grid lines) and the minor ones (light grid lines).
impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = self.fraction(*value);
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    // text and marker sizes scale with the panel (designed for 900 x 650)
    let k = (f64::from(w) / 900.0).min(f64::from(h) / 650.0).max(0.3);
    let px = |v: f64| (v * k).round().max(1.0);

    let mapped = map_series(panel);
    let mut x_ext = None;
    let mut y_ext = None;
    for m in &mapped {
        for &(x, y) in m.points.iter().flatten() {
            extend(&mut x_ext, x);
            extend(&mut y_ext, y);
        }
        for &(_, lo, hi) in &m.bars {
            lo.into_iter().chain(hi).for_each(|v| extend(&mut y_ext, v));
        }
    }
    let linear = panel.x_scale == Scale::Linear && panel.y_scale == Scale::Linear;
    if linear {
        for &(x, y) in panel.polygons.iter().flat_map(|p| &p.points) {
            if x.is_finite() && y.is_finite() {
                extend(&mut x_ext, x);
                extend(&mut y_ext, y);
            }
        }
    }
    let has_data = x_ext.is_some();
    if has_data {
        for &(a, b) in &panel.shaded_x_ranges {
            for v in [a, b] {
                if let Some(v) = panel.x_scale.to_plot(v) {
                    extend(&mut x_ext, v);
                }
            }
        }
    }
    if let (true, Some(x), Some(y)) = (linear && panel.equal_aspect, x_ext, y_ext) {
        // approximate plotting area: the panel minus margins and label areas
        let title_h = if panel.title.is_empty() {
            0.0
        } else {
            px(40.0)
        };
        let pw = f64::from(w) - px(12.0) - px(34.0) - px(104.0);
        let ph = f64::from(h) - 2.0 * px(12.0) - px(72.0) - title_h;
        let (x, y) = equal_aspect(x, y, pw, ph);
        x_ext = Some(x);
        y_ext = Some(y);
    }
    let xa = Axis::from_extent(panel.x_scale, x_ext);
    let ya = Axis::from_extent(panel.y_scale, y_ext);

    let mut builder = ChartBuilder::on(area);
    builder
        .margin(px(12.0) as u32)
        .margin_right(px(34.0) as u32)
        .x_label_area_size(px(72.0) as u32)
        .y_label_area_size(px(104.0) as u32);
    if !panel.title.is_empty() {
        builder.caption(panel.title.as_str(), (FONT, px(26.0)));
    }
    let mut chart = builder
        .build_cartesian_2d(xa.clone(), ya.clone())
        .map_err(msg)?;

    let xfmt = |v: &f64| xa.label(*v);
    let yfmt = |v: &f64| ya.label(*v);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .axis_desc_style((FONT, px(22.0)))
        .label_style((FONT, px(18.0)))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .bold_line_style(RGBColor(210, 210, 210).stroke_width(1))
        .light_line_style(RGBColor(238, 238, 238).stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(px(6.0) as u32)
        .draw()
        .map_err(msg)?;

    // shaded abscissa intervals, behind the data
    let shade = RGBColor(120, 120, 120).mix(0.18).filled();
    for &(a, b) in &panel.shaded_x_ranges {
        let end =
            |v: f64, fallback: f64| panel.x_scale.to_plot(v).map_or(fallback, |p| xa.clamp(p));
        let (a, b) = (end(a, xa.lo), end(b, xa.hi));
        if b > a {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(a, ya.lo), (b, ya.hi)],
                    shade,
                )))
                .map_err(msg)?;
        }
    }

    if linear {
        for poly in panel.polygons.iter().filter(|p| p.points.len() >= 3) {
            let pts: Vec<(f64, f64)> = poly.points.clone();
            if let Some(fill) = poly.fill {
                let style = fill.rgb_color().mix(poly.fill_opacity).filled();
                chart
                    .draw_series(std::iter::once(plotters::element::Polygon::new(
                        pts.clone(),
                        style,
                    )))
                    .map_err(msg)?;
            }
            if let Some(stroke) = poly.stroke {
                let mut closed = pts;
                closed.push(closed[0]);
                let width = px(poly.stroke_width).max(1.0) as u32;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        closed,
                        stroke.rgb_color().stroke_width(width),
                    )))
                    .map_err(msg)?;
            }
        }
    }

    let marker_r = px(5.5) as i32;
    let line_w = px(2.0) as u32;
    for (s, m) in panel.series.iter().zip(&mapped) {
        draw_series(&mut chart, &ya, s.style, m, marker_r, line_w, k)?;
        let anno = chart
            .draw_series(std::iter::empty::<Glyph<(f64, f64)>>())
            .map_err(msg)?;
        if panel.legend && !s.label.is_empty() {
            let style = s.style;
            let len = px(36.0) as i32;
            anno.label(s.label.as_str()).legend(move |c| Glyph {
                at: c,
                style,
                radius: marker_r,
                line_width: line_w,
                legend_len: Some(len),
            });
        }
    }

    if !has_data {
        chart
            .plotting_area()
            .draw(&Text::new(
                "no data",
                ((xa.lo + xa.hi) / 2.0, (ya.lo + ya.hi) / 2.0),
                TextStyle::from((FONT, px(24.0)).into_font())
                    .color(&RGBColor(130, 130, 130))
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))
            .map_err(msg)?;
    }

    // frame on all four sides
    chart
        .plotting_area()
        .draw(&Rectangle::new(
            [(xa.lo, ya.hi), (xa.hi, ya.lo)],
            BLACK.stroke_width(1),
        ))
        .map_err(msg)?;

    let labels: Vec<&str> = panel
        .series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    if panel.legend && !labels.is_empty() {
        let (font_px, margin, area) = (px(17.0), px(9.0) as i32, px(44.0) as i32);
        let dim = legend_size(&labels, font_px, area, margin);
        let plot_dim = chart.plotting_area().dim_in_pixel();
        let pos = legend_position(&xa, &ya, &mapped, plot_dim, dim, marker_r);
        chart
            .configure_series_labels()
            .position(pos)
            .margin(margin as u32)
            .legend_area_size(area as u32)
            .label_font((FONT, font_px))
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(msg)?;
    }
    Ok(())
}

/// Error bars, line and markers of one series.
fn draw_series<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Coords>,
    ya: &Axis,
    style: SeriesStyle,
    m: &Mapped,
    marker_r: i32,
    line_w: u32,
    k: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let colour = style.colour.rgb_color();
    let bar_style = colour.stroke_width(line_w.saturating_sub(1).max(1));
    let cap = marker_r + 1;
    for &(x, lo, hi) in &m.bars {
        let lo_c = lo.map(|v| ya.clamp(v));
        let hi_c = hi.map(|v| ya.clamp(v));
        let (a, b) = (lo_c.unwrap_or(ya.lo), hi_c.unwrap_or(ya.hi));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x, a), (x, b)],
                bar_style,
            )))
            .map_err(msg)?;
        // caps only where the bar ends inside the axes
        for (end, raw) in [(lo_c, lo), (hi_c, hi)] {
            if let (Some(e), Some(r)) = (end, raw) {
                if e == r {
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((x, e))
                                + PathElement::new(vec![(-cap, 0), (cap, 0)], bar_style),
                        ))
                        .map_err(msg)?;
                }
            }
        }
    }

    let line_style = colour.stroke_width(line_w);
    for run in runs(&m.points) {
        match style.line {
            Line::Solid => {
                chart
                    .draw_series(std::iter::once(PathElement::new(run, line_style)))
                    .map_err(msg)?;
            }
            Line::Dashed => {
                let dash = (10.0 * k).round().max(2.0) as i32;
                let gap = (6.0 * k).round().max(2.0) as i32;
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        run, dash, gap, line_style,
                    )))
                    .map_err(msg)?;
            }
            Line::None => {}
        }
    }

    if style.marker != Marker::None {
        chart
            .draw_series(m.points.iter().flatten().map(|&p| Glyph {
                at: p,
                style,
                radius: marker_r,
                line_width: line_w,
                legend_len: None,
            }))
            .map_err(msg)?;
    }
    Ok(())
}

/// The legend position overlapping the fewest data points (lines sampled
/// between their points): the four corners, then the edge midpoints, in the
/// order upper right, upper left, lower right, lower left, upper middle,
/// lower middle, middle right, middle left (first wins ties).
///
/// `plot_dim` is the plotting area in pixels, `legend_dim` the legend box.
fn legend_position(
    xa: &Axis,
    ya: &Axis,
    mapped: &[Mapped],
    plot_dim: (u32, u32),
    legend_dim: (i32, i32),
    pad: i32,
) -> SeriesLabelPosition {
    use SeriesLabelPosition as P;
    let (pw, ph) = (plot_dim.0 as i32, plot_dim.1 as i32);
    let (lw, lh) = legend_dim;
    // pixel positions (y down) of data points and of points along lines
    let mut samples = Vec::new();
    let to_px = |&(x, y): &(f64, f64)| {
        (
            xa.fraction(x) * f64::from(pw),
            (1.0 - ya.fraction(y)) * f64::from(ph),
        )
    };
    for m in mapped {
        for run in runs(&m.points) {
            let pts: Vec<(f64, f64)> = run.iter().map(to_px).collect();
            samples.extend(pts.iter().copied());
            for w in pts.windows(2) {
                let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                let n = (dx.hypot(dy) / 4.0).ceil().min(200.0) as usize;
                for t in 1..n {
                    let t = t as f64 / n as f64;
                    samples.push((w[0].0 + t * dx, w[0].1 + t * dy));
                }
            }
        }
    }
    // the layout plotters uses (5 px from the edges)
    let left = 5;
    let right = pw - lw - 5;
    let centre_x = (pw - lw) / 2;
    let top = 5;
    let bottom = ph - lh - 5;
    let centre_y = (ph - lh) / 2;
    let candidates = [
        (P::UpperRight, right, top),
        (P::UpperLeft, left, top),
        (P::LowerRight, right, bottom),
        (P::LowerLeft, left, bottom),
        (P::UpperMiddle, centre_x, top),
        (P::LowerMiddle, centre_x, bottom),
        (P::MiddleRight, right, centre_y),
        (P::MiddleLeft, left, centre_y),
    ];
    let mut best = (usize::MAX, P::UpperRight);
    for (pos, x0, y0) in candidates {
        let (x0, y0) = (f64::from(x0 - pad), f64::from(y0 - pad));
        let (x1, y1) = (x0 + f64::from(lw + 2 * pad), y0 + f64::from(lh + 2 * pad));
        let c = samples
            .iter()
            .filter(|&&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1)
            .count();
        if c < best.0 {
            best = (c, pos);
        }
    }
    best.1
}

/// Pixel size of the legend box plotters draws for `labels`.
fn legend_size(labels: &[&str], font_px: f64, area: i32, margin: i32) -> (i32, i32) {
    let font = (FONT, font_px).into_font();
    let mut w = 0;
    let mut last_h = font_px as i32;
    for l in labels {
        if let Ok((bw, bh)) = font.box_size(l) {
            w = w.max(bw as i32);
            last_h = bh as i32;
        }
    }
    let n = labels.len().max(1) as f64;
    let h = ((n - 1.0) * 1.25 * font_px) as i32 + last_h;
    (w + area + 2 * margin, h + 2 * margin)
}

/// A marker at a data point, or a legend sample (line and marker) when
/// `legend_len` is set.
struct Glyph<C> {
    at: C,
    style: SeriesStyle,
    radius: i32,
    line_width: u32,
    /// Length in pixels of the legend's line sample; `None` for data points.
    legend_len: Option<i32>,
}

impl<'a, C> PointCollection<'a, C> for &'a Glyph<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Glyph<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        let colour = self.style.colour.rgb_color();
        let stroke = colour.stroke_width(self.line_width);
        let centre = match self.legend_len {
            None => (x, y),
            Some(len) => {
                match self.style.line {
                    Line::Solid => backend.draw_line((x, y), (x + len, y), &stroke)?,
                    Line::Dashed => {
                        // three dashes with two gaps of half a dash
                        let d = len as f64 / 4.0;
                        for i in 0..3 {
                            let a = x + (1.5 * d * f64::from(i)).round() as i32;
                            let b = (a + d.round() as i32).min(x + len);
                            backend.draw_line((a, y), (b, y), &stroke)?;
                        }
                    }
                    Line::None => {}
                }
                (x + len / 2, y)
            }
        };
        let r = self.radius;
        let (cx, cy) = centre;
        match self.style.marker {
            Marker::None => {}
            Marker::Circle => backend.draw_circle(centre, r as u32, &colour.filled(), true)?,
            Marker::OpenCircle => {
                backend.draw_circle(centre, r as u32, &stroke, false)?;
            }
            Marker::Square | Marker::OpenSquare => {
                let s = (f64::from(r) * 0.9).round() as i32;
                let filled = self.style.marker == Marker::Square;
                let st = if filled { colour.filled() } else { stroke };
                backend.draw_rect((cx - s, cy - s), (cx + s, cy + s), &st, filled)?;
                // a light filled square (the white swatch of four-neighbour
                // cells) would vanish on white: outline it
                let c = self.style.colour;
                let luminance =
                    (0.2126 * f64::from(c.r) + 0.7152 * f64::from(c.g) + 0.0722 * f64::from(c.b))
                        / 255.0;
                if filled && luminance > 0.8 {
                    backend.draw_rect(
                        (cx - s, cy - s),
                        (cx + s, cy + s),
                        &BLACK.stroke_width(1),
                        false,
                    )?;
                }
            }
            Marker::Triangle | Marker::OpenTriangle => {
                let rf = f64::from(r) * 1.2;
                let pts = [
                    (cx, cy - rf.round() as i32),
                    (
                        cx - (rf * 0.866).round() as i32,
                        cy + (rf * 0.5).round() as i32,
                    ),
                    (
                        cx + (rf * 0.866).round() as i32,
                        cy + (rf * 0.5).round() as i32,
                    ),
                ];
                if self.style.marker == Marker::Triangle {
                    backend.fill_polygon(pts, &colour.filled())?;
                } else {
                    backend.draw_path([pts[0], pts[1], pts[2], pts[0]], &stroke)?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_break_at_missing_points() {
        let p = vec![
            None,
            Some((0.0, 0.0)),
            Some((1.0, 1.0)),
            None,
            None,
            Some((2.0, 2.0)),
            None,
        ];
        let r = runs(&p);
        assert_eq!(r, vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(2.0, 2.0)]]);
        assert!(runs(&[None, None]).is_empty());
    }
}
