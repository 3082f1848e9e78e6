//! `vertexrheo.Tissue` and its generators.

use crate::arrays::{ints, json, mat2, mats, to_py, vec1, vec2};
use crate::budget;
use crate::errors::{attached, detached, Error, Result};
use crate::interrupt::interruptible;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::io::{tissue_from_json, tissue_to_json, Provenance};
use vertexrheo::measure::Measurements;
use vertexrheo::model::{average_stress, cell_stresses, evaluate, CellMeasures, ModelParams};
use vertexrheo::resources;
use vertexrheo::solvers::{relax_observed, RelaxParams, TilingClass};
use vertexrheo::t1::{T1Params, T1Rule};
use vertexrheo::tiling::{disordered as build_disordered, hexagonal as build_hexagonal};
use vertexrheo::tiling::{DisorderedOptions, HexOptions};

/// The command recorded in the provenance of tissues made from Python.
fn command(call: String) -> String {
    format!("python: vertexrheo.{call}")
}

/// A vertex-model tissue: periodic box, vertex positions, cells (counter-
/// clockwise vertex loops with periodic image shifts) and per-cell
/// parameters, with its provenance.
///
/// Units: lengths in ``sqrt(A0)``, energies in ``K A0^2``, stresses in
/// ``K A0`` (tension positive), forces in ``K A0^{3/2}``.
///
/// Arrays computed from the tissue (``areas``, ``forces()``, ...) are handed
/// to numpy without copying; ``vertices`` and ``box`` are copies (changing
/// them does not change the tissue: the state changes only through
/// ``relax``, ``deform`` and ``apply``, which keep it valid).
#[pyclass(module = "vertexrheo", name = "Tissue")]
#[derive(Clone)]
pub struct PyTissue {
    pub tissue: vertexrheo::tissue::Tissue,
    pub provenance: Provenance,
}

/// A strain mode from its name.
pub fn strain_mode(mode: &str) -> Result<StrainMode> {
    match mode {
        "shear" => Ok(StrainMode::Shear),
        "bulk" => Ok(StrainMode::Bulk),
        other => Err(Error::Value(format!(
            "mode '{other}' is not one of 'shear', 'bulk'"
        ))),
    }
}

/// A pre-deformation from `KIND:A` (as the CLI's `--predeform`).
fn predeformation(p: Option<&str>) -> Result<Option<Predeformation>> {
    p.map(|s| Predeformation::parse(s).map_err(|e| Error::Value(format!("predeform: {e}"))))
        .transpose()
}

/// Relaxation parameters as the CLI's `RelaxOptions::params`: `t1=None` is
/// the library's rule (on, except for hexagonal tilings).
#[allow(clippy::too_many_arguments)]
fn relax_params(
    class: TilingClass,
    ftol: f64,
    max_iter: usize,
    t1: Option<bool>,
    t1_threshold: f64,
    t1_new_length_factor: f64,
    t1_rule: &str,
    polish: bool,
) -> Result<RelaxParams> {
    let rule = match t1_rule {
        "flip" => T1Rule::Flip,
        "two-stage" => T1Rule::TwoStage,
        other => {
            return Err(Error::Value(format!(
                "t1_rule '{other}' is not one of 'flip', 'two-stage'"
            )))
        }
    };
    let mut p = RelaxParams::for_tiling(class);
    p.fire.ftol = ftol;
    p.fire.max_iter = max_iter;
    p.polish = polish;
    let t1p = T1Params {
        threshold: t1_threshold,
        new_length_factor: t1_new_length_factor,
        rule,
        ..T1Params::default()
    };
    t1p.validate()
        .map_err(|e| Error::Value(format!("invalid relaxation option: {e}")))?;
    p.fire.t1 = match t1 {
        None => p.fire.t1.map(|_| t1p),
        Some(true) => Some(t1p),
        Some(false) => None,
    };
    Ok(p)
}

