//! Frequency sweeps, normal modes, the Hessian and the closed forms.

use crate::arrays::{ints, to_py, vec1};
use crate::budget;
use crate::errors::{attached, detached, Error, Result};
use crate::interrupt::interruptible;
use crate::tissue::{strain_mode, PyTissue};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use vertexrheo::geometry::{Predeformation, StrainMode};
use vertexrheo::model::ModelParams;
use vertexrheo::resources;
use vertexrheo::rheology::{
    log_frequencies, oscillate_interruptible, require_force_free, require_stable, schedule,
    sweep_linear_discrete_stoppable, sweep_linear_stoppable, LinearMethod, LinearOptions,
    RheologyError, Spectrum, SpectrumOptions, StabilityOptions, TimeDomainParams, FORCE_TOLERANCE,
};

fn linear_method(path: &str) -> Result<LinearMethod> {
    Ok(match path {
        "auto" => LinearMethod::Auto,
        "dense" => LinearMethod::Dense,
        "sparse" => LinearMethod::Sparse,
        "krylov" => LinearMethod::Krylov,
        other => {
            return Err(Error::Value(format!(
                "path '{other}' is not one of 'auto', 'dense', 'sparse', 'krylov'"
            )))
        }
    })
}

/// The frequencies: `omega` (any sequence of finite positive values), or
/// `points` log-spaced ones from `omega_min` to `omega_max` (as the CLI).
fn frequencies(
    omega: Option<Vec<f64>>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    points: usize,
) -> Result<Vec<f64>> {
    match (omega, omega_min, omega_max) {
        (Some(w), None, None) => {
            if w.is_empty() {
                return Err(Error::Value(
                    "at least one frequency point is needed".into(),
                ));
            }
            if let Some((i, x)) = w
                .iter()
                .enumerate()
                .find(|(_, x)| !(x.is_finite() && **x > 0.0))
            {
                return Err(Error::Value(format!(
                    "omega[{i}] = {x} must be finite and > 0"
                )));
            }
            Ok(w)
        }
        (None, Some(a), Some(b)) => {
            log_frequencies(a, b, points).map_err(|e| Error::rheology("", &e))
        }
        _ => Err(Error::Value(
            "give either omega (an array of frequencies) or both omega_min and omega_max".into(),
        )),
    }
}

fn unstable(e: RheologyError) -> Error {
    match e {
        RheologyError::Unstable { .. } => Error::Value(format!(
            "sweep: {e}; pass allow_unstable=True to compute its moduli anyway"
        )),
        e => Error::rheology("", &e),
    }
}

/// Storage and loss moduli of a sweep, with diagnostics (arrays of float64,
/// int64 or bool, one entry per frequency).
///
/// Attributes: ``omega`` (``K A0/gamma``), ``storage`` ``G'`` and ``loss``
/// ``G''`` (``K A0``, ``G'' >= 0``), ``method`` (``linear-dense``,
/// ``linear-sparse``, ``linear-krylov`` or ``time``), ``mode``, ``dt`` (time
/// step; NaN for the continuous linear response), ``cycles`` (time domain;
/// 0 for linear), ``converged`` (time domain: two successive 3-cycle blocks
/// agreed within ``tol``; always true for linear), ``last_change``
/// (relative change of ``G*`` between the last two blocks; NaN for linear).
/// ``complex`` is ``G' + i G''``.
#[pyclass(module = "vertexrheo", name = "SweepResult", frozen)]
pub struct PySweep {
    #[pyo3(get)]
    omega: Py<PyArray1<f64>>,
    #[pyo3(get)]
    storage: Py<PyArray1<f64>>,
    #[pyo3(get)]
    loss: Py<PyArray1<f64>>,
    #[pyo3(get)]
    dt: Py<PyArray1<f64>>,
    #[pyo3(get)]
    cycles: Py<PyArray1<i64>>,
    #[pyo3(get)]
    converged: Py<PyArray1<bool>>,
    #[pyo3(get)]
    last_change: Py<PyArray1<f64>>,
    #[pyo3(get)]
    method: String,
    #[pyo3(get)]
    mode: String,
    n: usize,
}

