//! Mutation fuzzing of the two parsers that read user files: the tissue
//! file (`tissue_from_json`) and the study file (`Study::from_toml`); here,
//! in the study crate, which depends on both.
//!
//! Valid inputs (a hexagonal tissue with nx = 3, the quick-start study) are
//! mutated at random: bytes deleted, inserted or replaced, numbers replaced
//! by extremes (`1e308`, `-0`, `NaN`, huge integers, ...), the text
//! truncated, a line duplicated. The parsers must never panic: they accept
//! the text or return an error. An accepted tissue must have a finite
//! energy, finite forces and stress, and finite measurements.

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::Config;
use std::panic::{catch_unwind, AssertUnwindSafe};
use vertexrheo::io::{tissue_from_json, tissue_to_json, Provenance};
use vertexrheo::measure::Measurements;
use vertexrheo::model::{
    energy, energy_and_forces, evaluate, CellMeasures, ModelParams, Workspace,
};
use vertexrheo::tiling::{hexagonal, HexOptions};
use vertexrheo::tissue::Tissue;
use vertexrheo_study::{Study, QUICKSTART};

/// Replacements for a number of the input.
const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-308",
    "5e-324",
    "-0",
    "-0.0",
    "0",
    "1",
    "-1",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "2147483647",
    "-2147483648",
    "2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999999",
    "1e20",
    "0.5",
    "3",
    "24",
];

/// Bytes worth inserting: structure of JSON and TOML, digits, signs.
const INSERTS: &[u8] = b"{}[]\",:=.-+0123456789eE \n#'\\nNaiIf";

/// One edit of the text.
#[derive(Debug, Clone)]
enum Mutation {
    Delete(Index, usize),
    Insert(Index, Vec<u8>),
    Replace(Index, u8),
    Number(Index, usize),
    /// Like `Number`, but only a number written with a `.` or an exponent
    /// (coordinates, box, parameters), so the topology stays intact.
    Float(Index, usize),
    Truncate(Index),
    DuplicateLine(Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let insert = prop::collection::vec(prop::sample::select(INSERTS.to_vec()), 1..4);
    prop_oneof![
        1 => (any::<Index>(), 1usize..8).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => (any::<Index>(), insert).prop_map(|(i, b)| Mutation::Insert(i, b)),
        1 => (any::<Index>(), prop::sample::select(INSERTS.to_vec()))
            .prop_map(|(i, b)| Mutation::Replace(i, b)),
        // most edits replace a number, so that many mutants still parse and
        // reach the validation and the model
        6 => (any::<Index>(), 0..EXTREMES.len()).prop_map(|(i, k)| Mutation::Number(i, k)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
    ]
}

/// Edits of the values only: most mutants stay valid tissue files, so the
/// validation and the model see extreme numbers.
fn value_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<Index>(), 0..EXTREMES.len()).prop_map(|(i, k)| Mutation::Float(i, k)),
        1 => mutation(),
    ]
}

