//! The configuration JSON of RheoVM / ActiveJunctionModel (the paper's
//! code), read and written.
//!
//! Its layout (as its mesh reader reads it): `mesh.box` with `periodic` and
//! either `lx`, `ly` (a rectangle) or box vectors `a`, `b`;
//! `mesh.vertices[]` with `id`, `r: [x, y]`, `boundary`, `type`,
//! `constraint` (`erased` too); `mesh.faces[]` with `vertices` (ids, in
//! order around the face), `outer`, `type` and the parameters `A0`, `P0`,
//! `kappa`, `gamma`, `lambda`. Vertex positions are wrapped into the box;
//! a face's corners are found by following its loop with minimum images.
//!
//! # Energy
//! RheoVM's run scripts describe the perimeter term as
//! `gamma/2 P^2 + lambda P`, but its force code uses the junction tension
//! `gamma P - lambda`, i.e. the energy `gamma/2 (P - P0)^2` with
//! `P0 = lambda/gamma`. We follow the code: a face's preferred perimeter is
//! `lambda/gamma` (its `P0` field only when `lambda` is absent).
//!
//! # Units
//! With `A0*` and `kappa*` those of the first cell (RheoVM's `A0`, `kappa`
//! in its length and energy units), our length unit is `l = sqrt(A0*)` and
//! our energy unit `kappa* A0*^2`:
//!
//! | RheoVM | here |
//! |---|---|
//! | position, box `r`, `lx`, `ly` | `r / l` |
//! | `kappa` | `K = kappa / kappa*` |
//! | `A0` | `A0 / A0*` |
//! | `gamma` | `Gamma = gamma / (kappa* A0*)` |
//! | `lambda`, `P0 = lambda/gamma` | `P0 / l` (shape index `p0 = P0/sqrt(A0)`) |
//! | energy `E` | `E / (kappa* A0*^2)` |
//! | stress, modulus | `/ (kappa* A0*)` |
//! | force | `/ (kappa* A0*^{3/2})` |
//!
//! Writing uses our units as RheoVM's (`l = 1`, `kappa* = 1`), with
//! `lambda = Gamma P0 - Lambda_C/2`: our line tension (`Lambda_C/2` per cell
//! and junction side, [`crate::model::terms::LineTension`]) lowers the
//! junction tension `gamma P - lambda` by that much, so it is folded into
//! `lambda` (read back, it becomes `P0 = lambda/gamma` and no line tension:
//! the same forces). RheoVM has no separate line tension; reading sets it
//! to 0.

use super::tissue_file::Provenance;
use super::{IoError, TissueFileError};
use crate::geometry::PeriodicBox;
use crate::model::{CellParams, ModelParams};
use crate::tissue::Tissue;
use crate::topology::{Corner, Topology};
use serde_json::{json, Value};

fn parse_error(origin: &str, message: impl Into<String>) -> IoError {
    IoError::Parse {
        path: origin.into(),
        message: format!("not a RheoVM configuration: {}", message.into()),
    }
}

fn number(v: &Value, what: &str, origin: &str) -> Result<f64, IoError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| parse_error(origin, format!("{what} is not a finite number")))
}

/// The unit conversion of a RheoVM configuration (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RheoVmUnits {
    /// Our length unit in RheoVM lengths, `sqrt(A0*)`.
    pub length: f64,
    /// Our energy unit in RheoVM energies, `kappa* A0*^2`.
    pub energy: f64,
    /// Our stress unit in RheoVM stresses, `kappa* A0*`.
    pub stress: f64,
}

