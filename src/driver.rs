//! Drives a scene: the integrator advances the state, and at each output
//! time the frame is measured and written.

use crate::analysis::Summary;
use crate::error::{Error, Result};
use crate::forces::ContactStats;
use crate::integrators::{Integrator, Stats};
use crate::io::checkpoint::Checkpoint;
use crate::io::{lammps, tables};
use crate::scenes::{Scene, SceneConfig};
use crate::state::expand;
use crate::system::System;
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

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
            )
            .with_overlap_limit(scene.max_overlap)
            .with_rigid(scene.rigid),
            coords: scene.initial.coords.clone(),
            time: 0.0,
            last_dt: 0.0,
            integrator: (scene.integrator.build)(&scene.settings),
        }
    }

    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// Continues from a checkpoint of the same scene.
    pub fn restore(&mut self, c: &Checkpoint) -> Result<()> {
        if c.coords.len() != self.coords.len() {
            return Err(Error::Runtime(format!(
                "the checkpoint holds {} coordinates, the scene {}",
                c.coords.len(),
                self.coords.len()
            )));
        }
        self.coords.clone_from(&c.coords);
        self.time = c.time;
        self.last_dt = c.last_dt;
        self.integrator.restore(&c.integrator)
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

/// How a run is carried out (not part of the physics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOptions {
    /// Run even if the initial spheres overlap by more than
    /// [`INITIAL_OVERLAP_LIMIT`].
    pub allow_overlap: bool,
    /// Write a checkpoint every this many frames (0: never).
    pub checkpoint_every: u64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            allow_overlap: false,
            checkpoint_every: 1,
        }
    }
}

/// Initial overlaps beyond this (in radii) need `allow_overlap`: the paper's
/// starters never touch, so a deeper overlap is most likely a mistake.
pub const INITIAL_OVERLAP_LIMIT: f64 = 0.01;

/// `run.toml`: how the output in a folder was made, and what `resume` reads.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    pub nadare: RunInfo,
    pub options: RunOptions,
    /// The scene as parsed, every default filled in.
    pub scene: SceneConfig,
    /// The scales the scene implies (written for the reader; `resume`
    /// recomputes them).
    #[serde(default)]
    pub derived: Derived,
}

/// The scene's derived scales, SI, at the spheres' mean radius a.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// The mean radius a (m) the scales are taken at.
    pub radius: f64,
    /// The contact spring k (N/m), given or from contact.alpha.
    pub stiffness: f64,
    /// alpha = F_g / (k a), the model's one dimensionless group.
    pub alpha: f64,
    /// U0 (m/s): one sphere's Stokes speed under the plane's gravity.
    pub stokes_speed: f64,
    /// a / U0 (s), the time unit of the reduced scenes.
    pub flow_time: f64,
    /// 6 pi mu a / k (s), the stiff scale.
    pub contact_time: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunInfo {
    pub version: String,
    pub threads: usize,
    /// The scene file (or the embedded demo's name).
    pub source: PathBuf,
    /// The folder the scene's particle file is relative to.
    pub base: PathBuf,
    pub seed: u64,
}

pub const RECORD: &str = "run.toml";
pub const TRAJECTORY: &str = "trajectory.lammpstrj";
pub const SUMMARY: &str = "summary.csv";
pub const FINAL: &str = "final.csv";
pub const CHECKPOINT: &str = "checkpoint.bin";
pub const LAST_GOOD: &str = "last_good.csv";
/// The initial and final states as LAMMPS data files (`read_data`).
pub const INITIAL_DATA: &str = "initial.data";
pub const FINAL_DATA: &str = "final.data";

/// Writes the state as a LAMMPS data file `name` in `dir`.
fn write_data(dir: &Path, name: &str, what: &str, scene: &Scene, radius: &[f64], position: &[[f64; 3]]) -> Result<()> {
    let path = dir.join(name);
    let mut text = Vec::new();
    let title = format!(
        "nadare {}: {what} of {}",
        env!("CARGO_PKG_VERSION"),
        scene.source.display()
    );
    lammps::write_data(&mut text, &title, radius, position, scene.physics.particle_density).expect("writing to memory");
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))
}

/// Frames after the initial one; the tolerance keeps t_end = 10 intervals
/// from becoming 11 by rounding.
fn frame_count(scene: &Scene) -> u64 {
    (scene.t_end / scene.output_interval * (1.0 - 1e-12)).ceil() as u64
}

