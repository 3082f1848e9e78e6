//! Rendering a [`Figure`] with plotters, generic over the SVG and bitmap
//! backends.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::axis::{extend, Axis, Scale};
use super::placement::{legend_spot, LegendSpot, Occupancy, Spot};
use super::polygon::equal_aspect;
use super::style::{Line, Marker, SeriesStyle};
use super::{Anchor, Figure, Panel, TextLabel, FONT};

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

/// Font scale of an inset relative to its parent panel.
const INSET_SCALE: f64 = 0.72;

/// Pixels between a legend or inset and the frame edges it touches.
const EDGE_GAP: f64 = 5.0;

/// Margins, label areas and title band of a panel, in pixels.
struct Layout {
    margin: f64,
    margin_right: f64,
    margin_bottom: f64,
    x_label_area: f64,
    y_label_area: f64,
    title: f64,
}

impl Layout {
    fn new(panel: &Panel, k: f64) -> Self {
        let px = |v: f64| (v * k).round().max(1.0);
        let title = if panel.title.is_empty() {
            0.0
        } else {
            px(40.0)
        };
        if !panel.axes {
            return Self {
                margin: px(4.0),
                margin_right: px(4.0),
                margin_bottom: px(4.0),
                x_label_area: 0.0,
                y_label_area: 0.0,
                title,
            };
        }
        // without an axis description only the tick labels need room
        let x_label_area = px(if panel.x_label.is_empty() { 40.0 } else { 72.0 });
        let y_label_area = px(if panel.y_label.is_empty() {
            76.0
        } else {
            104.0
        });
        Self {
            margin: px(12.0),
            margin_right: px(34.0),
            margin_bottom: px(12.0),
            x_label_area,
            y_label_area,
            title,
        }
    }

    /// The plotting area of a panel of `w` x `h` pixels (an estimate: the
    /// exact one is known once the chart is built).
    fn plot_dims(&self, w: u32, h: u32) -> (f64, f64) {
        (
            (f64::from(w) - self.margin - self.margin_right - self.y_label_area).max(1.0),
            (f64::from(h) - self.margin - self.margin_bottom - self.x_label_area - self.title)
                .max(1.0),
        )
    }
}

/// A fixed data range mapped to plot space (`None` if an end cannot be
/// shown or the range is empty).
fn plot_range(scale: Scale, range: Option<(f64, f64)>) -> Option<(f64, f64)> {
    let (a, b) = range?;
    let (a, b) = (scale.to_plot(a)?, scale.to_plot(b)?);
    let (lo, hi) = (a.min(b), a.max(b));
    (hi > lo).then_some((lo, hi))
}

/// Everything drawn in a panel, in pixels of a plotting area of `dims`.
fn occupancy(
    panel: &Panel,
    mapped: &[Mapped],
    xa: &Axis,
    ya: &Axis,
    dims: (f64, f64),
) -> Occupancy {
    let to_px = |&(x, y): &(f64, f64)| (xa.fraction(x) * dims.0, (1.0 - ya.fraction(y)) * dims.1);
    let mut o = Occupancy::default();
    for (s, m) in panel.series.iter().zip(mapped) {
        for run in runs(&m.points) {
            let pts: Vec<(f64, f64)> = run.iter().map(to_px).collect();
            if s.style.line != Line::None {
                o.path(&pts);
            }
            if s.style.marker != Marker::None {
                pts.iter().for_each(|&p| o.point(p));
            }
        }
        for &(x, lo, hi) in &m.bars {
            let (a, b) = (lo.unwrap_or(ya.lo), hi.unwrap_or(ya.hi));
            o.segment(to_px(&(x, ya.clamp(a))), to_px(&(x, ya.clamp(b))));
        }
    }
    if panel.x_scale == Scale::Linear && panel.y_scale == Scale::Linear {
        for poly in &panel.polygons {
            let mut pts: Vec<(f64, f64)> = poly.points.iter().map(to_px).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            o.path(&pts);
        }
    }
    for t in &panel.texts {
        if let (Some(x), Some(y)) = (panel.x_scale.to_plot(t.at.0), panel.y_scale.to_plot(t.at.1)) {
            o.point(to_px(&(x, y)));
        }
    }
    o
}

