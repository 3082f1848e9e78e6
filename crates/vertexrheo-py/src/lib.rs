//! Python bindings of the vertexrheo library: the extension module
//! `vertexrheo._core`, re-exported by the Python package `vertexrheo`
//! (`python/vertexrheo/`). Every function releases the GIL while it
//! computes (long ones can be stopped with Ctrl-C: [`interrupt`]), checks
//! sizes against a memory budget first ([`budget`]), catches panics ([`errors::InternalError`]) and raises the
//! library's one-line messages as Python exceptions.

mod arrays;
mod budget;
mod errors;
mod fit;
mod interrupt;
mod protocols;
mod rheology;
mod study;
mod tissue;

use pyo3::prelude::*;

/// The compiled core of the `vertexrheo` package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "ConvergenceError",
        py.get_type::<errors::ConvergenceError>(),
    )?;
    m.add("InternalError", py.get_type::<errors::InternalError>())?;
    m.add("FORCE_TOLERANCE", vertexrheo::rheology::FORCE_TOLERANCE)?;
    m.add_class::<tissue::PyTissue>()?;
    m.add_class::<rheology::PySweep>()?;
    m.add_class::<rheology::PySpectrum>()?;
    m.add_class::<fit::PyFit>()?;
    m.add_function(wrap_pyfunction!(tissue::hexagonal, m)?)?;
    m.add_function(wrap_pyfunction!(tissue::disordered, m)?)?;
    m.add_function(wrap_pyfunction!(rheology::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(rheology::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(protocols::step_strain, m)?)?;
    m.add_function(wrap_pyfunction!(protocols::creep, m)?)?;
    m.add_function(wrap_pyfunction!(rheology::hessian_csc, m)?)?;
    m.add_function(wrap_pyfunction!(rheology::theory, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit, m)?)?;
    m.add_function(wrap_pyfunction!(study::run_study, m)?)?;
    m.add_function(wrap_pyfunction!(budget::set_memory_limit, m)?)?;
    m.add_function(wrap_pyfunction!(budget::memory_limit, m)?)?;
    m.add_function(wrap_pyfunction!(panic_for_tests, m)?)?;
    Ok(())
}

/// Panic inside the library boundary (for the test that no panic reaches
/// Python: it must arrive as `vertexrheo.InternalError`).
#[pyfunction]
#[pyo3(name = "_panic_for_tests")]
fn panic_for_tests(py: Python<'_>) -> PyResult<()> {
    errors::detached(py, || -> errors::Result<()> {
        panic!("deliberate test panic")
    })
}
