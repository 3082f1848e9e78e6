//! The protocols beyond small oscillations from Python: step strain and
//! creep (``vertexrheo step``, ``vertexrheo creep``), with their exact
//! linear responses.

use crate::arrays::vec1;
use crate::budget;
use crate::errors::{detached, Error, Result};
use crate::interrupt::interruptible;
use crate::tissue::{strain_mode, PyTissue};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vertexrheo::geometry::StrainMode;
use vertexrheo::resources;
use vertexrheo::rheology::{
    creep_compliance_discrete, creep_stoppable, relaxation_modulus, relaxation_modulus_discrete,
    require_force_free, step_strain_stoppable, CreepEnd, CreepParams, Retardation, Spectrum,
    SpectrumOptions, StepStrainParams, FORCE_TOLERANCE,
};
use vertexrheo::t1::T1Event;
use vertexrheo::tissue::Tissue;

/// The exact linear response of a protocol at sample `steps` of time step
/// `dt`: `(times, f(spectrum, steps, times))`.
fn linear_response(
    py: Python<'_>,
    t: &Tissue,
    mode: StrainMode,
    dt: f64,
    steps: Vec<usize>,
    f: impl FnOnce(&Spectrum, &[usize], &[f64]) -> Result<Vec<f64>> + Send,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    budget::check(&resources::dense_spectrum(2 * t.n_vertices() as u64))?;
    detached(py, || {
        require_force_free(t, FORCE_TOLERANCE).map_err(|e| Error::rheology("", &e))?;
        let s = Spectrum::compute(t, mode, &SpectrumOptions::default())
            .map_err(|e| Error::rheology("", &e))?;
        let times: Vec<f64> = steps.iter().map(|&n| n as f64 * dt).collect();
        let v = f(&s, &steps, &times)?;
        Ok((times, v))
    })
}

/// T1 transitions that changed the topology up to each time.
fn t1_counts(times: &[f64], events: &[T1Event]) -> Vec<i64> {
    times
        .iter()
        .map(|&time| {
            events
                .iter()
                .filter(|e| e.changed_topology() && e.time <= time)
                .count() as i64
        })
        .collect()
}

/// Refuse `discrete` with the time method, and an unknown method.
fn check_method(method: &str, discrete: bool) -> PyResult<()> {
    if !matches!(method, "time" | "linear") {
        return Err(Error::Value(format!(
            "unknown method '{method}' (expected time or linear)"
        ))
        .into());
    }
    if discrete && method != "linear" {
        return Err(Error::Value("discrete=True applies to method=\"linear\" only".into()).into());
    }
    Ok(())
}

/// The result dict: `time`, the series under `name`, `t1_events` and
/// `method`; a non-finite value is an error naming it (`what` at `t`).
fn result<'py>(
    py: Python<'py>,
    (command, what, name): (&str, &str, &str),
    time: Vec<f64>,
    values: Vec<f64>,
    t1s: Vec<i64>,
    (method, discrete): (&str, bool),
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        return Err(Error::Runtime(format!(
            "{command}: {what} at t = {:e} is {}",
            time[i], values[i]
        ))
        .into());
    }
    let d = PyDict::new(py);
    d.set_item("time", vec1(py, time))?;
    d.set_item(name, vec1(py, values))?;
    d.set_item("t1_events", numpy::PyArray1::from_vec(py, t1s))?;
    let label = match (method, discrete) {
        ("linear", true) => "linear-discrete",
        ("linear", false) => "linear",
        _ => "time",
    };
    d.set_item("method", label)?;
    Ok(d)
}

