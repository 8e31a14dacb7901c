//! Drives a scene: the integrator advances the state, and at each output
//! time the frame is measured and written.

use crate::analysis::Summary;
use crate::error::{Error, Result};
use crate::forces::ContactStats;
use crate::integrators::{Integrator, Stats};
use crate::io::{lammps, tables};
use crate::scenes::Scene;
use crate::state::expand;
use crate::system::System;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// A scene in motion.
pub struct Simulation {
    pub system: System,
    /// Packed free coordinates (see [`State`]).
    pub coords: Vec<f64>,
    pub time: f64,
    /// Last accepted step (s).
    pub last_dt: f64,
    integrator: Box<dyn Integrator>,
}

/// Forces and velocities of one configuration, as full 3D vectors.
pub struct Observation {
    pub position: Vec<[f64; 3]>,
    pub force: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    pub contacts: ContactStats,
}

impl Simulation {
    pub fn new(scene: &Scene) -> Simulation {
        Simulation {
            system: System::new(
                scene.physics,
                scene.plane,
                scene.wall,
                scene.mobility,
                scene.initial.radius.clone(),
            ),
            coords: scene.initial.coords.clone(),
            time: 0.0,
            last_dt: 0.0,
            integrator: (scene.integrator.build)(&scene.settings),
        }
    }

    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// Steps until `t`, landing on it exactly.
    pub fn advance_to(&mut self, t: f64) -> Result<()> {
        loop {
            let remaining = t - self.time;
            if remaining <= 1e-12 * t.abs() {
                self.time = self.time.max(t);
                return Ok(());
            }
            let h = self
                .integrator
                .advance(&mut self.system, &mut self.coords, remaining)
                .map_err(|e| {
                    Error::Runtime(format!(
                        "at t = {:e} s, step {}: {e}",
                        self.time,
                        self.stats().steps + 1
                    ))
                })?;
            self.last_dt = h;
            self.time = if h >= remaining { t } else { self.time + h };
        }
    }

    /// Forces and velocities at the current state (not counted as an
    /// integrator evaluation).
    pub fn observe(&mut self) -> Observation {
        let n = self.system.len();
        let dims = self.system.plane.dims();
        let mut f = vec![0.0; dims * n];
        let mut v = vec![0.0; dims * n];
        let contacts = self.system.evaluate(&self.coords, &mut f, &mut v);
        let plane = self.system.plane;
        Observation {
            position: (0..n).map(|i| expand(plane, &self.coords, n, i)).collect(),
            force: (0..n).map(|i| expand(plane, &f, n, i)).collect(),
            velocity: (0..n).map(|i| expand(plane, &v, n, i)).collect(),
            contacts,
        }
    }

    pub fn summary(&self, obs: &Observation) -> Summary {
        let stats = self.stats();
        Summary::new(
            self.time,
            stats.steps,
            self.last_dt,
            stats,
            &obs.position,
            &obs.contacts,
        )
    }
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub stats: Stats,
    pub frames: usize,
    pub last: Summary,
}

/// Runs a scene to its end, writing `trajectory.lammpstrj`, `summary.csv`
/// and `final.csv` into `out_dir`. `on_frame` sees each summary row (for a
/// progress display).
pub fn run(scene: &Scene, out_dir: &Path, mut on_frame: impl FnMut(&Summary)) -> Result<RunReport> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let create = |name: &str| -> Result<(std::path::PathBuf, BufWriter<File>)> {
        let path = out_dir.join(name);
        let file = File::create(&path).map_err(|e| Error::io(&path, e))?;
        Ok((path, BufWriter::new(file)))
    };
    let (traj_path, mut traj) = create("trajectory.lammpstrj")?;
    let (summary_path, mut summary) = create("summary.csv")?;
    writeln!(summary, "{}", tables::SUMMARY_HEADER).map_err(|e| Error::io(&summary_path, e))?;

    let mut sim = Simulation::new(scene);
    // The tolerance keeps t_end = 10 intervals from becoming 11 by rounding.
    let frames = (scene.t_end / scene.output_interval * (1.0 - 1e-12)).ceil() as usize;
    let mut last = None;
    for k in 0..=frames {
        let t = (k as f64 * scene.output_interval).min(scene.t_end);
        sim.advance_to(t)?;
        let obs = sim.observe();
        let row = sim.summary(&obs);
        lammps::write_frame(
            &mut traj,
            &lammps::Frame {
                step: row.step,
                time: row.time,
                radius: &sim.system.radius,
                position: &obs.position,
                velocity: &obs.velocity,
                force: &obs.force,
            },
        )
        .and_then(|_| traj.flush())
        .map_err(|e| Error::io(&traj_path, e))?;
        tables::write_summary_row(&mut summary, &row)
            .and_then(|_| summary.flush())
            .map_err(|e| Error::io(&summary_path, e))?;
        on_frame(&row);
        last = Some((row, obs));
    }
    let (last, obs) = last.expect("at least the initial frame");
    let (final_path, mut fin) = create("final.csv")?;
    tables::write_positions(&mut fin, &sim.system.radius, &obs.position)
        .and_then(|_| fin.flush())
        .map_err(|e| Error::io(&final_path, e))?;
    Ok(RunReport {
        stats: sim.stats(),
        frames: frames + 1,
        last,
    })
}