/// The part of the segment `a`–`b` inside the rectangle `lo`–`hi`
/// (Liang–Barsky), or `None`.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    lo: (f64, f64),
    hi: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - lo.0),
        (dx, hi.0 - a.0),
        (-dy, a.1 - lo.1),
        (dy, hi.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// A polyline cut to the rectangle `lo`–`hi`: the pieces inside it.
fn clip_run(run: &[(f64, f64)], lo: (f64, f64), hi: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: &(f64, f64)| p.0 >= lo.0 && p.0 <= hi.0 && p.1 >= lo.1 && p.1 <= hi.1;
    if run.iter().all(inside) {
        return vec![run.to_vec()];
    }
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in run.windows(2) {
        match clip_segment(w[0], w[1], lo, hi) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() > 1 {
                        out.push(std::mem::take(&mut current));
                    }
                    current = vec![p];
                }
                current.push(q);
            }
            None => {
                if current.len() > 1 {
                    out.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        out.push(current);
    }
    if run.len() == 1 && inside(&run[0]) {
        out.push(run.to_vec());
    }
    out
}

/// Where an inset sits: its spot and size as fractions of the plotting
/// area.
struct InsetPlace {
    spot: Spot,
    size: (f64, f64),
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
    draw_panel_scaled(area, panel, k)
}

fn draw_panel_scaled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    k: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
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
    let fixed_x = plot_range(panel.x_scale, panel.x_range);
    let fixed_y = plot_range(panel.y_scale, panel.y_range);
    let mut layout = Layout::new(panel, k);
    let dims = layout.plot_dims(w, h);
    let (mut xa, mut ya) = (
        match fixed_x {
            Some((lo, hi)) => Axis::with_range(panel.x_scale, lo, hi),
            None => Axis::from_extent(panel.x_scale, x_ext),
        },
        match fixed_y {
            Some((lo, hi)) => Axis::with_range(panel.y_scale, lo, hi),
            None => Axis::from_extent(panel.y_scale, y_ext),
        },
    );
    let aspect = linear && panel.equal_aspect && (has_data || fixed_x.is_some());
    let data_ranges = ((xa.lo, xa.hi), (ya.lo, ya.hi));
    let equal = |dims: (f64, f64)| {
        let (x, y) = equal_aspect(data_ranges.0, data_ranges.1, dims.0, dims.1);
        (
            Axis::with_range(panel.x_scale, x.0, x.1),
            Axis::with_range(panel.y_scale, y.0, y.1),
        )
    };
    if aspect {
        (xa, ya) = equal(dims);
    }

    // insets, then the legend, where they cover the least of the data
    let marker_r = px(5.5) as i32;
    let line_w = px(2.0) as u32;
    let mut occupied = occupancy(panel, &mapped, &xa, &ya, dims);
    let gap = px(EDGE_GAP);
    let mut insets = Vec::with_capacity(panel.insets.len());
    for inset in &panel.insets {
        let frac = |v: f64| {
            if v.is_finite() {
                v.clamp(0.05, 1.0)
            } else {
                0.4
            }
        };
        let size = (frac(inset.size.0), frac(inset.size.1));
        let box_px = (size.0 * dims.0 - 2.0 * gap, size.1 * dims.1 - 2.0 * gap);
        let spot = match inset.corner {
            Some(c) => Spot::from(c),
            None => occupied
                .emptiest(&Spot::ALL, dims, box_px, gap, 0.0)
                .map_or(Spot::UpperRight, |(s, _)| s),
        };
        occupied.block(spot.rect(dims, box_px, gap));
        insets.push(InsetPlace { spot, size });
    }
    let entries: Vec<(&str, SeriesStyle)> = panel
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| (s.label.as_str(), s.style))
        .collect();
    let legend = LegendStyle::new(k);
    let mut columns = 1;
    let mut legend_dim = legend.size(&entries, columns);
    let legend_at = (panel.legend && !entries.is_empty())
        .then(|| legend_spot(&occupied, dims, legend_dim, gap, f64::from(marker_r)));
    // outside: right of the frame (one column, costs width) or below the
    // axis label (as many columns as fit, costs height), whichever leaves
    // the larger plotting area
    let mut below = false;
    if legend_at == Some(LegendSpot::Outside) {
        let across = legend.columns_within(&entries, dims.0);
        let below_dim = legend.size(&entries, across);
        let right_area = (dims.0 - legend_dim.0 - px(12.0)).max(0.0) * dims.1;
        let below_area = dims.0 * (dims.1 - below_dim.1 - gap).max(0.0);
        if below_area > right_area {
            below = true;
            columns = across;
            legend_dim = below_dim;
            layout.margin_bottom += legend_dim.1 + gap;
        } else {
            layout.margin_right += legend_dim.0 + px(12.0);
        }
        // the plotting area shrank: equal units again (insets and legend
        // are placed in fractions of it, and the legend is out of it)
        if aspect {
            (xa, ya) = equal(layout.plot_dims(w, h));
        }
    }

    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(layout.margin as u32)
        .margin_bottom(layout.margin_bottom as u32)
        .margin_left(layout.margin as u32)
        .margin_right(layout.margin_right as u32)
        .x_label_area_size(layout.x_label_area as u32)
        .y_label_area_size(layout.y_label_area as u32);
    if !panel.title.is_empty() {
        builder.caption(panel.title.as_str(), (FONT, px(26.0)));
    }
    let mut chart = builder
        .build_cartesian_2d(xa.clone(), ya.clone())
        .map_err(msg)?;

    if panel.axes {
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
    }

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

    let (lo, hi) = ((xa.lo, ya.lo), (xa.hi, ya.hi));
    let inside = |p: &(f64, f64)| p.0 >= lo.0 && p.0 <= hi.0 && p.1 >= lo.1 && p.1 <= hi.1;
    if linear {
        // a polygon reaching outside fixed ranges is not drawn
        for poly in panel
            .polygons
            .iter()
            .filter(|p| p.points.len() >= 3 && p.points.iter().all(inside))
        {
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

    let glyph = GlyphSize {
        radius: marker_r,
        line_width: line_w,
        k,
    };
    for (s, m) in panel.series.iter().zip(&mapped) {
        draw_series(&mut chart, &xa, &ya, s.style, m, glyph)?;
    }
    for t in &panel.texts {
        if let (Some(x), Some(y)) = (panel.x_scale.to_plot(t.at.0), panel.y_scale.to_plot(t.at.1)) {
            if inside(&(x, y)) {
                chart
                    .draw_series(std::iter::once(text_element(t, (x, y), k)))
                    .map_err(msg)?;
            }
        }
    }

    if !has_data && panel.axes {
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

    if panel.axes {
        // frame on all four sides
        chart
            .plotting_area()
            .draw(&Rectangle::new(
                [(xa.lo, ya.hi), (xa.hi, ya.lo)],
                BLACK.stroke_width(1),
            ))
            .map_err(msg)?;
    }

    // the plotting area as built, relative to this panel's area
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let base = area.get_base_pixel();
    let origin = (f64::from(xr.start - base.0), f64::from(yr.start - base.1));
    let real = (
        f64::from((xr.end - xr.start).max(1)),
        f64::from((yr.end - yr.start).max(1)),
    );
    for (inset, place) in panel.insets.iter().zip(&insets) {
        let size = (
            place.size.0 * real.0 - 2.0 * gap,
            place.size.1 * real.1 - 2.0 * gap,
        );
        let r = place.spot.rect(real, size, gap);
        let at = (
            (origin.0 + r.x0).round() as i32,
            (origin.1 + r.y0).round() as i32,
        );
        let dim = (
            size.0.max(1.0).round() as u32,
            size.1.max(1.0).round() as u32,
        );
        let sub = area.clone().shrink(at, dim);
        sub.fill(&WHITE).map_err(msg)?;
        draw_panel_scaled(&sub, &inset.panel, k * INSET_SCALE)?;
    }

    if let Some(spot) = legend_at {
        let top_left = match spot {
            LegendSpot::Inside(s) => {
                let r = s.rect(real, legend_dim, gap);
                (origin.0 + r.x0, origin.1 + r.y0)
            }
            LegendSpot::Outside if below => {
                (origin.0, origin.1 + real.1 + layout.x_label_area + gap)
            }
            LegendSpot::Outside => (origin.0 + real.0 + px(12.0), origin.1),
        };
        legend.draw(area, top_left, &entries, columns, glyph)?;
    }
    Ok(())
}

/// Marker radius, line width and pattern scale of a panel.
#[derive(Clone, Copy)]
struct GlyphSize {
    radius: i32,
    line_width: u32,
    k: f64,
}

/// Sizes of a legend: font, margin, width of the sample column, row height.
struct LegendStyle {
    font_px: f64,
    margin: f64,
    sample: f64,
    row: f64,
}

impl LegendStyle {
    fn new(k: f64) -> Self {
        let px = |v: f64| (v * k).round().max(1.0);
        let font_px = px(17.0);
        Self {
            font_px,
            margin: px(9.0),
            sample: px(44.0),
            row: (1.3 * font_px).round(),
        }
    }

    /// Width of one column of `entries`: sample, gap, the longest label,
    /// gap.
    fn column_width(&self, entries: &[(&str, SeriesStyle)]) -> f64 {
        let font = (FONT, self.font_px).into_font();
        let text_w = entries
            .iter()
            .filter_map(|(l, _)| font.box_size(l).ok())
            .map(|(w, _)| f64::from(w))
            .fold(0.0, f64::max);
        self.sample + text_w + 2.0 * self.margin
    }

    /// The most columns of `entries` that fit in `width` pixels (at least
    /// one).
    fn columns_within(&self, entries: &[(&str, SeriesStyle)], width: f64) -> usize {
        let n = ((width - self.margin) / self.column_width(entries)).floor();
        (n.max(1.0) as usize).min(entries.len().max(1))
    }

    /// Rows of `n` entries in `columns` columns.
    fn rows(n: usize, columns: usize) -> usize {
        n.div_ceil(columns.max(1)).max(1)
    }

    /// Pixel size of the legend box of `entries` in `columns` columns
    /// (filled column by column).
    fn size(&self, entries: &[(&str, SeriesStyle)], columns: usize) -> (f64, f64) {
        let columns = columns.clamp(1, entries.len().max(1));
        (
            columns as f64 * self.column_width(entries) + self.margin,
            Self::rows(entries.len(), columns) as f64 * self.row + 2.0 * self.margin,
        )
    }

    /// Draw the legend of `entries` in `columns` columns with its upper
    /// left corner at `top_left` (pixels of `area`).
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        top_left: (f64, f64),
        entries: &[(&str, SeriesStyle)],
        columns: usize,
        glyph: GlyphSize,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (bw, bh) = self.size(entries, columns);
        let rows = Self::rows(entries.len(), columns.clamp(1, entries.len().max(1)));
        let col_w = self.column_width(entries);
        let (x0, y0) = (top_left.0.round() as i32, top_left.1.round() as i32);
        let x1 = x0 + bw.round() as i32;
        let y1 = y0 + bh.round() as i32;
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y1)],
            WHITE.mix(0.88).filled(),
        ))
        .map_err(msg)?;
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y1)],
            RGBColor(160, 160, 160).stroke_width(1),
        ))
        .map_err(msg)?;
        let style = TextStyle::from((FONT, self.font_px).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        let sample_len = (self.sample - self.margin).round() as i32;
        for (i, (label, st)) in entries.iter().enumerate() {
            let (col, row) = ((i / rows) as f64, (i % rows) as f64);
            let left = top_left.0 + col * col_w;
            let y = (top_left.1 + self.margin + (row + 0.5) * self.row).round() as i32;
            let x = (left + self.margin).round() as i32;
            area.draw(&Anchored {
                at: (x, y),
                item: Glyph {
                    style: *st,
                    size: glyph,
                    legend_len: Some(sample_len),
                },
            })
            .map_err(msg)?;
            let tx = (left + self.margin + self.sample).round() as i32;
            area.draw(&Text::new(*label, (tx, y), style.clone()))
                .map_err(msg)?;
        }
        Ok(())
    }
}

