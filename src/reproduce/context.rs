//! The ensembles `reproduce` runs or reuses, and the context the report's
//! sections share: the plan, the folders, the rows compared and what every
//! ensemble cost.

use super::results::Row;
use super::Plan;
use super::PAPER_PRESETS_ARE_RANDOM;
use crate::analysis::run::{analyze, Findings};
use crate::driver;
use crate::error::{Error, Result};
use crate::plots::{self, Axis, Series};
use crate::rundir::{read_record, RunOptions, CHECKPOINT, FINAL};
use crate::scenes::{Scene, SceneConfig};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where a run records its wall time (s), next to its output.
const WALL: &str = "wall_s";

/// One ensemble: its runs' findings and folders, and what they cost.
pub(crate) struct Ensemble {
    pub name: String,
    pub scene: Scene,
    pub runs: Vec<Findings>,
    pub dirs: Vec<PathBuf>,
    /// Wall time of the runs made now or recorded by an earlier
    /// `reproduce` (s), and how many of them that covers.
    pub wall: f64,
    pub timed: usize,
    pub reused: usize,
    /// Threads the runs used (the last run's record).
    pub threads: usize,
    /// CPU seconds of each timed run: its wall time times its threads.
    pub cpu: Vec<f64>,
    /// What the ensemble is, for the table of runs.
    pub what: String,
}

impl Ensemble {
    /// A series of `value(run, k)` at each frame k every run has
    /// (`frames(run)` of them): the mean over the samples against sample
    /// 1's time of frame k (`time`) in flow times, the spread as error bars.
    pub fn over_samples(
        &self,
        series: Series,
        frames: impl Fn(&Findings) -> usize,
        time: impl Fn(&Findings, usize) -> f64,
        value: impl Fn(&Findings, usize) -> f64,
    ) -> Series {
        let frames = self.runs.iter().map(frames).min().unwrap_or(0);
        let flow = self.flow_time();
        let (mut points, mut errors) = (vec![], vec![]);
        for k in 0..frames {
            let (m, sd) = super::stats::mean_sd(&self.runs.iter().map(|r| value(r, k)).collect::<Vec<_>>());
            points.push((time(&self.runs[0], k) / flow, m));
            errors.push(sd);
        }
        Series { points, ..series }.with_errors(errors)
    }

    /// The flow time a / U0 of the ensemble's scene (s).
    pub fn flow_time(&self) -> f64 {
        self.scene.flow_time()
    }

    pub fn radius(&self) -> f64 {
        self.scene.config.initial.radius
    }
}

/// What one ensemble cost, for the tables of runs.
pub(crate) struct Cost {
    pub name: String,
    pub samples: usize,
    /// Wall time (s) of the runs timed, and their CPU seconds (each run's
    /// wall time times its threads).
    pub wall: f64,
    pub cpu: f64,
    /// The CPU seconds of its fastest timed run (infinite with none).
    pub fastest: f64,
    pub timed: usize,
    pub reused: usize,
    pub what: String,
}

impl Cost {
    /// The row of the tables of runs.
    pub fn row(&self) -> String {
        format!(
            "| {} | {} | {:.1} | {:.1} | {} | {} | {} |",
            self.name, self.samples, self.wall, self.cpu, self.timed, self.reused, self.what
        )
    }
}

/// The header of the tables of runs.
pub(crate) const COST_HEADER: &str =
    "| ensemble | samples | wall (s) | CPU (s) | runs timed | runs reused | what |\n|---|---|---|---|---|---|---|\n";

/// What a run folder holds for a planned scene.
enum Previous {
    Done(Option<f64>),
    Stopped,
    Nothing,
}

