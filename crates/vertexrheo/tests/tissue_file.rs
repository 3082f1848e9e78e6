//! The tissue file round-trips exactly and rejects bad input.

mod common;
use common::*;
use vertexrheo::io::{tissue_from_json, tissue_to_json, Provenance};

#[test]
fn tissue_file_round_trips_exactly() {
    let t = hex(5, 3.8, 1e-3, 3);
    let prov = Provenance {
        generator: "hex".into(),
        seed: Some(3),
        ..Provenance::default()
    };
    let text = tissue_to_json(&t, &prov);
    let (back, prov2) = tissue_from_json(&text, "memory").unwrap();
    assert_eq!(back, t);
    assert_eq!(prov2, prov);
    assert_eq!(tissue_to_json(&back, &prov2), text);
}

#[test]
fn per_cell_parameters_round_trip() {
    let mut t = hex(3, 3.8, 1e-3, 3);
    t.params.k[2] = 2.5;
    t.params.p0[1] = 3.1;
    let text = tissue_to_json(&t, &Provenance::default());
    assert!(text.contains("per_cell"));
    let (back, _) = tissue_from_json(&text, "memory").unwrap();
    assert_eq!(back, t);
}

#[test]
fn bad_tissue_files_name_the_problem() {
    let good = tissue_to_json(&hex(3, 3.6, 0.0, 0), &Provenance::default());
    let cases = [
        (
            good.replace("\"version\": 3", "\"version\": 7"),
            "unsupported version 7",
        ),
        (
            good.replacen("\"format\"", "\"colour\": 1, \"format\"", 1),
            "unknown field `colour`",
        ),
        (good.replace("\"p0\": 3.6", "\"p0\": -1.0"), "p0 = -1"),
        (
            good.replace("\"box\": [", "\"box\": [[0.0, 0.0], [0.0, 0.0]], \"x\": ["),
            "unknown field",
        ),
        ("{\"format\": ".to_string(), "EOF"),
    ];
    for (text, expected) in cases {
        let err = tissue_from_json(&text, "case.json")
            .unwrap_err()
            .to_string();
        assert!(err.contains(expected), "{err}");
        assert!(err.starts_with("case.json"), "{err}");
        assert!(!err.contains('\n'), "{err}");
    }
}

/// The JSON of a 12-cell honeycomb, as a `serde_json::Value` to edit.
fn good_value() -> serde_json::Value {
    serde_json::from_str(&tissue_to_json(
        &hex(3, 3.6, 0.0, 0),
        &Provenance::default(),
    ))
    .unwrap()
}

fn load_err(v: &serde_json::Value) -> String {
    let err = tissue_from_json(&v.to_string(), "case.json")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("case.json: "), "{err}");
    assert!(!err.contains('\n'), "{err}");
    err
}

#[test]
fn cell_listing_a_vertex_twice_is_rejected_at_load() {
    // consecutively (a zero-length self-junction, which used to pass the
    // junction check because it is its own reverse) and apart
    let mut v = good_value();
    let first = v["cells"][0][0].clone();
    v["cells"][0]
        .as_array_mut()
        .unwrap()
        .insert(1, first.clone());
    let err = load_err(&v);
    assert!(
        err.contains("cell 0 lists vertex 0 (image [0, 0]) twice"),
        "{err}"
    );
    let mut v = good_value();
    v["cells"][3].as_array_mut().unwrap()[2] = v["cells"][3][0].clone();
    let err = load_err(&v);
    assert!(err.contains("cell 3 lists vertex"), "{err}");
}

#[test]
fn zero_length_junction_is_rejected_at_load() {
    let mut v = good_value();
    // move the second corner of cell 0 onto the first (same unwrapped point)
    let c = v["cells"][0].clone();
    let (a, b) = (&c[0], &c[1]);
    let idx = |x: &serde_json::Value| x[0].as_u64().unwrap() as usize;
    let s = |x: &serde_json::Value, k| x[k].as_i64().unwrap() as f64;
    let bx = v["box"].clone();
    let bm = |i: usize, j: usize| bx[i][j].as_f64().unwrap();
    let (dx, dy) = (s(a, 1) - s(b, 1), s(a, 2) - s(b, 2));
    let ra = v["vertices"][idx(a)].clone();
    let (x, y) = (ra[0].as_f64().unwrap(), ra[1].as_f64().unwrap());
    v["vertices"][idx(b)] = serde_json::json!([
        x + bm(0, 0) * dx + bm(0, 1) * dy,
        y + bm(1, 0) * dx + bm(1, 1) * dy
    ]);
    let err = load_err(&v);
    assert!(err.contains("cell 0: junction"), "{err}");
    assert!(err.contains("(zero-length junction)"), "{err}");
}

