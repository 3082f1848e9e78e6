//! Figures written by `vertexrheo_study::plot`: both files exist, the SVG is XML
//! with the expected text, the PNG decodes with the expected size and shows
//! rendered text; awkward data (non-positive values on log axes, empty
//! series) does not panic; malformed input is an error.

use std::path::{Path, PathBuf};

use vertexrheo_study::plot::{
    moduli_panel, write_figure, write_figure_sized, xy_panel, Colour, Figure, Marker, ModuliCurve,
    Panel, PlotError, Polygon, Scale, Series, SeriesStyle, PANEL_SIZE,
};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vertexrheo-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

fn sls(omega: &[f64], e1: f64, e2: f64, tau: f64) -> (Vec<f64>, Vec<f64>) {
    omega
        .iter()
        .map(|&w| {
            let wt = w * tau;
            (
                e2 + e1 * wt * wt / (1.0 + wt * wt),
                e1 * wt / (1.0 + wt * wt),
            )
        })
        .unzip()
}

fn two_panel_figure(title: &str) -> Figure {
    let omega = logspace(-4.0, 3.0, 15);
    let fit_omega = logspace(-4.0, 3.0, 100);
    let (gs, gl) = sls(&omega, 0.5, 0.2, 3.0);
    let (fs, fl) = sls(&fit_omega, 0.5, 0.2, 3.0);
    let curve = ModuliCurve {
        label: "p0 = 3.70".into(),
        omega: omega.clone(),
        storage_err: Some(gs.iter().map(|g| 0.05 * g).collect()),
        storage: gs,
        loss: gl,
        loss_err: None,
        fit: Some((fit_omega, fs, fl)),
    };
    let moduli = moduli_panel("moduli", &[curve]);
    let p0: Vec<f64> = (0..8).map(|i| 3.6 + 0.04 * i as f64).collect();
    let e: Vec<f64> = p0.iter().map(|p| (3.72 - p).max(0.0)).collect();
    let mut linear = xy_panel(
        "constants",
        "p0",
        "E1 [K A0]",
        Scale::Linear,
        Scale::Linear,
        vec![Series::new(
            "spring E1",
            p0,
            e,
            SeriesStyle::line_markers(2, Marker::Square),
        )
        .with_err(vec![0.01; 8])],
    );
    linear.shaded_x_ranges.push((3.70, 3.76));
    Figure {
        title: title.into(),
        panels: vec![moduli, linear],
        columns: 2,
    }
}

/// All text content of an SVG document, one entry per text node.
fn svg_texts(path: &Path) -> Vec<String> {
    let src = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&src).expect("SVG is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(src.contains("<svg"));
    doc.descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .filter(|t| !t.is_empty())
        .collect()
}

/// Every one of `expected` is a text node of the SVG file at `path`.
fn assert_texts(path: &Path, expected: &[&str]) {
    let texts = svg_texts(path);
    for e in expected {
        assert!(
            texts.iter().any(|t| t == e),
            "{e:?} not among SVG texts {texts:?}"
        );
    }
}

