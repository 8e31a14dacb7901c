//! A run's frames read back from its trajectory, for `analyze` and
//! `render`.

use crate::error::{Error, Result};
use crate::io::lammps;
use std::path::Path;

/// One frame read back from the trajectory.
pub(crate) struct Frame {
    pub time: f64,
    pub radius: Vec<f64>,
    pub position: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
}

/// The trajectory's complete frames, and a note if a cut-short last one
/// was left out.
pub(crate) fn read_frames(path: &Path) -> Result<(Vec<Frame>, Option<String>)> {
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
            let c: Vec<usize> = ["radius", "x", "y", "z", "vx", "vy", "vz"]
                .iter()
                .map(|n| column(f, n))
                .collect::<Result<_>>()?;
            Ok(Frame {
                time: f.time.ok_or_else(|| Error::Parse {
                    path: path.into(),
                    message: format!("frame at step {} has no ITEM: TIME", f.step),
                })?,
                radius: f.rows.iter().map(|r| r[c[0]]).collect(),
                position: f.rows.iter().map(|r| [r[c[1]], r[c[2]], r[c[3]]]).collect(),
                velocity: f.rows.iter().map(|r| [r[c[4]], r[c[5]], r[c[6]]]).collect(),
            })
        })
        .collect::<Result<Vec<_>>>()
        .map(|frames| (frames, skipped))
}