#[test]
fn huge_p0_is_rejected() {
    for (p0, shown, ok) in [
        (1e300, "1e300", false),
        (100.5, "100.5", false),
        (0.0, "0", false),
        (100.0, "", true),
        (3.6, "", true),
    ] {
        let mut v = good_value();
        v["parameters"]["uniform"]["p0"] = serde_json::json!(p0);
        let r = tissue_from_json(&v.to_string(), "case.json");
        assert_eq!(r.is_ok(), ok, "p0 = {p0}");
        if !ok {
            let err = r.unwrap_err().to_string();
            assert!(
                err.contains(&format!(
                    "p0 = {shown} is not physical: must be finite and in (0, 100]"
                )),
                "{err}"
            );
        }
    }
    for (key, value, expected) in [
        ("k", 1e300, "K = 1e300 is not physical"),
        ("a0", 1e-9, "A0 = 1e-9 is not physical"),
        ("gamma", -0.1, "Gamma = -0.1 is not physical"),
    ] {
        let mut v = good_value();
        v["parameters"]["uniform"][key] = serde_json::json!(value);
        let err = load_err(&v);
        assert!(err.contains(expected), "{err}");
    }
}

#[test]
fn per_cell_parameters_are_validated() {
    let mut t = hex(3, 3.6, 0.0, 0);
    t.params.k[1] = 2.0;
    let good: serde_json::Value =
        serde_json::from_str(&tissue_to_json(&t, &Provenance::default())).unwrap();
    assert!(good["parameters"]["per_cell"].is_object());
    for (key, cell, value, expected) in [
        ("k", 5, -1.0, "K = -1 (cell 5) is not physical"),
        ("a0", 2, 0.0, "A0 = 0 (cell 2) is not physical"),
        ("gamma", 4, 1e300, "Gamma = 1e300 (cell 4) is not physical"),
        (
            "p0",
            7,
            1e300,
            "P0 = 1e300 (cell 7) is not physical: must be finite and in (0, 100 sqrt(A0)]",
        ),
    ] {
        let mut v = good.clone();
        v["parameters"]["per_cell"][key][cell] = serde_json::json!(value);
        let err = load_err(&v);
        assert!(err.contains(expected), "{err}");
    }
    let mut v = good.clone();
    v["parameters"]["per_cell"]["k"]
        .as_array_mut()
        .unwrap()
        .pop();
    assert!(load_err(&v).contains("per-cell K has 11 values for 12 cells"));
}

#[test]
fn non_finite_geometry_is_rejected_at_load() {
    let mut v = good_value();
    v["vertices"][5] = serde_json::json!([1e300, 0.5]);
    let err = load_err(&v);
    assert!(
        err.contains("not finite") || err.contains("non-positive area"),
        "{err}"
    );
}

#[test]
fn unknown_provenance_entries_round_trip() {
    let t = hex(3, 3.6, 0.0, 0);
    let mut v: serde_json::Value = serde_json::from_str(&tissue_to_json(
        &t,
        &Provenance {
            generator: "hex".into(),
            ..Provenance::default()
        },
    ))
    .unwrap();
    v["provenance"]["build"] = serde_json::json!({"commit": "0123abc", "features": ["simd"]});
    v["provenance"]["zz_note"] = serde_json::json!("from a newer version");
    let text = serde_json::to_string_pretty(&v).unwrap();
    let (back, prov) = tissue_from_json(&text, "newer.json").unwrap();
    assert_eq!(back, t);
    assert_eq!(prov.other["build"]["commit"], "0123abc");
    // written back with the entries preserved (known entries first, unknown
    // ones after them in sorted order), and from then on byte for byte
    let written = tissue_to_json(&back, &prov);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&written).unwrap(),
        v
    );
    let (again, prov2) = tissue_from_json(&written, "written.json").unwrap();
    assert_eq!(tissue_to_json(&again, &prov2), written);
    // geometry and parameters stay strict
    let mut w = v.clone();
    w["parameters"]["uniform"]["colour"] = serde_json::json!(1);
    assert!(load_err(&w).contains("unknown field `colour`"));
}