/// Byte ranges of the numbers (maximal runs of `0-9 + - . e E` holding a digit).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |b: u8| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E');
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if is_num(text[i]) && (i == 0 || !text[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < text.len() && is_num(text[i]) {
                i += 1;
            }
            let run = &text[start..i];
            if run.iter().any(u8::is_ascii_digit)
                && (i == text.len() || !text[i].is_ascii_alphanumeric())
            {
                out.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let at = |i: &Index, len: usize| if len == 0 { 0 } else { i.index(len) };
    match m {
        Mutation::Delete(i, n) => {
            let s = at(i, text.len());
            let e = (s + n).min(text.len());
            text.drain(s..e);
        }
        Mutation::Insert(i, b) => {
            let s = at(i, text.len() + 1);
            text.splice(s..s, b.iter().copied());
        }
        Mutation::Replace(i, b) => {
            if !text.is_empty() {
                let s = at(i, text.len());
                text[s] = *b;
            }
        }
        Mutation::Number(i, k) => {
            let nums = numbers(text);
            if !nums.is_empty() {
                let (s, e) = nums[at(i, nums.len())];
                text.splice(s..e, EXTREMES[*k].bytes());
            }
        }
        Mutation::Float(i, k) => {
            let floats: Vec<(usize, usize)> = numbers(text)
                .into_iter()
                .filter(|&(s, e)| text[s..e].iter().any(|b| matches!(b, b'.' | b'e' | b'E')))
                .collect();
            if !floats.is_empty() {
                let (s, e) = floats[at(i, floats.len())];
                text.splice(s..e, EXTREMES[*k].bytes());
            }
        }
        Mutation::Truncate(i) => {
            let s = at(i, text.len() + 1);
            text.truncate(s);
        }
        Mutation::DuplicateLine(i) => {
            let starts: Vec<usize> = std::iter::once(0)
                .chain(
                    text.iter()
                        .enumerate()
                        .filter(|(_, b)| **b == b'\n')
                        .map(|(k, _)| k + 1),
                )
                .filter(|&k| k < text.len())
                .collect();
            if !starts.is_empty() {
                let s = starts[at(i, starts.len())];
                let e = text[s..]
                    .iter()
                    .position(|b| *b == b'\n')
                    .map_or(text.len(), |p| s + p + 1);
                let line = text[s..e].to_vec();
                text.splice(e..e, line);
            }
        }
    }
}

fn mutated(base: &str, edits: &[Mutation]) -> String {
    let mut bytes = base.as_bytes().to_vec();
    for m in edits {
        apply(&mut bytes, m);
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn base_tissue() -> String {
    let t = hexagonal(&HexOptions {
        nx: 3,
        model: ModelParams::default(),
        ..HexOptions::default()
    })
    .expect("valid tiling");
    tissue_to_json(&t, &Provenance::default())
}

fn config() -> Config {
    Config {
        cases: 4096,
        // the failing input is reported by the test output; no file is
        // written next to the sources
        failure_persistence: None,
        ..Config::default()
    }
}

/// What is not finite in an accepted tissue (empty if all is).
fn non_finite(t: &Tissue) -> Vec<String> {
    let mut bad = Vec::new();
    let mut check = |what: &str, x: f64| {
        if !x.is_finite() {
            bad.push(format!("{what} = {x}"));
        }
    };
    check("energy", energy(t));
    let mut ws = Workspace::new();
    let mut forces = vec![[0.0; 2]; t.n_vertices()];
    check(
        "energy (with forces)",
        energy_and_forces(t, &mut ws, &mut forces),
    );
    if let Some(f) = forces.iter().flatten().find(|f| !f.is_finite()) {
        check("a force component", *f);
    }
    let (_, _, s) = evaluate(t);
    for (k, x) in s.iter().flatten().enumerate() {
        check(&format!("stress[{k}]"), *x);
    }
    let cm = CellMeasures::of(t);
    if let Some(a) = cm.area.iter().find(|a| !a.is_finite()) {
        check("a cell area", *a);
    }
    if let Some(p) = cm.perimeter.iter().find(|p| !p.is_finite()) {
        check("a cell perimeter", *p);
    }
    let m = Measurements::of(t);
    for (what, x) in [
        ("box_area", m.box_area),
        ("measured energy", m.energy),
        ("area_mean", m.area_mean),
        ("perimeter_mean", m.perimeter_mean),
        ("shape_index_mean", m.shape_index_mean),
        ("stress.xx", m.stress.xx),
        ("stress.xy", m.stress.xy),
        ("stress.yy", m.stress.yy),
        ("pressure", m.pressure),
        ("max_force", m.max_force),
        ("shear_modulus_affine", m.shear_modulus_affine),
        ("bulk_modulus_affine", m.bulk_modulus_affine),
    ] {
        check(what, x);
    }
    bad
}

/// The part of the mutant that differs from the base (common prefix and
/// suffix cut, with a little context).
fn excerpt(base: &str, text: &str) -> String {
    let (b, t) = (base.as_bytes(), text.as_bytes());
    let prefix = b.iter().zip(t).take_while(|(x, y)| x == y).count();
    let room = b.len().min(t.len()) - prefix;
    let suffix = b
        .iter()
        .rev()
        .zip(t.iter().rev())
        .take(room)
        .take_while(|(x, y)| x == y)
        .count();
    let mut lo = prefix.saturating_sub(60);
    while !text.is_char_boundary(lo) {
        lo -= 1;
    }
    let mut hi = (t.len() - suffix + 60).min(t.len());
    while !text.is_char_boundary(hi) {
        hi += 1;
    }
    format!(
        "bytes {lo}..{hi} of the mutant ({} bytes, base {}): <<<{}>>>",
        t.len(),
        b.len(),
        &text[lo..hi]
    )
}

/// A panic's message.
fn message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

#[test]
fn the_bases_are_valid() {
    let text = base_tissue();
    let (t, _) = tissue_from_json(&text, "base").unwrap();
    assert!(non_finite(&t).is_empty());
    assert!(!numbers(text.as_bytes()).is_empty());
    Study::from_toml(QUICKSTART, "quickstart").unwrap();
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn tissue_parser_never_panics(edits in prop::collection::vec(mutation(), 1..5)) {
        let text = mutated(&base_tissue(), &edits);
        let r = catch_unwind(|| tissue_from_json(&text, "fuzz").map(|_| ()));
        prop_assert!(
            r.is_ok(),
            "tissue_from_json panicked ({}) on {}",
            message(&*r.unwrap_err()),
            excerpt(&base_tissue(), &text)
        );
    }

    #[test]
    fn accepted_tissues_have_finite_energy_forces_and_measures(
        edits in prop::collection::vec(value_mutation(), 1..4)
    ) {
        let text = mutated(&base_tissue(), &edits);
        if let Ok(Ok((t, _))) = catch_unwind(|| tissue_from_json(&text, "fuzz")) {
            let r = catch_unwind(AssertUnwindSafe(|| non_finite(&t)));
            match r {
                Ok(bad) => prop_assert!(
                    bad.is_empty(),
                    "accepted tissue has {} on {}",
                    bad.join(", "),
                    excerpt(&base_tissue(), &text)
                ),
                Err(p) => prop_assert!(
                    false,
                    "the model panicked ({}) on an accepted tissue {}",
                    message(&*p),
                    excerpt(&base_tissue(), &text)
                ),
            }
        }
    }

    #[test]
    fn study_parser_never_panics(edits in prop::collection::vec(mutation(), 1..5)) {
        let text = mutated(QUICKSTART, &edits);
        let r = catch_unwind(|| Study::from_toml(&text, "fuzz").map(|_| ()));
        prop_assert!(
            r.is_ok(),
            "Study::from_toml panicked ({}) on {}",
            message(&*r.unwrap_err()),
            excerpt(QUICKSTART, &text)
        );
    }
}
