//! Tissue snapshots (paper Fig. 1), reference/deformed overlays (Fig. 2a-b,
//! 5a-b) and the making of a disordered tiling (Fig. S1).

use super::{figure_points_of, grid, load_tissue, picked_tissues, Built, FigureInput};
use crate::compute::tissue_from_record;
use crate::figure_points::FigureData;
use crate::plot::{Colour, Figure, Marker, Panel, Polygon, Series, SeriesStyle};
use crate::render::{box_corners, clip_to_convex, clipped_polygons, colours::neighbour_colour};
use crate::schema::PlotSpec;
use vertexrheo::tissue::Tissue;

/// Write a VTK PolyData snapshot to `snapshots/<file>` (cell data: number
/// of neighbours, area, perimeter, pressure, stress; ParaView reads it).
fn write_vtk(input: &FigureInput, file: &str, t: &Tissue) -> Result<(), String> {
    let dir = input.store.root().join("snapshots");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    crate::render::write_vtp(t, &dir.join(file)).map_err(|e| e.to_string())
}

fn pts(q: &[[f64; 2]]) -> Vec<(f64, f64)> {
    q.iter().map(|p| (p[0], p[1])).collect()
}

fn colour(c: [u8; 3]) -> Colour {
    Colour::rgb(c[0], c[1], c[2])
}

fn frame(title: String) -> Panel {
    let mut p = Panel::new(title, "x [sqrt(A0)]", "y [sqrt(A0)]").with_equal_aspect();
    p.legend = true;
    p
}

fn box_outline(t: &Tissue) -> Polygon {
    Polygon::outline(pts(&box_corners(t)), Colour::BLACK, 2.5)
}

/// Cells coloured by number of neighbours, clipped to the box (the
/// periodic tiling seen through it: a boundary cell appears in pieces on
/// opposite sides), box outline, colour legend.
pub(crate) fn tissue_panel(t: &Tissue, title: String) -> Panel {
    let sides = t.topology.sides();
    let mut panel = frame(title);
    for (n, q) in clipped_polygons(t) {
        panel = panel.with_polygon(Polygon::filled(pts(&q), colour(neighbour_colour(n))));
    }
    panel = panel.with_polygon(box_outline(t));
    let mut present: Vec<usize> = sides.clone();
    present.sort_unstable();
    present.dedup();
    for n in present {
        let name = match n {
            0..=3 => "green",
            4 => "white",
            5 => "red",
            6 => "grey",
            7 => "blue",
            8 => "yellow",
            _ => "purple",
        };
        panel = panel.with_series(Series::new(
            format!("{n} neighbours ({name})"),
            Vec::new(),
            Vec::new(),
            SeriesStyle::markers(0, Marker::Square).with_colour(colour(neighbour_colour(n))),
        ));
    }
    panel
}

/// One snapshot per selected family.
pub(super) fn snapshot(input: &FigureInput, spec: &PlotSpec) -> Result<Option<Built>, String> {
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for (fam, key, t) in picked_tissues(input, spec)? {
        write_vtk(input, &format!("{}.vtp", key.id()), &t)?;
        let sides = t.topology.sides();
        let mean = sides.iter().sum::<usize>() as f64 / sides.len() as f64;
        notes.push(format!(
            "`{}` p0 = {}, seed {}: {} cells, mean number of neighbours {mean:.4}",
            fam.name,
            key.p0,
            key.seed,
            t.n_cells()
        ));
        panels.push(tissue_panel(
            &t,
            format!("{} (p0 = {}, {} cells)", fam.name, key.p0, t.n_cells()),
        ));
    }
    Ok(grid(panels, 3).map(|f| (f, notes)))
}

/// A cell's corners in order.
type Outline = Vec<[f64; 2]>;

/// Cell polygons of a reference tissue and of its deformed copy (same
/// topology), each cell translated by the same box image in both, so that
/// corresponding corners can be compared.
fn matched_polygons(t: &Tissue, d: &Tissue) -> (Vec<Outline>, Vec<Outline>) {
    let mut a = Vec::with_capacity(t.n_cells());
    let mut b = Vec::with_capacity(t.n_cells());
    // each tissue's own corners: relaxation may re-wrap vertices, which
    // changes the corners' image shifts but not their unwrapped positions
    for (cell, dcell) in t.topology.cells().zip(d.topology.cells()) {
        let q: Vec<[f64; 2]> = cell.iter().map(|&c| t.corner_position(c)).collect();
        let r: Vec<[f64; 2]> = dcell.iter().map(|&c| d.corner_position(c)).collect();
        let m = q.len() as f64;
        let c = [
            q.iter().map(|p| p[0]).sum::<f64>() / m,
            q.iter().map(|p| p[1]).sum::<f64>() / m,
        ];
        let n = t.pbox.wrap_shift(c);
        let (o, od) = (t.pbox.image(n), d.pbox.image(n));
        a.push(q.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect());
        b.push(r.iter().map(|p| [p[0] - od[0], p[1] - od[1]]).collect());
    }
    (a, b)
}

