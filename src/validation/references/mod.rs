//! Cases against reference data from tools nobody here wrote, committed in
//! `reference/` beside the scripts that regenerate them.
//!
//! One file per tool, as `reference/` is laid out; this one holds where the
//! data are and the velocity files pystokes and Swan & Brady share.

mod exact;
mod inertia;
mod lammps;
mod pystokes;
mod swan_brady;

pub use exact::{exact_cases, exact_table, wall_self_cases, wall_self_mobility, ExactRow};
pub use inertia::{compare_inertia, inertia_cases, InertiaComparison, INERTIA_CASES, PILE_PER_SPHERE_FRAMES};
pub use lammps::{compare_lammps, lammps_case, lammps_pair_closed_form, LammpsComparison, LAMMPS_CASES};
pub use pystokes::{pystokes_case, pystokes_wall_cases, rpb_self, PYSTOKES_FILES, PYSTOKES_WALL_FILES};
pub use swan_brady::{swan_brady_case, SWAN_BRADY_FILES};

use crate::error::{Error, Result};
use crate::mobility::{Mobility, MobilityKind};
use crate::state::{Plane, State};
use std::path::{Path, PathBuf};

/// Where the reference data are: `NADARE_REFERENCE`, else the source tree's
/// `reference/` (when it still exists), else `./reference`.
pub fn default_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("NADARE_REFERENCE") {
        return d.into();
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    if built.is_dir() {
        built
    } else {
        PathBuf::from("reference")
    }
}

/// A velocity file (x,y,z,radius,fx,fy,fz,vx,vy,vz), and nadare's
/// velocities for the same spheres and forces.
struct Velocities {
    plane: Plane,
    rows: Vec<[f64; 10]>,
    ours: Vec<[f64; 3]>,
}

impl Velocities {
    /// The largest per-sphere |v - v_ref| / |v_ref|.
    fn worst_relative(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for (r, got) in self.rows.iter().zip(&self.ours) {
            let diff: f64 = (0..3).map(|d| (got[d] - r[7 + d]).powi(2)).sum::<f64>().sqrt();
            let norm: f64 = (0..3).map(|d| r[7 + d].powi(2)).sum::<f64>().sqrt();
            worst = worst.max(diff / norm);
        }
        worst
    }
}

fn velocities(path: &Path, plane: Plane, kind: MobilityKind) -> Result<Velocities> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rows: Vec<[f64; 10]> = vec![];
    for (k, rec) in csv::Reader::from_reader(file).records().enumerate() {
        let rec = rec.map_err(|e| Error::Row {
            path: path.to_path_buf(),
            row: k + 2,
            message: e.to_string(),
        })?;
        let mut row = [0.0; 10];
        for (c, v) in row.iter_mut().enumerate() {
            *v = rec.get(c).and_then(|s| s.parse().ok()).ok_or_else(|| Error::Row {
                path: path.to_path_buf(),
                row: k + 2,
                message: format!("column {c} is not a number"),
            })?;
        }
        rows.push(row);
    }
    let pos: Vec<[f64; 3]> = rows.iter().map(|r| [r[0], r[1], r[2]]).collect();
    let radius: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    let state = State::from_positions(plane, &pos, radius.clone());
    let forces = State::from_positions(
        plane,
        &rows.iter().map(|r| [r[4], r[5], r[6]]).collect::<Vec<_>>(),
        radius.clone(),
    );
    let mut v = vec![0.0; state.coords.len()];
    let mu = crate::physics::Physics::default().viscosity;
    Mobility::new(kind, mu).apply(plane.dims(), &radius, &state.coords, &forces.coords, &mut v);
    let n = rows.len();
    let ours = (0..n).map(|i| crate::state::expand(plane, &v, n, i)).collect();
    Ok(Velocities { plane, rows, ours })
}

/// The plane a reference file's name starts with (`top`, `side`, else 3d).
fn plane_of(name: &str) -> Plane {
    if name.starts_with("top") {
        Plane::Top
    } else if name.starts_with("side") {
        Plane::Side
    } else {
        Plane::ThreeD
    }
}