fn previous(dir: &Path, config: &SceneConfig) -> Previous {
    // A record missing or unreadable: nothing to reuse, run it again.
    let Ok(record) = read_record(dir) else {
        return Previous::Nothing;
    };
    if record.scene != *config {
        return Previous::Nothing;
    }
    if dir.join(FINAL).is_file() {
        let wall = std::fs::read_to_string(dir.join(WALL))
            .ok()
            .and_then(|s| s.trim().parse().ok());
        return Previous::Done(wall);
    }
    if dir.join(CHECKPOINT).is_file() {
        Previous::Stopped
    } else {
        Previous::Nothing
    }
}

/// A sample of an ensemble: its folder's finished run (and the wall time
/// recorded), a twin's folder, or a folder it runs in now.
enum Sample {
    Reused(PathBuf, Option<f64>),
    Twin(PathBuf),
    Made(PathBuf),
}

/// Runs `todo` (folder, scene, whether to resume, the scene it was made
/// from, for its source and base folder), as many at once as
/// there are threads, each on one thread (`docs/performance.md`: two
/// samples at once on one thread each beat one at a time on two), and
/// returns each new run's wall time (none for a resumed one), in order,
/// saying after each run how many are made. A thread that finishes takes
/// the next run, so none waits for a longer run beside it.
/// A run's bits do not depend on its threads, so neither does the report.
fn run_all(
    name: &str,
    todo: &[(PathBuf, SceneConfig, bool, &Scene)],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Option<f64>>> {
    let jobs = rayon::current_num_threads().max(1).min(todo.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut walls: Vec<Option<Result<Option<f64>>>> = (0..todo.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (sent, received) = std::sync::mpsc::channel();
        for _ in 0..jobs {
            let (sent, next) = (sent.clone(), &next);
            scope.spawn(move || {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((dir, config, resume, base)) = todo.get(k) else {
                        break;
                    };
                    let wall = match &pool {
                        Ok(pool) => pool.install(|| run_one(dir, config, *resume, base)),
                        Err(e) => Err(Error::Runtime(e.to_string())),
                    };
                    let failed = wall.is_err();
                    if sent.send((k, wall)).is_err() || failed {
                        break;
                    }
                }
            });
        }
        drop(sent);
        let mut made = 0;
        for (k, wall) in received {
            made += 1;
            walls[k] = Some(wall);
            progress(&format!("{name}: {made} of {} runs made", todo.len()));
        }
    });
    // A thread stops at its first error; the runs it left are not made.
    walls
        .into_iter()
        .map(|w| {
            w.unwrap_or_else(|| {
                Err(Error::Runtime(format!(
                    "{name}: a run was not made after another failed"
                )))
            })
        })
        .collect()
}

/// One run in `dir` (resumed, or made and its wall time recorded).
fn run_one(dir: &Path, config: &SceneConfig, resume: bool, base: &Scene) -> Result<Option<f64>> {
    if resume {
        driver::resume(dir, ())?;
        return Ok(None);
    }
    let started = Instant::now();
    let scene = Scene::from_config(config.clone(), &base.source, &base.base)?;
    driver::run(&scene, dir, RunOptions::default(), ())?;
    let wall = started.elapsed().as_secs_f64();
    std::fs::write(dir.join(WALL), format!("{wall}\n")).map_err(|err| Error::io(dir.join(WALL), err))?;
    Ok(Some(wall))
}

/// Runs (or reuses) the ensembles and collects the report's parts.
pub(crate) struct Context<'a> {
    pub plan: &'a Plan,
    work: &'a Path,
    pub out: &'a Path,
    progress: &'a mut dyn FnMut(&str),
    /// Every ensemble run, for the table of costs.
    pub ran: Vec<Cost>,
    pub rows: Vec<Row>,
    /// Every finished run's scene and folder: a preset that is another's
    /// scene under another name (`side-large` and `side-medium-radius`)
    /// reads the other's runs instead of running them again.
    finished: Vec<(SceneConfig, PathBuf)>,
}

