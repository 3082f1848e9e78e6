//! PNG snapshots rasterised with plotters' bitmap backend and encoded with
//! the `png` crate (see the module conventions in [`super`]). Pixels outside
//! the box parallelogram are white; the image is the box's bounding box at
//! [`super::RenderOptions::scale`] pixels per `sqrt(A0)`.

use super::colours::neighbour_colour;
use super::{box_bounds, box_corners, drawn_polygons, RenderError, RenderOptions};
use plotters::prelude::*;
use std::path::Path;
use vertexrheo::geometry::{cross, sub, Vec2};
use vertexrheo::tissue::Tissue;

/// Image size in pixels for a tissue.
pub fn png_size(t: &Tissue, opts: &RenderOptions) -> (u32, u32) {
    let (x0, y0, x1, y1) = box_bounds(t);
    (
        ((x1 - x0) * opts.scale).ceil().max(1.0) as u32,
        ((y1 - y0) * opts.scale).ceil().max(1.0) as u32,
    )
}

fn err<E: std::fmt::Debug>(e: E) -> RenderError {
    RenderError::Encode(format!("{e:?}"))
}

/// Encoded PNG bytes (8-bit RGB) of a snapshot.
pub fn render_png(t: &Tissue, opts: &RenderOptions) -> Result<Vec<u8>, RenderError> {
    opts.validate()?;
    let (w, h) = png_size(t, opts);
    if (w as u64) * (h as u64) > 100_000_000 {
        return Err(RenderError::BadOption(format!(
            "a {w} x {h} image is too large: lower the scale"
        )));
    }
    let (x0, _, _, y1) = box_bounds(t);
    let s = opts.scale;
    let px = |p: Vec2| -> (i32, i32) {
        (
            ((p[0] - x0) * s).round() as i32,
            ((y1 - p[1]) * s).round() as i32,
        )
    };
    let lw = (opts.line_width * s).round().max(1.0) as u32;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        for (n, q) in drawn_polygons(t) {
            let pts: Vec<(i32, i32)> = q.iter().map(|&p| px(p)).collect();
            let c = neighbour_colour(n);
            root.draw(&Polygon::new(
                pts.clone(),
                RGBColor(c[0], c[1], c[2]).filled(),
            ))
            .map_err(err)?;
            let mut closed = pts;
            closed.push(closed[0]);
            root.draw(&PathElement::new(closed, BLACK.stroke_width(lw)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    // white outside the box parallelogram (sheared boxes)
    let corners = box_corners(t);
    let inside = |p: Vec2| {
        (0..4).all(|k| cross(sub(corners[(k + 1) % 4], corners[k]), sub(p, corners[k])) >= 0.0)
    };
    for iy in 0..h {
        for ix in 0..w {
            let p = [x0 + (ix as f64 + 0.5) / s, y1 - (iy as f64 + 0.5) / s];
            if !inside(p) {
                let k = ((iy * w + ix) * 3) as usize;
                buf[k..k + 3].copy_from_slice(&[255, 255, 255]);
            }
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let mut outline: Vec<(i32, i32)> = corners.iter().map(|&p| px(p)).collect();
        outline.push(outline[0]);
        // keep the outline inside the image
        for p in outline.iter_mut() {
            p.0 = p.0.clamp(0, w as i32 - 1);
            p.1 = p.1.clamp(0, h as i32 - 1);
        }
        root.draw(&PathElement::new(
            outline,
            BLACK.stroke_width((2 * lw).max(1)),
        ))
        .map_err(err)?;
        root.present().map_err(err)?;
    }
    let mut bytes = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut bytes, w, h);
        enc.set_color(::png::ColorType::Rgb);
        enc.set_depth(::png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(err)?;
        wr.write_image_data(&buf).map_err(err)?;
    }
    Ok(bytes)
}

/// Write a PNG snapshot atomically.
pub fn write_png(t: &Tissue, path: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let b = render_png(t, opts)?;
    vertexrheo::io::write_atomic(path, &b)?;
    Ok(())
}
