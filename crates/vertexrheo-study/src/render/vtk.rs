//! VTK XML PolyData (`.vtp`) snapshots and `.pvd` collections, readable by
//! ParaView. ASCII, one polygon per cell with its own points (unwrapped,
//! vertex mean in the box; see [`super`]). Cell data:
//!
//! * `neighbours` (Int32): number of sides (= neighbours for three-fold
//!   vertices), the quantity coloured in the paper's Fig. 1;
//! * `area`, `perimeter` (Float64, `A0`, `sqrt(A0)`);
//! * `pressure` (Float64, `K A0`): `-K (A - A0)`;
//! * `stress` (Float64, 3 components `xx, xy, yy`, `K A0`, tension
//!   positive): the per-cell stress of [`vertexrheo::model::cell_stresses`].

use super::{cell_polygons, RenderError};
use std::fmt::Write;
use std::path::Path;
use vertexrheo::model::{cell_stresses, CellMeasures};
use vertexrheo::tissue::Tissue;

fn data_array<T: std::fmt::Display>(
    out: &mut String,
    ty: &str,
    name: &str,
    comps: usize,
    values: impl Iterator<Item = T>,
) {
    let _ = write!(
        out,
        r#"        <DataArray type="{ty}" Name="{name}" NumberOfComponents="{comps}" format="ascii">"#
    );
    for (k, v) in values.enumerate() {
        if k % 6 == 0 {
            out.push_str("\n          ");
        } else {
            out.push(' ');
        }
        let _ = write!(out, "{v}");
    }
    out.push_str("\n        </DataArray>\n");
}

/// The `.vtp` document of a tissue.
pub fn vtp_string(t: &Tissue) -> String {
    let polys = cell_polygons(t);
    let m = CellMeasures::of(t);
    let pressure = m.pressure(t);
    let stress = cell_stresses(t);
    let n_points: usize = polys.iter().map(|p| p.len()).sum();
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str(
        r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">
  <PolyData>
"#,
    );
    let _ = writeln!(
        out,
        r#"    <Piece NumberOfPoints="{n_points}" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="{}">"#,
        polys.len()
    );
    out.push_str("      <Points>\n");
    data_array(
        &mut out,
        "Float64",
        "Points",
        3,
        polys
            .iter()
            .flatten()
            .flat_map(|p| [p[0], p[1], 0.0])
            .map(|x| format!("{x:e}")),
    );
    out.push_str("      </Points>\n      <Polys>\n");
    data_array(&mut out, "Int64", "connectivity", 1, 0..n_points as i64);
    let mut off = 0i64;
    let offsets: Vec<i64> = polys
        .iter()
        .map(|p| {
            off += p.len() as i64;
            off
        })
        .collect();
    data_array(&mut out, "Int64", "offsets", 1, offsets.into_iter());
    out.push_str("      </Polys>\n      <CellData Scalars=\"neighbours\">\n");
    data_array(
        &mut out,
        "Int32",
        "neighbours",
        1,
        t.topology.sides().into_iter().map(|s| s as i32),
    );
    let e = |v: &[f64]| v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>();
    data_array(&mut out, "Float64", "area", 1, e(&m.area).into_iter());
    data_array(
        &mut out,
        "Float64",
        "perimeter",
        1,
        e(&m.perimeter).into_iter(),
    );
    data_array(&mut out, "Float64", "pressure", 1, e(&pressure).into_iter());
    data_array(
        &mut out,
        "Float64",
        "stress",
        3,
        stress
            .iter()
            .flat_map(|s| [s[0][0], s[0][1], s[1][1]])
            .map(|x| format!("{x:e}")),
    );
    out.push_str("      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    out
}

/// Write a `.vtp` snapshot atomically.
pub fn write_vtp(t: &Tissue, path: &Path) -> Result<(), RenderError> {
    vertexrheo::io::write_atomic(path, vtp_string(t).as_bytes())?;
    Ok(())
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A ParaView `.pvd` collection of frames `(time, file)`; file names are
/// written as given (relative to the `.pvd` file's directory).
pub fn pvd_string(frames: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (time, file) in frames {
        let _ = writeln!(
            out,
            r#"    <DataSet timestep="{time:e}" group="" part="0" file="{}"/>"#,
            xml_escape(file)
        );
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out
}

/// Write a `.pvd` collection atomically. Times must be finite.
pub fn write_pvd(path: &Path, frames: &[(f64, String)]) -> Result<(), RenderError> {
    if let Some((t, _)) = frames.iter().find(|(t, _)| !t.is_finite()) {
        return Err(RenderError::BadOption(format!(
            "frame time {t} is not finite"
        )));
    }
    vertexrheo::io::write_atomic(path, pvd_string(frames).as_bytes())?;
    Ok(())
}
