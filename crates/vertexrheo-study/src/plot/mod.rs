//! Publication-style figures of plain data: SVG and PNG files.
//!
//! A [`Figure`] is a grid of [`Panel`]s; a panel holds [`Series`] of `(x, y)`
//! points with optional error bars, drawn with a [`SeriesStyle`] (colour,
//! solid/dashed/no line, marker). [`write_figure`] renders it to `stem.svg`
//! and `stem.png`, atomically. Convenience builders make the paper's kinds
//! of panels: [`moduli_panel`] / [`moduli_panel_for`] (storage and loss
//! moduli against frequency on log–log axes, with dashed fits) and
//! [`xy_panel`].
//!
//! Conventions:
//!
//! * **Log axes.** Points with a non-positive (or non-finite) coordinate on
//!   a log axis cannot be shown: they are skipped, and a line through them is
//!   broken there. Non-finite values are skipped on linear axes too. Error
//!   bars reaching below zero on a log axis are cut at the bottom of the axis.
//! * **Ranges** come from the data (including error bars and shaded ranges)
//!   with a 5% margin; log axes are labelled at decades (`1e-3`, `0.1`, `1`,
//!   `10`, `1e3`), linear axes at 1–2–5 steps.
//! * **Polygons** (tissue snapshots) are drawn in data coordinates behind
//!   the series and count as data for the ranges; on a log axis they are
//!   skipped. `equal_aspect` widens the shorter range so that cells are not
//!   squashed.
//! * **Empty data.** A series without points is allowed and draws nothing;
//!   a panel with nothing drawable is rendered as an empty frame with a
//!   "no data" note (a study with a failed point still gets its figure).
//!   Malformed input — `x` and `y` (or `y_err`) of different lengths, a
//!   figure without panels, zero columns — is a [`PlotError`].
//! * **Text** uses the embedded DejaVu Sans font (no system font library is
//!   needed); the PNG rasterises it, the SVG names the family `sans-serif`
//!   and lays text out with the same metrics.
//! * **Legends** list the series with a non-empty label, on a light
//!   background. They never cover data: of the four corners and four edge
//!   midpoints of the frame, the first whose box holds no drawn point,
//!   line, error bar, polygon, text or inset is taken; if every one does,
//!   the legend goes outside the frame, to its right.
//! * **Insets** ([`Inset`]) are small panels drawn inside a panel's frame,
//!   in a given corner or, of the corners and edge midpoints, where their
//!   box holds the fewest drawn points, on a white background; [`Panel::zoomed`] makes one of a panel
//!   over a smaller abscissa range (e.g. the neighbourhood of `p_c`).
//! * **Fixed ranges** (`x_range`, `y_range`) replace the data's range on
//!   that axis; lines are clipped at the frame and points outside it are
//!   not drawn.
//! * **Diagrams**: a panel with `axes = false` draws no grid, ticks, labels
//!   or frame; with [`TextLabel`]s and plain black lines it draws schematics
//!   such as the spring–dashpot models of [`schematic_panel`].
//! * **Colours** have one meaning each: data series take [`PALETTE`]
//!   colours, reference lines (closed forms, theory)
//!   [`SeriesStyle::reference`] styles (black or grey, dashed, dotted or
//!   dash-dotted), which the palette does not contain.

mod axis;
mod builders;
mod draw;
mod placement;
mod polygon;
mod schematic;
mod style;

use std::path::{Path, PathBuf};

pub use axis::Scale;
pub use builders::{moduli_panel, moduli_panel_for, round_off_to_zero, xy_panel, ModuliCurve};
pub use placement::Corner;
pub use polygon::Polygon;
pub use schematic::{schematic_panel, Element};
pub use style::{Colour, Line, Marker, SeriesStyle, PALETTE, REFERENCE_COLOURS};

/// Default size of one panel in pixels (width, height).
pub const PANEL_SIZE: (u32, u32) = (900, 650);