#[pymethods]
impl PySweep {
    /// ``G' + i G''`` as a complex128 array.
    #[getter]
    fn complex<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self.storage.bind(py);
        let l = self.loss.bind(py);
        let j = pyo3::types::PyComplex::from_doubles(py, 0.0, 1.0);
        s.add(l.mul(j)?)
    }

    /// The result as a ``pandas.DataFrame`` (columns as the CLI's CSV);
    /// needs pandas.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas")?;
        let d = PyDict::new(py);
        d.set_item("omega", self.omega.bind(py))?;
        d.set_item("storage", self.storage.bind(py))?;
        d.set_item("loss", self.loss.bind(py))?;
        d.set_item("method", vec![self.method.clone(); self.n])?;
        d.set_item("dt", self.dt.bind(py))?;
        d.set_item("cycles", self.cycles.bind(py))?;
        d.set_item("converged", self.converged.bind(py))?;
        d.set_item("last_change", self.last_change.bind(py))?;
        pd.call_method1("DataFrame", (d,))
    }

    fn __len__(&self) -> usize {
        self.n
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let w = self.omega.bind(py).to_vec().unwrap_or_default();
        let range = match (w.first(), w.last()) {
            (Some(a), Some(b)) => format!("omega {a:e} .. {b:e}"),
            _ => "no frequencies".into(),
        };
        format!(
            "<vertexrheo.SweepResult {} {} points, {range}, method '{}'>",
            self.mode, self.n, self.method
        )
    }
}

struct SweepRows {
    omega: Vec<f64>,
    storage: Vec<f64>,
    loss: Vec<f64>,
    dt: Vec<f64>,
    cycles: Vec<i64>,
    converged: Vec<bool>,
    last_change: Vec<f64>,
    method: String,
}

fn check_finite(rows: &SweepRows) -> Result<()> {
    for (name, v) in [
        ("storage modulus", &rows.storage),
        ("loss modulus", &rows.loss),
    ] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::Runtime(format!(
                "sweep: {name} at omega = {:e} is {}",
                rows.omega[i], v[i]
            )));
        }
    }
    Ok(())
}

