//! Long calls that Ctrl-C can stop: the computation runs on a worker
//! thread with the GIL released, the calling thread polls Python's signal
//! handlers every 100 ms, and on a signal a flag the computation watches is
//! set ([`Cancel`]: a FIRE observer, a study observer, or a plain
//! predicate for the rheology sweeps). The computation stops at its next
//! check (a FIRE iteration, a frequency, a stress sample, a study point),
//! is waited for, and the signal's exception (`KeyboardInterrupt`) is
//! raised. A study keeps the points it finished.

use crate::errors::{guarded, Error, Result};
use pyo3::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::time::Duration;
use vertexrheo::solvers::{FireObserver, FireStatus, NewtonStatus};
use vertexrheo::tissue::Tissue;
use vertexrheo_study::StudyObserver;

/// The flag set when a signal arrived: observers that stop on it.
#[derive(Clone, Copy)]
pub struct Cancel<'a>(pub &'a AtomicBool);

impl Cancel<'_> {
    /// A signal arrived: stop.
    pub fn requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl FireObserver for Cancel<'_> {
    fn observe(&mut self, _tissue: &Tissue, _status: &FireStatus) -> ControlFlow<()> {
        if self.requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    fn polish_step(&mut self, _status: &NewtonStatus) -> ControlFlow<()> {
        if self.requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

impl StudyObserver for Cancel<'_> {
    fn stop_requested(&self) -> bool {
        self.requested()
    }
}

/// Run `f` on a worker thread with the GIL released while the calling
/// thread checks for pending signals (Ctrl-C) every 100 ms. On a signal the
/// flag handed to `f` ([`Cancel`]) is set, `f` (which must watch it) is waited for, and
/// the signal's exception (`KeyboardInterrupt`) is raised.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(Cancel<'_>) -> Result<T> + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let (tx, mut rx) = std::sync::mpsc::channel();
    std::thread::scope(|s| {
        let flag = &cancel;
        s.spawn(move || {
            let _ = tx.send(guarded(|| f(Cancel(flag))));
        });
        loop {
            // the receiver is not `Sync`: move it in and out of the closure
            let (r, back) = py.allow_threads(move || {
                let r = rx.recv_timeout(Duration::from_millis(100));
                (r, rx)
            });
            rx = back;
            match r {
                Ok(result) => return result.map_err(PyErr::from),
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        cancel.store(true, Ordering::Relaxed);
                        py.allow_threads(move || {
                            let _ = rx.recv();
                        });
                        return Err(e);
                    }
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(
                        Error::Panic("the worker thread ended without a result".into()).into(),
                    )
                }
            }
        }
    })
}