impl<'a> Context<'a> {
    pub fn new(plan: &'a Plan, work: &'a Path, out: &'a Path, progress: &'a mut dyn FnMut(&str)) -> Context<'a> {
        Context {
            plan,
            work,
            out,
            progress,
            ran: vec![],
            rows: vec![],
            finished: vec![],
        }
    }

    /// Sample `k` of the ensemble `name` of `base`: its scene (seed k + 1,
    /// t_end and output interval scaled by the plan's time factor) and
    /// folder.
    fn sample(&self, name: &str, base: &Scene, k: usize) -> (SceneConfig, PathBuf) {
        let mut config = base.config.clone();
        config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM).seed = 1 + k as u64;
        config.run.t_end *= self.plan.time_factor;
        config.run.output_interval = config.run.output_interval.map(|d| d * self.plan.time_factor);
        (config, self.work.join(format!("{name}-{}", k + 1)))
    }

    /// Makes the runs the ensembles `planned` (name, scene, samples) lack,
    /// all in one queue, before a section asks for them: a thread that
    /// finishes one ensemble's last run takes the next ensemble's first
    /// instead of waiting for the run beside it. A scene planned under two
    /// names is run once.
    pub fn prefetch(&mut self, planned: &[(String, Scene, usize)]) -> Result<()> {
        let (mut todo, mut seen) = (vec![], vec![]);
        for (name, base, samples) in planned {
            for k in 0..*samples {
                let (config, dir) = self.sample(name, base, k);
                if seen.contains(&config) {
                    continue;
                }
                match previous(&dir, &config) {
                    Previous::Done(_) => {}
                    p => todo.push((dir, config.clone(), matches!(p, Previous::Stopped), base)),
                }
                seen.push(config);
            }
        }
        run_all("the paper's presets", &todo, &mut *self.progress).map(|_| ())
    }

    /// `samples` runs of `base` (seeds 1, 2, ...), its t_end and output
    /// interval scaled by the plan's time factor, in `work/NAME-k`.
    pub fn ensemble(&mut self, name: &str, base: &Scene, samples: usize, what: &str) -> Result<Ensemble> {
        let mut e = Ensemble {
            name: name.into(),
            scene: base.clone(),
            runs: vec![],
            dirs: vec![],
            wall: 0.0,
            timed: 0,
            reused: 0,
            threads: rayon::current_num_threads(),
            cpu: vec![],
            what: what.into(),
        };
        // What each sample needs: its own finished run, a twin's (the same
        // scene under another name), or a run (resumed where stopped).
        let mut todo = Vec::new();
        let mut samples_at = Vec::new();
        for k in 0..samples {
            let (config, dir) = self.sample(name, base, k);
            let twin = self.finished.iter().find(|(c, _)| *c == config).map(|(_, d)| d.clone());
            let sample = match (previous(&dir, &config), twin) {
                (Previous::Done(wall), _) => Sample::Reused(dir, wall),
                (_, Some(twin)) => Sample::Twin(twin),
                (previous, None) => {
                    todo.push((dir.clone(), config.clone(), matches!(previous, Previous::Stopped), base));
                    Sample::Made(dir)
                }
            };
            samples_at.push((config, sample));
        }
        let mut made = run_all(name, &todo, &mut *self.progress)?.into_iter();
        for (k, (config, sample)) in samples_at.into_iter().enumerate() {
            let (dir, wall, status) = match sample {
                Sample::Reused(dir, wall) => {
                    e.reused += 1;
                    (dir, wall, "reused".to_string())
                }
                Sample::Twin(dir) => {
                    e.reused += 1;
                    let status = format!("the same scene as {}, reused", dir.display());
                    (dir, None, status)
                }
                Sample::Made(dir) => {
                    let wall = made.next().expect("one result per run");
                    let status = wall.map_or("resumed".to_string(), |w| format!("{w:.1} s"));
                    (dir, wall, status)
                }
            };
            if !self.finished.iter().any(|(c, _)| *c == config) {
                self.finished.push((config, dir.clone()));
            }
            if let Ok(r) = read_record(&dir) {
                e.threads = r.nadare.threads;
            }
            if let Some(w) = wall {
                e.wall += w;
                e.timed += 1;
                e.cpu.push(w * e.threads as f64);
            }
            e.dirs.push(dir);
            (self.progress)(&format!("{name} sample {}/{samples} ({status})", k + 1));
        }
        // Each run's analysis is its own folder's: as many at once as there
        // are threads, in the samples' order.
        e.runs = e.dirs.par_iter().map(|d| analyze(d)).collect::<Result<_>>()?;
        // An ensemble asked for again (a section reading sample 1 of one
        // run before) is listed, and its cost counted, once: with the most
        // samples asked for.
        let entry = Cost {
            name: e.name.clone(),
            samples,
            wall: e.wall,
            // A fold from +0: an empty f64 sum is -0, printed "-0".
            cpu: e.cpu.iter().fold(0.0, |a, c| a + c),
            fastest: e.cpu.iter().cloned().fold(f64::INFINITY, f64::min),
            timed: e.timed,
            reused: e.reused,
            what: e.what.clone(),
        };
        match self.ran.iter_mut().find(|r| r.name == e.name) {
            Some(r) if r.samples < samples => *r = entry,
            Some(_) => {}
            None => self.ran.push(entry),
        }
        Ok(e)
    }

    /// [`Self::ensemble`] of a preset.
    pub fn preset(&mut self, preset: &str, samples: usize) -> Result<Ensemble> {
        let scene = Scene::preset(preset)?;
        self.ensemble(
            preset,
            &scene,
            samples,
            &format!("`nadare run --preset {preset}` (seed k)"),
        )
    }

    /// Copies a figure a run made into the report's folder.
    pub fn copy(&self, from: &Path, name: &str) -> Result<()> {
        std::fs::copy(from, self.out.join(name))
            .map(|_| ())
            .map_err(|e| Error::io(from, e))
    }

    pub fn chart(&self, name: &str, title: &str, x: &str, y: &str, series: &[Series]) -> Result<()> {
        self.draw(name, title, linear(x, false), linear(y, false), series)
    }

    /// A chart whose y axis counts (ticks at whole numbers).
    pub fn count_chart(&self, name: &str, title: &str, x: &str, y: &str, series: &[Series]) -> Result<()> {
        self.draw(name, title, linear(x, false), linear(y, true), series)
    }

    /// A chart of `series` on logarithmic axes (both).
    pub fn log_chart(&self, name: &str, title: &str, x: &str, y: &str, series: &[Series]) -> Result<()> {
        let log = |label| Axis {
            label,
            log: true,
            integer: false,
        };
        self.draw(name, title, log(x), log(y), series)
    }

    fn draw(&self, name: &str, title: &str, x: Axis, y: Axis, series: &[Series]) -> Result<()> {
        plots::chart(&self.out.join(name), title, x, y, series)
    }
}

fn linear(label: &str, integer: bool) -> Axis<'_> {
    Axis {
        label,
        log: false,
        integer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two presets that are one scene (as `side-large` and
    /// `side-medium-radius`): the second reads the first's runs, and none
    /// of its own is made.
    #[test]
    fn a_scene_under_two_names_runs_once() {
        let plan = Plan {
            samples: 1,
            side_samples: 1,
            time_factor: 1e-3,
            sizes: vec![],
            cross_check: vec![],
            beyond: super::super::Beyond::No,
            questions: vec![],
        };
        let work = tempfile::tempdir().unwrap();
        let mut quiet = |_: &str| {};
        let mut ctx = Context::new(&plan, work.path(), work.path(), &mut quiet);
        let demo = Scene::preset("demo").unwrap();
        let first = ctx.ensemble("one", &demo, 2, "").unwrap();
        let second = ctx.ensemble("two", &demo, 2, "").unwrap();
        assert_eq!(first.dirs, second.dirs);
        assert_eq!((first.reused, second.reused), (0, 2));
        assert!(!work.path().join("two-1").exists());
    }
}