/// A text label at plot-space `at`: its main part and, after `_`, a
/// subscript in a smaller font, lowered; black.
fn text_element(t: &TextLabel, at: (f64, f64), k: f64) -> Anchored<(f64, f64), LabelElement> {
    let size = (t.size * k).round().max(4.0);
    let sub_size = (0.72 * size).round().max(3.0);
    let (main, sub) = match t.text.split_once('_') {
        Some((m, s)) => (m.to_string(), s.to_string()),
        None => (t.text.clone(), String::new()),
    };
    let width = |s: &str, px: f64| -> f64 {
        if s.is_empty() {
            return 0.0;
        }
        (FONT, px)
            .into_font()
            .box_size(s)
            .map_or(0.6 * px * s.chars().count() as f64, |(w, _)| f64::from(w))
    };
    let (wm, ws) = (width(&main, size), width(&sub, sub_size));
    let total = wm + ws;
    let x0 = match t.anchor {
        Anchor::Left => 0.0,
        Anchor::Centre | Anchor::Below | Anchor::Above => -0.5 * total,
    };
    // text centre line relative to the anchor (y down)
    let yc = match t.anchor {
        Anchor::Centre | Anchor::Left => 0.0,
        Anchor::Below => -0.6 * size,
        Anchor::Above => 0.6 * size,
    };
    let mut parts = vec![(main, size, (x0.round() as i32, yc.round() as i32))];
    if !sub.is_empty() {
        parts.push((
            sub,
            sub_size,
            ((x0 + wm).round() as i32, (yc + 0.3 * size).round() as i32),
        ));
    }
    Anchored {
        at,
        item: LabelElement { parts },
    }
}

