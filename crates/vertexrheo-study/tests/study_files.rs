//! Every study file shipped in `studies/` parses and validates, and
//! `paper.toml` includes one study per figure of the paper.

use std::path::Path;
use vertexrheo_study::{collection, Study};

fn studies_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies")
}

#[test]
fn every_shipped_study_file_is_valid() {
    let dir = studies_dir();
    let mut files = Vec::new();
    for sub in [dir.clone(), dir.join("paper")] {
        for e in std::fs::read_dir(&sub).unwrap().flatten() {
            if e.path().extension().is_some_and(|x| x == "toml") {
                files.push(e.path());
            }
        }
    }
    assert!(files.len() >= 25, "{files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        if let Err(e) = Study::from_toml(&text, &f.display().to_string()) {
            panic!("{e}");
        }
    }
}

#[test]
fn paper_collection_has_one_study_per_figure() {
    let dir = studies_dir();
    let text = std::fs::read_to_string(dir.join("paper.toml")).unwrap();
    let paper = Study::from_toml(&text, "paper.toml").unwrap();
    let members = collection::members(&paper, &dir).unwrap();
    let mut figures: Vec<String> = members
        .iter()
        .map(|m| m.study.name.split('_').next().unwrap().to_string())
        .collect();
    figures.sort();
    let mut expected: Vec<String> = (1..=10)
        .map(|i| format!("fig{i:02}"))
        .chain((1..=12).map(|i| format!("figS{i:02}")))
        .collect();
    expected.sort();
    assert_eq!(figures, expected);
    // every member draws at least one figure
    assert!(members.iter().all(|m| !m.study.plots.is_empty()));
}

/// The error of a study made of `body` under a valid name and one family.
fn study_error(family_extra: &str, rest: &str) -> String {
    let text = format!(
        "name = \"s\"\n{rest}\n[[tissues]]\nname = \"f\"\nkind = \"hex\"\np0 = [3.6]\n{family_extra}\n"
    );
    vertexrheo_study::Study::from_toml(&text, "s.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn misspelt_fit_model_is_a_parse_error_with_line_and_column() {
    // regression: `burger` ran with the fits silently skipped (`model none`)
    let e = study_error(
        "",
        "[analysis]\nfit_solid = { shear = \"burger\", bulk = \"spring\" }",
    );
    assert!(e.contains("unknown model `burger`"), "{e}");
    assert!(e.contains("line 3"), "{e}");
}

#[test]
fn zero_and_negative_sizes_are_parse_errors_with_line_and_column() {
    // regression: nx = 0 and cells = 0 failed only at run time, as failed points
    for (extra, phrase) in [
        ("nx = 0", "nx must be >= 2"),
        ("nx = 1", "nx must be >= 2"),
        ("perturb = -1.0", "must be finite and >= 0"),
    ] {
        let e = study_error(extra, "");
        assert!(e.contains(phrase) && e.contains("line 7"), "{extra}: {e}");
    }
    let text =
        "name = \"s\"\n[[tissues]]\nname = \"f\"\nkind = \"disordered\"\np0 = [3.6]\ncells = 0\n";
    let e = vertexrheo_study::Study::from_toml(text, "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cells must be >= 3") && e.contains("line 6"),
        "{e}"
    );
    let e = study_error("", "[frequencies]\npoints = 0");
    assert!(e.contains("must be >= 1") && e.contains("line 3"), "{e}");
}

/// The time method's sampling order is a study option (issue 14):
/// `sample = "before"` parses, defaults to `after`, and a misspelling is a
/// parse error.
#[test]
fn time_method_sampling_order_is_a_study_option() {
    use vertexrheo::rheology::SampleOrder;
    let text = |analysis: &str| {
        format!("name = \"s\"\n[analysis]\n{analysis}\n[[tissues]]\nname = \"f\"\nkind = \"hex\"\np0 = [3.6]\n")
    };
    let s = Study::from_toml(&text("method = \"time\"\nsample = \"before\""), "s.toml").unwrap();
    assert_eq!(s.analysis.sample, SampleOrder::Before);
    let s = Study::from_toml(&text("method = \"time\""), "s.toml").unwrap();
    assert_eq!(s.analysis.sample, SampleOrder::After);
    assert!(Study::from_toml(&text("sample = \"during\""), "s.toml").is_err());
}

/// A constants figure's zoomed inset (`inset = [from, to]`, paper Fig. 3a)
/// parses; an empty or reversed interval is refused with the key named.
#[test]
fn constants_figure_inset_is_an_interval() {
    let text = |inset: &str| {
        format!("name = \"s\"\n[[tissues]]\nname = \"f\"\nkind = \"hex\"\np0 = [3.6]\n[[plots]]\nkind = \"springs\"\n{inset}\n")
    };
    let s = Study::from_toml(&text("inset = [3.66, 3.82]"), "s.toml").unwrap();
    assert_eq!(s.plots[0].inset, Some([3.66, 3.82]));
    assert_eq!(
        Study::from_toml(&text(""), "s.toml").unwrap().plots[0].inset,
        None
    );
    for bad in ["inset = [3.8, 3.7]", "inset = [3.7, 3.7]", "inset = [3.7]"] {
        let e = Study::from_toml(&text(bad), "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("inset"), "{bad}: {e}");
    }
}
