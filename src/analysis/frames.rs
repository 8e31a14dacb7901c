//! A run's frames read back from its trajectory, for `analyze`, `render`
//! and Python's `read_frames`; and what the side view measures in one
//! (its pile and speeds), which the analysis and its pictures share.

use crate::error::{Error, Result};
use crate::io::lammps;
use crate::measures::side::SideProfile;
use std::path::Path;

/// One frame read back from the trajectory (SI).
pub struct Frame {
    pub time: f64,
    /// The spheres' ids, from 1 in the scene's order.
    pub id: Vec<u64>,
    pub radius: Vec<f64>,
    pub position: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    pub force: Vec<[f64; 3]>,
}

/// The trajectory's complete frames, and a note if a cut-short last one
/// was left out.
pub fn read_frames(path: &Path) -> Result<(Vec<Frame>, Option<String>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let (dump, skipped) = lammps::read_dump_complete(&text, path)?;
    let column = |f: &lammps::DumpFrame, name: &str| {
        f.column(name).ok_or_else(|| Error::Parse {
            path: path.into(),
            message: format!("frame at step {} has no `{name}` column", f.step),
        })
    };
    dump.iter()
        .map(|f| {
            let c: Vec<usize> = ["id", "radius", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"]
                .iter()
                .map(|n| column(f, n))
                .collect::<Result<_>>()?;
            Ok(Frame {
                time: f.time.ok_or_else(|| Error::Parse {
                    path: path.into(),
                    message: format!("frame at step {} has no ITEM: TIME", f.step),
                })?,
                // Ids are written as integers, exactly representable.
                id: f.rows.iter().map(|r| r[c[0]] as u64).collect(),
                radius: f.rows.iter().map(|r| r[c[1]]).collect(),
                position: f.rows.iter().map(|r| [r[c[2]], r[c[3]], r[c[4]]]).collect(),
                velocity: f.rows.iter().map(|r| [r[c[5]], r[c[6]], r[c[7]]]).collect(),
                force: f.rows.iter().map(|r| [r[c[8]], r[c[9]], r[c[10]]]).collect(),
            })
        })
        .collect::<Result<Vec<_>>>()
        .map(|frames| (frames, skipped))
}

/// The side view's pile in one frame, with its speeds (m/s, downslope
/// positive).
#[derive(Debug, Clone)]
pub struct SideFrame {
    pub time: f64,
    pub pile: SideProfile,
    /// Of the pile's front (central differences over frames; NaN with one
    /// frame).
    pub front_speed: f64,
    /// Mean along-slope speed of the head's and of the tail's spheres (NaN
    /// where the part is empty).
    pub head_speed: f64,
    pub tail_speed: f64,
    /// Share of the 5 % fastest spheres that are in the head.
    pub fastest_in_head: f64,
}