/// Read a RheoVM configuration (text; `origin` names it in errors) as a
/// tissue in our units, with the conversion used.
pub fn tissue_from_rheovm(
    text: &str,
    origin: &str,
) -> Result<(Tissue, Provenance, RheoVmUnits), IoError> {
    let j: Value = serde_json::from_str(text).map_err(|e| parse_error(origin, e.to_string()))?;
    let mesh = j
        .get("mesh")
        .ok_or_else(|| parse_error(origin, "no `mesh` object"))?;
    let b = mesh.get("box").ok_or_else(|| {
        parse_error(
            origin,
            "no `mesh.box` (only periodic configurations are read)",
        )
    })?;
    if b.get("periodic").and_then(Value::as_bool) != Some(true) {
        return Err(parse_error(origin, "`mesh.box.periodic` is not true"));
    }
    let matrix = if let (Some(a), Some(bb)) = (b.get("a"), b.get("b")) {
        let ax = number(&a[0], "box a[0]", origin)?;
        let ay = number(&a[1], "box a[1]", origin)?;
        let bx = number(&bb[0], "box b[0]", origin)?;
        let by = number(&bb[1], "box b[1]", origin)?;
        [[ax, bx], [ay, by]]
    } else {
        let lx = number(&b["lx"], "box lx", origin)?;
        let ly = number(&b["ly"], "box ly", origin)?;
        [[lx, 0.0], [0.0, ly]]
    };
    let verts = mesh["vertices"]
        .as_array()
        .ok_or_else(|| parse_error(origin, "no `mesh.vertices` array"))?;
    let mut index = std::collections::HashMap::new();
    let mut positions = Vec::new();
    for (i, v) in verts.iter().enumerate() {
        if v.get("erased").and_then(Value::as_bool) == Some(true) {
            continue;
        }
        let id = v["id"].as_i64().unwrap_or(i as i64);
        let x = number(&v["r"][0], &format!("vertex {id} r[0]"), origin)?;
        let y = number(&v["r"][1], &format!("vertex {id} r[1]"), origin)?;
        if index.insert(id, positions.len()).is_some() {
            return Err(parse_error(origin, format!("vertex id {id} appears twice")));
        }
        positions.push([x, y]);
    }
    let faces = mesh["faces"]
        .as_array()
        .ok_or_else(|| parse_error(origin, "no `mesh.faces` array"))?;
    let faces: Vec<&Value> = faces
        .iter()
        .filter(|f| f.get("outer").and_then(Value::as_bool) != Some(true))
        .collect();
    let first = faces
        .first()
        .ok_or_else(|| parse_error(origin, "no cells (faces that are not outer)"))?;
    let a0_ref = match first.get("A0") {
        Some(v) => number(v, "face 0 A0", origin)?,
        None => 1.0,
    };
    let kappa_ref = match first.get("kappa") {
        Some(v) => number(v, "face 0 kappa", origin)?,
        None => 1.0,
    };
    if !(a0_ref > 0.0 && kappa_ref > 0.0) {
        return Err(parse_error(
            origin,
            "the first cell's A0 and kappa must be > 0",
        ));
    }
    let l = a0_ref.sqrt();
    let units = RheoVmUnits {
        length: l,
        energy: kappa_ref * a0_ref * a0_ref,
        stress: kappa_ref * a0_ref,
    };
    let pbox = PeriodicBox::new(matrix)
        .ok_or_else(|| parse_error(origin, "the box is degenerate or flipped"))?;
    let mut cells = Vec::new();
    // RheoVM's face parameters; every other parameter takes its default
    let mut params = CellParams::uniform(0, &ModelParams::default());
    for (c, f) in faces.iter().enumerate() {
        let ids = f["vertices"]
            .as_array()
            .ok_or_else(|| parse_error(origin, format!("face {c} has no `vertices` list")))?;
        let mut loop_: Vec<usize> = Vec::new();
        for id in ids {
            let id = id.as_i64().ok_or_else(|| {
                parse_error(origin, format!("face {c}: a vertex id is not an integer"))
            })?;
            loop_.push(*index.get(&id).ok_or_else(|| {
                parse_error(
                    origin,
                    format!("face {c}: vertex {id} is not listed (or erased)"),
                )
            })?);
        }
        if loop_.len() < 3 {
            return Err(parse_error(
                origin,
                format!("face {c} has fewer than 3 vertices"),
            ));
        }
        // unwrap the loop by minimum images; corner shift = (unwrapped - r) in box units
        let mut unwrapped = vec![positions[loop_[0]]];
        for k in 1..loop_.len() {
            let (p, q) = (positions[loop_[k - 1]], positions[loop_[k]]);
            let d = pbox.minimum_image([q[0] - p[0], q[1] - p[1]]);
            let u = unwrapped[k - 1];
            unwrapped.push([u[0] + d[0], u[1] + d[1]]);
        }
        let mut corners: Vec<Corner> = loop_
            .iter()
            .zip(&unwrapped)
            .map(|(&v, u)| {
                let r = positions[v];
                let s = pbox.fractional([u[0] - r[0], u[1] - r[1]]);
                Corner::new(v as u32, [s[0].round() as i32, s[1].round() as i32])
            })
            .collect();
        let signed: f64 = (0..unwrapped.len())
            .map(|k| {
                let (p, q) = (unwrapped[k], unwrapped[(k + 1) % unwrapped.len()]);
                p[0] * q[1] - q[0] * p[1]
            })
            .sum();
        if signed < 0.0 {
            corners.reverse();
        }
        cells.push(corners);
        let get = |key: &str, default: f64| -> Result<f64, IoError> {
            match f.get(key) {
                Some(v) => number(v, &format!("face {c} {key}"), origin),
                None => Ok(default),
            }
        };
        let kappa = get("kappa", kappa_ref)?;
        let a0 = get("A0", a0_ref)?;
        let gamma = get("gamma", 0.0)?;
        // the force code's P0 = lambda/gamma; the P0 field where it agrees
        // with it (to round-off), so that a written file reads back exactly
        let p0_field = get("P0", 0.0)?;
        let p0 = match (f.get("lambda"), gamma > 0.0) {
            (Some(lam), true) => {
                let p = number(lam, &format!("face {c} lambda"), origin)? / gamma;
                if (p - p0_field).abs() <= 1e-12 * p.abs() {
                    p0_field
                } else {
                    p
                }
            }
            _ => p0_field,
        };
        params.k.push(kappa / kappa_ref);
        params.a0.push(a0 / a0_ref);
        params.gamma.push(gamma / (kappa_ref * a0_ref));
        params.p0.push(p0 / l);
    }
    params.fill_defaults(faces.len());
    let positions: Vec<[f64; 2]> = positions.iter().map(|r| [r[0] / l, r[1] / l]).collect();
    let matrix = [
        [matrix[0][0] / l, matrix[0][1] / l],
        [matrix[1][0] / l, matrix[1][1] / l],
    ];
    let invalid = |reason: TissueFileError| IoError::Invalid {
        path: origin.into(),
        reason,
    };
    let pbox = PeriodicBox::new(matrix).ok_or_else(|| invalid(TissueFileError::BadBox))?;
    let topology = Topology::from_cells(positions.len(), &cells).map_err(|e| invalid(e.into()))?;
    let tissue = Tissue::new(pbox, positions, topology, params).map_err(|e| invalid(e.into()))?;
    let provenance = Provenance {
        generator: "rheovm".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        options: json!({ "rheovm_units": units }),
        ..Provenance::default()
    };
    Ok((tissue, provenance, units))
}

