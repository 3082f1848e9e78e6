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
            good.replace("\"version\": 1", "\"version\": 7"),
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
