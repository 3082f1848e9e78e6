//! Issue 14: the settings that decide the disordered transition (RSA
//! exclusion distance, T1 threshold and new-junction length) are settable in
//! study files and recorded in every tissue's provenance.

use vertexrheo::solvers::TilingClass;
use vertexrheo_study::compute::{build_tissue, relax_params};
use vertexrheo_study::definition::tissue_definition;
use vertexrheo_study::{Study, TissueKey};

fn study(extra: &str) -> Study {
    let text = format!(
        r#"
name = "t1"
[frequencies]
min = 0.1
max = 1.0
points = 2

[[tissues]]
name = "d"
kind = "disordered"
cells = 40
box = 8.0
p0 = [3.7]
{extra}
"#
    );
    Study::from_toml(&text, "t1.toml").unwrap()
}

fn key() -> TissueKey {
    TissueKey {
        family: "d".into(),
        p0: 3.7,
        seed: 1,
        predeform: None,
    }
}

#[test]
fn t1_settings_of_a_family_reach_the_relaxation_and_the_provenance() {
    let s = study("t1_threshold = 0.02\nt1_new_length_factor = 1.5\nexclusion = 0.4");
    let (_, prov) = build_tissue(&key(), &s.tissues[0]).unwrap();
    let relax = &prov.options["relax"];
    assert_eq!(relax["t1_threshold"], 0.02);
    assert!((relax["new_junction_length"].as_f64().unwrap() - 0.03).abs() < 1e-15);
    assert_eq!(prov.options["tiling"]["exclusion_distance"], 0.4);
}

#[test]
fn default_settings_are_recorded_as_numbers() {
    let s = study("");
    let (_, prov) = build_tissue(&key(), &s.tissues[0]).unwrap();
    // the default exclusion 0.5 L/sqrt(N), not `null`
    let d = prov.options["tiling"]["exclusion_distance"]
        .as_f64()
        .unwrap();
    assert!((d - 0.5 * 8.0 / 40f64.sqrt()).abs() < 1e-15, "{d}");
    assert_eq!(prov.options["relax"]["t1_threshold"], 0.01);
    // T1s can be turned off for a disordered family (its relaxation then
    // has no T1 sweeps; without them this tiling's FIRE run inverts a cell)
    let off = study("t1 = false");
    let p = relax_params(&off.tissues[0], TilingClass::Disordered);
    assert_eq!(p.fire.t1, None);
}

#[test]
fn unset_t1_keys_leave_result_definitions_unchanged() {
    // studies written before the keys existed keep their stored results
    let plain = tissue_definition(&key(), &study("").tissues[0]);
    let text = &plain.canonical;
    assert!(!text.contains("t1"), "{text}");
    let set = tissue_definition(&key(), &study("t1_threshold = 0.02").tissues[0]);
    assert!(set.canonical.contains(r#""t1_threshold":0.02"#));
    assert_ne!(plain.digest, set.digest);
}