/// Texts at pixel offsets from an anchor point.
struct LabelElement {
    /// Text, font size in pixels, offset of its left end (vertical centre).
    parts: Vec<(String, f64, (i32, i32))>,
}

impl AtPixel for LabelElement {
    fn draw_at<DB: DrawingBackend>(
        &self,
        (x, y): BackendCoord,
        backend: &mut DB,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        for (text, size, (dx, dy)) in &self.parts {
            let style =
                TextStyle::from((FONT, *size).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
            backend.draw_text(text, &style, (x + dx, y + dy))?;
        }
        Ok(())
    }
}

/// Error bars, line and markers of one series (lines clipped to the axes,
/// markers outside them not drawn).
fn draw_series<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Coords>,
    xa: &Axis,
    ya: &Axis,
    style: SeriesStyle,
    m: &Mapped,
    glyph: GlyphSize,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let colour = style.colour.rgb_color();
    let bar_style = colour.stroke_width(glyph.line_width.saturating_sub(1).max(1));
    let cap = glyph.radius + 1;
    let (lo, hi) = ((xa.lo, ya.lo), (xa.hi, ya.hi));
    let inside = |p: &(f64, f64)| p.0 >= lo.0 && p.0 <= hi.0 && p.1 >= lo.1 && p.1 <= hi.1;
    for &(x, blo, bhi) in m.bars.iter().filter(|b| b.0 >= lo.0 && b.0 <= hi.0) {
        let lo_c = blo.map(|v| ya.clamp(v));
        let hi_c = bhi.map(|v| ya.clamp(v));
        let (a, b) = (lo_c.unwrap_or(ya.lo), hi_c.unwrap_or(ya.hi));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x, a), (x, b)],
                bar_style,
            )))
            .map_err(msg)?;
        // caps only where the bar ends inside the axes
        for (end, raw) in [(lo_c, blo), (hi_c, bhi)] {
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

    let line_style = colour.stroke_width(glyph.line_width);
    if style.line != Line::None {
        for run in runs(&m.points) {
            for piece in clip_run(&run, lo, hi) {
                chart
                    .draw_series(std::iter::once(PatternPath {
                        points: piece,
                        pattern: dash_pattern(style.line, glyph.k),
                        style: line_style,
                    }))
                    .map_err(msg)?;
            }
        }
    }

    if style.marker != Marker::None {
        chart
            .draw_series(
                m.points
                    .iter()
                    .flatten()
                    .filter(|p| inside(p))
                    .map(|&p| Anchored {
                        at: p,
                        item: Glyph {
                            style,
                            size: glyph,
                            legend_len: None,
                        },
                    }),
            )
            .map_err(msg)?;
    }
    Ok(())
}