/// One data series of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label; an empty label keeps the series out of the legend.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Symmetric error bars (half-widths), as many as `y`; non-finite or
    /// negative entries draw no bar.
    pub y_err: Option<Vec<f64>>,
    /// Colour, line and marker.
    pub style: SeriesStyle,
}

impl Series {
    /// A series without error bars.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: SeriesStyle) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            y_err: None,
            style,
        }
    }

    /// The same series with error bars.
    pub fn with_err(mut self, y_err: Vec<f64>) -> Self {
        self.y_err = Some(y_err);
        self
    }
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title above the axes (empty: none).
    pub title: String,
    /// Abscissa label, with units, e.g. `"ω [K A0/γ]"`.
    pub x_label: String,
    /// Ordinate label, with units.
    pub y_label: String,
    /// Abscissa scale.
    pub x_scale: Scale,
    /// Ordinate scale.
    pub y_scale: Scale,
    /// The data, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Abscissa intervals `(from, to)` shaded in light grey behind the data,
    /// e.g. the paper's intermediate regime between solid and fluid.
    pub shaded_x_ranges: Vec<(f64, f64)>,
    /// Polygons in data coordinates (tissue snapshots), drawn after the
    /// shaded ranges and before the series, in order; linear axes only.
    pub polygons: Vec<Polygon>,
    /// One data unit has the same length in pixels on both axes (the
    /// shorter range is widened around its centre); linear axes only.
    pub equal_aspect: bool,
    /// Whether to draw a legend (series with non-empty labels only).
    pub legend: bool,
    /// Fixed abscissa range in data coordinates (`None`: from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed ordinate range in data coordinates (`None`: from the data).
    pub y_range: Option<(f64, f64)>,
    /// Text in data coordinates, drawn on top of the series.
    pub texts: Vec<TextLabel>,
    /// Small panels drawn inside this one's frame.
    pub insets: Vec<Inset>,
    /// Whether to draw grid, ticks, tick labels, axis labels and frame
    /// (`false`: a diagram, see [`schematic_panel`]).
    pub axes: bool,
}

/// Where a [`TextLabel`]'s anchor point is on its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Anchor {
    /// Centre of the text.
    Centre,
    /// Middle of the text's lower edge (the text lies above the point).
    Below,
    /// Middle of the text's upper edge (the text lies below the point).
    Above,
    /// Middle of the text's left edge (the text lies right of the point).
    Left,
}

/// A text in data coordinates. `_` starts a subscript that runs to the end
/// (`"E_1"`, `"η_2"`, `"E_solid"`); the text is black.
#[derive(Debug, Clone, PartialEq)]
pub struct TextLabel {
    /// Anchor point, data coordinates.
    pub at: (f64, f64),
    /// The text, with an optional `_subscript`.
    pub text: String,
    /// Font size in pixels at the default panel size.
    pub size: f64,
    /// Which point of the text is at `at`.
    pub anchor: Anchor,
}

impl TextLabel {
    /// A text of the default size (18 px) centred on `at`.
    pub fn new(at: (f64, f64), text: impl Into<String>) -> Self {
        Self {
            at,
            text: text.into(),
            size: 18.0,
            anchor: Anchor::Centre,
        }
    }

    /// The same text with another anchor.
    pub fn anchored(mut self, anchor: Anchor) -> Self {
        self.anchor = anchor;
        self
    }
}

/// A small panel inside another one's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inset {
    /// The panel drawn (with its own axes, ranges and texts; its legend is
    /// drawn like any panel's).
    pub panel: Panel,
    /// Width and height as fractions of the parent's plotting area, each in
    /// `(0, 1]`.
    pub size: (f64, f64),
    /// The corner it goes in (`None`: of the corners and edge midpoints,
    /// the place holding the fewest drawn points of the parent).
    pub corner: Option<Corner>,
}

impl Inset {
    /// An inset of `size` (fractions of the parent's plotting area) in the
    /// emptiest place.
    pub fn new(panel: Panel, size: (f64, f64)) -> Self {
        Self {
            panel,
            size,
            corner: None,
        }
    }
}