/// Relax `t` (GIL released, Ctrl-C stops it within a FIRE iteration: see
/// [`crate::interrupt`]) and return the provenance record. Interrupted, `t`
/// is left unchanged.
fn relax_interruptible(
    py: Python<'_>,
    t: &mut vertexrheo::tissue::Tissue,
    params: RelaxParams,
) -> PyResult<serde_json::Value> {
    let (relaxed, record) = interruptible(py, |cancel| {
        let mut work = t.clone();
        let mut observer = cancel;
        let report = relax_observed(&params, &mut work, &mut observer)
            .map_err(|e| Error::relax("relaxation failed", &e))?;
        let record = params.record(&report, &work);
        Ok((work, record))
    })?;
    *t = relaxed;
    Ok(record)
}

/// Build a regular hexagonal tiling (``vertexrheo tissue hex``).
///
/// Parameters
/// ----------
/// nx : int
///     Cells per row (15 gives 240 cells); ``nx + 1`` rows for odd ``nx``.
/// p0 : float
///     Target shape index ``P0 / sqrt(A0)``.
/// gamma : float, optional
///     Perimeter modulus ``Gamma`` in ``K A0`` (default ``1/(2 sqrt 3)``).
/// line_tension : float
///     Junction line tension ``Lambda`` in ``K A0^(3/2)`` (default 0; may be
///     negative, ``|Lambda| <= 1e6``).
/// perturb : float
///     Standard deviation of a Gaussian vertex perturbation, ``sqrt(A0)``.
/// seed : int
///     Seed of the perturbation.
/// predeform : str, optional
///     ``"uniaxial:A"``, ``"biaxial:A"`` or ``"pure-shear:A"``.
/// stress_free : bool
///     Rescale the box to remove the residual hydrostatic stress.
/// relax : bool
///     Relax afterwards with the default relaxation (topology fixed).
#[pyfunction]
#[pyo3(signature = (nx = HexOptions::default().nx, p0 = ModelParams::default().p0, *, gamma = None, line_tension = 0.0, perturb = HexOptions::default().perturb, seed = HexOptions::default().seed, predeform = None, stress_free = false, relax = false))]
#[allow(clippy::too_many_arguments)]
pub fn hexagonal(
    py: Python<'_>,
    nx: usize,
    p0: f64,
    gamma: Option<f64>,
    line_tension: f64,
    perturb: f64,
    seed: u64,
    predeform: Option<&str>,
    stress_free: bool,
    relax: bool,
) -> PyResult<PyTissue> {
    let predeform = predeformation(predeform)?;
    budget::check(&resources::tissue(
        resources::hex_cells(nx),
        "a hexagonal tiling",
    ))?;
    let mut model = ModelParams::default()
        .with_p0(p0)
        .with_line_tension(line_tension);
    if let Some(g) = gamma {
        model.gamma = g;
    }
    let opts = HexOptions {
        nx,
        model,
        perturb,
        seed,
        predeform,
        stress_free,
    };
    let mut t = detached(py, || {
        build_hexagonal(&opts).map_err(|e| Error::input("cannot build the hexagonal tiling", &e))
    })?;
    let mut options = serde_json::to_value(&opts).map_err(|e| Error::Panic(e.to_string()))?;
    if relax {
        let p = RelaxParams::for_tiling(TilingClass::Hexagonal);
        options["relax"] = relax_interruptible(py, &mut t, p)?;
    }
    let provenance = Provenance {
        generator: "hex".into(),
        command: command(format!("hexagonal(nx={nx}, p0={p0})")),
        seed: (perturb > 0.0).then_some(seed),
        version: env!("CARGO_PKG_VERSION").into(),
        options,
        ..Provenance::default()
    };
    Ok(PyTissue {
        tissue: t,
        provenance,
    })
}

