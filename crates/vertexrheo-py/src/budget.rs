//! The memory budget of the package: every call that allocates in
//! proportion to a size the caller chose (building a tiling, a sweep, a
//! spectrum, the Hessian, a study) estimates its memory first and raises
//! `MemoryError` with the CLI's one-line message when the estimate is above
//! the budget, before allocating. The default budget is the CLI's (a share
//! of this machine's memory); `vertexrheo.set_memory_limit` changes it for
//! the process, as `vertexrheo --memory-limit` does for one command.

use crate::errors::{Error, Result};
use pyo3::prelude::*;
use std::sync::RwLock;
use vertexrheo::resources::{parse_size, Estimate, MemoryBudget};

/// `None`: the machine's budget.
static LIMIT: RwLock<Option<MemoryBudget>> = RwLock::new(None);

const HINT: &str = "raise it with vertexrheo.set_memory_limit";

/// The budget in force.
pub fn budget() -> MemoryBudget {
    let explicit = LIMIT.read().map(|l| l.clone()).unwrap_or(None);
    explicit.unwrap_or_else(|| MemoryBudget::machine().with_hint(HINT))
}

/// Refuse `estimate` if it is above the budget.
pub fn check(estimate: &Estimate) -> Result<()> {
    budget()
        .check(estimate)
        .map_err(|e| Error::Memory(e.to_string()))
}

/// Set the memory budget of this process's vertexrheo calls.
///
/// Parameters
/// ----------
/// limit : int or str or None
///     Bytes (``2_000_000_000``), or a size as the CLI's ``--memory-limit``
///     takes it (``"16G"``, ``"500 MB"``, ``"2GiB"``); ``None`` restores the
///     default (a share of this machine's memory).
#[pyfunction]
#[pyo3(signature = (limit))]
pub fn set_memory_limit(limit: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
    let new = match limit {
        None => None,
        Some(v) => {
            let bytes = if let Ok(n) = v.extract::<u64>() {
                n
            } else if let Ok(s) = v.extract::<String>() {
                parse_size(&s).map_err(|e| Error::Value(format!("memory limit: {e}")))?
            } else {
                return Err(Error::Value(
                    "memory limit: expected a number of bytes, a size such as \"16G\", or None"
                        .into(),
                )
                .into());
            };
            if bytes == 0 {
                return Err(Error::Value("memory limit: must be > 0 bytes".into()).into());
            }
            Some(MemoryBudget::bytes(bytes, "vertexrheo.set_memory_limit").with_hint(HINT))
        }
    };
    *LIMIT
        .write()
        .map_err(|_| Error::Runtime("memory limit: lock poisoned".into()))? = new;
    Ok(())
}

/// The memory budget in bytes (see ``set_memory_limit``).
#[pyfunction]
pub fn memory_limit() -> u64 {
    budget().limit
}
