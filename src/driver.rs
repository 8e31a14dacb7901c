//! Drives a scene: the integrator advances the state, and at each output
//! time the frame is measured and written.

use crate::error::{Error, Result};
use crate::integrators::{Integrator, Problem, Stats};
use crate::io::checkpoint::Checkpoint;
use crate::measures::{Observation, Summary};
use crate::ranks;
use crate::rundir::outputs::{self, Checkpoints, FinalState, Frame, Lengths, Output, SummaryTable, Trajectory};
use crate::rundir::{self, Derived, RunInfo, RunOptions, RunRecord, CHECKPOINT, LAST_GOOD};
use crate::scenes::Scene;
use crate::state::expand;
use crate::system::System;
use std::path::Path;

/// A scene in motion.
pub struct Simulation {
    pub system: System,
    /// Packed free coordinates (see [`crate::state::State`]); with
    /// inertia followed by as many velocities (see [`Simulation::positions`]).
    pub coords: Vec<f64>,
    pub time: f64,
    /// Last accepted step (s).
    pub last_dt: f64,
    integrator: Box<dyn Integrator>,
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
            .with_rigid(scene.rigid)
            .with_inertia(scene.inertia)
            .with_far_field(scene.far_field)
            .expect("the scene's checks refuse a far field its mobility cannot take"),
            coords: [&scene.initial.coords[..], &scene.initial_velocity].concat(),
            time: 0.0,
            last_dt: 0.0,
            integrator: (scene.integrator.build)(&scene.settings),
        }
    }

    /// The packed positions of the state.
    pub fn positions(&self) -> &[f64] {
        &self.coords[..self.system.plane.dims() * self.system.len()]
    }

    /// The integrator's counts, with the problem's evaluations.
    pub fn stats(&self) -> Stats {
        Stats {
            evaluations: self.system.evaluations(),
            ..self.integrator.stats()
        }
    }

    /// Continues from a checkpoint of the same scene (read from `path`,
    /// which errors name).
    pub fn restore(&mut self, c: &Checkpoint, path: &Path) -> Result<()> {
        let misfit = |message| Error::Checkpoint {
            path: path.into(),
            message,
        };
        if c.coords.len() != self.coords.len() {
            return Err(misfit(format!(
                "the checkpoint holds {} coordinates, the scene {}",
                c.coords.len(),
                self.coords.len()
            )));
        }
        self.coords.clone_from(&c.coords);
        self.time = c.time;
        self.last_dt = c.last_dt;
        self.system.set_evaluations(c.integrator.stats.evaluations);
        self.system.set_far_field_rungs(c.far_field_rungs as usize);
        self.integrator.restore(&c.integrator).map_err(misfit)
    }

    /// Steps until `t`, landing on it exactly.
    pub fn advance_to(&mut self, t: f64) -> Result<()> {
        self.advance_watched(t, &mut |_, _| true).map(|_| ())
    }

    /// [`Simulation::advance_to`], calling `on_step(time, dt)` after each
    /// step; it returns whether to go on, and `Ok(false)` says it stopped.
    fn advance_watched(&mut self, t: f64, on_step: &mut dyn FnMut(f64, f64) -> bool) -> Result<bool> {
        loop {
            let remaining = t - self.time;
            if remaining <= 1e-12 * t.abs() {
                self.time = self.time.max(t);
                return Ok(true);
            }
            let h = self
                .integrator
                .advance(&mut self.system, &mut self.coords, remaining)
                .map_err(|cause| Error::Stopped {
                    time: self.time,
                    step: self.stats().steps + 1,
                    cause,
                    last_good: None,
                })?;
            self.last_dt = h;
            self.time = if h >= remaining { t } else { self.time + h };
            if !on_step(self.time, h) {
                return Ok(false);
            }
        }
    }

    /// Forces and velocities at the current state (not counted as an
    /// integrator evaluation).
    pub fn observe(&mut self) -> Observation {
        self.observe_measured().0
    }

    /// [`Simulation::observe`], with `fmm` its pair sum's error measured
    /// on [`crate::mobility::CHECK_ROWS`] rows summed directly: an error
    /// above the accuracy asked for tightens the far field a rung (kept
    /// for the rest of the run, and in its checkpoints) and measures again;
    /// past the last rung, or NaN, it is [`Error::FarField`]. No silent
    /// wrong answers. The measured error, if any, beside.
    pub fn observe_checked(&mut self) -> Result<(Observation, Option<f64>)> {
        loop {
            let (obs, error) = self.observe_measured();
            let Some((measured, accuracy)) = error.filter(|&(m, a)| m.is_nan() || m > a) else {
                return Ok((obs, error.map(|(measured, _)| measured)));
            };
            // Above the accuracy: a rung tighter, for this product and every
            // one after, until it holds.
            if measured.is_nan() || !self.system.tighten_far_field() {
                return Err(Error::FarField {
                    time: self.time,
                    rows: crate::mobility::CHECK_ROWS,
                    measured,
                    accuracy,
                });
            }
        }
    }

    /// The observation, and with `fmm` the measured error and the accuracy.
    fn observe_measured(&mut self) -> (Observation, Option<(f64, f64)>) {
        let n = self.system.len();
        let dims = self.system.plane.dims();
        let mut f = vec![0.0; dims * n];
        let mut v = vec![0.0; dims * n];
        let contacts = self.system.evaluate(&self.coords, &mut f, &mut v);
        let error = self.system.far_field_error(self.positions(), &f, &v);
        let plane = self.system.plane;
        if self.system.is_inertial() {
            // The spheres' own velocities, not the overdamped M F.
            v.copy_from_slice(&self.coords[dims * n..]);
        }
        let obs = Observation {
            position: (0..n).map(|i| expand(plane, self.positions(), n, i)).collect(),
            force: (0..n).map(|i| expand(plane, &f, n, i)).collect(),
            velocity: (0..n).map(|i| expand(plane, &v, n, i)).collect(),
            contacts,
        };
        (obs, error)
    }

    fn frame<'a>(&'a self, index: u64, last: bool, summary: &'a Summary, observation: &'a Observation) -> Frame<'a> {
        Frame {
            index,
            last,
            summary,
            observation,
            radius: &self.system.radius,
            coords: &self.coords,
            time: self.time,
            last_dt: self.last_dt,
            integrator: self.integrator.as_ref(),
            far_field_rungs: self.system.far_field_rungs() as u64,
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

/// Initial overlaps beyond this (in radii) need `allow_overlap`: the paper's
/// starters never touch, so a deeper overlap is most likely a mistake.
pub const INITIAL_OVERLAP_LIMIT: f64 = 0.01;

/// Frames after the initial one; the tolerance keeps t_end = 10 intervals
/// from becoming 11 by rounding.
fn frame_count(scene: &Scene) -> u64 {
    (scene.t_end / scene.output_interval * (1.0 - 1e-12)).ceil() as u64
}

fn record(scene: &Scene, opts: RunOptions) -> RunRecord {
    let p = &scene.physics;
    let a = scene.initial.radius.iter().sum::<f64>() / scene.initial.len().max(1) as f64;
    RunRecord {
        nadare: RunInfo {
            version: env!("CARGO_PKG_VERSION").into(),
            threads: rayon::current_num_threads(),
            ranks: ranks::world().size(),
            source: scene.source.clone(),
            base: std::path::absolute(&scene.base).unwrap_or_else(|_| scene.base.clone()),
            seed: scene.config.initial.random().map(|r| r.seed),
        },
        options: opts,
        scene: scene.config.clone(),
        derived: Derived {
            radius: a,
            stiffness: p.stiffness,
            alpha: p.alpha(a),
            stokes_speed: p.stokes_speed(scene.plane, a),
            flow_time: a / p.stokes_speed(scene.plane, a),
            contact_time: p.contact_time(a),
        },
    }
}

/// The outputs of a run in `dir`, in the order they are written: the
/// growing files first, so the checkpoint sees their lengths.
fn outputs(
    scene: &Scene,
    dir: &Path,
    growing: [Box<dyn Output>; 2],
    checkpoint_every: u64,
    fresh: bool,
) -> Vec<Box<dyn Output>> {
    let [trajectory, summary] = growing;
    vec![
        trajectory,
        summary,
        Box::new(Checkpoints::new(dir, checkpoint_every, fresh)),
        Box::new(FinalState::new(
            dir,
            &scene.source,
            scene.mass_density(),
            scene.inertia.is_some(),
        )),
    ]
}

/// What a run reports as it goes: each frame's summary row and, for a
/// display between frames, each step. A closure over the row is a `Watch`
/// of the frames alone; `()` watches nothing.
pub trait Watch {
    fn frame(&mut self, row: &Summary);
    /// After each step: the time reached and the step's length.
    fn step(&mut self, _time: f64, _dt: f64) {}
    /// Asked after each step and each frame: true stops the run with
    /// [`Error::Interrupted`], leaving the last frame's checkpoint to
    /// resume from.
    fn stop(&mut self) -> bool {
        false
    }
}

/// Nothing watched.
impl Watch for () {
    fn frame(&mut self, _row: &Summary) {}
}

impl<F: FnMut(&Summary)> Watch for F {
    fn frame(&mut self, row: &Summary) {
        self(row)
    }
}

/// Runs a scene to its end in `out_dir`: `run.toml`, `trajectory.lammpstrj`,
/// `summary.csv`, `final.csv`, `initial.data` and `final.data` (LAMMPS data
/// files) and, if asked, `checkpoint.bin`. `watch`
/// sees each summary row and each step (for a progress display). Input errors are found
/// before anything is written.
pub fn run(scene: &Scene, out_dir: &Path, opts: RunOptions, watch: impl Watch) -> Result<RunReport> {
    run_with(scene, out_dir, opts, vec![], watch)
}

/// [`run`], with `extra` outputs written after the standard ones (each
/// sees every frame and the end; see [`Output`]).
pub fn run_with(
    scene: &Scene,
    out_dir: &Path,
    opts: RunOptions,
    extra: Vec<Box<dyn Output>>,
    watch: impl Watch,
) -> Result<RunReport> {
    let overlap = scene.initial_overlap();
    if overlap > INITIAL_OVERLAP_LIMIT && !opts.allow_overlap {
        return Err(Error::Invalid {
            path: scene.source.clone(),
            key: "initial".into(),
            message: format!(
                "the initial spheres overlap each other or the slope by up to {overlap:.3} radii (more than {INITIAL_OVERLAP_LIMIT}); pass --allow-overlap (Python: allow_overlap = True) to run them anyway{}",
                // A run stops at overlaps beyond max_overlap: say so up front.
                if overlap > scene.max_overlap {
                    format!(", with run.max_overlap raised above them (now {})", scene.max_overlap)
                } else {
                    String::new()
                }
            ),
        });
    }
    let mut sim = Simulation::new(scene);
    // With several MPI ranks, all step the same state; the first writes.
    if !ranks::world().is_root() {
        return drive(scene, &mut sim, out_dir, &mut [], 0, watch);
    }
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    rundir::write_record(out_dir, &record(scene, opts))?;
    let growing: [Box<dyn Output>; 2] = [
        Box::new(Trajectory::create(out_dir)?),
        Box::new(SummaryTable::create(out_dir)?),
    ];
    let mut outs = outputs(scene, out_dir, growing, opts.checkpoint_every, true);
    outs.extend(extra);
    let start: Vec<[f64; 3]> = (0..scene.initial.len()).map(|i| scene.initial.position(i)).collect();
    let moving = scene.initial_velocities();
    let spheres = (&scene.initial.radius[..], &start[..], moving.as_deref());
    outputs::write_initial_data(out_dir, &scene.source, spheres, scene.mass_density())?;
    drive(scene, &mut sim, out_dir, &mut outs, 0, watch)
}

/// Continues the run in `out_dir` from its last checkpoint. The files are
/// cut back to that checkpoint, so the result is the same, bit for bit, as
/// a run that was never stopped.
pub fn resume(out_dir: &Path, watch: impl Watch) -> Result<RunReport> {
    let record = rundir::read_record(out_dir)?;
    let scene = Scene::from_config(record.scene, &record.nadare.source, &record.nadare.base)?;
    let checkpoint_path = out_dir.join(CHECKPOINT);
    if !checkpoint_path.exists() {
        return Err(Error::Checkpoint {
            path: checkpoint_path,
            message: "no checkpoint: the run stopped before its first one; start it again with `nadare run`".into(),
        });
    }
    let c = Checkpoint::read(&checkpoint_path)?;
    let mut sim = Simulation::new(&scene);
    sim.restore(&c, &checkpoint_path)?;
    if !ranks::world().is_root() {
        return drive(&scene, &mut sim, out_dir, &mut [], c.frame + 1, watch);
    }
    let growing: [Box<dyn Output>; 2] = [
        Box::new(Trajectory::reopen(out_dir, c.trajectory_len)?),
        Box::new(SummaryTable::reopen(out_dir, c.summary_len)?),
    ];
    let mut outs = outputs(&scene, out_dir, growing, record.options.checkpoint_every, false);
    drive(&scene, &mut sim, out_dir, &mut outs, c.frame + 1, watch)
}

/// The frame loop shared by `run` and `resume`.
fn drive(
    scene: &Scene,
    sim: &mut Simulation,
    dir: &Path,
    outs: &mut [Box<dyn Output>],
    first: u64,
    mut watch: impl Watch,
) -> Result<RunReport> {
    let frames = frame_count(scene);
    let mut last = None;
    for k in first..=frames {
        let t = (k as f64 * scene.output_interval).min(scene.t_end);
        let interrupted = |time| Error::Interrupted {
            time,
            dir: dir.to_path_buf(),
        };
        let went_on = sim.advance_watched(t, &mut |time, dt| {
            watch.step(time, dt);
            !watch.stop()
        });
        if let Ok(false) = went_on {
            return Err(interrupted(sim.time));
        }
        if let Err(mut e) = went_on {
            let path = dir.join(LAST_GOOD);
            // Every rank observes (it is collective); the first writes, and
            // the others wait for it before reporting the file.
            let obs = sim.observe();
            let velocity = sim.system.is_inertial().then_some(&obs.velocity[..]);
            if ranks::world().is_root() {
                outputs::write_positions_file(&path, &sim.system.radius, &obs.position, velocity)?;
            }
            ranks::world().check_agree("last good states", &sim.coords)?;
            if let Error::Stopped { last_good, .. } = &mut e {
                *last_good = Some(path);
            }
            return Err(e);
        }
        // A fast far field that misses its accuracy stops the run (the
        // frames so far are written).
        let (obs, _) = sim.observe_checked()?;
        let row = sim.summary(&obs);
        let frame = sim.frame(k, k == frames, &row, &obs);
        let mut lengths = Lengths::new();
        for out in outs.iter_mut() {
            out.frame(&frame, &lengths)?;
            lengths.extend(out.length());
        }
        watch.frame(&row);
        if k < frames && watch.stop() {
            return Err(interrupted(sim.time));
        }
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
    let frame = sim.frame(frames, true, &last, &obs);
    for out in outs.iter_mut() {
        out.finish(&frame)?;
    }
    // Every rank stepped the same state; a difference would be a bug
    // (one rank's data not reaching the others).
    ranks::world().check_agree("final states", &sim.coords)?;
    Ok(RunReport {
        stats: sim.stats(),
        frames: (frames + 1) as usize,
        last,
    })
}