/// On and off lengths in pixels of a line style (`None`: solid or none).
fn dash_pattern(line: Line, k: f64) -> Option<Vec<f64>> {
    let s = |v: f64| (v * k).max(1.5);
    match line {
        Line::Solid | Line::None => None,
        Line::Dashed => Some(vec![s(10.0), s(6.0)]),
        Line::Dotted => Some(vec![s(2.5), s(4.5)]),
        Line::DashDot => Some(vec![s(11.0), s(4.5), s(2.5), s(4.5)]),
    }
}

/// The "on" pieces of a polyline (pixels) drawn with an on/off `pattern`
/// that runs on across its vertices.
fn dashes(points: &[(f64, f64)], pattern: &[f64]) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    if pattern.is_empty() || pattern.iter().any(|&p| !(p > 0.0 && p.is_finite())) {
        return out;
    }
    let (mut phase, mut left) = (0usize, pattern[0]);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if !len.is_finite() {
            continue;
        }
        let mut t = 0.0;
        while t < len {
            let step = left.min(len - t);
            if phase % 2 == 0 {
                let p = |s: f64| (a.0 + (b.0 - a.0) * s / len, a.1 + (b.1 - a.1) * s / len);
                out.push((p(t), p(t + step)));
            }
            t += step;
            left -= step;
            if left <= 1e-9 {
                phase = (phase + 1) % pattern.len();
                left = pattern[phase];
            }
        }
    }
    out
}

