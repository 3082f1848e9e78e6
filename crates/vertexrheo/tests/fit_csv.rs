//! Moduli CSV fixtures: good and malformed files.

use std::path::PathBuf;
use vertexrheo::fit::{fit, read_moduli_csv, ModelSpec};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/moduli")
        .join(name)
}

/// The error message, with the fixture's full path replaced by its name.
fn error_of(name: &str) -> String {
    let path = fixture(name);
    let e = read_moduli_csv(&path).unwrap_err().to_string();
    e.replace(&path.display().to_string(), name)
}

#[test]
fn missing_column_names_header_line() {
    assert_eq!(
        error_of("missing_column.csv"),
        "missing_column.csv: line 2: header has no column `loss` (expected a header starting `omega,storage,loss`)"
    );
}

#[test]
fn non_positive_frequency_names_line() {
    assert_eq!(
        error_of("nonpositive_frequency.csv"),
        "nonpositive_frequency.csv: line 3: non-positive frequency omega = 0"
    );
}

#[test]
fn nan_names_line_and_column() {
    assert_eq!(
        error_of("nan.csv"),
        "nan.csv: line 3: column `loss`: value `NaN` is not finite"
    );
}

#[test]
fn non_numeric_names_line_and_column() {
    assert_eq!(
        error_of("non_numeric.csv"),
        "non_numeric.csv: line 4: column `storage`: `abc` is not a number"
    );
}

#[test]
fn empty_file_names_line_one() {
    assert_eq!(
        error_of("empty.csv"),
        "empty.csv: line 1: empty file: expected a header starting `omega,storage,loss`"
    );
}

#[test]
fn missing_file_names_file() {
    let e = read_moduli_csv(fixture("does_not_exist.csv"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("does_not_exist.csv: cannot read"), "{e}");
}

#[test]
fn fewer_rows_than_parameters_is_an_error() {
    let d = read_moduli_csv(fixture("two_rows.csv")).unwrap();
    let e = fit(&d, "burgers".parse::<ModelSpec>().unwrap())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "2 data rows give 4 usable residuals, fewer than needed (more than 4) for the 4 parameters of model burgers"
    );
}

#[test]
fn good_file_with_extra_column_fits() {
    let d = read_moduli_csv(fixture("sls_good.csv")).unwrap();
    assert_eq!(d.len(), 40);
    let r = fit(&d, "sls".parse::<ModelSpec>().unwrap()).unwrap();
    for (name, t) in [("E1", 0.8), ("E2", 0.3), ("eta1", 2.0)] {
        let v = r.parameters.get(name).unwrap();
        assert!(((v - t) / t).abs() < 1e-6, "{name}: {v}");
    }
}
