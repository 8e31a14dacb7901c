//! Reading particle files and writing what a run produces: LAMMPS dump
//! trajectories (OVITO reads them), CSV tables.

pub mod checkpoint;
pub mod lammps;
pub mod particles;
pub mod tables;

/// 17 significant digits: enough to round-trip an f64.
pub(crate) fn fmt17(x: f64) -> String {
    format!("{x:.16e}")
}