/// A polyline with an optional on/off dash pattern (pixels).
struct PatternPath {
    points: Vec<(f64, f64)>,
    pattern: Option<Vec<f64>>,
    style: ShapeStyle,
}

impl<'a> PointCollection<'a, (f64, f64)> for &'a PatternPath {
    type Point = &'a (f64, f64);
    type IntoIter = &'a [(f64, f64)];
    fn point_iter(self) -> Self::IntoIter {
        &self.points
    }
}

impl<DB: DrawingBackend> Drawable<DB> for PatternPath {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let px: Vec<BackendCoord> = points.collect();
        draw_patterned(backend, &px, self.pattern.as_deref(), &self.style)
    }
}

/// Draw a pixel polyline solid, or with an on/off pattern.
fn draw_patterned<DB: DrawingBackend>(
    backend: &mut DB,
    px: &[BackendCoord],
    pattern: Option<&[f64]>,
    style: &ShapeStyle,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    match pattern {
        None => backend.draw_path(px.iter().copied(), style),
        Some(pattern) => {
            let pts: Vec<(f64, f64)> = px
                .iter()
                .map(|&(x, y)| (f64::from(x), f64::from(y)))
                .collect();
            let round = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
            for (a, b) in dashes(&pts, pattern) {
                backend.draw_line(round(a), round(b), style)?;
            }
            Ok(())
        }
    }
}