/// A tissue as a RheoVM configuration (our units as its units; see the
/// module docs), pretty JSON.
pub fn tissue_to_rheovm(t: &Tissue) -> String {
    let m = t.pbox.matrix;
    let b = if m[0][1] == 0.0 && m[1][0] == 0.0 {
        json!({ "periodic": true, "lx": m[0][0], "ly": m[1][1] })
    } else {
        json!({ "periodic": true, "a": [m[0][0], m[1][0]], "b": [m[0][1], m[1][1]] })
    };
    let vertices: Vec<Value> = t
        .positions
        .iter()
        .enumerate()
        .map(|(i, r)| {
            json!({
                "id": i, "r": [r[0], r[1]], "boundary": false, "erased": false,
                "type": "regular", "constraint": "none",
            })
        })
        .collect();
    let p = &t.params;
    let faces: Vec<Value> = t
        .topology
        .cells()
        .enumerate()
        .map(|(c, cell)| {
            json!({
                "id": c,
                "vertices": cell.iter().map(|k| k.vertex).collect::<Vec<_>>(),
                "nsides": cell.len(),
                "outer": false,
                "type": "passive",
                "kappa": p.k[c],
                "A0": p.a0[c],
                "gamma": p.gamma[c],
                "lambda": p.gamma[c] * p.p0[c] - 0.5 * p.line_tension[c],
                "P0": p.p0[c],
            })
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&json!({
        "mesh": { "box": b, "vertices": vertices, "faces": faces }
    }))
    .expect("a configuration serialises");
    s.push('\n');
    s
}
