//! Definitions of stored results: what a tissue or point was computed
//! from, so that a result is reused only for exactly the same question.
//!
//! A **definition** is a JSON object of everything a result depends on:
//! ```json
//! {"vertexrheo_version": "0.1.0", "numerics_version": 6,
//!  "tissues": {"kind": "hex", "nx": 15, "perturb": null, ..., "p0": 3.6, "seed": 0, "predeform": null},
//!  "mode": "shear",                                                      // points only
//!  "analysis": {"method": "linear", "fit_solid": {"shear": "sls"}, "fit_fluid": {"shear": "burgers"}},
//!  "frequencies": {"min": 0.00001, "max": 1000.0, "points": 36}}
//! ```
//! `tissues` is the family's definition without its name and member lists
//! (`name`, `p0`, `seeds`, `predeform`), with the member's own `p0`, `seed`
//! and `predeform`; `null` is a key left unset in the study file (its
//! default). Points add the strain mode, the method, the models fitted in
//! that mode and the frequency grid. Keys read like the study file's, so a
//! difference names the key to look at (`tissues.nx`, `frequencies.points`).
//!
//! The **canonical** text of a definition is its JSON without white space,
//! object keys sorted by their UTF-8 bytes, numbers in serde_json's
//! shortest round-trip form. The **digest** is `blake3:` and the hex
//! BLAKE3-256 hash of the canonical text. Every tissue and point file of a
//! study stores both (points as top-level `definition` and `digest`;
//! tissue files, whose top level is the tissue file format, in
//! `provenance.options`). A stored result is reused only if its digest
//! *and* its definition equal the ones asked for, so a hash collision can
//! never serve a wrong result.

use super::points::{PointKey, TissueKey};
use super::schema::{Study, TissueFamily};
use super::store::Store;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::fmt::Write;
use vertexrheo::io::IoError;

/// Version of the numerics behind stored and cached results: bump it
/// whenever a change of the code changes any tissue or point (history: 1 =
/// first cache; 2 = trust-region Newton polish in `solvers::relax`; 3 =
/// settling time in the steady-state test of the time-domain protocol,
/// which changes points of the time method; 4 = balanced fit objective
/// (relative error of `G*`), bounds and data-derived starts in `fit`, and
/// the fit quality stored with every point's fit; 5 = the Jeffreys models
/// `jeffreys` and `burgers-jeffreys` among the candidates of `auto`, which
/// changes the choice of a study fitting `auto` on some moduli even without
/// internal dissipation, e.g. a perturbed hexagonal fluid on a window that
/// ends below its fast relaxations, `tests/fit_linear_response.rs`; fits of
/// a fixed model are bitwise the same; 6 = the phase, zero modes and density
/// of states of systems between `DENSE_MAX_DOFS` and
/// `compute::PHASE_MAX_DOFS` degrees of freedom, which now have them, and
/// so are fitted with the fluid model when fluid; their moduli are
/// unchanged). The energy terms of
/// `model::terms` (with the line tension) did not bump it: without a line
/// tension every tissue and point is bitwise the same as before (the term
/// adds exact zeros; checked on relaxed hexagonal and disordered tissues,
/// linear and time-domain sweeps and spectra), and a line tension is part
/// of the tissue definition when set; 7 = the time-domain engine's
/// junction lengths computed once per step and its stress summed in a fixed
/// split (time-method and protocol points change at round-off), and the
/// `auto` linear back end by measured cost (the protocols' linear
/// references of small systems now from Krylov, within 2e-11); 8 = the
/// relaxation hands a slow FIRE run over to the Newton polish after 5000
/// iterations, and the polish is a sparse trust-region Newton method
/// (disordered tissues that FIRE relaxed in more than 5000 iterations reach
/// a minimum to the same tolerance by another path; a few reach another
/// minimum: `docs/performance.md`).
pub const NUMERICS_VERSION: u32 = 8;

