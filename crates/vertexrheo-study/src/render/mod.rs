//! Rendering of tissue snapshots: SVG, PNG and VTK XML PolyData (`.vtp`,
//! plus `.pvd` collections of frames), for ParaView like the paper's
//! figures.
//!
//! # Conventions
//!
//! * Cells are filled by their number of neighbours as in the paper's
//!   Fig. 1 ([`colours`]); the number of neighbours is the number of sides,
//!   which is the same for tilings with three-fold vertices.
//! * Junctions are black lines, the box outline is black.
//! * Periodic boundary (SVG, PNG): each cell is drawn as its *unwrapped*
//!   polygon, translated by a lattice vector so that its vertex mean lies in
//!   the primary box; the copies shifted by the eight neighbouring lattice
//!   vectors are drawn too, and the picture is clipped to the box
//!   parallelogram. So the picture is exactly the periodic tiling seen
//!   through the box, with boundary-crossing cells appearing in pieces on
//!   opposite sides.
//! * VTP: every cell is one polygon with its own (unwrapped) points,
//!   translated so that its vertex mean lies in the box, and not clipped
//!   (boundary cells stick out of the box by less than one cell; ParaView
//!   users can clip with a filter).
//! * Lengths are in `sqrt(A0)`; [`RenderOptions::scale`] gives pixels per
//!   unit length for SVG and PNG.
//!
//! All files are written atomically ([`vertexrheo::io::write_atomic`]).

pub mod colours;
pub mod png;
pub mod svg;
pub mod vtk;

use std::path::Path;
use vertexrheo::geometry::Vec2;
use vertexrheo::tissue::Tissue;

pub use colours::{neighbour_colour, OTHER_HIGH, OTHER_LOW};
pub use png::{render_png, write_png};
pub use svg::{render_svg, write_svg};
pub use vtk::{pvd_string, vtp_string, write_pvd, write_vtp};

/// Errors of rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Writing failed.
    #[error(transparent)]
    Io(#[from] vertexrheo::io::IoError),
    /// Encoding or rasterising failed.
    #[error("cannot encode the image: {0}")]
    Encode(String),
    /// Bad options or file name.
    #[error("{0}")]
    BadOption(String),
}

/// Options of SVG and PNG snapshots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Pixels per `sqrt(A0)` (default 40).
    pub scale: f64,
    /// Junction line width in `sqrt(A0)` (default 0.04).
    pub line_width: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            scale: 40.0,
            line_width: 0.04,
        }
    }
}

impl RenderOptions {
    fn validate(&self) -> Result<(), RenderError> {
        if !(self.scale.is_finite() && self.scale > 0.0 && self.scale <= 1000.0) {
            return Err(RenderError::BadOption(format!(
                "scale {} must be in (0, 1000] pixels per sqrt(A0)",
                self.scale
            )));
        }
        if !(self.line_width.is_finite() && self.line_width >= 0.0) {
            return Err(RenderError::BadOption(format!(
                "line width {} must be >= 0",
                self.line_width
            )));
        }
        Ok(())
    }
}

/// Each cell's unwrapped polygon (counter-clockwise), translated so that its
/// vertex mean lies in the primary box.
pub fn cell_polygons(t: &Tissue) -> Vec<Vec<Vec2>> {
    t.topology
        .cells()
        .map(|cell| {
            let q: Vec<Vec2> = cell.iter().map(|&c| t.corner_position(c)).collect();
            let m = q.len() as f64;
            let c = [
                q.iter().map(|p| p[0]).sum::<f64>() / m,
                q.iter().map(|p| p[1]).sum::<f64>() / m,
            ];
            let o = t.pbox.image(t.pbox.wrap_shift(c));
            q.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect()
        })
        .collect()
}

/// The box corners `0, a1, a1 + a2, a2` (counter-clockwise).
pub fn box_corners(t: &Tissue) -> [Vec2; 4] {
    let (a1, a2) = t.pbox.vectors();
    [[0.0, 0.0], a1, [a1[0] + a2[0], a1[1] + a2[1]], a2]
}

/// Axis-aligned bounding box `(xmin, ymin, xmax, ymax)` of the box.
pub(crate) fn box_bounds(t: &Tissue) -> (f64, f64, f64, f64) {
    let c = box_corners(t);
    let xs = c.iter().map(|p| p[0]);
    let ys = c.iter().map(|p| p[1]);
    (
        xs.clone().fold(f64::INFINITY, f64::min),
        ys.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
        ys.fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Cell polygons and their periodic copies that overlap the box's bounding
/// box, with each polygon's number of sides.
pub(crate) fn drawn_polygons(t: &Tissue) -> Vec<(usize, Vec<Vec2>)> {
    let (x0, y0, x1, y1) = box_bounds(t);
    let sides = t.topology.sides();
    let mut out = Vec::new();
    for (c, q) in cell_polygons(t).into_iter().enumerate() {
        for i in -1..=1 {
            for j in -1..=1 {
                let o = t.pbox.image([i, j]);
                let p: Vec<Vec2> = q.iter().map(|r| [r[0] + o[0], r[1] + o[1]]).collect();
                let inside = p.iter().any(|r| r[0] > x0 && r[0] < x1)
                    && p.iter().any(|r| r[1] > y0 && r[1] < y1)
                    && p.iter().map(|r| r[0]).fold(f64::INFINITY, f64::min) < x1
                    && p.iter().map(|r| r[0]).fold(f64::NEG_INFINITY, f64::max) > x0
                    && p.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min) < y1
                    && p.iter().map(|r| r[1]).fold(f64::NEG_INFINITY, f64::max) > y0;
                if inside {
                    out.push((sides[c], p));
                }
            }
        }
    }
    out
}

/// The periodic tiling seen through the box: every piece of a cell (or of
/// one of its eight periodic copies) inside the box parallelogram, clipped
/// to it, with the cell's number of sides. For figures drawn without a
/// clip path (the plot layer), so that no cell hangs outside the box.
pub fn clipped_polygons(t: &Tissue) -> Vec<(usize, Vec<Vec2>)> {
    let frame = box_corners(t);
    drawn_polygons(t)
        .into_iter()
        .filter_map(|(n, q)| {
            let c = clip_to_convex(&q, &frame);
            (c.len() >= 3).then_some((n, c))
        })
        .collect()
}

/// Sutherland–Hodgman clipping of polygon `q` to the convex,
/// counter-clockwise polygon `clip`.
pub fn clip_to_convex(q: &[Vec2], clip: &[Vec2]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = q.to_vec();
    let m = clip.len();
    for k in 0..m {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[k], clip[(k + 1) % m]);
        // > 0: left of a -> b, inside a counter-clockwise polygon
        let side = |p: Vec2| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let input = std::mem::take(&mut out);
        let n = input.len();
        for i in 0..n {
            let (p, q) = (input[i], input[(i + 1) % n]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    out
}

/// Write a snapshot, choosing the format from the extension of `path`:
/// `.svg`, `.png` or `.vtp`.
pub fn write_snapshot(t: &Tissue, path: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("svg") => write_svg(t, path, opts),
        Some("png") => write_png(t, path, opts),
        Some("vtp") => write_vtp(t, path),
        _ => Err(RenderError::BadOption(format!(
            "{}: unknown image format (use .svg, .png or .vtp)",
            path.display()
        ))),
    }
}
