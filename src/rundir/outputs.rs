//! What the driver writes, behind one trait: each output sees every frame
//! and the end of the run. The growing files report their lengths, which a
//! checkpoint records so that a resume can cut them back to it.

use super::{CHECKPOINT, FINAL, FINAL_DATA, INITIAL_DATA, SUMMARY, TRAJECTORY};
use crate::error::{Error, Result};
use crate::integrators::Integrator;
use crate::io::checkpoint::Checkpoint;
use crate::io::{fmt17, lammps, tables};
use crate::measures::{Observation, Summary};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One output frame, as the outputs see it.
pub struct Frame<'a> {
    /// Index of the frame (0: the initial state).
    pub index: u64,
    /// Whether this is the run's last frame.
    pub last: bool,
    pub summary: &'a Summary,
    pub observation: &'a Observation,
    pub radius: &'a [f64],
    /// What a checkpoint needs to continue bit for bit.
    pub coords: &'a [f64],
    pub time: f64,
    pub last_dt: f64,
    pub integrator: &'a dyn Integrator,
    /// `fmm`: rungs tightened past the tables' row.
    pub far_field_rungs: u64,
}

/// Lengths (bytes) of the growing files written so far, by file name.
pub type Lengths = Vec<(&'static str, u64)>;

/// Something the driver writes.
pub trait Output {
    /// Writes frame `f`; `lengths` holds the lengths of the growing files
    /// earlier in the list, after this frame.
    fn frame(&mut self, f: &Frame, lengths: &Lengths) -> Result<()>;
    /// Writes what only the end of the run has (the last frame again).
    fn finish(&mut self, _last: &Frame) -> Result<()> {
        Ok(())
    }
    /// For a growing file: its name and length, which a resume cuts it
    /// back to.
    fn length(&self) -> Option<(&'static str, u64)> {
        None
    }
}

/// An append-only file and its length.
struct Growing {
    name: &'static str,
    path: PathBuf,
    file: File,
    len: u64,
}

impl Growing {
    fn create(dir: &Path, name: &'static str) -> Result<Growing> {
        let path = dir.join(name);
        let file = File::create(&path).map_err(|e| Error::io(&path, e))?;
        Ok(Growing {
            name,
            path,
            file,
            len: 0,
        })
    }

    /// Opens the file for appending, cut back to `len`.
    fn reopen(dir: &Path, name: &'static str, len: u64) -> Result<Growing> {
        let path = dir.join(name);
        let io = |e| Error::io(&path, e);
        let file = OpenOptions::new().append(true).open(&path).map_err(io)?;
        let have = file.metadata().map_err(io)?.len();
        if have < len {
            return Err(Error::Checkpoint {
                path,
                message: format!("{have} bytes, but the checkpoint was taken at {len}: the output was changed since"),
            });
        }
        file.set_len(len).map_err(io)?;
        Ok(Growing { name, path, file, len })
    }

    /// One write per call, so no crash leaves half of a frame.
    fn write(&mut self, bytes: &[u8]) -> Result<()> {
        self.file.write_all(bytes).map_err(|e| Error::io(&self.path, e))?;
        self.len += bytes.len() as u64;
        Ok(())
    }
}

/// `trajectory.lammpstrj`: every frame as a LAMMPS dump.
pub struct Trajectory(Growing);

impl Trajectory {
    pub fn create(dir: &Path) -> Result<Self> {
        Growing::create(dir, TRAJECTORY).map(Trajectory)
    }
    pub fn reopen(dir: &Path, len: u64) -> Result<Self> {
        Growing::reopen(dir, TRAJECTORY, len).map(Trajectory)
    }
}

impl Output for Trajectory {
    fn frame(&mut self, f: &Frame, _: &Lengths) -> Result<()> {
        let o = f.observation;
        let view = lammps::Frame {
            step: f.summary.step,
            time: f.summary.time,
            radius: f.radius,
            position: &o.position,
            velocity: &o.velocity,
            force: &o.force,
        };
        let mut bytes = Vec::new();
        lammps::write_frame(&mut bytes, &view).expect("writing to memory");
        self.0.write(&bytes)
    }
    fn length(&self) -> Option<(&'static str, u64)> {
        Some((self.0.name, self.0.len))
    }
}

pub const SUMMARY_HEADER: &str =
    "time,step,dt,rejected,centroid_x,centroid_y,centroid_z,front_y,max_overlap_ratio,elastic_energy,evaluations";

/// `summary.csv`: one row per frame.
pub struct SummaryTable(Growing);

impl SummaryTable {
    pub fn create(dir: &Path) -> Result<Self> {
        let mut g = Growing::create(dir, SUMMARY)?;
        g.write(format!("{SUMMARY_HEADER}\n").as_bytes())?;
        Ok(SummaryTable(g))
    }
    pub fn reopen(dir: &Path, len: u64) -> Result<Self> {
        Growing::reopen(dir, SUMMARY, len).map(SummaryTable)
    }
}

pub fn write_summary_row(out: &mut impl Write, s: &Summary) -> std::io::Result<()> {
    writeln!(
        out,
        "{},{},{},{},{},{},{},{},{},{},{}",
        fmt17(s.time),
        s.step,
        fmt17(s.dt),
        s.rejected,
        fmt17(s.centroid[0]),
        fmt17(s.centroid[1]),
        fmt17(s.centroid[2]),
        fmt17(s.front_y),
        fmt17(s.max_overlap_ratio),
        fmt17(s.elastic_energy),
        s.evaluations
    )
}

impl Output for SummaryTable {
    fn frame(&mut self, f: &Frame, _: &Lengths) -> Result<()> {
        let mut line = Vec::new();
        write_summary_row(&mut line, f.summary).expect("writing to memory");
        self.0.write(&line)
    }
    fn length(&self) -> Option<(&'static str, u64)> {
        Some((self.0.name, self.0.len))
    }
}

/// `checkpoint.bin` every `every` frames and at the last one.
pub struct Checkpoints {
    path: PathBuf,
    every: u64,
}

impl Checkpoints {
    /// `every = 0`: never. A fresh run removes an old checkpoint, so a
    /// resume never continues someone else's run.
    pub fn new(dir: &Path, every: u64, fresh: bool) -> Self {
        let path = dir.join(CHECKPOINT);
        if fresh {
            let _ = std::fs::remove_file(&path);
        }
        Checkpoints { path, every }
    }
}

impl Output for Checkpoints {
    fn frame(&mut self, f: &Frame, lengths: &Lengths) -> Result<()> {
        if self.every == 0 || !(f.index.is_multiple_of(self.every) || f.last) {
            return Ok(());
        }
        let len = |name| lengths.iter().find(|(n, _)| *n == name).map_or(0, |(_, l)| *l);
        Checkpoint {
            frame: f.index,
            time: f.time,
            last_dt: f.last_dt,
            coords: f.coords.to_vec(),
            integrator: {
                let mut s = f.integrator.snapshot();
                s.stats.evaluations = f.summary.evaluations;
                s
            },
            trajectory_len: len(TRAJECTORY),
            summary_len: len(SUMMARY),
            far_field_rungs: f.far_field_rungs,
        }
        .write_atomic(&self.path)
    }
}

/// The last state: `final.csv` (a particle file) and `final.data` (LAMMPS).
pub struct FinalState {
    dir: PathBuf,
    /// Titles the data file.
    source: PathBuf,
    density: f64,
    /// Whether the velocities are state (a run with inertia) and are kept.
    inertial: bool,
}

impl FinalState {
    pub fn new(dir: &Path, source: &Path, density: f64, inertial: bool) -> Self {
        FinalState {
            dir: dir.into(),
            source: source.into(),
            density,
            inertial,
        }
    }
}

impl Output for FinalState {
    fn frame(&mut self, _: &Frame, _: &Lengths) -> Result<()> {
        Ok(())
    }
    fn finish(&mut self, last: &Frame) -> Result<()> {
        let position = &last.observation.position;
        let velocity = self.inertial.then_some(&last.observation.velocity[..]);
        write_positions_file(&self.dir.join(FINAL), last.radius, position, velocity)?;
        write_data(
            &self.dir,
            FINAL_DATA,
            "the final state",
            &self.source,
            (last.radius, position, velocity),
            self.density,
        )
    }
}

/// The spheres' radii, positions and, with inertia, velocities.
pub type Spheres<'a> = (&'a [f64], &'a [[f64; 3]], Option<&'a [[f64; 3]]>);

/// `initial.data`: the starting state as a LAMMPS data file.
pub fn write_initial_data(dir: &Path, source: &Path, spheres: Spheres, density: f64) -> Result<()> {
    write_data(dir, INITIAL_DATA, "the initial state", source, spheres, density)
}

/// `id,x,y,z,radius` (and `vx,vy,vz` with velocities) at `path` (the final
/// or the last good state).
pub fn write_positions_file(
    path: &Path,
    radius: &[f64],
    position: &[[f64; 3]],
    velocity: Option<&[[f64; 3]]>,
) -> Result<()> {
    let mut text = Vec::new();
    tables::write_positions(&mut text, radius, position, velocity).expect("writing to memory");
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

fn write_data(
    dir: &Path,
    name: &str,
    what: &str,
    source: &Path,
    (radius, position, velocity): Spheres,
    density: f64,
) -> Result<()> {
    let path = dir.join(name);
    let mut text = Vec::new();
    let title = format!("nadare {}: {what} of {}", env!("CARGO_PKG_VERSION"), source.display());
    lammps::write_data(&mut text, &title, radius, position, density, velocity).expect("writing to memory");
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))
}