/// Runs a scene to its end in `out_dir`: `run.toml`, `trajectory.lammpstrj`,
/// `summary.csv`, `final.csv`, `initial.data` and `final.data` (LAMMPS data
/// files) and, if asked, `checkpoint.bin`. `on_frame`
/// sees each summary row (for a progress display). Input errors are found
/// before anything is written.
pub fn run(scene: &Scene, out_dir: &Path, opts: RunOptions, on_frame: impl FnMut(&Summary)) -> Result<RunReport> {
    let overlap = scene.initial_overlap();
    if overlap > INITIAL_OVERLAP_LIMIT && !opts.allow_overlap {
        return Err(Error::Invalid {
            path: scene.source.clone(),
            key: "initial".into(),
            message: format!(
                "the initial spheres overlap by up to {overlap:.3} radii (more than {INITIAL_OVERLAP_LIMIT}); pass --allow-overlap to run them anyway"
            ),
        });
    }
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let record = RunRecord {
        nadare: RunInfo {
            version: env!("CARGO_PKG_VERSION").into(),
            threads: rayon::current_num_threads(),
            source: scene.source.clone(),
            base: std::path::absolute(&scene.base).unwrap_or_else(|_| scene.base.clone()),
            seed: scene.config.initial.seed,
        },
        options: opts,
        scene: scene.config.clone(),
        derived: {
            let p = &scene.physics;
            let a = scene.initial.radius.iter().sum::<f64>() / scene.initial.len().max(1) as f64;
            Derived {
                radius: a,
                stiffness: p.stiffness,
                alpha: p.alpha(a),
                stokes_speed: p.stokes_speed(scene.plane, a),
                flow_time: a / p.stokes_speed(scene.plane, a),
                contact_time: p.contact_time(a),
            }
        },
    };
    let record_path = out_dir.join(RECORD);
    let text = toml::to_string(&record).expect("a run record serialises");
    std::fs::write(
        &record_path,
        format!("# How this output was made; `nadare resume` reads it.\n{text}"),
    )
    .map_err(|e| Error::io(&record_path, e))?;
    let _ = std::fs::remove_file(out_dir.join(CHECKPOINT));
    let mut out = Outputs::create(out_dir)?;
    out.write(Outputs::SUMMARY, format!("{}\n", tables::SUMMARY_HEADER).as_bytes())?;
    let start: Vec<[f64; 3]> = (0..scene.initial.len()).map(|i| scene.initial.position(i)).collect();
    write_data(
        out_dir,
        INITIAL_DATA,
        "the initial state",
        scene,
        &scene.initial.radius,
        &start,
    )?;
    let mut sim = Simulation::new(scene);
    drive(scene, &mut sim, &mut out, 0, opts, on_frame)
}