/// Width, height and RGB pixels of a PNG file.
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().expect("PNG header decodes");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data decodes");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn two_panel_figure_writes_valid_svg_and_png() {
    let dir = scratch("two-panel");
    let stem = dir.join("fig");
    let paths = write_figure(&two_panel_figure(""), &stem).unwrap();
    assert_eq!(paths, vec![dir.join("fig.svg"), dir.join("fig.png")]);
    assert!(paths.iter().all(|p| p.is_file()));

    assert_texts(
        &paths[0],
        &[
            "p0 = 3.70",
            "G′",
            "G″",
            "fit",
            "spring E1",
            "moduli",
            "constants",
            "p0",
            "10⁻³",
            "10²",
        ],
    );
    let (w, h, rgb) = decode_png(&paths[1]);
    assert_eq!((w, h), (2 * PANEL_SIZE.0, PANEL_SIZE.1));
    // the first palette colour (markers of the moduli curve) is drawn
    let c = Colour::palette(0);
    assert!(rgb.chunks(3).any(|p| p == [c.r, c.g, c.b]));

    // nothing but the two figures in the directory: no temporary files left
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["fig.png", "fig.svg"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn title_text_is_rasterised_in_png() {
    let dir = scratch("title");
    let paths = write_figure(&two_panel_figure("A FIGURE TITLE"), &dir.join("t.v2")).unwrap();
    assert_eq!(paths[0], dir.join("t.v2.svg"), "suffix appended to stem");
    assert!(svg_texts(&paths[0]).contains(&"A FIGURE TITLE".to_string()));
    let (w, h, rgb) = decode_png(&paths[1]);
    assert_eq!(w, 2 * PANEL_SIZE.0);
    assert!(h > PANEL_SIZE.1, "title band added");
    // dark pixels in the title band (top 50 px): the embedded font rendered
    let dark = rgb[..(w * 50 * 3) as usize]
        .chunks(3)
        .filter(|p| p.iter().all(|&v| v < 100))
        .count();
    assert!(dark > 100, "only {dark} dark pixels in the title band");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn non_positive_values_on_log_axes_are_skipped() {
    let dir = scratch("nonpositive");
    let x = vec![-1.0, 0.0, 1e-3, 1e-2, 1e-1, 1.0, f64::NAN, 10.0];
    let y = vec![1.0, 2.0, 0.0, -3.0, 0.5, 0.2, 1.0, f64::INFINITY];
    let err = vec![0.1, 0.1, 0.1, 0.1, 1.0, 0.01, f64::NAN, 0.1];
    let panel = xy_panel(
        "log",
        "x",
        "y",
        Scale::Log,
        Scale::Log,
        vec![
            Series::new(
                "mixed",
                x.clone(),
                y.clone(),
                SeriesStyle::line_markers(0, Marker::Circle),
            )
            .with_err(err),
            Series::new("dashed", x, y, SeriesStyle::dashed(1)),
        ],
    );
    let fig = Figure {
        title: String::new(),
        panels: vec![panel.with_shaded(-5.0, 0.05)],
        columns: 1,
    };
    let paths = write_figure(&fig, &dir.join("log")).unwrap();
    let texts = svg_texts(&paths[0]);
    assert!(texts.iter().any(|t| t == "mixed"));
    assert!(!texts.iter().any(|t| t == "no data"));
    assert_eq!(decode_png(&paths[1]).0, PANEL_SIZE.0);

    // nothing positive at all: an empty panel, not a panic
    let none = xy_panel(
        "all non-positive",
        "x",
        "y",
        Scale::Log,
        Scale::Log,
        vec![Series::new(
            "zeros",
            vec![0.0, -1.0],
            vec![1.0, 0.0],
            SeriesStyle::line(0),
        )],
    );
    let paths = write_figure(&Figure::single(none), &dir.join("none")).unwrap();
    assert!(svg_texts(&paths[0]).iter().any(|t| t == "no data"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn empty_series_give_an_empty_panel() {
    let dir = scratch("empty");
    let empty = Panel::new("empty", "x [a.u.]", "y [a.u.]").with_series(Series::new(
        "nothing",
        vec![],
        vec![],
        SeriesStyle::line(0),
    ));
    let no_series = Panel::new("", "x", "y").with_scales(Scale::Log, Scale::Linear);
    let fig = Figure {
        title: "empties".into(),
        panels: vec![empty, no_series, moduli_panel("no curves", &[])],
        columns: 2,
    };
    let paths = write_figure_sized(&fig, &dir.join("empty"), (400, 300)).unwrap();
    let texts = svg_texts(&paths[0]);
    assert_eq!(texts.iter().filter(|t| *t == "no data").count(), 3);
    assert!(
        texts.iter().any(|t| t == "nothing"),
        "legend still lists the series"
    );
    let (w, h, _) = decode_png(&paths[1]);
    assert_eq!(w, 800);
    assert!(h > 600, "two rows plus title");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_figures_are_errors() {
    let dir = scratch("errors");
    let bad = Panel::new("p", "x", "y").with_series(Series::new(
        "short",
        vec![1.0, 2.0],
        vec![1.0],
        SeriesStyle::line(0),
    ));
    let err = write_figure(&Figure::single(bad), &dir.join("a")).unwrap_err();
    assert!(matches!(err, PlotError::LengthMismatch { .. }), "{err}");
    assert!(err.to_string().contains("short"));

    let bad_err = Panel::new("p", "x", "y").with_series(
        Series::new("e", vec![1.0, 2.0], vec![1.0, 2.0], SeriesStyle::line(0)).with_err(vec![0.1]),
    );
    let err = write_figure(&Figure::single(bad_err), &dir.join("b")).unwrap_err();
    assert!(matches!(err, PlotError::LengthMismatch { .. }), "{err}");

    let none = Figure {
        title: String::new(),
        panels: vec![],
        columns: 1,
    };
    assert!(matches!(
        write_figure(&none, &dir.join("c")),
        Err(PlotError::NoPanels)
    ));
    let mut zero = two_panel_figure("");
    zero.columns = 0;
    assert!(matches!(
        write_figure(&zero, &dir.join("d")),
        Err(PlotError::ZeroColumns)
    ));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bulk_moduli_panel_with_vanishing_loss() {
    // solid phase under bulk deformation: B'' = 0 everywhere (off the log axis)
    let omega = logspace(-3.0, 2.0, 6);
    let curve = ModuliCurve {
        label: "p0 = 3.60".into(),
        storage: vec![1.5; 6],
        loss: vec![0.0; 6],
        omega,
        ..ModuliCurve::default()
    };
    let panel = vertexrheo_study::plot::moduli_panel_for("bulk", &[curve], "B");
    assert_eq!(panel.y_label, "B′, B″ [K A0]");
    let labels: Vec<&str> = panel.series.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(
        labels,
        vec!["p0 = 3.60", "", "B′", "B″"],
        "no fit key without fits"
    );
    let dir = scratch("bulk");
    let paths = write_figure(&Figure::single(panel), &dir.join("bulk")).unwrap();
    let texts = svg_texts(&paths[0]);
    assert!(texts.iter().any(|t| t == "B″"));
    assert!(!texts.iter().any(|t| t == "no data"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn polygons_are_drawn_filled_in_svg_and_png() {
    let dir = scratch("polygons");
    let red = Colour::rgb(255, 0, 0);
    let blue = Colour::rgb(0, 0, 255);
    let square = |x0: f64| vec![(x0, 0.0), (x0 + 1.0, 0.0), (x0 + 1.0, 1.0), (x0, 1.0)];
    let panel = Panel::new("", "x", "y")
        .with_polygon(Polygon::filled(square(0.0), red))
        .with_polygon(Polygon::filled(square(1.0), blue))
        .with_equal_aspect();
    let stem = dir.join("cells");
    write_figure(&Figure::single(panel), &stem).unwrap();
    let src = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    let doc = roxmltree::Document::parse(&src).expect("SVG is XML");
    let fills: Vec<String> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polygon")
        .filter_map(|n| n.attribute("fill").map(|f| f.to_ascii_uppercase()))
        .collect();
    assert!(fills.iter().any(|f| f == "#FF0000"), "fills: {fills:?}");
    assert!(fills.iter().any(|f| f == "#0000FF"), "fills: {fills:?}");

    // one red square filling the data range: red at the centre of the panel's plot area
    let panel = Panel::new("", "x", "y").with_polygon(Polygon::filled(square(0.0), red));
    let stem = dir.join("red");
    write_figure(&Figure::single(panel), &stem).unwrap();
    let (w, h, px) = decode_png(&stem.with_extension("png"));
    // plot area: left label area ~104 px + margin, bottom ~72 px
    let (cx, cy) = (
        (12 + 104 + (w as usize - 12 - 34 - 104) / 2),
        (12 + (h as usize - 24 - 72) / 2),
    );
    let i = 3 * (cy * w as usize + cx);
    assert_eq!(&px[i..i + 3], &[255, 0, 0], "centre pixel of {w}x{h}");
}

#[test]
fn polygons_on_log_axes_are_skipped() {
    let dir = scratch("polygons-log");
    let panel = Panel::new("", "x", "y")
        .with_scales(Scale::Log, Scale::Log)
        .with_polygon(Polygon::filled(
            vec![(1.0, 1.0), (2.0, 1.0), (2.0, 2.0)],
            Colour::rgb(255, 0, 0),
        ));
    write_figure(&Figure::single(panel), &dir.join("log")).unwrap();
    let src = std::fs::read_to_string(dir.join("log.svg")).unwrap();
    assert!(!src.to_ascii_uppercase().contains("#FF0000"));
}

/// Issue 14, Fig. 6c/6e: the bulk loss modulus of an exactly elastic
/// response is `~1e-30` (round-off); drawn on the log axis it stretched the
/// ordinate over thirty decades and squashed `B'` into a line.
#[test]
fn moduli_zero_to_round_off_are_not_drawn_on_log_axes() {
    let omega = logspace(-2.0, 2.0, 9);
    let curve = ModuliCurve {
        label: String::new(),
        omega: omega.clone(),
        storage: vec![2.0; 9],
        loss: omega.iter().map(|w| 3e-30 * w).collect(),
        ..ModuliCurve::default()
    };
    let panel = moduli_panel("bulk", &[curve]);
    let drawn: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|&y| y > 0.0)
        .collect();
    assert_eq!(drawn, vec![2.0; 9], "only B' is drawn");
    // a small but real loss modulus (1e-6 of the storage) is drawn
    let curve = ModuliCurve {
        omega: omega.clone(),
        storage: vec![2.0; 9],
        loss: vec![2e-6; 9],
        ..ModuliCurve::default()
    };
    let panel = moduli_panel("bulk", &[curve]);
    let n = panel
        .series
        .iter()
        .flat_map(|s| s.y.iter())
        .filter(|&&y| y > 0.0)
        .count();
    assert_eq!(n, 18);
}

/// Insets (a zoom of the same data and a spring–dashpot schematic) and a
/// legend pushed out of a frame full of data render to SVG and PNG; the
/// schematic's labels are there with their subscripts.
#[test]
fn insets_schematics_and_outside_legends_render() {
    use vertexrheo_study::plot::{schematic_panel, Element, Inset};
    let dir = scratch("insets");
    let p0: Vec<f64> = (0..40).map(|i| 3.4 + 0.015 * i as f64).collect();
    let e: Vec<f64> = p0.iter().map(|p| (3.72 - p).abs()).collect();
    let main = Panel::new("constants", "p0", "E [K A0]")
        .with_series(Series::new(
            "E1",
            p0.clone(),
            e.clone(),
            SeriesStyle::line_markers(0, Marker::Square),
        ))
        .with_series(Series::new("reference", p0, e, SeriesStyle::reference(0)));
    let zoom = main.zoomed((3.65, 3.8));
    assert_eq!(zoom.x_range, Some((3.65, 3.8)));
    let (lo, hi) = zoom.y_range.unwrap();
    // drawn inside the window: 0.005 (p0 = 3.715) to 0.07 (p0 = 3.79), 5% margins
    assert!(
        lo < 0.005 && lo > 0.0 && hi > 0.07 && hi < 0.08,
        "{lo} {hi}"
    );
    let sls = Element::Parallel(vec![
        Element::Spring("E_2".into()),
        Element::Series(vec![
            Element::Spring("E_1".into()),
            Element::Dashpot("η_1".into()),
        ]),
    ]);
    let with_insets = main
        .clone()
        .with_inset(Inset::new(zoom, (0.4, 0.4)))
        .with_inset(Inset::new(schematic_panel(&sls), (0.35, 0.3)));
    // a grid of lines through every candidate place: the legend goes out
    let mut crowded = Panel::new("crowded", "x", "y");
    for i in 0..=10 {
        let v = i as f64 / 10.0;
        crowded = crowded
            .with_series(Series::new(
                "",
                vec![0.0, 1.0],
                vec![v, v],
                SeriesStyle::line(1),
            ))
            .with_series(Series::new(
                "",
                vec![v, v],
                vec![0.0, 1.0],
                SeriesStyle::line(2),
            ));
    }
    crowded = crowded.with_series(Series::new(
        "a legend entry",
        vec![0.5],
        vec![0.5],
        SeriesStyle::markers(0, Marker::Circle),
    ));
    let fig = Figure {
        title: String::new(),
        panels: vec![with_insets, crowded],
        columns: 2,
    };
    let paths = write_figure(&fig, &dir.join("insets")).unwrap();
    // the subscripts are texts of their own
    let expected = ["E", "1", "2", "η", "E1", "reference", "a legend entry"];
    assert_texts(&paths[0], &expected);
    let (w, h, _) = decode_png(&paths[1]);
    assert_eq!((w, h), (2 * PANEL_SIZE.0, PANEL_SIZE.1));
    let _ = std::fs::remove_dir_all(&dir);
}