/// Step strain (``vertexrheo step``): an affine step to ``strain`` at
/// ``t = 0``, then relaxation at fixed box, T1 transitions allowed unless
/// ``t1=False``.
///
/// Returns a dict of float64 arrays ``time`` (``gamma0/(K A0)``) and
/// ``relaxation_modulus`` (``G(t) = (sigma(t) - sigma_0)/strain``, ``K
/// A0``), an int64 array ``t1_events`` (T1s performed up to each time) and
/// ``method``. ``method="linear"``: the exact ``G(t) = G_eq + sum g_n
/// exp(-t/tau_n)`` from the relaxation spectrum, with ``discrete=True`` the
/// exact response of the time-stepping scheme. Ctrl-C stops the time
/// method within 1000 steps (``KeyboardInterrupt``).
#[pyfunction]
#[pyo3(signature = (tissue, strain = StepStrainParams::default().strain, *, mode = "shear", t_max = StepStrainParams::default().t_max, points = StepStrainParams::default().points, dt = StepStrainParams::default().dt, method = "time", discrete = false, t1 = true))]
#[allow(clippy::too_many_arguments)]
pub fn step_strain<'py>(
    py: Python<'py>,
    tissue: PyRef<'_, PyTissue>,
    strain: f64,
    mode: &str,
    t_max: f64,
    points: usize,
    dt: f64,
    method: &str,
    discrete: bool,
    t1: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let t = tissue.tissue.clone();
    drop(tissue);
    let smode = strain_mode(mode)?;
    let p = StepStrainParams {
        strain,
        t_max,
        points,
        dt,
        t1: t1.then(vertexrheo::t1::T1Params::default),
    };
    p.validate().map_err(|e| Error::rheology("", &e))?;
    check_method(method, discrete)?;
    let (time, g, t1s) = if method == "time" {
        budget::check(&resources::tissue(
            t.n_cells() as u64,
            "the step-strain protocol",
        ))?;
        let r = interruptible(py, |cancel| {
            require_force_free(&t, FORCE_TOLERANCE).map_err(|e| Error::rheology("", &e))?;
            let stop = || cancel.requested();
            step_strain_stoppable(&t, smode, &p, &stop).map_err(|e| Error::rheology("", &e))
        })?;
        let t1s = t1_counts(&r.time, &r.t1_events);
        (r.time, r.relaxation_modulus, t1s)
    } else {
        let (times, g) =
            linear_response(py, &t, smode, p.dt, p.sample_steps(), |s, steps, times| {
                Ok(if discrete {
                    relaxation_modulus_discrete(s, p.dt, steps)
                } else {
                    relaxation_modulus(s, times)
                })
            })?;
        let n = times.len();
        (times, g, vec![0; n])
    };
    result(
        py,
        ("step", "relaxation modulus", "relaxation_modulus"),
        time,
        g,
        t1s,
        (method, discrete),
    )
}

/// Creep under an imposed stress (``vertexrheo creep``): the box strain is
/// chosen at every step so that the stress stays ``stress`` (``S0``, ``K
/// A0``) above the reference state's; T1 transitions allowed unless
/// ``t1=False``; the run ends early when ``|strain| > strain_max``.
///
/// Returns a dict of float64 arrays ``time`` (``gamma0/(K A0)``),
/// ``compliance`` (``J(t) = e(t)/S0``, ``1/(K A0)``) and ``strain``, an
/// int64 array ``t1_events`` (T1s performed up to each time), ``method``
/// and ``end`` (``"completed"`` or ``"strain-limit"``; ``None`` for the
/// linear method). ``method="linear"``: the exact ``J(t)`` of the
/// retardation spectrum, with ``discrete=True`` the exact response of the
/// time-stepping scheme. Ctrl-C stops the time method within 1000 steps
/// (``KeyboardInterrupt``).
#[pyfunction]
#[pyo3(signature = (tissue, stress = CreepParams::default().stress, *, mode = "shear", t_max = CreepParams::default().t_max, points = CreepParams::default().points, dt = CreepParams::default().dt, strain_max = CreepParams::default().strain_max, method = "time", discrete = false, t1 = true))]
#[allow(clippy::too_many_arguments)]
pub fn creep<'py>(
    py: Python<'py>,
    tissue: PyRef<'_, PyTissue>,
    stress: f64,
    mode: &str,
    t_max: f64,
    points: usize,
    dt: f64,
    strain_max: f64,
    method: &str,
    discrete: bool,
    t1: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let t = tissue.tissue.clone();
    drop(tissue);
    let smode = strain_mode(mode)?;
    let p = CreepParams {
        stress,
        t_max,
        points,
        dt,
        strain_max,
        t1: t1.then(vertexrheo::t1::T1Params::default),
        ..CreepParams::default()
    };
    p.validate().map_err(|e| Error::rheology("", &e))?;
    check_method(method, discrete)?;
    let (time, j, t1s, end) = if method == "time" {
        budget::check(&resources::tissue(t.n_cells() as u64, "the creep protocol"))?;
        let r = interruptible(py, |cancel| {
            require_force_free(&t, FORCE_TOLERANCE).map_err(|e| Error::rheology("", &e))?;
            let stop = || cancel.requested();
            creep_stoppable(&t, smode, &p, &stop).map_err(|e| Error::rheology("", &e))
        })?;
        let t1s = t1_counts(&r.time, &r.t1_events);
        (r.time, r.compliance, t1s, Some(r.end))
    } else {
        let (times, j) =
            linear_response(py, &t, smode, p.dt, p.sample_steps(), |s, steps, times| {
                if discrete {
                    return Ok(creep_compliance_discrete(s, p.dt, steps));
                }
                let r = Retardation::of(s).map_err(|e| Error::rheology("", &e))?;
                Ok(times.iter().map(|&t| r.compliance(t)).collect())
            })?;
        let n = times.len();
        (times, j, vec![0; n], None)
    };
    let strain: Vec<f64> = j.iter().map(|x| x * p.stress).collect();
    let d = result(
        py,
        ("creep", "compliance", "compliance"),
        time,
        j,
        t1s,
        (method, discrete),
    )?;
    d.set_item("strain", vec1(py, strain))?;
    d.set_item(
        "end",
        end.map(|e| match e {
            CreepEnd::Completed => "completed",
            CreepEnd::StrainLimit => "strain-limit",
        }),
    )?;
    Ok(d)
}