/// Something drawn in pixels around one point.
trait AtPixel {
    /// Draw around the pixel `at`.
    fn draw_at<DB: DrawingBackend>(
        &self,
        at: BackendCoord,
        backend: &mut DB,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>>;
}

/// An [`AtPixel`] item at a point of coordinate type `C` (data or pixels).
struct Anchored<C, T> {
    at: C,
    item: T,
}

impl<'a, C, T> PointCollection<'a, C> for &'a Anchored<C, T> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, T: AtPixel, DB: DrawingBackend> Drawable<DB> for Anchored<C, T> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match points.next() {
            Some(at) => self.item.draw_at(at, backend),
            None => Ok(()),
        }
    }
}

/// A marker at a data point, or a legend sample (line and marker) when
/// `legend_len` is set.
struct Glyph {
    style: SeriesStyle,
    size: GlyphSize,
    /// Length in pixels of the legend's line sample; `None` for data points.
    legend_len: Option<i32>,
}

impl AtPixel for Glyph {
    fn draw_at<DB: DrawingBackend>(
        &self,
        (x, y): BackendCoord,
        backend: &mut DB,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let colour = self.style.colour.rgb_color();
        let stroke = colour.stroke_width(self.size.line_width);
        let centre = match self.legend_len {
            None => (x, y),
            Some(len) => {
                if self.style.line != Line::None {
                    let pattern = dash_pattern(self.style.line, self.size.k);
                    draw_patterned(
                        backend,
                        &[(x, y), (x + len, y)],
                        pattern.as_deref(),
                        &stroke,
                    )?;
                }
                (x + len / 2, y)
            }
        };
        let r = self.size.radius;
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

    #[test]
    fn lines_are_clipped_at_the_frame() {
        let (lo, hi) = ((0.0, 0.0), (1.0, 1.0));
        // inside: unchanged
        let run = vec![(0.1, 0.1), (0.5, 0.9)];
        assert_eq!(clip_run(&run, lo, hi), vec![run.clone()]);
        // out, in, out: one piece from edge to edge
        let run = vec![(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5)];
        assert_eq!(
            clip_run(&run, lo, hi),
            vec![vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)]]
        );
        // in, out, in: two pieces
        let run = vec![(0.5, 0.5), (0.5, 3.0), (0.2, 0.2)];
        let pieces = clip_run(&run, lo, hi);
        assert_eq!(pieces.len(), 2);
        assert!(pieces
            .iter()
            .flatten()
            .all(|p| p.0 >= 0.0 && p.0 <= 1.0 && p.1 <= 1.0 + 1e-12));
        // entirely outside, and a segment passing by a corner
        assert!(clip_run(&[(2.0, 2.0), (3.0, 5.0)], lo, hi).is_empty());
        assert!(clip_segment((1.5, 0.0), (0.0, 1.5), lo, hi).is_some());
        assert!(clip_segment((2.5, 0.0), (0.0, 2.5), lo, hi).is_none());
    }

    #[test]
    fn dash_patterns_run_across_vertices() {
        // 10 on, 5 off along an L of 20 + 20 pixels
        let d = dashes(&[(0.0, 0.0), (20.0, 0.0), (20.0, 20.0)], &[10.0, 5.0]);
        let on: f64 = d.iter().map(|(a, b)| (b.0 - a.0).hypot(b.1 - a.1)).sum();
        // on from 0-10, 15-25, 30-40: 30 pixels
        assert!((on - 30.0).abs() < 1e-9, "{on}");
        assert_eq!(d[0], ((0.0, 0.0), (10.0, 0.0)));
        // the dash from 15 to 25 turns the corner
        assert!(d.contains(&((15.0, 0.0), (20.0, 0.0))));
        assert!(d.contains(&((20.0, 0.0), (20.0, 5.0))));
        // bad patterns draw nothing rather than looping
        assert!(dashes(&[(0.0, 0.0), (1.0, 0.0)], &[]).is_empty());
        assert!(dashes(&[(0.0, 0.0), (1.0, 0.0)], &[0.0, 1.0]).is_empty());
        assert!(dash_pattern(Line::Solid, 1.0).is_none());
        assert_eq!(dash_pattern(Line::DashDot, 1.0).map(|p| p.len()), Some(4));
    }
}