/// Frequency sweep of the storage and loss moduli (``vertexrheo sweep``).
///
/// Parameters
/// ----------
/// tissue : Tissue
///     A force-free tissue (max force <= 1e-9 ``K A0^{3/2}``).
/// omega : array_like, optional
///     Frequencies (``K A0/gamma``); or give ``omega_min``, ``omega_max``
///     and ``points`` for a log-spaced grid (the CLI's).
/// mode : str
///     ``"shear"`` (conjugate stress ``sigma_xy``) or ``"bulk"``
///     (``(sigma_xx + sigma_yy)/2``).
/// method : str
///     ``"linear"`` (exact linear response from the Hessian) or ``"time"``
///     (the paper's oscillatory protocol; runs frequencies in parallel and
///     checks for Ctrl-C between them).
/// path : str
///     Linear-response path: ``"auto"``, ``"dense"``, ``"sparse"``, ``"krylov"``.
/// discrete : bool
///     Linear method: the exact steady state of the time-stepping scheme.
/// dt : float, optional
///     Largest time step (``gamma/(K A0)``) of the time domain (and of
///     ``discrete``); default the paper's.
/// amplitude, tol, max_cycles
///     Time domain: strain amplitude, steady-state tolerance, cycle limit.
/// allow_unstable : bool
///     Compute the moduli of a saddle point instead of refusing it.
///
/// Returns
/// -------
/// SweepResult
#[pyfunction]
#[pyo3(signature = (tissue, omega = None, *, omega_min = None, omega_max = None, points = 25, mode = "shear", method = "linear", path = "auto", discrete = false, dt = None, amplitude = TimeDomainParams::default().amplitude, tol = TimeDomainParams::default().rel_tol, max_cycles = TimeDomainParams::default().max_cycles, allow_unstable = false))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    tissue: PyRef<'_, PyTissue>,
    omega: Option<Vec<f64>>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    points: usize,
    mode: &str,
    method: &str,
    path: &str,
    discrete: bool,
    dt: Option<f64>,
    amplitude: f64,
    tol: f64,
    max_cycles: usize,
    allow_unstable: bool,
) -> PyResult<PySweep> {
    let t = tissue.tissue.clone();
    drop(tissue);
    let smode = strain_mode(mode)?;
    let omegas = frequencies(omega, omega_min, omega_max, points)?;
    for (name, v) in [("amplitude", amplitude), ("tol", tol)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::Value(format!("{name} = {v} must be finite and > 0")).into());
        }
    }
    if let Some(v) = dt {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::Value(format!("dt = {v} must be finite and > 0")).into());
        }
    }
    let rows = match method {
        "linear" => {
            let lpath = linear_method(path)?;
            if dt.is_some() && !discrete {
                return Err(
                    Error::Value("dt with method='linear' needs discrete=True".into()).into(),
                );
            }
            check_sweep_memory(&t, lpath, omegas.len())?;
            interruptible(py, |cancel| {
                let stop = || cancel.requested();
                require_force_free(&t, FORCE_TOLERANCE).map_err(|e| Error::rheology("", &e))?;
                let opts = LinearOptions {
                    method: lpath,
                    dt: None,
                    require_stable: !allow_unstable,
                    ..LinearOptions::default()
                };
                let s = if discrete {
                    sweep_linear_discrete_stoppable(&t, smode, &omegas, dt, &opts, &stop)
                        .map_err(unstable)?
                } else {
                    sweep_linear_stoppable(&t, smode, &omegas, &opts, &stop).map_err(unstable)?
                };
                let name = match s.method {
                    LinearMethod::Sparse => "linear-sparse",
                    LinearMethod::Krylov => "linear-krylov",
                    _ => "linear-dense",
                };
                let mut dts = Vec::new();
                for p in &s.points {
                    dts.push(if discrete {
                        schedule(p.omega, dt, 25)
                            .map_err(|e| Error::rheology("", &e))?
                            .dt
                    } else {
                        f64::NAN
                    });
                }
                let n = s.points.len();
                Ok(SweepRows {
                    omega: s.points.iter().map(|p| p.omega).collect(),
                    storage: s.points.iter().map(|p| p.storage).collect(),
                    loss: s.points.iter().map(|p| p.loss).collect(),
                    dt: dts,
                    cycles: vec![0; n],
                    converged: vec![true; n],
                    last_change: vec![f64::NAN; n],
                    method: name.into(),
                })
            })?
        }
        "time" => {
            if discrete {
                return Err(Error::Value("discrete applies to method='linear' only".into()).into());
            }
            let params = TimeDomainParams {
                amplitude,
                dt,
                rel_tol: tol,
                max_cycles,
                ..TimeDomainParams::default()
            };
            // the engine holds a few arrays per vertex, as the Krylov path
            check_sweep_memory(&t, LinearMethod::Krylov, omegas.len())?;
            detached(py, || {
                require_force_free(&t, FORCE_TOLERANCE).map_err(|e| Error::rheology("", &e))?;
                if !allow_unstable {
                    let sd = vertexrheo::model::second_derivatives(&t, smode);
                    require_stable(&sd, LinearMethod::Auto, &StabilityOptions::default())
                        .map_err(unstable)?;
                }
                Ok(())
            })?;
            time_domain(py, &t, smode, &omegas, &params)?
        }
        other => {
            return Err(
                Error::Value(format!("method '{other}' is not one of 'linear', 'time'")).into(),
            )
        }
    };
    attached(|| check_finite(&rows))?;
    let n = rows.omega.len();
    Ok(PySweep {
        omega: vec1(py, rows.omega).unbind(),
        storage: vec1(py, rows.storage).unbind(),
        loss: vec1(py, rows.loss).unbind(),
        dt: vec1(py, rows.dt).unbind(),
        cycles: ints(py, rows.cycles).unbind(),
        converged: PyArray1::from_vec(py, rows.converged).unbind(),
        last_change: vec1(py, rows.last_change).unbind(),
        method: rows.method,
        mode: smode.name().into(),
        n,
    })
}