/// Build a disordered tiling as in the paper (``vertexrheo tissue
/// disordered``): random sequential addition of ``cells`` seeds in a
/// ``box`` x ``box`` periodic square, periodic Voronoi, ``A0 = box^2 /
/// cells``; the tissue is in units of ``sqrt(A0)`` (box side ``sqrt(cells)``).
///
/// Parameters
/// ----------
/// cells : int
///     Number of cells (>= 3).
/// box : float
///     Box side ``L`` in input units.
/// seed : int
///     Seed of the random sequential addition (ChaCha8).
/// p0 : float
///     Target shape index.
/// gamma : float, optional
///     Perimeter modulus in ``K A0`` (default ``1/(2 sqrt 3)``).
/// line_tension : float
///     Junction line tension ``Lambda`` in ``K A0^(3/2)`` (default 0).
/// exclusion : float, optional
///     RSA exclusion distance in input units (default ``0.5 L/sqrt(N)``).
/// max_attempts : int
///     Limit on rejected RSA candidates.
/// relax : bool
///     Relax afterwards with the default relaxation (T1 transitions on).
#[pyfunction]
#[pyo3(signature = (cells = DisorderedOptions::default().cells, r#box = DisorderedOptions::default().side, seed = DisorderedOptions::default().seed, p0 = ModelParams::default().p0, *, gamma = None, line_tension = 0.0, exclusion = None, max_attempts = DisorderedOptions::default().max_attempts, relax = false))]
#[allow(clippy::too_many_arguments)]
pub fn disordered(
    py: Python<'_>,
    cells: usize,
    r#box: f64,
    seed: u64,
    p0: f64,
    gamma: Option<f64>,
    line_tension: f64,
    exclusion: Option<f64>,
    max_attempts: u64,
    relax: bool,
) -> PyResult<PyTissue> {
    budget::check(&resources::tissue(cells as u64, "a disordered tiling"))?;
    let mut model = ModelParams::default()
        .with_p0(p0)
        .with_line_tension(line_tension);
    if let Some(g) = gamma {
        model.gamma = g;
    }
    let side = r#box;
    let opts = DisorderedOptions {
        cells,
        side,
        exclusion,
        max_attempts,
        seed,
        model,
    };
    let mut t = detached(py, || {
        build_disordered(&opts).map_err(|e| Error::input("cannot build the disordered tiling", &e))
    })?;
    let mut options = serde_json::to_value(&opts).map_err(|e| Error::Panic(e.to_string()))?;
    options["exclusion_distance"] = serde_json::json!(opts.exclusion_distance());
    options["a0_input_units"] = serde_json::json!(side * side / cells as f64);
    if relax {
        let p = RelaxParams::for_tiling(TilingClass::Disordered);
        options["relax"] = relax_interruptible(py, &mut t, p)?;
    }
    let provenance = Provenance {
        generator: "disordered".into(),
        command: command(format!(
            "disordered(cells={cells}, box={side}, seed={seed}, p0={p0})"
        )),
        seed: Some(seed),
        version: env!("CARGO_PKG_VERSION").into(),
        options,
        ..Provenance::default()
    };
    Ok(PyTissue {
        tissue: t,
        provenance,
    })
}

#[pymethods]
impl PyTissue {
    /// Read a tissue file (the CLI's versioned JSON); validated as the CLI
    /// does (``ValueError`` for invalid content, ``OSError`` for I/O).
    #[staticmethod]
    pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyTissue> {
        detached(py, || {
            let (tissue, provenance) =
                vertexrheo::io::read_tissue(&path).map_err(|e| Error::input("", &e))?;
            Ok(PyTissue { tissue, provenance })
        })
    }

    /// Parse a tissue from the text of a tissue file.
    #[staticmethod]
    pub fn from_json(py: Python<'_>, text: String) -> PyResult<PyTissue> {
        detached(py, || {
            let (tissue, provenance) =
                tissue_from_json(&text, "<string>").map_err(|e| Error::input("", &e))?;
            Ok(PyTissue { tissue, provenance })
        })
    }