/// Reference (grey) and exaggerated deformed (yellow) configurations: the
/// stored tissue and its figure point's deformed copy (strained by
/// [`crate::figure_points::PROBE_STRAIN`] and relaxed), the displacement scaled up to the strain
/// shown (linear response).
pub(super) fn overlay(
    input: &FigureInput,
    spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let shown = spec.strain.unwrap_or(0.2);
    let grey = Colour::rgb(170, 170, 170);
    let yellow = Colour::rgb(255, 210, 0);
    let mut panels = Vec::new();
    let (found, mut notes) = figure_points_of(input, stem);
    for (fam, p, data) in found {
        let FigureData::Probe {
            mode,
            strain,
            deformed,
        } = data
        else {
            continue;
        };
        let (mode, probe) = (*mode, *strain);
        let k = shown / probe;
        let key = &p.key.tissue;
        let t = load_tissue(input.store, key)?;
        let d = tissue_from_record(deformed, &p.key.id())?;
        // the reference and the (unexaggerated) deformed state as a series
        let id = key.id();
        let (f0, f1) = (format!("{id}.vtp"), format!("{id}-{}.vtp", mode.name()));
        write_vtk(input, &f0, &t)?;
        write_vtk(input, &f1, &d)?;
        crate::render::write_pvd(
            &input
                .store
                .root()
                .join("snapshots")
                .join(format!("{id}-{}.pvd", mode.name())),
            &[(0.0, f0), (probe, f1)],
        )
        .map_err(|e| e.to_string())?;
        let (p_ref, p_def) = matched_polygons(&t, &d);
        let scale = |a: &[[f64; 2]], b: &[[f64; 2]]| -> Vec<(f64, f64)> {
            a.iter()
                .zip(b)
                .map(|(r, s)| (r[0] + k * (s[0] - r[0]), r[1] + k * (s[1] - r[1])))
                .collect()
        };
        // non-affine part of the displacement, relative to the affine one
        let g = mode.gradient(probe);
        let (mut na, mut af) = (0.0, 0.0);
        for (a, b) in p_ref.iter().zip(&p_def) {
            for (r, s) in a.iter().zip(b) {
                let aff = [
                    g[0][0] * r[0] + g[0][1] * r[1] - r[0],
                    g[1][0] * r[0] + g[1][1] * r[1] - r[1],
                ];
                na += (s[0] - r[0] - aff[0]).powi(2) + (s[1] - r[1] - aff[1]).powi(2);
                af += aff[0].powi(2) + aff[1].powi(2);
            }
        }
        let ratio = (na / af.max(f64::MIN_POSITIVE)).sqrt();
        let phase = input
            .points
            .iter()
            .find(|q| &q.key.tissue == key)
            .and_then(|q| q.phase);
        let warning = if phase == Some(vertexrheo::rheology::Phase::Unstable) || ratio > 1.0 {
            " (WARNING: the reference is not a stable minimum, so this is not a linear response; relax it or choose another tissue)"
        } else {
            ""
        };
        notes.push(format!(
            "`{}` p0 = {}: non-affine / affine displacement (rms) = {ratio:.4} under {}{warning}",
            fam.name,
            key.p0,
            mode.name()
        ));
        let mut panel = frame(format!(
            "{} p0 = {} ({} strain {shown} shown)",
            fam.name,
            key.p0,
            mode.name()
        ));
        let (refs, shown_cells) = overlay_pieces(&t, &d, k);
        for q in &refs {
            panel = panel.with_polygon(Polygon::filled(pts(q), grey));
        }
        for q in &shown_cells {
            let mut p = Polygon::filled(pts(q), yellow).with_opacity(0.55);
            p.stroke = Some(Colour::rgb(150, 110, 0));
            panel = panel.with_polygon(p);
        }
        let bx: Vec<[f64; 2]> = box_corners(&t).to_vec();
        let by: Vec<[f64; 2]> = box_corners(&d).to_vec();
        panel = panel.with_polygon(box_outline(&t));
        panel = panel.with_polygon(Polygon::outline(scale(&bx, &by), yellow, 2.5));
        panel.legend = false;
        panels.push(panel);
    }
    Ok(grid(panels, 3).map(|f| (f, notes)))
}

/// The cells of an overlay: every periodic image of each cell of the
/// reference `t` clipped to its box, and of the copy exaggerated `k` times
/// towards the deformed `d` (same topology) clipped to the exaggerated box;
/// so no cell hangs outside the frame and each tiles its box exactly.
fn overlay_pieces(t: &Tissue, d: &Tissue, k: f64) -> (Vec<Outline>, Vec<Outline>) {
    let (p_ref, p_def) = matched_polygons(t, d);
    let towards = |r: [f64; 2], s: [f64; 2]| [r[0] + k * (s[0] - r[0]), r[1] + k * (s[1] - r[1])];
    let bx = box_corners(t);
    let by = box_corners(d);
    let shown_box: Vec<[f64; 2]> = bx.iter().zip(&by).map(|(r, s)| towards(*r, *s)).collect();
    let (mut refs, mut shown) = (Vec::new(), Vec::new());
    for (a, b) in p_ref.iter().zip(&p_def) {
        for (i, j) in (-1..=1).flat_map(|i| (-1..=1).map(move |j| (i, j))) {
            let (o, od) = (t.pbox.image([i, j]), d.pbox.image([i, j]));
            let ra: Outline = a.iter().map(|r| [r[0] + o[0], r[1] + o[1]]).collect();
            let big: Outline = a
                .iter()
                .zip(b)
                .map(|(r, s)| towards([r[0] + o[0], r[1] + o[1]], [s[0] + od[0], s[1] + od[1]]))
                .collect();
            let piece = clip_to_convex(&ra, &bx);
            if piece.len() >= 3 {
                refs.push(piece);
            }
            let piece = clip_to_convex(&big, &shown_box);
            if piece.len() >= 3 {
                shown.push(piece);
            }
        }
    }
    (refs, shown)
}