/// Refuse a sweep whose memory estimate (as the CLI's) is above the budget.
fn check_sweep_memory(
    t: &vertexrheo::tissue::Tissue,
    method: LinearMethod,
    points: usize,
) -> Result<()> {
    let dofs = 2 * t.n_vertices() as u64;
    let threads = rayon::current_num_threads() as u64;
    budget::check(&resources::linear_sweep(
        method,
        dofs,
        !t.dissipation.is_substrate_only(),
        points as u64,
        1,
        threads,
    ))
}

/// The time-domain protocol at every frequency, in parallel, the GIL
/// released; Ctrl-C (any pending signal) stops it within a stress sample
/// (see [`crate::interrupt`]).
fn time_domain(
    py: Python<'_>,
    t: &vertexrheo::tissue::Tissue,
    mode: StrainMode,
    omegas: &[f64],
    params: &TimeDomainParams,
) -> PyResult<SweepRows> {
    let results = interruptible(py, |cancel| {
        let stop = || cancel.requested();
        let runs = omegas
            .par_iter()
            .map(|&w| {
                if stop() {
                    return Ok(None);
                }
                oscillate_interruptible(t, mode, w, params, &mut |_| {}, &stop)
            })
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|e| Error::rheology("", &e))?;
        runs.into_iter()
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| Error::Runtime("sweep interrupted".into()))
    })?;
    Ok(SweepRows {
        omega: results.iter().map(|r| r.omega).collect(),
        storage: results.iter().map(|r| r.storage).collect(),
        loss: results.iter().map(|r| r.loss).collect(),
        dt: results.iter().map(|r| r.schedule.dt).collect(),
        cycles: results.iter().map(|r| r.cycles as i64).collect(),
        converged: results.iter().map(|r| r.converged).collect(),
        last_change: results
            .iter()
            .map(|r| r.last_change.unwrap_or(f64::NAN))
            .collect(),
        method: "time".into(),
    })
}

/// Normal-mode analysis of a tissue for one strain mode (``vertexrheo
/// spectrum``): Hessian eigenvalues, zero modes, phase, density of states
/// and relaxation spectrum.
///
/// Attributes: ``eigenvalues`` (all ``2 Nv``, ascending, ``K A0``;
/// translations as exact zeros), ``phase`` (``"solid"``, ``"fluid"`` or
/// ``"unstable"``), ``zero_modes``, ``translation_modes``,
/// ``zero_mode_tolerance``, ``lambda_min_nontrivial``,
/// ``zero_mode_coupling``, ``zero_modes_coupled``, ``affine_modulus`` and
/// ``equilibrium_modulus`` (``K A0``), ``dos`` (a tuple ``(omega,
/// cumulative)``: eigenfrequencies ``sqrt(lambda)`` and the fraction of
/// modes at or below them), ``relaxation_spectrum`` (a tuple ``(tau,
/// weight)``, ``gamma/(K A0)`` and ``K A0``).
#[pyclass(module = "vertexrheo", name = "Spectrum", frozen)]
pub struct PySpectrum {
    spectrum: Spectrum,
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<f64>>,
    #[pyo3(get)]
    dos: Py<PyTuple>,
    #[pyo3(get)]
    relaxation_spectrum: Py<PyTuple>,
}

