//! Every study file shipped in `studies/` parses and validates, and
//! `paper.toml` includes one study per figure of the paper.

use std::path::Path;
use vertexrheo::study::{collection, Study};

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