/// Continues the run in `out_dir` from its last checkpoint. The files are
/// cut back to that checkpoint, so the result is the same, bit for bit, as
/// a run that was never stopped.
pub fn resume(out_dir: &Path, on_frame: impl FnMut(&Summary)) -> Result<RunReport> {
    let record_path = out_dir.join(RECORD);
    let text = std::fs::read_to_string(&record_path).map_err(|e| Error::io(&record_path, e))?;
    let record: RunRecord = toml::from_str(&text).map_err(|e| Error::Parse {
        path: record_path.clone(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let scene = Scene::from_config(record.scene, &record.nadare.source, &record.nadare.base)?;
    let checkpoint_path = out_dir.join(CHECKPOINT);
    if !checkpoint_path.exists() {
        return Err(Error::Runtime(format!(
            "{}: no checkpoint: the run stopped before its first one; start it again with `nadare run`",
            checkpoint_path.display()
        )));
    }
    let c = Checkpoint::read(&checkpoint_path)?;
    let mut sim = Simulation::new(&scene);
    sim.restore(&c)?;
    let mut out = Outputs::reopen(out_dir, c.trajectory_len, c.summary_len)?;
    drive(&scene, &mut sim, &mut out, c.frame + 1, record.options, on_frame)
}

/// The frame loop shared by `run` and `resume`.
fn drive(
    scene: &Scene,
    sim: &mut Simulation,
    out: &mut Outputs,
    first: u64,
    opts: RunOptions,
    mut on_frame: impl FnMut(&Summary),
) -> Result<RunReport> {
    let frames = frame_count(scene);
    let mut last = None;
    for k in first..=frames {
        let t = (k as f64 * scene.output_interval).min(scene.t_end);
        if let Err(e) = sim.advance_to(t) {
            let obs = sim.observe();
            let path = out.dir.join(LAST_GOOD);
            let mut text = Vec::new();
            tables::write_positions(&mut text, &sim.system.radius, &obs.position).expect("writing to memory");
            std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
            return Err(Error::Runtime(format!(
                "{e}; the last good state (t = {:e} s) is in {}",
                sim.time,
                path.display()
            )));
        }
        let obs = sim.observe();
        let row = sim.summary(&obs);
        // Each frame goes out in one write, so no crash leaves half of one.
        let mut frame = Vec::new();
        let view = lammps::Frame {
            step: row.step,
            time: row.time,
            radius: &sim.system.radius,
            position: &obs.position,
            velocity: &obs.velocity,
            force: &obs.force,
        };
        lammps::write_frame(&mut frame, &view).expect("writing to memory");
        out.write(Outputs::TRAJECTORY, &frame)?;
        let mut line = Vec::new();
        tables::write_summary_row(&mut line, &row).expect("writing to memory");
        out.write(Outputs::SUMMARY, &line)?;
        if opts.checkpoint_every > 0 && (k % opts.checkpoint_every == 0 || k == frames) {
            Checkpoint {
                frame: k,
                time: sim.time,
                last_dt: sim.last_dt,
                coords: sim.coords.clone(),
                integrator: sim.integrator.snapshot(),
                trajectory_len: out.len[Outputs::TRAJECTORY],
                summary_len: out.len[Outputs::SUMMARY],
            }
            .write_atomic(&out.dir.join(CHECKPOINT))?;
        }
        on_frame(&row);
        last = Some((row, obs));
    }
    let (last, obs) = match last {
        Some(l) => l,
        // Resuming a finished run: nothing left to do.
        None => {
            let obs = sim.observe();
            (sim.summary(&obs), obs)
        }
    };
    let final_path = out.dir.join(FINAL);
    let mut text = Vec::new();
    tables::write_positions(&mut text, &sim.system.radius, &obs.position).expect("writing to memory");
    std::fs::write(&final_path, text).map_err(|e| Error::io(&final_path, e))?;
    write_data(
        &out.dir,
        FINAL_DATA,
        "the final state",
        scene,
        &sim.system.radius,
        &obs.position,
    )?;
    Ok(RunReport {
        stats: sim.stats(),
        frames: (frames + 1) as usize,
        last,
    })
}

/// The growing output files, with their lengths.
struct Outputs {
    dir: PathBuf,
    files: [(PathBuf, File); 2],
    len: [u64; 2],
}

impl Outputs {
    const TRAJECTORY: usize = 0;
    const SUMMARY: usize = 1;

    fn create(dir: &Path) -> Result<Outputs> {
        let open = |name: &str| {
            let path = dir.join(name);
            File::create(&path)
                .map(|f| (path.clone(), f))
                .map_err(|e| Error::io(&path, e))
        };
        Ok(Outputs {
            dir: dir.into(),
            files: [open(TRAJECTORY)?, open(SUMMARY)?],
            len: [0, 0],
        })
    }

    /// Opens the files for appending, cut back to the given lengths.
    fn reopen(dir: &Path, trajectory_len: u64, summary_len: u64) -> Result<Outputs> {
        let open = |name: &str, len: u64| {
            let path = dir.join(name);
            let io = |e| Error::io(&path, e);
            let f = OpenOptions::new().append(true).open(&path).map_err(io)?;
            let have = f.metadata().map_err(io)?.len();
            if have < len {
                return Err(Error::Runtime(format!(
                    "{}: {have} bytes, but the checkpoint was taken at {len}: the output was changed since",
                    path.display()
                )));
            }
            f.set_len(len).map_err(io)?;
            Ok((path, f))
        };
        Ok(Outputs {
            dir: dir.into(),
            files: [open(TRAJECTORY, trajectory_len)?, open(SUMMARY, summary_len)?],
            len: [trajectory_len, summary_len],
        })
    }

    fn write(&mut self, which: usize, bytes: &[u8]) -> Result<()> {
        let (path, f) = &mut self.files[which];
        f.write_all(bytes).map_err(|e| Error::io(&*path, e))?;
        self.len[which] += bytes.len() as u64;
        Ok(())
    }
}
