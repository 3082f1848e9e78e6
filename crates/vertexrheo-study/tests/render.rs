//! Snapshot writers: SVG and VTP parse as XML with one polygon per cell,
//! PNG decodes with the right size, PVD lists its frames.

use vertexrheo::geometry::Predeformation;
use vertexrheo::tiling::{disordered, hexagonal, DisorderedOptions, HexOptions};
use vertexrheo_study::render::{
    neighbour_colour, pvd_string, render_png, render_svg, vtp_string, write_pvd, write_snapshot,
    RenderOptions,
};

fn small() -> vertexrheo::tissue::Tissue {
    disordered(&DisorderedOptions {
        cells: 30,
        side: 15.0 * (30f64 / 200.0).sqrt(),
        seed: 5,
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn vtp_parses_with_one_polygon_per_cell_and_cell_data() {
    let t = small();
    let s = vtp_string(&t);
    let doc = roxmltree::Document::parse(&s).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("type"), Some("PolyData"));
    let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
    assert_eq!(piece.attribute("NumberOfPolys"), Some("30"));
    let n_points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
    let arrays: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataArray"))
        .collect();
    let get = |name: &str| -> Vec<f64> {
        let a = arrays
            .iter()
            .find(|a| a.attribute("Name") == Some(name))
            .unwrap_or_else(|| panic!("no array {name}"));
        a.text()
            .unwrap_or("")
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect()
    };
    assert_eq!(get("Points").len(), 3 * n_points);
    assert_eq!(get("connectivity").len(), n_points);
    let offsets = get("offsets");
    assert_eq!(offsets.len(), 30);
    assert_eq!(*offsets.last().unwrap() as usize, n_points);
    let sides: Vec<f64> = t.topology.sides().iter().map(|&s| s as f64).collect();
    assert_eq!(get("neighbours"), sides);
    for (name, comps) in [
        ("area", 1),
        ("perimeter", 1),
        ("pressure", 1),
        ("stress", 3),
    ] {
        assert_eq!(get(name).len(), 30 * comps, "{name}");
    }
    let total: f64 = get("area").iter().sum();
    assert!((total - t.pbox.area()).abs() < 1e-9 * t.pbox.area());
}

#[test]
fn svg_parses_and_colours_cells_by_neighbours() {
    let t = small();
    let s = render_svg(&t, &RenderOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&s).unwrap();
    let polys: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .collect();
    // every cell at least once (plus periodic copies), a clip path and the outline
    assert!(polys.len() >= 30 + 2);
    let fills: std::collections::HashSet<_> =
        polys.iter().filter_map(|p| p.attribute("fill")).collect();
    for n in t.topology.sides() {
        let c = neighbour_colour(n);
        let h = format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
        assert!(fills.contains(h.as_str()), "{h}");
    }
}

#[test]
fn png_decodes_with_the_right_size_even_for_a_sheared_box() {
    let mut t = hexagonal(&HexOptions {
        nx: 5,
        ..Default::default()
    })
    .unwrap();
    for sheared in [false, true] {
        if sheared {
            t.deform(&Predeformation::parse("pure-shear:1.1").unwrap().gradient())
                .unwrap();
            t.deform(&[[1.0, 0.2], [0.0, 1.0]]).unwrap();
        }
        let opts = RenderOptions {
            scale: 20.0,
            ..Default::default()
        };
        let bytes = render_png(&t, &opts).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        let (w, h) = vertexrheo_study::render::png::png_size(&t, &opts);
        assert_eq!((info.width, info.height), (w, h));
        let (a1, a2) = t.pbox.vectors();
        let xw = (a1[0].max(a1[0] + a2[0]).max(a2[0]) - 0f64.min(a2[0]).min(a1[0])) * 20.0;
        assert_eq!(w, xw.ceil() as u32);
        // grey hexagons are present
        let grey = buf
            .chunks(3)
            .filter(|p| p == &[180u8, 180, 180].as_slice())
            .count();
        assert!(grey > (w * h / 4) as usize, "{grey} grey pixels");
    }
}

#[test]
fn snapshots_are_written_by_extension_and_pvd_lists_frames() {
    let t = small();
    let dir = tempfile::tempdir().unwrap();
    for ext in ["svg", "png", "vtp"] {
        let p = dir.path().join(format!("t.{ext}"));
        write_snapshot(&t, &p, &RenderOptions::default()).unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 100);
    }
    assert!(write_snapshot(&t, &dir.path().join("t.bmp"), &RenderOptions::default()).is_err());
    let frames: Vec<(f64, String)> = (0..3)
        .map(|k| (k as f64 * 0.5, format!("f{k}.vtp")))
        .collect();
    let p = dir.path().join("run.pvd");
    write_pvd(&p, &frames).unwrap();
    let s = std::fs::read_to_string(&p).unwrap();
    assert_eq!(s, pvd_string(&frames));
    let doc = roxmltree::Document::parse(&s).unwrap();
    let ds: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .collect();
    assert_eq!(ds.len(), 3);
    assert_eq!(ds[2].attribute("file"), Some("f2.vtp"));
    assert_eq!(
        ds[1].attribute("timestep").unwrap().parse::<f64>().unwrap(),
        0.5
    );
    assert!(write_pvd(&p, &[(f64::NAN, "x.vtp".into())]).is_err());
}

/// Issue 14: hexagonal snapshots showed cells hanging outside the box.
/// The clipped pieces tile the box exactly: they lie inside it and their
/// areas add up to the box area (the tiling covers the torus once).
#[test]
fn snapshots_clipped_to_the_box_tile_it_exactly() {
    use vertexrheo_study::render::{box_corners, clipped_polygons};
    let hex = vertexrheo::tiling::hexagonal(&vertexrheo::tiling::HexOptions {
        nx: 5,
        ..Default::default()
    })
    .unwrap();
    let mut sheared = vertexrheo::tiling::disordered(&vertexrheo::tiling::DisorderedOptions {
        cells: 30,
        side: 30f64.sqrt(),
        seed: 3,
        ..Default::default()
    })
    .unwrap();
    sheared
        .deform(&vertexrheo::geometry::StrainMode::Shear.gradient(0.3))
        .unwrap();
    for t in [hex, sheared] {
        let pieces = clipped_polygons(&t);
        let area: f64 = pieces
            .iter()
            .map(|(_, q)| {
                let m = q.len();
                0.5 * (0..m)
                    .map(|k| q[k][0] * q[(k + 1) % m][1] - q[(k + 1) % m][0] * q[k][1])
                    .sum::<f64>()
            })
            .sum();
        let c = box_corners(&t);
        let box_area = c[1][0] * c[3][1] - c[1][1] * c[3][0];
        assert!(
            (area - box_area).abs() < 1e-9 * box_area,
            "{area} vs {box_area}"
        );
        // every corner inside the parallelogram (fractional coordinates in [0, 1])
        for (_, q) in &pieces {
            for p in q {
                let f = t.pbox.fractional(*p);
                assert!(f.iter().all(|x| (-1e-9..=1.0 + 1e-9).contains(x)), "{f:?}");
            }
        }
    }
}
