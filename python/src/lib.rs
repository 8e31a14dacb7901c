//! nadare from Python: the crate's library behind numpy arrays, no second
//! implementation of anything. `velocities`, the scene tables and the
//! errors here; running in `run.rs`, reading a run's output in `read.rs`.

mod read;
mod run;

use nadare::driver::{Simulation, INITIAL_OVERLAP_LIMIT};
use nadare::scenes::{Scene, PRESETS};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ffi::CString;
use std::path::Path;

pyo3::create_exception!(
    nadare,
    Error,
    PyValueError,
    "What nadare refuses or cannot do, with the command line's message: the file, key or row to fix."
);

/// A library error as `nadare.Error`, its message the command line's.
pub(crate) fn error(e: nadare::Error) -> PyErr {
    Error::new_err(e.to_string())
}

/// Runs `work` with the GIL released, a panic (a bug in nadare, never
/// bad input) coming back as a `RuntimeError` instead of unwinding into
/// Python.
pub(crate) fn released<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)))
        .map_err(|p| {
            let what = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            PyRuntimeError::new_err(format!("nadare: internal error (a bug; please report it): {what}"))
        })
}

/// A Python `UserWarning` with `message`, pointing `stack` frames up (1:
/// the caller; 2: its caller, past the package's Python wrapper).
pub(crate) fn warn(py: Python<'_>, message: &str, stack: i32) -> PyResult<()> {
    let text = CString::new(message.replace('\0', " ")).expect("no NUL left");
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, stack)
}

/// An (N, 3) array from rows of three.
pub(crate) fn rows<'py>(py: Python<'py>, rows: &[[f64; 3]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), 3), flat)
        .expect("three columns a row")
        .into_pyarray(py)
}

/// Forces and velocities of the spheres at `positions` (N, 3) with `radii`
/// (N,), SI, in the scene's frame (`top` holds z = 0, `side` x = 0), for
/// the scene in `scene` (TOML text as a scene file holds it; its
/// `[initial]` starter is not placed, its `radius` stays the reference of
/// `contact.alpha`). Returns `(forces, velocities)`, each (N, 3): what
/// `nadare velocities` computes, bit for bit.
#[pyfunction]
fn velocities<'py>(
    py: Python<'py>,
    scene: String,
    positions: PyReadonlyArray2<'py, f64>,
    radii: PyReadonlyArray1<'py, f64>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let p = positions.as_array();
    if p.ncols() != 3 {
        return Err(Error::new_err(format!("positions: shape {:?}; need (N, 3)", p.shape())));
    }
    let positions: Vec<[f64; 3]> = p.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
    let radii = radii.as_array().to_vec();
    let (warnings, result) = released(py, move || {
        let scene = Scene::with_particles(&scene, Path::new("<scene>"), positions, radii)?;
        let mut warnings = scene.warnings.clone();
        if scene.config.units.reduced {
            warnings.push(
                "units.reduced = true: positions and radii are taken in SI (m), not in radii, and the results are SI"
                    .into(),
            );
        }
        let overlap = scene.initial_overlap();
        if overlap > INITIAL_OVERLAP_LIMIT {
            warnings.push(format!(
                "the spheres overlap each other or the slope by up to {overlap:.3} radii; evaluating them anyway"
            ));
        }
        let (obs, _) = Simulation::new(&scene).observe_checked()?;
        Ok::<_, nadare::Error>((warnings, (obs.force, obs.velocity)))
    })?
    .map_err(error)?;
    for w in &warnings {
        warn(py, w, 2)?;
    }
    Ok((rows(py, &result.0), rows(py, &result.1)))
}

/// The built-in scenes (`nadare presets`): name -> their parameters, and
/// `scene`, the TOML text a run of it parses.
#[pyfunction]
fn presets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let all = PyDict::new(py);
    for p in PRESETS {
        let scene = Scene::preset(p.name).map_err(error)?;
        let a = scene.config.initial.radius;
        let (starter, fraction) = scene.starter().unwrap_or_else(|| ("file".into(), f64::NAN));
        let d = PyDict::new(py);
        d.set_item("reading", p.reading.map(|r| r.name()))?;
        d.set_item("radius", a)?;
        d.set_item("count", scene.initial.len())?;
        d.set_item("starter", starter)?;
        d.set_item("fraction", fraction)?;
        d.set_item("alpha", scene.physics.alpha(a))?;
        d.set_item("t_end", scene.t_end)?;
        d.set_item("flow_times", scene.t_end / scene.flow_time())?;
        d.set_item("integrator", scene.integrator.name)?;
        d.set_item("description", p.summary)?;
        d.set_item("scene", p.text)?;
        all.set_item(p.name, d)?;
    }
    Ok(all)
}

/// The integrators a scene's `integrator.kind` accepts, as
/// `nadare integrators` lists them.
#[pyfunction]
fn integrators() -> Vec<&'static str> {
    nadare::integrators::REGISTRY.iter().map(|s| s.name).collect()
}

#[pymodule]
fn _nadare(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(velocities, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(integrators, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::resume, m)?)?;
    m.add_function(wrap_pyfunction!(read::read_frames, m)?)?;
    m.add_function(wrap_pyfunction!(read::summary, m)?)?;
    m.add_function(wrap_pyfunction!(read::analyze, m)?)?;
    Ok(())
}
