//! Hand-written SVG snapshots (see the module conventions in
//! [`super`]). The y axis points up as in the simulation (SVG coordinates
//! are flipped); one user unit is one pixel at [`super::RenderOptions::scale`].

use super::colours::{hex, neighbour_colour};
use super::{box_bounds, box_corners, drawn_polygons, RenderError, RenderOptions};
use std::fmt::Write;
use std::path::Path;
use vertexrheo::geometry::Vec2;
use vertexrheo::tissue::Tissue;

fn points(q: &[Vec2], map: &dyn Fn(Vec2) -> (f64, f64)) -> String {
    let mut s = String::new();
    for (k, p) in q.iter().enumerate() {
        let (x, y) = map(*p);
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{x:.3},{y:.3}");
    }
    s
}

/// The SVG document of a snapshot.
pub fn render_svg(t: &Tissue, opts: &RenderOptions) -> Result<String, RenderError> {
    opts.validate()?;
    let (x0, y0, x1, y1) = box_bounds(t);
    let s = opts.scale;
    let lw = opts.line_width * s;
    let margin = lw.max(1.0);
    let w = (x1 - x0) * s + 2.0 * margin;
    let h = (y1 - y0) * s + 2.0 * margin;
    let map = move |p: Vec2| ((p[0] - x0) * s + margin, (y1 - p[1]) * s + margin);
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.3} {h:.3}">"#
    );
    let boxp = points(&box_corners(t), &map);
    let _ = writeln!(
        out,
        r#"<defs><clipPath id="box"><polygon points="{boxp}"/></clipPath></defs>"#
    );
    let _ = writeln!(
        out,
        r#"<g clip-path="url(#box)" stroke="black" stroke-width="{lw:.3}" stroke-linejoin="round">"#
    );
    for (n, q) in drawn_polygons(t) {
        let _ = writeln!(
            out,
            r#"<polygon points="{}" fill="{}"/>"#,
            points(&q, &map),
            hex(neighbour_colour(n))
        );
    }
    let _ = writeln!(out, "</g>");
    let _ = writeln!(
        out,
        r#"<polygon points="{boxp}" fill="none" stroke="black" stroke-width="{:.3}"/>"#,
        (2.0 * lw).max(1.0)
    );
    let _ = writeln!(out, "</svg>");
    Ok(out)
}

/// Write an SVG snapshot atomically.
pub fn write_svg(t: &Tissue, path: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let s = render_svg(t, opts)?;
    vertexrheo::io::write_atomic(path, s.as_bytes())?;
    Ok(())
}