    /// Read a RheoVM / ActiveJunctionModel configuration JSON file, in our
    /// units: lengths in ``sqrt(A0*)``, energies in ``kappa* A0*^2`` with
    /// ``A0*``, ``kappa*`` those of its first cell; the perimeter term
    /// ``gamma/2 (P - lambda/gamma)^2`` of its force code. The conversion is
    /// in ``provenance["options"]["rheovm_units"]`` (``length``, ``energy``,
    /// ``stress``: our units in RheoVM's).
    #[staticmethod]
    pub fn load_rheovm(py: Python<'_>, path: PathBuf) -> PyResult<PyTissue> {
        detached(py, || {
            let origin = path.display().to_string();
            let text = std::fs::read_to_string(&path)
                .map_err(|e| Error::Os(e.kind(), format!("{origin}: {e}")))?;
            let (tissue, provenance, _) = vertexrheo::io::tissue_from_rheovm(&text, &origin)
                .map_err(|e| Error::input("", &e))?;
            Ok(PyTissue { tissue, provenance })
        })
    }

    /// Parse a RheoVM configuration from its JSON text (see ``load_rheovm``).
    #[staticmethod]
    pub fn from_rheovm_json(py: Python<'_>, text: String) -> PyResult<PyTissue> {
        detached(py, || {
            let (tissue, provenance, _) = vertexrheo::io::tissue_from_rheovm(&text, "<string>")
                .map_err(|e| Error::input("", &e))?;
            Ok(PyTissue { tissue, provenance })
        })
    }

    /// The tissue as RheoVM configuration JSON (our units as its units;
    /// ``lambda = Gamma P0``).
    pub fn to_rheovm_json(&self) -> String {
        vertexrheo::io::tissue_to_rheovm(&self.tissue)
    }

    /// Write the tissue as a RheoVM configuration file, atomically.
    pub fn save_rheovm(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        detached(py, || {
            vertexrheo::io::write_atomic(&path, self.to_rheovm_json().as_bytes())
                .map_err(|e| Error::input("", &e))
        })
    }