/// A definition with its canonical text and digest.
#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    /// The definition.
    pub value: Value,
    /// Its canonical JSON text.
    pub canonical: String,
    /// `blake3:<64 hex digits>` of the canonical text.
    pub digest: String,
}

impl Definition {
    /// Wrap a definition value.
    pub fn new(value: Value) -> Self {
        let canonical = canonical_json(&value);
        let digest = digest(&canonical);
        Definition {
            value,
            canonical,
            digest,
        }
    }

    /// The hex digits of the digest (the cache's file names).
    pub fn hex(&self) -> &str {
        self.digest.trim_start_matches("blake3:")
    }

    /// Compare with what a file stores: equal digests and equal
    /// definitions, or the first difference.
    pub fn check(&self, stored: &Stamp) -> Result<(), Mismatch> {
        let (Some(def), Some(dig)) = (&stored.definition, &stored.digest) else {
            return Err(Mismatch::Missing);
        };
        if canonical_json(def) != self.canonical {
            return Err(match first_difference(def, &self.value) {
                Some(d) => Mismatch::Field(d),
                // equal values with unequal texts cannot happen (the text is
                // a function of the value); be safe anyway
                None => Mismatch::Digest,
            });
        }
        if *dig != self.digest {
            return Err(Mismatch::Digest);
        }
        Ok(())
    }

    /// The stamp to store with a result.
    pub fn stamp(&self) -> Stamp {
        Stamp {
            definition: Some(self.value.clone()),
            digest: Some(self.digest.clone()),
        }
    }
}

/// The definition and digest as stored with a result (either may be
/// missing in files written before definitions were stored).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Stamp {
    /// The stored definition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub definition: Option<Value>,
    /// The stored digest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

/// How a stored result differs from what is asked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mismatch {
    /// A field of the definition differs.
    Field(Difference),
    /// The file has no stored definition (written before definitions were
    /// stored).
    Missing,
    /// The stored digest does not belong to the stored definition.
    Digest,
}

/// The first differing field of two definitions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Difference {
    /// Key path, e.g. `tissues.nx` or `frequencies.points`.
    pub path: String,
    /// The stored value (canonical JSON; `(unset)` for `null`, `(absent)`
    /// for a missing key).
    pub stored: String,
    /// The asked value (same notation).
    pub asked: String,
}

/// BLAKE3-256 of `text` as `blake3:<hex>`.
pub fn digest(text: &str) -> String {
    format!("blake3:{}", blake3::hash(text.as_bytes()).to_hex())
}

/// Canonical JSON text of `v`: no white space, object keys sorted.
pub fn canonical_json(v: &Value) -> String {
    let mut s = String::new();
    write_canonical(v, &mut s);
    s
}

fn write_canonical(v: &Value, out: &mut String) {
    match v {
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                write_canonical(&m[k], out);
            }
            out.push('}');
        }
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(x, out);
            }
            out.push(']');
        }
        other => {
            let _ = write!(out, "{other}");
        }
    }
}

