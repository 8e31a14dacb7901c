//! The ensembles `reproduce` runs or reuses, and the context the report's
//! sections share: the plan, the folders, the rows compared and what every
//! ensemble cost.

use super::queue::{previous, run_all, Job, Previous};
use super::results::Row;
use super::Plan;
use super::PAPER_PRESETS_ARE_RANDOM;
use crate::analysis::run::{analyze, Findings};
use crate::error::{Error, Result};
use crate::plots::{self, Axis, Series};
use crate::rundir::read_record;
use crate::scenes::{Scene, SceneConfig};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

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

/// A sample of an ensemble: its folder's finished run (and the wall time
/// recorded), a twin's folder, or a folder it runs in now.
enum Sample {
    Reused(PathBuf, Option<f64>),
    Twin(PathBuf),
    Made(PathBuf),
}

/// An ensemble a section reads: `samples` runs of `scene` named `name`,
/// and what it is, for the table of runs. Sections list theirs, so
/// [`Context::prefetch`] can make every run in one queue.
pub(crate) struct Planned {
    pub name: String,
    pub scene: Scene,
    pub samples: usize,
    pub what: String,
}

impl Planned {
    /// `samples` runs of the preset `name`.
    pub fn preset(name: &str, samples: usize) -> Result<Planned> {
        Ok(Planned {
            name: name.into(),
            scene: Scene::preset(name)?,
            samples,
            what: format!("`nadare run --preset {name}` (seed k)"),
        })
    }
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
    /// Every run analysed, by folder: a run is analysed once, by the
    /// thread that made it where it was made now.
    analysed: HashMap<PathBuf, Findings>,
    /// The runs [`Self::prefetch`] made (or resumed): theirs, not reused.
    made: Vec<PathBuf>,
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
            analysed: HashMap::new(),
            made: vec![],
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
    pub fn prefetch(&mut self, planned: &[Planned]) -> Result<()> {
        let mut jobs = vec![];
        for p in planned {
            for k in 0..p.samples {
                let (config, dir) = self.sample(&p.name, &p.scene, k);
                if self.finished.iter().any(|(c, _)| *c == config) {
                    continue;
                }
                let run = match previous(&dir, &config) {
                    Previous::Done(_) => None,
                    r => Some((config.clone(), matches!(r, Previous::Stopped), &p.scene)),
                };
                jobs.push(Job { dir: dir.clone(), run });
                self.finished.push((config, dir));
            }
        }
        let done = run_all("the report's runs", &jobs, &mut *self.progress)?;
        for (job, (_, findings)) in jobs.into_iter().zip(done) {
            if job.run.is_some() {
                self.made.push(job.dir.clone());
            }
            self.analysed.insert(job.dir, findings);
        }
        Ok(())
    }

    /// [`Self::ensemble`] of a planned one.
    pub fn planned(&mut self, p: &Planned) -> Result<Ensemble> {
        self.ensemble(&p.name, &p.scene, p.samples, &p.what)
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
                    let run = Some((config.clone(), matches!(previous, Previous::Stopped), base));
                    todo.push(Job { dir: dir.clone(), run });
                    Sample::Made(dir)
                }
            };
            samples_at.push((config, sample));
        }
        let mut made = run_all(name, &todo, &mut *self.progress)?.into_iter();
        for (k, (config, sample)) in samples_at.into_iter().enumerate() {
            let (dir, wall, status) = match sample {
                Sample::Reused(dir, wall) if self.made.contains(&dir) => (dir, wall, "made in the queue".to_string()),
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
                    let (wall, findings) = made.next().expect("one result per run");
                    self.analysed.insert(dir.clone(), findings);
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
        // Each run's analysis is its own folder's: those not analysed yet,
        // as many at once as there are threads.
        let missing: Vec<&PathBuf> = e.dirs.iter().filter(|d| !self.analysed.contains_key(*d)).collect();
        let found = missing.par_iter().map(|d| analyze(d)).collect::<Result<Vec<_>>>()?;
        self.analysed.extend(missing.into_iter().cloned().zip(found));
        e.runs = e.dirs.iter().map(|d| self.analysed[d].clone()).collect();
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
        self.planned(&Planned::preset(preset, samples)?)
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