    /// Write the tissue file atomically (temporary file, then rename).
    pub fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        detached(py, || {
            vertexrheo::io::write_tissue(&path, &self.tissue, &self.provenance)
                .map_err(|e| Error::input("", &e))
        })
    }

    /// The text of the tissue file.
    pub fn to_json(&self) -> String {
        tissue_to_json(&self.tissue, &self.provenance)
    }

    /// Number of cells.
    #[getter]
    pub fn n_cells(&self) -> usize {
        self.tissue.n_cells()
    }

    /// Number of vertices.
    #[getter]
    pub fn n_vertices(&self) -> usize {
        self.tissue.n_vertices()
    }

    /// Vertex positions, ``(n_vertices, 2)`` float64, ``sqrt(A0)`` (a copy).
    #[getter]
    pub fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vec2(py, self.tissue.positions.clone())
    }

    /// Box matrix ``(2, 2)``, columns are the box vectors (a copy).
    #[getter(r#box)]
    pub fn box_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        mat2(py, self.tissue.pbox.matrix)
    }

    /// Box area, ``A0``.
    #[getter]
    pub fn box_area(&self) -> f64 {
        self.tissue.pbox.area()
    }

    /// Cells as a list of int64 arrays of vertex indices (counter-clockwise).
    #[getter]
    pub fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let cells: Vec<_> = self
            .tissue
            .topology
            .cells()
            .map(|c| ints(py, c.iter().map(|k| k.vertex as i64)))
            .collect();
        PyList::new(py, cells)
    }

    /// Cells as a list of ``(m, 3)`` int64 arrays ``[vertex, nx, ny]``: the
    /// corner at ``vertices[vertex] + box @ (nx, ny)``.
    #[getter]
    pub fn corners<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut out = Vec::new();
        for c in self.tissue.topology.cells() {
            let flat: Vec<i64> = c
                .iter()
                .flat_map(|k| [k.vertex as i64, k.shift[0] as i64, k.shift[1] as i64])
                .collect();
            out.push(numpy::PyArrayMethods::reshape(
                &numpy::PyArray1::from_vec(py, flat),
                [c.len(), 3],
            )?);
        }
        PyList::new(py, out)
    }

    /// Unwrapped corner positions of every cell: a list of ``(m, 2)`` float64
    /// arrays (``sqrt(A0)``), for drawing.
    #[getter]
    pub fn polygons<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut out = Vec::new();
        for c in self.tissue.topology.cells() {
            let pts: Vec<[f64; 2]> = c.iter().map(|&k| self.tissue.corner_position(k)).collect();
            out.push(vec2(py, pts)?);
        }
        PyList::new(py, out)
    }

    /// Cell areas ``(n_cells,)``, ``A0``.
    #[getter]
    pub fn areas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = attached(|| Ok(CellMeasures::of(&self.tissue)))?;
        Ok(vec1(py, m.area))
    }

    /// Cell perimeters ``(n_cells,)``, ``sqrt(A0)``.
    #[getter]
    pub fn perimeters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = attached(|| Ok(CellMeasures::of(&self.tissue)))?;
        Ok(vec1(py, m.perimeter))
    }

    /// Cell shape indices ``P / sqrt(A)`` ``(n_cells,)``.
    #[getter]
    pub fn shape_index<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = attached(|| Ok(CellMeasures::of(&self.tissue).shape_index()))?;
        Ok(vec1(py, m))
    }

    /// Number of neighbours (sides) of every cell ``(n_cells,)`` int64.
    #[getter]
    pub fn neighbours<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        ints(
            py,
            self.tissue.topology.sides().into_iter().map(|s| s as i64),
        )
    }

    /// Per-cell stress tensors ``(n_cells, 2, 2)``, ``K A0``, tension
    /// positive (their area-weighted mean is ``stress()``).
    #[getter]
    pub fn cell_stress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let s = attached(|| Ok(cell_stresses(&self.tissue)))?;
        mats(py, s)
    }

    /// Per-cell parameters: ``k``, ``a0``, ``gamma`` and ``p0`` (preferred
    /// perimeters ``P_C0``, not shape indices) as float64 arrays, and
    /// ``uniform`` (``{k, a0, gamma, p0}`` with the shape index, or ``None``).
    #[getter]
    pub fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.tissue.params;
        let d = PyDict::new(py);
        d.set_item("k", vec1(py, p.k.clone()))?;
        d.set_item("a0", vec1(py, p.a0.clone()))?;
        d.set_item("gamma", vec1(py, p.gamma.clone()))?;
        d.set_item("p0", vec1(py, p.p0.clone()))?;
        match p.as_uniform() {
            Some(m) => d.set_item("uniform", to_py(py, &m)?)?,
            None => d.set_item("uniform", py.None())?,
        }
        Ok(d)
    }

    /// The provenance: generator, command, seed, version, options (a dict).
    #[getter]
    pub fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.provenance)
    }

    /// Total energy, ``K A0^2``.
    pub fn energy(&self) -> PyResult<f64> {
        attached(|| Ok(vertexrheo::model::energy(&self.tissue)))
    }

    /// Vertex forces ``-dE/dr`` ``(n_vertices, 2)``, ``K A0^{3/2}``.
    pub fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (_, f, _) = attached(|| Ok(evaluate(&self.tissue)))?;
        vec2(py, f)
    }

    /// Largest vertex force in units of ``K A0^{3/2}``.
    pub fn max_force(&self) -> PyResult<f64> {
        attached(|| Ok(vertexrheo::rheology::max_force(&self.tissue)))
    }

    /// Average (virial) stress ``(2, 2)``, ``K A0``, tension positive.
    pub fn stress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = attached(|| Ok(average_stress(&self.tissue)))?;
        mat2(py, s)
    }

    /// Pressure ``-(sigma_xx + sigma_yy)/2``, ``K A0``.
    pub fn pressure(&self) -> PyResult<f64> {
        let s = attached(|| Ok(average_stress(&self.tissue)))?;
        Ok(-0.5 * (s[0][0] + s[1][1]))
    }

    /// The measurements of ``vertexrheo measure`` as a dict: energy, mean
    /// area/perimeter/shape index, stress, pressure, max force, neighbour
    /// histogram, affine shear and bulk moduli.
    pub fn measure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = detached(py, || {
            let m = Measurements::of(&self.tissue);
            if let Some((quantity, value)) = m.first_non_finite() {
                return Err(Error::Runtime(format!("measure: {quantity} is {value}")));
            }
            Ok(m)
        })?;
        to_py(py, &m)
    }

    /// Relax in place to a force-free state (``vertexrheo relax``): FIRE with
    /// T1 transitions, then trust-region Newton polishing, in rounds.
    ///
    /// Parameters
    /// ----------
    /// ftol : float
    ///     Largest vertex force at the end, ``K A0^{3/2}``.
    /// max_iter : int
    ///     FIRE iterations of one round (at most 12 rounds).
    /// t1 : bool, optional
    ///     T1 transitions; ``None``: on, except for hexagonal tilings (by the
    ///     provenance), which keep their topology.
    /// t1_threshold : float
    ///     Junctions shorter than this (``sqrt(A0)``) are flipped.
    /// t1_new_length_factor : float
    ///     Length of a new junction, in units of the threshold.
    /// t1_rule : str
    ///     ``"flip"`` (default) or ``"two-stage"``: the paper's code's rule,
    ///     a short junction collapses into a four-fold vertex that splits
    ///     when a force test finds it unstable.
    /// polish : bool
    ///     Newton polishing after FIRE stalls.
    ///
    /// Returns
    /// -------
    /// dict
    ///     The record stored in ``provenance["options"]["relax"]``: the
    ///     parameters used, the final max force and the report.
    ///
    /// Raises ``ConvergenceError`` when the relaxation does not converge,
    /// ``KeyboardInterrupt`` on Ctrl-C; the tissue is then left as it was.
    #[pyo3(signature = (*, ftol = RelaxParams::default().fire.ftol, max_iter = RelaxParams::default().fire.max_iter, t1 = None, t1_threshold = T1Params::default().threshold, t1_new_length_factor = T1Params::default().new_length_factor, t1_rule = "flip", polish = RelaxParams::default().polish))]
    #[allow(clippy::too_many_arguments)]
    pub fn relax<'py>(
        &mut self,
        py: Python<'py>,
        ftol: f64,
        max_iter: usize,
        t1: Option<bool>,
        t1_threshold: f64,
        t1_new_length_factor: f64,
        t1_rule: &str,
        polish: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let class = self.provenance.tiling_class();
        let params = relax_params(
            class,
            ftol,
            max_iter,
            t1,
            t1_threshold,
            t1_new_length_factor,
            t1_rule,
            polish,
        )?;
        let mut history = relax_interruptible(py, &mut self.tissue, params)?;
        history["command"] = command("Tissue.relax()".into()).into();
        history["input_generator"] = self.provenance.generator.clone().into();
        history["tiling_class"] =
            serde_json::to_value(class).map_err(|e| Error::Panic(e.to_string()))?;
        match &mut self.provenance.options {
            serde_json::Value::Object(m) => {
                m.insert("relax".into(), history.clone());
            }
            v => *v = serde_json::json!({ "relax": history.clone() }),
        }
        json(py, &history)
    }

    /// The dissipation (``dict``): substrate ``friction`` gamma and the
    /// internal ``junction_viscosity``, ``perimeter_viscosity``,
    /// ``area_viscosity`` and ``cell_friction``, and ``rates``
    /// (``"total"`` or ``"nonaffine"``). Units: ``gamma0`` (the friction
    /// unit; time in ``gamma0/(K A0)``), the area viscosity in
    /// ``gamma0/A0``. Sweeps, spectra and saved files use it.
    #[getter]
    pub fn dissipation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(self.tissue.dissipation)
            .map_err(|e| Error::Panic(e.to_string()))?;
        json(py, &v)
    }

    /// Set the dissipation, in place: each given keyword replaces the
    /// tissue's value (see ``dissipation``); ``friction`` must be > 0, the
    /// viscosities >= 0. Raises ``ValueError`` on a value out of range.
    #[pyo3(signature = (*, friction = None, junction_viscosity = None, perimeter_viscosity = None, area_viscosity = None, cell_friction = None, rates = None))]
    pub fn set_dissipation(
        &mut self,
        friction: Option<f64>,
        junction_viscosity: Option<f64>,
        perimeter_viscosity: Option<f64>,
        area_viscosity: Option<f64>,
        cell_friction: Option<f64>,
        rates: Option<&str>,
    ) -> PyResult<()> {
        let rates = rates
            .map(vertexrheo::model::RateReading::parse)
            .transpose()
            .map_err(Error::Value)?;
        let d = vertexrheo::model::DissipationOverrides {
            friction,
            junction_viscosity,
            perimeter_viscosity,
            area_viscosity,
            cell_friction,
            rates,
        }
        .apply(self.tissue.dissipation);
        d.validate().map_err(|e| Error::Value(e.to_string()))?;
        self.tissue.dissipation = d;
        Ok(())
    }

    /// Deform box and vertices together, in place.
    ///
    /// ``kind``: ``"shear"`` (``F = [[1, amount], [0, 1]]``), ``"bulk"``
    /// (``F = (1 + amount) I``), or a pre-deformation by the factor
    /// ``amount``: ``"uniaxial"`` (``diag(a, 1)``), ``"biaxial"``
    /// (``diag(a, a)``), ``"pure-shear"`` (``diag(a, 1/a)``). The result is
    /// not relaxed.
    pub fn deform(&mut self, kind: &str, amount: f64) -> PyResult<()> {
        let f = match kind {
            "shear" | "bulk" => {
                if !amount.is_finite() {
                    return Err(Error::Value(format!("strain {amount} must be finite")).into());
                }
                strain_mode(kind)?.gradient(amount)
            }
            _ => Predeformation::parse(&format!("{kind}:{amount}"))
                .map_err(|e| {
                    Error::Value(format!(
                        "{e} (kind: shear, bulk, uniaxial, biaxial or pure-shear)"
                    ))
                })?
                .gradient(),
        };
        self.apply(f)
    }

    /// Apply the deformation gradient ``F`` (2x2) to box and vertices, in
    /// place (``r -> F r``, box ``B -> F B``).
    pub fn apply(&mut self, f: [[f64; 2]; 2]) -> PyResult<()> {
        attached(|| {
            let mut t = self.tissue.clone();
            t.deform(&f).map_err(|e| Error::input("", &e))?;
            t.check_geometry().map_err(|e| Error::input("", &e))?;
            self.tissue = t;
            Ok(())
        })
    }

    /// An independent copy.
    pub fn copy(&self) -> PyTissue {
        self.clone()
    }

    fn __copy__(&self) -> PyTissue {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> PyTissue {
        self.clone()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.extract::<PyRef<'_, PyTissue>>() {
            Ok(o) => o.tissue == self.tissue,
            Err(_) => false,
        }
    }

    fn __len__(&self) -> usize {
        self.tissue.n_cells()
    }

    fn __repr__(&self) -> String {
        let p = match self.tissue.params.as_uniform() {
            Some(m) => format!("p0={}", m.p0),
            None => "per-cell parameters".into(),
        };
        let g = if self.provenance.generator.is_empty() {
            "unknown"
        } else {
            &self.provenance.generator
        };
        format!(
            "<vertexrheo.Tissue {} cells, {} vertices, {p}, generator '{g}'>",
            self.tissue.n_cells(),
            self.tissue.n_vertices()
        )
    }
}