/// RSA seeds, their periodic Voronoi tessellation (the plot's figure
/// point), and the relaxed tiling (the stored tissue) of the first selected
/// disordered family.
pub(super) fn procedure(
    input: &FigureInput,
    _spec: &PlotSpec,
    stem: &str,
) -> Result<Option<Built>, String> {
    let (found, mut notes) = figure_points_of(input, stem);
    let Some((fam, p, data)) = found.into_iter().next() else {
        // failed figure points: an empty frame with their notes
        return Ok((!notes.is_empty()).then(|| (Figure::single(Panel::new("", "", "")), notes)));
    };
    let FigureData::Procedure {
        seeds,
        exclusion_distance,
        side,
        voronoi,
    } = data
    else {
        return Ok(None);
    };
    let key = &p.key.tissue;
    let voronoi = tissue_from_record(voronoi, &p.key.id())?;
    let relaxed = load_tissue(input.store, key)?;
    write_vtk(input, &format!("{}-voronoi.vtp", key.id()), &voronoi)?;
    write_vtk(input, &format!("{}.vtp", key.id()), &relaxed)?;
    let box_side = voronoi.pbox.vectors().0[0];
    let mut a = frame(format!("(a) {} RSA seed points", seeds.len()));
    a.legend = false;
    a = a
        .with_polygon(box_outline(&voronoi))
        .with_series(Series::new(
            "",
            seeds.iter().map(|q| q[0] * box_side).collect(),
            seeds.iter().map(|q| q[1] * box_side).collect(),
            SeriesStyle::markers(0, Marker::Circle),
        ));
    let mut b = tissue_panel(&voronoi, "(b) periodic Voronoi tessellation".into());
    b.legend = false;
    let c = tissue_panel(&relaxed, format!("(c) relaxed, p0 = {}", key.p0));
    let count = |t: &Tissue, n: usize| t.topology.sides().iter().filter(|&&s| s == n).count();
    notes.push(format!(
        "`{}` seed {}: {} seeds, exclusion distance {:.4} (box {}); six-sided cells {} before and {} after relaxation",
        fam.name,
        key.seed,
        seeds.len(),
        exclusion_distance,
        side,
        count(&voronoi, 6),
        count(&relaxed, 6)
    ));
    Ok(Some((
        Figure {
            title: String::new(),
            panels: vec![a, b, c],
            columns: 3,
        },
        notes,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use vertexrheo::geometry::StrainMode;
    use vertexrheo::tiling::{hexagonal, HexOptions};

    fn area(q: &[[f64; 2]]) -> f64 {
        let n = q.len();
        (0..n)
            .map(|i| {
                let (a, b) = (q[i], q[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            / 2.0
    }

    /// Regression (overlays drew boundary cells hanging outside the box):
    /// the pieces lie inside their boxes and tile them exactly, for the
    /// reference and for an exaggerated sheared copy.
    #[test]
    fn overlay_cells_are_clipped_to_the_box_and_tile_it() {
        let t = hexagonal(&HexOptions {
            nx: 4,
            ..HexOptions::default()
        })
        .unwrap();
        let mut d = t.clone();
        d.deform(&StrainMode::Shear.gradient(1e-4)).unwrap();
        let k = 0.2 / 1e-4;
        let (refs, shown) = overlay_pieces(&t, &d, k);
        let box_area = |c: [[f64; 2]; 4]| area(&c);
        let sheared = {
            let (b0, b1) = (box_corners(&t), box_corners(&d));
            let mut c = [[0.0; 2]; 4];
            for i in 0..4 {
                for x in 0..2 {
                    c[i][x] = b0[i][x] + k * (b1[i][x] - b0[i][x]);
                }
            }
            c
        };
        for (pieces, frame) in [(&refs, box_corners(&t)), (&shown, sheared)] {
            let total: f64 = pieces.iter().map(|q| area(q)).sum();
            let want = box_area(frame);
            assert!((total - want).abs() < 1e-9 * want, "{total} vs {want}");
            // every corner inside the frame (to round-off)
            for q in pieces.iter() {
                for p in q {
                    for e in 0..4 {
                        let (a, b) = (frame[e], frame[(e + 1) % 4]);
                        let side = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                        assert!(side >= -1e-9, "corner {p:?} outside the frame");
                    }
                }
            }
        }
    }
}