fn shown(v: Option<&Value>) -> String {
    match v {
        None => "(absent)".into(),
        Some(Value::Null) => "(unset)".into(),
        Some(v) => canonical_json(v),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// The first field in which `stored` and `asked` differ, or `None` if they
/// are equal. Fields are visited breadth-first (shallower keys first, keys
/// of one object in sorted order), so a changed version is named before
/// the fields it also changes; an array element is named `key[i]`.
pub fn first_difference(stored: &Value, asked: &Value) -> Option<Difference> {
    let mut queue: std::collections::VecDeque<(String, &Value, &Value)> =
        std::collections::VecDeque::from([(String::new(), stored, asked)]);
    while let Some((path, a, b)) = queue.pop_front() {
        if canonical_json(a) == canonical_json(b) {
            continue;
        }
        match (a, b) {
            (Value::Object(ma), Value::Object(mb)) => {
                let mut keys: Vec<&String> = ma.keys().chain(mb.keys()).collect();
                keys.sort();
                keys.dedup();
                // this level's own differences (scalars, missing keys) first
                let mut deeper = Vec::new();
                for k in keys {
                    let (x, y) = (ma.get(k), mb.get(k));
                    match (x, y) {
                        (Some(x @ Value::Object(_)), Some(y @ Value::Object(_)))
                        | (Some(x @ Value::Array(_)), Some(y @ Value::Array(_))) => {
                            deeper.push((join(&path, k), x, y))
                        }
                        _ if x != y => {
                            return Some(Difference {
                                path: join(&path, k),
                                stored: shown(x),
                                asked: shown(y),
                            })
                        }
                        _ => {}
                    }
                }
                queue.extend(deeper);
            }
            (Value::Array(xa), Value::Array(xb)) if xa.len() == xb.len() => {
                let mut deeper = Vec::new();
                for (i, (x, y)) in xa.iter().zip(xb).enumerate() {
                    let p = format!("{path}[{i}]");
                    match (x, y) {
                        (Value::Object(_), Value::Object(_))
                        | (Value::Array(_), Value::Array(_)) => deeper.push((p, x, y)),
                        _ if x != y => {
                            return Some(Difference {
                                path: p,
                                stored: shown(Some(x)),
                                asked: shown(Some(y)),
                            })
                        }
                        _ => {}
                    }
                }
                queue.extend(deeper);
            }
            _ => {
                return Some(Difference {
                    path: if path.is_empty() {
                        "(root)".into()
                    } else {
                        path
                    },
                    stored: shown(Some(a)),
                    asked: shown(Some(b)),
                })
            }
        }
    }
    None
}

pub(super) fn tissue_value(key: &TissueKey, fam: &TissueFamily) -> Map<String, Value> {
    let Value::Object(mut family) = serde_json::to_value(fam).expect("family serialises") else {
        unreachable!("a family serialises to an object")
    };
    // the family without what names or enumerates its members; the member
    // itself is given by its p0, seed and pre-deformation
    for k in ["name", "p0", "seeds", "predeform"] {
        family.remove(k);
    }
    family.insert("p0".into(), serde_json::json!(key.p0));
    family.insert("seed".into(), serde_json::json!(key.seed));
    family.insert("predeform".into(), serde_json::json!(key.predeform));
    let mut m = Map::new();
    m.insert(
        "vertexrheo_version".into(),
        Value::String(env!("CARGO_PKG_VERSION").into()),
    );
    m.insert(
        "numerics_version".into(),
        serde_json::json!(NUMERICS_VERSION),
    );
    m.insert("tissues".into(), Value::Object(family));
    m
}

/// The definition of a tissue of a study.
pub fn tissue_definition(key: &TissueKey, fam: &TissueFamily) -> Definition {
    let mut m = tissue_value(key, fam);
    // the dissipation does not change the minimum: it belongs to the points
    if let Some(Value::Object(f)) = m.get_mut("tissues") {
        for k in TissueFamily::DISSIPATION_FIELDS {
            f.remove(k);
        }
    }
    Definition::new(Value::Object(m))
}

/// The definition of a point of a study.
pub fn point_definition(study: &Study, key: &PointKey, fam: &TissueFamily) -> Definition {
    let a = &study.analysis;
    let mode = key.mode.name();
    let mut m = tissue_value(&key.tissue, fam);
    m.insert("mode".into(), serde_json::json!(key.mode));
    let mut analysis = serde_json::json!({
        "method": a.method,
        "fit_solid": { mode: a.fit_solid.get(key.mode) },
        "fit_fluid": { mode: a.fit_fluid.get(key.mode) },
    });
    // the sampling order decides the time method's numbers only
    if a.method == super::schema::Method::Time {
        analysis["sample"] = serde_json::json!(a.sample);
    }
    m.insert("analysis".into(), analysis);
    m.insert(
        "frequencies".into(),
        serde_json::to_value(study.frequencies).expect("grid serialises"),
    );
    Definition::new(Value::Object(m))
}

/// The stamp of a stored tissue record (in `provenance.options`).
pub fn tissue_stamp(record: &Value) -> Stamp {
    let opts = record.get("provenance").and_then(|p| p.get("options"));
    Stamp {
        definition: opts.and_then(|o| o.get("definition")).cloned(),
        digest: opts
            .and_then(|o| o.get("digest"))
            .and_then(Value::as_str)
            .map(String::from),
    }
}

#[derive(Deserialize)]
struct TissueStampFile {
    #[serde(default)]
    provenance: Option<ProvenanceStamp>,
}

#[derive(Deserialize)]
struct ProvenanceStamp {
    #[serde(default)]
    options: Option<Stamp>,
}

/// The stamp of the stored tissue `id` of `store` (`None` if there is no
/// such file), read without building the tissue's JSON tree.
pub fn read_tissue_stamp(store: &Store, id: &str) -> Result<Option<Stamp>, IoError> {
    Ok(store
        .load::<TissueStampFile>("tissues", id)?
        .map(|f| f.provenance.and_then(|p| p.options).unwrap_or_default()))
}

/// The stamp of the stored point `id` of `store` (`None` if there is no
/// such file).
pub fn read_point_stamp(store: &Store, id: &str) -> Result<Option<Stamp>, IoError> {
    store.load::<Stamp>("points", id)
}

/// Store `def` in a tissue record's `provenance.options`.
pub fn stamp_tissue(record: &mut Value, def: &Definition) {
    let Some(prov) = record.get_mut("provenance").and_then(Value::as_object_mut) else {
        return;
    };
    let opts = prov
        .entry("options")
        .or_insert_with(|| Value::Object(Map::new()));
    if !opts.is_object() {
        *opts = Value::Object(Map::new());
    }
    let o = opts.as_object_mut().expect("made an object");
    o.insert("definition".into(), def.value.clone());
    o.insert("digest".into(), Value::String(def.digest.clone()));
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn blake3_reference_values() {
        // published BLAKE3 test vectors
        assert_eq!(
            digest(""),
            "blake3:af1349b9f5f9a1a6a0404dea36dcc9499bcb25c9adc112b7cc9a93cae41f3262"
        );
        assert_eq!(
            digest("abc"),
            "blake3:6437b3ac38465133ffb63b75273a8db548c558465d79db03fd359c6cd5bd9d85"
        );
    }

    #[test]
    fn canonical_text_sorts_keys_and_has_no_white_space() {
        let v = json!({"b": [1, {"z": null, "a": "x y"}], "a": 1e-5, "c": 1000.0});
        assert_eq!(
            canonical_json(&v),
            r#"{"a":0.00001,"b":[1,{"a":"x y","z":null}],"c":1000.0}"#
        );
        let parsed: Value =
            serde_json::from_str(&serde_json::to_string_pretty(&v).unwrap()).unwrap();
        assert_eq!(canonical_json(&parsed), canonical_json(&v));
    }

    #[test]
    fn definition_diff_names_the_first_differing_field() {
        let old = json!({"vertexrheo_version": "0.1.0", "numerics_version": 2,
            "tissues": {"kind": "hex", "nx": 15, "perturb": null},
            "frequencies": {"min": 1e-5, "max": 1000.0, "points": 36}});
        let mut new = old.clone();
        new["tissues"]["nx"] = json!(16);
        new["frequencies"]["points"] = json!(40);
        // sorted keys of one level: frequencies before tissues
        let d = first_difference(&old, &new).unwrap();
        assert_eq!(
            d,
            Difference {
                path: "frequencies.points".into(),
                stored: "36".into(),
                asked: "40".into()
            }
        );
        new["frequencies"]["points"] = json!(36);
        let d = first_difference(&old, &new).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("tissues.nx", "15", "16")
        );
        // shallower keys first: a version change is named before nx
        new["vertexrheo_version"] = json!("0.2.0");
        let d = first_difference(&old, &new).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("vertexrheo_version", "\"0.1.0\"", "\"0.2.0\"")
        );
        // unset and absent keys
        let mut p = old.clone();
        p["tissues"]["perturb"] = json!(0.02);
        let d = first_difference(&old, &p).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("tissues.perturb", "(unset)", "0.02")
        );
        let mut q = old.clone();
        q["tissues"].as_object_mut().unwrap().remove("kind");
        let d = first_difference(&q, &old).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("tissues.kind", "(absent)", "\"hex\"")
        );
        // arrays by index
        let d = first_difference(&json!({"a": [1, [2, 3]]}), &json!({"a": [1, [2, 4]]})).unwrap();
        assert_eq!(d.path, "a[1][1]");
        assert_eq!(first_difference(&old, &old.clone()), None);
    }

    fn family(text: &str) -> TissueFamily {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn definitions_ignore_family_names_and_member_lists() {
        let key = TissueKey {
            family: "a".into(),
            p0: 3.6,
            seed: 0,
            predeform: None,
        };
        let a = tissue_definition(
            &key,
            &family("name = \"a\"\nkind = \"hex\"\np0 = [3.6]\nnx = 5\n"),
        );
        let b = tissue_definition(
            &key,
            &family("name = \"b\"\nkind = \"hex\"\np0 = [3.5, 3.6]\nseeds = [0, 1]\nnx = 5\n"),
        );
        assert_eq!(a, b);
        let seven = tissue_definition(
            &key,
            &family("name = \"a\"\nkind = \"hex\"\np0 = [3.6]\nnx = 7\n"),
        );
        assert_ne!(a.digest, seven.digest);
        let d = first_difference(&a.value, &seven.value).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("tissues.nx", "5", "7")
        );
        let other = TissueKey { p0: 3.60001, ..key };
        let d = first_difference(
            &a.value,
            &tissue_definition(
                &other,
                &family("name = \"a\"\nkind = \"hex\"\np0 = [3.6]\nnx = 5\n"),
            )
            .value,
        )
        .unwrap();
        assert_eq!(d.path, "tissues.p0");
    }

    /// A line tension enters the tissue definition (an edited study is
    /// detected); an unset one leaves the definition as it was before the
    /// key existed (stored studies keep their digests).
    #[test]
    fn line_tension_is_part_of_the_definition_only_when_set() {
        let key = TissueKey {
            family: "a".into(),
            p0: 3.6,
            seed: 0,
            predeform: None,
        };
        let base = "name = \"a\"\nkind = \"hex\"\np0 = [3.6]\nnx = 5\n";
        let a = tissue_definition(&key, &family(base));
        assert!(a.value["tissues"].get("line_tension").is_none());
        assert!(!a.canonical.contains("line_tension"));
        let b = tissue_definition(&key, &family(&format!("{base}line_tension = 0.1\n")));
        let d = first_difference(&a.value, &b.value).unwrap();
        assert_eq!(
            (d.path.as_str(), d.stored.as_str(), d.asked.as_str()),
            ("tissues.line_tension", "(absent)", "0.1")
        );
        let c = tissue_definition(&key, &family(&format!("{base}line_tension = -0.1\n")));
        assert_ne!(b.digest, c.digest);
    }

    #[test]
    fn a_stamp_is_accepted_only_with_equal_digest_and_definition() {
        let def = Definition::new(json!({"a": 1}));
        assert_eq!(def.check(&def.stamp()), Ok(()));
        assert_eq!(def.check(&Stamp::default()), Err(Mismatch::Missing));
        // same digest, other definition (a collision, or an edited file)
        let forged = Stamp {
            definition: Some(json!({"a": 2})),
            digest: Some(def.digest.clone()),
        };
        assert!(matches!(def.check(&forged), Err(Mismatch::Field(d)) if d.path == "a"));
        let bad_digest = Stamp {
            definition: Some(json!({"a": 1})),
            digest: Some(digest("other")),
        };
        assert_eq!(def.check(&bad_digest), Err(Mismatch::Digest));
    }
}
