//! Viscoelastic fits.

use crate::arrays::to_py;
use crate::errors::{detached, Error, Result};
use crate::rheology::complex_array;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vertexrheo::fit::{CsvProblem, FitResult, ModelSpec, ModuliData};

/// The data of a fit, checked as the CLI checks a moduli CSV file (finite
/// values, positive and strictly increasing frequencies); errors name the
/// array element.
fn moduli_data(omega: Vec<f64>, storage: Vec<f64>, loss: Vec<f64>) -> Result<ModuliData> {
    if omega.len() != storage.len() || omega.len() != loss.len() {
        return Err(Error::Value(format!(
            "omega, storage and loss need the same length (got {}, {} and {})",
            omega.len(),
            storage.len(),
            loss.len()
        )));
    }
    if omega.is_empty() {
        return Err(Error::Value(format!("fit: {}", CsvProblem::NoRows)));
    }
    let bad = |name: &str, i: usize, p: CsvProblem| Error::Value(format!("fit: {name}[{i}]: {p}"));
    for (name, v) in [("omega", &omega), ("storage", &storage), ("loss", &loss)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(bad(
                name,
                i,
                CsvProblem::NotFinite {
                    column: name.into(),
                    text: v[i].to_string(),
                },
            ));
        }
    }
    for i in 0..omega.len() {
        if omega[i] <= 0.0 {
            return Err(bad("omega", i, CsvProblem::NonPositiveFrequency(omega[i])));
        }
        if i > 0 && omega[i] <= omega[i - 1] {
            return Err(bad(
                "omega",
                i,
                CsvProblem::NotIncreasing(omega[i], omega[i - 1]),
            ));
        }
    }
    Ok(ModuliData {
        omega,
        storage,
        loss,
    })
}

/// A fitted viscoelastic model (``vertexrheo fit``).
///
/// Attributes: ``model`` (e.g. ``"sls"``, ``"maxwell:3"``), ``parameters``
/// (dict: the paper's names ``E1, E2, eta1, ...``; ``E0`` the parallel
/// spring of ``maxwell:N``; ``V1, alpha`` the springpot of ``fractional``;
/// ``eta_inf`` the parallel dashpot of ``jeffreys`` and
/// ``burgers-jeffreys``; ``E`` in ``K A0``, ``eta`` and ``eta_inf`` in
/// ``gamma``), ``errors`` (standard errors,
/// the same keys; ``None`` where ``J^T J`` is singular), ``timescales``
/// (``tauK = etaK/EK``, ``gamma/(K A0)``), ``aic``, ``bic``,
/// ``quality`` (rms relative residual per channel and loss-peak error,
/// ``good`` when all three are at most 0.05), ``rms_log_residual``, ``converged``, ``termination``,
/// ``n_points``,
/// ``candidates`` (the models compared by an automatic choice).
/// Calling it, ``fit(omega)``, gives the model's complex modulus
/// ``G' + i G''`` (complex128).
#[pyclass(module = "vertexrheo", name = "FitResult", frozen)]
pub struct PyFit {
    result: FitResult,
}

#[pymethods]
impl PyFit {
    #[getter]
    fn model(&self) -> &str {
        &self.result.model
    }
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.result.parameters.0 {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
    #[getter]
    fn errors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.result.stderr.0 {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
    #[getter]
    fn timescales<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.result.timescales.0 {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
    #[getter]
    fn aic(&self) -> f64 {
        self.result.aic
    }
    #[getter]
    fn bic(&self) -> f64 {
        self.result.bic
    }
    #[getter]
    fn rms_log_residual(&self) -> f64 {
        self.result.rms_log_residual
    }
    /// ``{"storage": ..., "loss": ..., "peak": ..., "good": ...}``: rms
    /// relative residual per channel on the scale ``|G*|``, the relative
    /// error of the loss peak height, and whether all three are within the
    /// threshold (0.05).
    #[getter]
    fn quality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.result.quality)
    }
    #[getter]
    fn converged(&self) -> bool {
        self.result.converged
    }
    #[getter]
    fn termination(&self) -> &str {
        &self.result.termination
    }
    #[getter]
    fn n_points(&self) -> usize {
        self.result.n_points
    }
    #[getter]
    fn candidates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.result.candidates)
    }
    /// The result as the CLI's JSON object (a dict).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.result)
    }
    /// ``G*(omega) = G' + i G''`` of the fitted model (complex128).
    fn __call__<'py>(&self, py: Python<'py>, omega: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        let g: Vec<(f64, f64)> = omega.iter().map(|&w| self.result.modulus(w)).collect();
        complex_array(py, &g)
    }
    fn __repr__(&self) -> String {
        let p: Vec<String> = self
            .result
            .parameters
            .0
            .iter()
            .map(|(k, v)| format!("{k}={v:.4e}"))
            .collect();
        format!(
            "<vertexrheo.FitResult {} {}, bic {:.3}>",
            self.result.model,
            p.join(" "),
            self.result.bic
        )
    }
}

/// Fit a viscoelastic model jointly to ``G'`` and ``G''`` (relative error
/// of ``G*``, both channels on the scale ``|G*|``), as ``vertexrheo fit``.
///
/// Parameters
/// ----------
/// omega, storage, loss : array_like
///     Frequencies (``K A0/gamma``, increasing) and moduli (``K A0``); a
///     ``SweepResult`` may be passed as ``omega`` alone.
/// model : str
///     ``"sls"``, ``"burgers"``, ``"jeffreys"`` (SLS with a parallel
///     dashpot ``eta_inf``), ``"burgers-jeffreys"`` (Burgers with a parallel
///     dashpot), ``"maxwell:N"`` (N elements and a parallel spring),
///     ``"maxwell-fluid:N"``, ``"maxwell:auto"``, ``"fractional"`` or
///     ``"auto"`` (by BIC).
#[pyfunction]
#[pyo3(signature = (omega, storage = None, loss = None, model = "auto"))]
pub fn fit(
    py: Python<'_>,
    omega: &Bound<'_, PyAny>,
    storage: Option<Vec<f64>>,
    loss: Option<Vec<f64>>,
    model: &str,
) -> PyResult<PyFit> {
    let (w, s, l) = match (storage, loss) {
        (Some(s), Some(l)) => (omega.extract::<Vec<f64>>()?, s, l),
        (None, None) => (
            omega.getattr("omega")?.extract()?,
            omega.getattr("storage")?.extract()?,
            omega.getattr("loss")?.extract()?,
        ),
        _ => {
            return Err(Error::Value("give storage and loss, or a SweepResult alone".into()).into())
        }
    };
    let spec: ModelSpec = model.parse().map_err(|e| Error::input("", &e))?;
    let data = moduli_data(w, s, l)?;
    let result = detached(py, || {
        vertexrheo::fit::fit(&data, spec).map_err(|e| Error::input("fit failed", &e))
    })?;
    Ok(PyFit { result })
}
