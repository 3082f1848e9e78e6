//! Errors: every library error becomes a Python exception with the one-line
//! message the CLI prints (without its `error: ` prefix), and no panic
//! reaches Python.
//!
//! | library error | Python exception |
//! |---|---|
//! | bad parameter, option, input data, file content | `ValueError` |
//! | a file that cannot be read or written | `OSError` (`FileNotFoundError`, `PermissionError`, ...) |
//! | a minimiser or iteration that does not converge | `vertexrheo.ConvergenceError` (a `RuntimeError`) |
//! | a request whose memory estimate is above the budget ([`crate::budget`]) | `MemoryError` |
//! | a numerical failure (non-finite result, factorisation) | `RuntimeError` |
//! | a panic (a bug) | `vertexrheo.InternalError` (a `RuntimeError`) |

use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyIsADirectoryError, PyMemoryError, PyOSError,
    PyPermissionError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use vertexrheo::rheology::RheologyError;
use vertexrheo::solvers::{FireError, RelaxError};

pyo3::create_exception!(
    vertexrheo,
    ConvergenceError,
    PyRuntimeError,
    "A minimiser or iteration did not converge (FIRE, Newton polishing, the Krylov recurrence)."
);
pyo3::create_exception!(
    vertexrheo,
    InternalError,
    PyRuntimeError,
    "An internal error of vertexrheo (a bug: please report it with the message)."
);

/// An error on its way to Python (plain data, so that it crosses
/// `allow_threads`).
#[derive(Debug)]
pub enum Error {
    /// `ValueError`.
    Value(String),
    /// `OSError` of this kind.
    Os(std::io::ErrorKind, String),
    /// `vertexrheo.ConvergenceError`.
    Convergence(String),
    /// `RuntimeError`.
    Runtime(String),
    /// `MemoryError`: a size above the memory budget.
    Memory(String),
    /// `vertexrheo.InternalError`.
    Panic(String),
    /// An exception raised by Python code (e.g. `KeyboardInterrupt`).
    Py(PyErr),
}

pub type Result<T> = std::result::Result<T, Error>;

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        use std::io::ErrorKind as K;
        match e {
            Error::Value(m) => PyValueError::new_err(m),
            Error::Os(kind, m) => match kind {
                K::NotFound => PyFileNotFoundError::new_err(m),
                K::PermissionDenied => PyPermissionError::new_err(m),
                K::AlreadyExists => PyFileExistsError::new_err(m),
                K::IsADirectory => PyIsADirectoryError::new_err(m),
                _ => PyOSError::new_err(m),
            },
            Error::Convergence(m) => ConvergenceError::new_err(m),
            Error::Runtime(m) => PyRuntimeError::new_err(m),
            Error::Memory(m) => PyMemoryError::new_err(m),
            Error::Panic(m) => InternalError::new_err(format!("internal error (a bug): {m}")),
            Error::Py(e) => e,
        }
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error::Py(e)
    }
}

/// The CLI's one line for an error: the chain of causes joined by `: `,
/// each left out when the text so far already contains it, newlines folded.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = String::new();
    let mut cause = Some(e);
    while let Some(c) = cause {
        let text = c.to_string().replace('\n', " ");
        let text = text.trim();
        if !text.is_empty() && !line.contains(text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(text);
        }
        cause = c.source();
    }
    line
}

/// `context: one_line(e)` (the CLI's `.context(...)`), or `one_line(e)`.
fn with_context(context: &str, e: &(dyn std::error::Error + 'static)) -> String {
    let l = one_line(e);
    if context.is_empty() {
        l
    } else {
        format!("{context}: {l}")
    }
}

/// The first I/O error in the chain of causes.
fn io_kind(e: &(dyn std::error::Error + 'static)) -> Option<std::io::ErrorKind> {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            return Some(io.kind());
        }
        cause = c.source();
    }
    None
}

impl Error {
    /// `ValueError`, or `OSError` when an I/O error is among the causes.
    pub fn input(context: &str, e: &(dyn std::error::Error + 'static)) -> Error {
        let m = with_context(context, e);
        match io_kind(e) {
            Some(k) => Error::Os(k, m),
            None => Error::Value(m),
        }
    }

    /// A rheology error: Krylov or Lanczos non-convergence is a `ConvergenceError`,
    /// numerical failures `RuntimeError`, the rest bad input (`ValueError`).
    pub fn rheology(context: &str, e: &RheologyError) -> Error {
        let m = with_context(context, e);
        match e {
            RheologyError::NotConverged { .. } | RheologyError::LanczosNotConverged { .. } => {
                Error::Convergence(m)
            }
            RheologyError::Factorisation(_)
            | RheologyError::Eigen(_)
            | RheologyError::NonFinite(_)
            | RheologyError::Interrupted => Error::Runtime(m),
            _ => Error::Value(m),
        }
    }

    /// A relaxation error: bad parameters are a `ValueError`, every other
    /// failure of the minimisers a `ConvergenceError`.
    pub fn relax(context: &str, e: &RelaxError) -> Error {
        let m = with_context(context, e);
        match e {
            RelaxError::Fire(FireError::BadParams(_)) => Error::Value(m),
            RelaxError::Stopped { .. } => Error::Runtime(m),
            _ => Error::Convergence(m),
        }
    }
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_string()
    }
}

/// Run `f`, turning a panic into [`Error::Panic`].
pub fn guarded<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(Error::Panic(panic_text(p))))
}

/// Run `f` without the GIL (other Python threads go on), panics caught.
pub fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T> + Send) -> PyResult<T> {
    py.allow_threads(|| guarded(f)).map_err(PyErr::from)
}

/// Run `f` holding the GIL, panics caught.
pub fn attached<T>(f: impl FnOnce() -> Result<T>) -> PyResult<T> {
    guarded(f).map_err(PyErr::from)
}