/// Version-1 files (before the line tension) are read with `Lambda = 0`,
/// in both parameter forms, and written back as version 3.
#[test]
fn version_1_files_read_with_zero_line_tension() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/tissue_v1");
    for name in ["hex_nx3_uniform.json", "hex_nx3_per_cell.json"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(text.contains("\"version\": 1") && !text.contains("line_tension"));
        let (t, prov) = vertexrheo::io::read_tissue(&dir.join(name)).unwrap();
        assert_eq!(t.n_cells(), 12, "{name}");
        assert!(t.params.line_tension.iter().all(|&l| l == 0.0), "{name}");
        let out = tissue_to_json(&t, &prov);
        assert!(out.contains("\"version\": 3") && out.contains("line_tension"));
        let (back, _) = tissue_from_json(&out, "memory").unwrap();
        assert_eq!(back, t, "{name}");
    }
    let (t, _) = vertexrheo::io::read_tissue(&dir.join("hex_nx3_per_cell.json")).unwrap();
    assert_eq!(t.params.k[2], 1.5);
    assert_eq!(t.params.p0[4], 3.75);
    // the energy of a version-1 file is that of the two elastic terms
    let (u, _) = vertexrheo::io::read_tissue(&dir.join("hex_nx3_uniform.json")).unwrap();
    let e = vertexrheo::model::energy(&u);
    let expected = 12.0 * 0.5 * u.params.gamma[0] * (vertexrheo::theory::p_c() - 3.6).powi(2);
    assert!((e - expected).abs() < 1e-12, "{e} vs {expected}");
}

/// A version-1 file cannot carry a line tension; version 2 round-trips it.
#[test]
fn line_tension_needs_version_2_and_round_trips() {
    let mut t = hex(3, 3.6, 1e-3, 3);
    t.params.line_tension.iter_mut().for_each(|l| *l = -0.25);
    let text = tissue_to_json(&t, &Provenance::default());
    assert!(text.contains("\"line_tension\": -0.25"));
    let (back, _) = tissue_from_json(&text, "memory").unwrap();
    assert_eq!(back, t);
    let v1 = text.replace("\"version\": 3", "\"version\": 1");
    let err = tissue_from_json(&v1, "case.json").unwrap_err().to_string();
    assert!(
        err.contains("line_tension is not part of version 1"),
        "{err}"
    );
    t.params.line_tension[5] = 0.5;
    let text = tissue_to_json(&t, &Provenance::default());
    assert!(text.contains("per_cell"));
    let (back, _) = tissue_from_json(&text, "memory").unwrap();
    assert_eq!(back, t);
    let mut bad: serde_json::Value = serde_json::from_str(&text).unwrap();
    bad["parameters"]["per_cell"]["line_tension"][5] = serde_json::json!(1e300);
    let err = tissue_from_json(&bad.to_string(), "case.json")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("Lambda = 1e300 (cell 5) is not physical"),
        "{err}"
    );
}

/// Version 3 stores the dissipation (only when it is not substrate friction
/// 1 alone); versions 1 and 2 cannot carry it; a bad value is refused with
/// its reason.
#[test]
fn dissipation_needs_version_3_and_round_trips() {
    use vertexrheo::model::{Dissipation, RateReading};
    let t = hex(3, 3.6, 1e-3, 3);
    let plain = tissue_to_json(&t, &Provenance::default());
    assert!(plain.contains("\"version\": 3") && !plain.contains("dissipation"));
    let d = Dissipation {
        friction: 0.5,
        junction_viscosity: 0.25,
        cell_friction: 1.5,
        rates: RateReading::Nonaffine,
        ..Dissipation::default()
    };
    let t = t.with_dissipation(d).unwrap();
    let text = tissue_to_json(&t, &Provenance::default());
    assert!(text.contains("\"junction_viscosity\": 0.25") && text.contains("\"nonaffine\""));
    let (back, _) = tissue_from_json(&text, "memory").unwrap();
    assert_eq!(back, t);
    assert_eq!(tissue_to_json(&back, &Provenance::default()), text);
    for v in [1, 2] {
        let old = text.replace("\"version\": 3", &format!("\"version\": {v}"));
        let old = if v == 1 {
            // a version-1 file has no line tension either
            old.replace(",\n      \"line_tension\": 0.0", "")
        } else {
            old
        };
        let err = tissue_from_json(&old, "case.json").unwrap_err().to_string();
        assert!(err.contains("dissipation is not part of version"), "{err}");
    }
    for (from, to, expected) in [
        (
            "\"friction\": 0.5",
            "\"friction\": 0.0",
            "friction 0 is not supported",
        ),
        (
            "\"junction_viscosity\": 0.25",
            "\"junction_viscosity\": -1.0",
            "junction viscosity -1",
        ),
        (
            "\"nonaffine\"",
            "\"sideways\"",
            "unknown variant `sideways`",
        ),
    ] {
        let err = tissue_from_json(&text.replace(from, to), "case.json")
            .unwrap_err()
            .to_string();
        assert!(err.contains(expected), "{err}");
        assert!(!err.contains('\n'), "{err}");
    }
}
