//! A run folder read back as numpy arrays: its frames, its summary table
//! and what `nadare analyze` measures, by the library's own readers.

use crate::{error, released, rows, warn};
use nadare::analysis::frames::read_frames as frames;
use nadare::rundir::{self, TRAJECTORY};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};

/// A run folder, or the folder of a file in one.
fn folder(path: &Path) -> PathBuf {
    if path.is_file() {
        path.parent().unwrap_or(Path::new(".")).to_path_buf()
    } else {
        path.to_path_buf()
    }
}

/// One dict per complete frame of the run's trajectory (`path`: the run
/// folder or its `trajectory.lammpstrj`): `time` (s), `id` (N,), `radius`
/// (N,), `position`, `velocity` and `force` (N, 3), SI. A frame cut short
/// (a run still writing, or killed) is left out with a warning.
#[pyfunction]
pub(crate) fn read_frames(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyList>> {
    let file = folder(&path).join(TRAJECTORY);
    let (all, skipped) = released(py, move || frames(&file))?.map_err(error)?;
    if let Some(note) = skipped {
        warn(py, &note, 1)?;
    }
    let list = PyList::empty(py);
    for f in all {
        let d = PyDict::new(py);
        d.set_item("time", f.time)?;
        d.set_item("id", PyArray1::from_vec(py, f.id))?;
        d.set_item("radius", PyArray1::from_vec(py, f.radius))?;
        d.set_item("position", rows(py, &f.position))?;
        d.set_item("velocity", rows(py, &f.velocity))?;
        d.set_item("force", rows(py, &f.force))?;
        list.append(d)?;
    }
    Ok(list)
}

/// The columns of the run's `summary.csv` (`path`: the folder or the
/// file), by name: one float array each, a row per frame.
#[pyfunction]
pub(crate) fn summary(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let columns = rundir::read_summary(&folder(&path)).map_err(error)?;
    let d = PyDict::new(py);
    for (name, values) in columns {
        d.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(d)
}

/// A float array of `f` over `items`.
fn column<'py, T>(py: Python<'py>, items: &[T], f: impl Fn(&T) -> f64) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, items.iter().map(f).collect())
}

/// What `nadare analyze` measures in the run folder `path` (or the folder
/// of a file in it), writing its tables and figures to `analysis/` there:
/// `time`, `front_y` (m) and `front_speed` (m/s) per frame; in the top
/// view (and 3D) `head_count` per frame and `heads`, a dict of arrays per
/// frame (`x`, `width`, `tip_y`, `thickness`, `count`); in the side view
/// (and 3D) `side`, a dict of arrays per frame (pile, head, tail, frontal
/// angle and speeds); in 3D on the slope `height` (crest height, where it
/// stands, mean height). Lengths in m.
#[pyfunction]
pub(crate) fn analyze(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let dir = folder(&path);
    let f = released(py, move || nadare::analysis::run::analyze(&dir))?.map_err(error)?;
    if let Some(note) = &f.skipped {
        warn(py, note, 1)?;
    }
    let d = PyDict::new(py);
    d.set_item("frames", f.frames)?;
    d.set_item("spheres", f.spheres)?;
    d.set_item("radius", f.radius)?;
    d.set_item("stokes_speed", f.stokes_speed)?;
    d.set_item("out", f.out.display().to_string())?;
    d.set_item("time", column(py, &f.front, |r| r.0))?;
    d.set_item("front_y", column(py, &f.front, |r| r.1))?;
    d.set_item("front_speed", column(py, &f.front, |r| r.2))?;
    if !f.heads.is_empty() {
        let counts: Vec<i64> = f.heads.iter().map(|(_, h)| h.len() as i64).collect();
        d.set_item("head_count", PyArray1::from_vec(py, counts))?;
        let per_frame = PyList::empty(py);
        for (_, heads) in &f.heads {
            let h = PyDict::new(py);
            h.set_item("x", column(py, heads, |h| h.x))?;
            h.set_item("width", column(py, heads, |h| h.width))?;
            h.set_item("tip_y", column(py, heads, |h| h.tip_y))?;
            h.set_item("thickness", column(py, heads, |h| h.thickness))?;
            let counts: Vec<i64> = heads.iter().map(|h| h.count as i64).collect();
            h.set_item("count", PyArray1::from_vec(py, counts))?;
            per_frame.append(h)?;
        }
        d.set_item("heads", per_frame)?;
    }
    if !f.side.is_empty() {
        let s = PyDict::new(py);
        let side = &f.side;
        s.set_item("time", column(py, side, |r| r.time))?;
        type Field = (&'static str, fn(&nadare::analysis::run::SideFrame) -> f64);
        let fields: [Field; 18] = [
            ("front_y", |r| r.pile.front_y),
            ("rear_y", |r| r.pile.rear_y),
            ("head_y", |r| r.pile.head_y),
            ("head_height", |r| r.pile.head_height),
            ("head_prominence", |r| r.pile.head_prominence),
            ("head_rear_y", |r| r.pile.head_rear_y),
            ("head_length", |r| r.pile.head_length),
            ("head_count", |r| r.pile.head_count as f64),
            ("tail_length", |r| r.pile.tail_length),
            ("tail_count", |r| r.pile.tail_count as f64),
            ("tail_thickness", |r| r.pile.tail_thickness),
            ("stragglers", |r| r.pile.stragglers as f64),
            ("angle_fit_deg", |r| r.pile.angle_fit_deg),
            ("angle_chord_deg", |r| r.pile.angle_chord_deg),
            ("front_speed", |r| r.front_speed),
            ("head_speed", |r| r.head_speed),
            ("tail_speed", |r| r.tail_speed),
            ("fastest_in_head", |r| r.fastest_in_head),
        ];
        for (name, get) in fields {
            s.set_item(name, column(py, side, get))?;
        }
        d.set_item("side", s)?;
    }
    if !f.height.is_empty() {
        let h = PyDict::new(py);
        h.set_item("time", column(py, &f.height, |r| r.0))?;
        h.set_item("crest_height", column(py, &f.height, |r| r.1))?;
        h.set_item("crest_y", column(py, &f.height, |r| r.2))?;
        h.set_item("mean_height", column(py, &f.height, |r| r.3))?;
        d.set_item("height", h)?;
    }
    Ok(d)
}
