//! numpy arrays out of Rust vectors without copying the data: the vector's
//! buffer becomes the array's (numpy frees it through the Rust allocator).

use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;

/// `Vec<[f64; N]>` as a flat `Vec<f64>`, reusing the allocation.
fn flatten<const N: usize>(v: Vec<[f64; N]>) -> Vec<f64> {
    let mut v = std::mem::ManuallyDrop::new(v);
    let (ptr, len, cap) = (v.as_mut_ptr(), v.len(), v.capacity());
    // SAFETY: `[f64; N]` has the size of N f64 and the alignment of f64, so
    // the allocation of `cap` arrays is that of `N * cap` f64 values, of
    // which the first `N * len` are initialised.
    unsafe { Vec::from_raw_parts(ptr.cast::<f64>(), N * len, N * cap) }
}

/// A 1-D float64 array owning `v`.
pub fn vec1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A 1-D int64 array.
pub fn ints<'py>(py: Python<'py>, v: impl IntoIterator<Item = i64>) -> Bound<'py, PyArray1<i64>> {
    PyArray1::from_vec(py, v.into_iter().collect())
}

/// An `(n, 2)` float64 array owning `v`.
pub fn vec2<'py>(py: Python<'py>, v: Vec<[f64; 2]>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len();
    PyArray1::from_vec(py, flatten(v)).reshape([n, 2])
}

/// A `(2, 2)` float64 array.
pub fn mat2<'py>(py: Python<'py>, m: [[f64; 2]; 2]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    vec2(py, m.to_vec())
}

/// An `(n, 2, 2)` float64 array owning `v`.
pub fn mats<'py>(py: Python<'py>, v: Vec<[[f64; 2]; 2]>) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let n = v.len();
    let flat: Vec<[f64; 4]> = v
        .into_iter()
        .map(|m| [m[0][0], m[0][1], m[1][0], m[1][1]])
        .collect();
    PyArray1::from_vec(py, flatten(flat)).reshape([n, 2, 2])
}

/// A JSON value as the Python object `json.loads` makes of it.
pub fn json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| {
        PyErr::from(crate::errors::Error::Panic(format!(
            "result not serialisable: {e}"
        )))
    })?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Any serialisable value as a Python object (via JSON).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(v).map_err(|e| {
        PyErr::from(crate::errors::Error::Panic(format!(
            "result not serialisable: {e}"
        )))
    })?;
    json(py, &v)
}