#[pymethods]
impl PySpectrum {
    /// ``"solid"``, ``"fluid"`` or ``"unstable"``.
    #[getter]
    fn phase(&self) -> &'static str {
        vertexrheo_study::ensemble::phase_name(self.spectrum.phase)
    }
    /// Strain mode of the couplings.
    #[getter]
    fn mode(&self) -> &'static str {
        self.spectrum.mode.name()
    }
    /// Number of non-trivial zero modes.
    #[getter]
    fn zero_modes(&self) -> usize {
        self.spectrum.zero_modes
    }
    /// Number of translation modes removed (2).
    #[getter]
    fn translation_modes(&self) -> usize {
        self.spectrum.translation_modes
    }
    /// Absolute zero-mode tolerance (``K A0``).
    #[getter]
    fn zero_mode_tolerance(&self) -> f64 {
        self.spectrum.zero_mode_tolerance
    }
    /// Smallest eigenvalue that is neither a translation nor a zero mode.
    #[getter]
    fn lambda_min_nontrivial(&self) -> Option<f64> {
        self.spectrum.lambda_min_nontrivial
    }
    /// Coupling ``|P_0 Xi|^2/|Xi|^2`` of the zero modes to the strain.
    #[getter]
    fn zero_mode_coupling(&self) -> f64 {
        self.spectrum.zero_mode_coupling
    }
    /// Whether the zero modes couple to the strain (``G* ~ 1/omega``).
    #[getter]
    fn zero_modes_coupled(&self) -> bool {
        self.spectrum.zero_modes_coupled
    }
    /// Affine modulus ``A`` (``K A0``).
    #[getter]
    fn affine_modulus(&self) -> f64 {
        self.spectrum.affine_modulus
    }
    /// Zero-frequency modulus ``G_eq`` (``K A0``).
    #[getter]
    fn equilibrium_modulus(&self) -> f64 {
        self.spectrum.equilibrium_modulus()
    }

    /// High-frequency viscosity ``eta_inf = lim G''/omega`` (``gamma0``; 0
    /// with substrate friction alone or non-affine rates).
    #[getter]
    fn high_frequency_viscosity(&self) -> f64 {
        self.spectrum.high_frequency_viscosity()
    }

    /// Each mode's element as an ``(n, 4)`` float64 array: ``tau`` (``gamma0/(K
    /// A0)``), spring ``g`` (``K A0``), series dashpot ``g tau`` and
    /// parallel dashpot (``gamma0``; the mode's correction to the affine
    /// viscosity). ``G* = equilibrium_modulus + i omega
    /// high_frequency_viscosity + sum g i omega tau/(1 + i omega tau)``.
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .spectrum
            .elements()
            .iter()
            .map(|e| e.to_vec())
            .collect();
        let n = rows.len();
        let flat: Vec<f64> = rows.into_iter().flatten().collect();
        numpy::PyArray1::from_vec(py, flat)
            .reshape([n, 4])
            .expect("n x 4 elements")
    }
    /// The complex modulus ``G*(omega)`` from the modes, complex128.
    fn modulus<'py>(&self, py: Python<'py>, omega: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        let g: Vec<(f64, f64)> = omega
            .iter()
            .map(|&w| {
                let z = self.spectrum.modulus(w);
                (z.re, z.im)
            })
            .collect();
        complex_array(py, &g)
    }
    fn __repr__(&self) -> String {
        format!(
            "<vertexrheo.Spectrum {} modes, {}, {} zero modes, affine modulus {:e}>",
            self.spectrum.eigenvalues.len(),
            vertexrheo_study::ensemble::phase_name(self.spectrum.phase),
            self.spectrum.zero_modes,
            self.spectrum.affine_modulus
        )
    }
}

/// A complex128 numpy array from `(re, im)` pairs.
pub fn complex_array<'py>(py: Python<'py>, v: &[(f64, f64)]) -> PyResult<Bound<'py, PyAny>> {
    let re = vec1(py, v.iter().map(|x| x.0).collect());
    let im = vec1(py, v.iter().map(|x| x.1).collect());
    let j = pyo3::types::PyComplex::from_doubles(py, 0.0, 1.0);
    re.add(im.mul(j)?)
}