impl Panel {
    /// An empty panel with linear axes and a legend.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: Vec::new(),
            shaded_x_ranges: Vec::new(),
            polygons: Vec::new(),
            equal_aspect: false,
            legend: true,
            x_range: None,
            y_range: None,
            texts: Vec::new(),
            insets: Vec::new(),
            axes: true,
        }
    }

    /// The same panel with one more inset.
    pub fn with_inset(mut self, inset: Inset) -> Self {
        self.insets.push(inset);
        self
    }

    /// A copy for an inset over the abscissa interval `x` (data
    /// coordinates): the same series, polygons and scales, no title, legend,
    /// shaded ranges or insets, the ordinate range fitted to what is drawn
    /// inside `x` (with a 5% margin; the whole range if nothing is).
    pub fn zoomed(&self, x: (f64, f64)) -> Panel {
        let (lo, hi) = (x.0.min(x.1), x.0.max(x.1));
        let inside = |v: f64| v >= lo && v <= hi;
        let mut y_ext: Option<(f64, f64)> = None;
        for s in &self.series {
            for (i, (&xv, &yv)) in s.x.iter().zip(&s.y).enumerate() {
                if !inside(xv) || self.y_scale.to_plot(yv).is_none() {
                    continue;
                }
                // a NaN half-width draws no bar: 0 here
                let e = s.y_err.as_ref().map_or(0.0, |e| e[i]).max(0.0);
                for v in [yv - e, yv, yv + e] {
                    if self.y_scale.to_plot(v).is_some() {
                        axis::extend(&mut y_ext, v);
                    }
                }
            }
        }
        let y_range = y_ext.map(|(a, b)| match self.y_scale {
            Scale::Linear => {
                let pad = 0.05 * (b - a);
                (a - pad, b + pad)
            }
            Scale::Log => {
                let f = (b / a).powf(0.05);
                (a / f, b * f)
            }
        });
        Panel {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x_scale: self.x_scale,
            y_scale: self.y_scale,
            series: self.series.clone(),
            shaded_x_ranges: Vec::new(),
            polygons: self.polygons.clone(),
            equal_aspect: false,
            legend: false,
            x_range: Some((lo, hi)),
            y_range,
            texts: Vec::new(),
            insets: Vec::new(),
            axes: true,
        }
    }

    /// The same panel with one more polygon.
    pub fn with_polygon(mut self, polygon: Polygon) -> Self {
        self.polygons.push(polygon);
        self
    }

    /// The same panel with more polygons.
    pub fn with_polygons(mut self, polygons: impl IntoIterator<Item = Polygon>) -> Self {
        self.polygons.extend(polygons);
        self
    }

    /// The same panel with equal data-to-pixel scales on both axes.
    pub fn with_equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// The same panel with the given axis scales.
    pub fn with_scales(mut self, x_scale: Scale, y_scale: Scale) -> Self {
        self.x_scale = x_scale;
        self.y_scale = y_scale;
        self
    }

    /// The same panel with one more series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The same panel with one more shaded abscissa interval.
    pub fn with_shaded(mut self, from: f64, to: f64) -> Self {
        self.shaded_x_ranges.push((from, to));
        self
    }
}

/// A grid of panels with an optional overall title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title above all panels (empty: none).
    pub title: String,
    /// Panels, filled row by row.
    pub panels: Vec<Panel>,
    /// Number of panel columns (≥ 1; more than the number of panels is
    /// reduced to it).
    pub columns: usize,
}

impl Figure {
    /// A figure of a single panel.
    pub fn single(panel: Panel) -> Self {
        Self {
            title: String::new(),
            panels: vec![panel],
            columns: 1,
        }
    }

    /// Grid shape `(rows, columns)`.
    fn grid(&self) -> (usize, usize) {
        let cols = self.columns.min(self.panels.len()).max(1);
        (self.panels.len().div_ceil(cols), cols)
    }
}