/// Normal modes of ``tissue`` (dense eigendecomposition of the Hessian; for
/// small and medium tissues, ``2 Nv <= 2500`` is instant to seconds).
#[pyfunction]
#[pyo3(signature = (tissue, mode = "shear"))]
pub fn spectrum(py: Python<'_>, tissue: PyRef<'_, PyTissue>, mode: &str) -> PyResult<PySpectrum> {
    let t = tissue.tissue.clone();
    drop(tissue);
    let smode = strain_mode(mode)?;
    budget::check(&resources::dense_spectrum(2 * t.n_vertices() as u64))?;
    let s = detached(py, || {
        let s = Spectrum::compute(&t, smode, &SpectrumOptions::default())
            .map_err(|e| Error::rheology("", &e))?;
        if let Some(i) = s.eigenvalues.iter().position(|x| !x.is_finite()) {
            return Err(Error::Runtime(format!(
                "spectrum: eigenvalue {i} is {}",
                s.eigenvalues[i]
            )));
        }
        Ok(s)
    })?;
    let (w, cum) = s.dos();
    let (tau, weight): (Vec<f64>, Vec<f64>) = s.relaxation_spectrum().into_iter().unzip();
    Ok(PySpectrum {
        eigenvalues: vec1(py, s.eigenvalues.clone()).unbind(),
        dos: PyTuple::new(py, [vec1(py, w), vec1(py, cum)])?.unbind(),
        relaxation_spectrum: PyTuple::new(py, [vec1(py, tau), vec1(py, weight)])?.unbind(),
        spectrum: s,
    })
}

/// The Hessian ``d2E/dr dr`` (``K A0``) in compressed-column form:
/// ``(data, indices, indptr, n)`` with degrees of freedom ordered
/// ``x0, y0, x1, y1, ...``, and the force-strain coupling ``Xi`` of
/// ``mode`` (``K A0^{3/2}``). Use ``vertexrheo.hessian`` for a
/// ``scipy.sparse`` matrix.
#[pyfunction]
#[pyo3(signature = (tissue, mode = "shear"))]
pub fn hessian_csc<'py>(
    py: Python<'py>,
    tissue: PyRef<'py, PyTissue>,
    mode: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let t = tissue.tissue.clone();
    drop(tissue);
    let smode = strain_mode(mode)?;
    let sd = detached(py, || Ok(vertexrheo::model::second_derivatives(&t, smode)))?;
    let h = sd.hessian;
    let data = vec1(py, h.values);
    let indices = ints(py, h.row_idx.into_iter().map(|x| x as i64));
    let indptr = ints(py, h.col_ptr.into_iter().map(|x| x as i64));
    let n = h.n.into_pyobject(py)?.into_any();
    let xi = vec1(py, sd.xi);
    PyTuple::new(
        py,
        [
            data.into_any(),
            indices.into_any(),
            indptr.into_any(),
            n,
            xi.into_any(),
        ],
    )
}

/// Closed forms for the hexagonal tiling (``vertexrheo theory``): ``p_c``,
/// affine and relaxed shear moduli, ``alpha``, Murisic's ``E2``, the bulk
/// modulus and the exact SLS of the hexagonal solid, as a dict (moduli in
/// ``K A0``, rates in ``K A0/gamma``).
#[pyfunction]
#[pyo3(signature = (p0 = ModelParams::default().p0, *, gamma = None, k = ModelParams::default().k, a0 = ModelParams::default().a0, predeform = None))]
pub fn theory<'py>(
    py: Python<'py>,
    p0: f64,
    gamma: Option<f64>,
    k: f64,
    a0: f64,
    predeform: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    for (name, v) in [("p0", p0), ("k", k), ("a0", a0)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::Value(format!("{name} = {v} must be finite and > 0")).into());
        }
    }
    let pre = predeform
        .map(|s| Predeformation::parse(s).map_err(|e| Error::Value(format!("predeform: {e}"))))
        .transpose()?;
    let gamma = gamma.unwrap_or(ModelParams::default().gamma);
    let r = attached(|| {
        vertexrheo::theory::theory_report(p0, gamma, k, a0, pre).map_err(|e| Error::input("", &e))
    })?;
    to_py(py, &r)
}