/// Errors of building or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The figure has no panels.
    #[error("figure has no panels")]
    NoPanels,
    /// `columns` is zero.
    #[error("figure has zero columns")]
    ZeroColumns,
    /// A series has coordinate vectors of different lengths.
    #[error("panel {panel:?}, series {series:?}: {what}")]
    LengthMismatch {
        /// Title of the panel.
        panel: String,
        /// Label of the series.
        series: String,
        /// Which lengths differ.
        what: String,
    },
    /// The embedded font could not be loaded.
    #[error("embedded font could not be registered")]
    Font,
    /// Drawing failed.
    #[error("rendering {path}: {message}")]
    Render {
        /// Output file.
        path: String,
        /// The backend's message.
        message: String,
    },
    /// Writing a file failed.
    #[error(transparent)]
    Io(#[from] vertexrheo::io::IoError),
}

/// The embedded DejaVu Sans font (Bitstream Vera licence, see
/// `assets/fonts/LICENSE-DejaVu.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Font family every text element is drawn with. The embedded DejaVu Sans
/// is registered under this name, which is also plotters' own default
/// family, so any text plotters draws resolves to the embedded font.
pub const FONT_FAMILY: &str = "sans-serif";
pub(crate) use FONT_FAMILY as FONT;

/// Register the embedded DejaVu Sans with plotters' `ab_glyph` font table as
/// [`FONT_FAMILY`] (idempotent; done once per process). [`write_figure`]
/// calls it; other plotters users in the crate can call it before drawing
/// text.
pub fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, plotters::style::FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// Check the figure's shape and every series' lengths.
fn validate(fig: &Figure) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::NoPanels);
    }
    if fig.columns == 0 {
        return Err(PlotError::ZeroColumns);
    }
    for p in &fig.panels {
        validate_panel(p)?;
    }
    Ok(())
}

/// Check every series' lengths of a panel and of its insets.
fn validate_panel(p: &Panel) -> Result<(), PlotError> {
    for s in &p.series {
        let mismatch = |what: String| PlotError::LengthMismatch {
            panel: p.title.clone(),
            series: s.label.clone(),
            what,
        };
        if s.x.len() != s.y.len() {
            return Err(mismatch(format!(
                "x has {} values, y has {}",
                s.x.len(),
                s.y.len()
            )));
        }
        if let Some(e) = &s.y_err {
            if e.len() != s.y.len() {
                return Err(mismatch(format!(
                    "y has {} values, y_err has {}",
                    s.y.len(),
                    e.len()
                )));
            }
        }
    }
    for inset in &p.insets {
        validate_panel(&inset.panel)?;
    }
    Ok(())
}

/// `stem` with `.ext` appended (not replacing any dot already in the name).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Write `fig` to `stem.svg` and `stem.png` with [`PANEL_SIZE`] per panel;
/// see [`write_figure_sized`].
pub fn write_figure(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    write_figure_sized(fig, stem, PANEL_SIZE)
}

/// Write `fig` to `stem.svg` and `stem.png` (the suffixes are appended to
/// `stem`), each panel `panel_size` pixels, and return the two paths.
///
/// The parent directory is created if missing. Each file is rendered in
/// memory and written atomically (temporary file in the same directory, then
/// rename), so a reader never sees a partial figure.
pub fn write_figure_sized(
    fig: &Figure,
    stem: &Path,
    panel_size: (u32, u32),
) -> Result<Vec<PathBuf>, PlotError> {
    validate(fig)?;
    ensure_font()?;
    let size = draw::figure_size(fig, panel_size);
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| vertexrheo::io::IoError::Io {
            path: dir.display().to_string(),
            source,
        })?;
    }

    let svg_path = with_suffix(stem, "svg");
    let svg = draw::render_svg(fig, size).map_err(|message| PlotError::Render {
        path: svg_path.display().to_string(),
        message,
    })?;
    vertexrheo::io::write_atomic(&svg_path, svg.as_bytes())?;

    let png_path = with_suffix(stem, "png");
    let png = draw::render_png(fig, size).map_err(|message| PlotError::Render {
        path: png_path.display().to_string(),
        message,
    })?;
    vertexrheo::io::write_atomic(&png_path, &png)?;

    Ok(vec![svg_path, png_path])
}
