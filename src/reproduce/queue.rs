//! The queue `reproduce` makes its runs in: what a run folder holds, and
//! the runs made (and analysed) as many at once as there are threads.

use crate::analysis::run::{analyze, Findings};
use crate::driver;
use crate::error::{Error, Result};
use crate::rundir::{read_record, RunOptions, CHECKPOINT, FINAL};
use crate::scenes::{Scene, SceneConfig};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where a run records its wall time (s), next to its output.
const WALL: &str = "wall_s";

/// What a run folder holds for a planned scene.
pub(super) enum Previous {
    Done(Option<f64>),
    Stopped,
    Nothing,
}

pub(super) fn previous(dir: &Path, config: &SceneConfig) -> Previous {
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

/// A run to make in `dir` (its scene, whether to resume, the scene it was
/// made from, for its source and base folder), or with `run` none, a
/// finished run to analyse.
pub(super) struct Job<'a> {
    pub dir: PathBuf,
    pub run: Option<(SceneConfig, bool, &'a Scene)>,
}

/// A job done: the run's wall time (none for a resumed or an earlier run)
/// and its analysis.
pub(super) type Done = (Option<f64>, Findings);

/// Does `jobs`, as many at once as there are threads, each on one thread
/// (`docs/performance.md`: two samples at once on one thread each beat one
/// at a time on two), and returns what each gave, in order, saying after
/// each how many are done. A thread that finishes takes the next job, so
/// none waits for a longer run beside it; each run is analysed by the
/// thread that made it, as soon as it is made.
/// A run's bits do not depend on its threads, so neither does the report.
pub(super) fn run_all(name: &str, jobs: &[Job], progress: &mut dyn FnMut(&str)) -> Result<Vec<Done>> {
    let threads = rayon::current_num_threads().max(1).min(jobs.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut done: Vec<Option<Result<Done>>> = (0..jobs.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (sent, received) = std::sync::mpsc::channel();
        for _ in 0..threads {
            let (sent, next) = (sent.clone(), &next);
            scope.spawn(move || {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(job) = jobs.get(k) else {
                        break;
                    };
                    let result = match &pool {
                        Ok(pool) => pool.install(|| one(job)),
                        Err(e) => Err(Error::Runtime(e.to_string())),
                    };
                    let failed = result.is_err();
                    if sent.send((k, result)).is_err() || failed {
                        break;
                    }
                }
            });
        }
        drop(sent);
        let mut count = 0;
        for (k, result) in received {
            count += 1;
            done[k] = Some(result);
            progress(&format!("{name}: {count} of {} runs done", jobs.len()));
        }
    });
    // A thread stops at its first error; the jobs it left are not done.
    done.into_iter()
        .map(|w| {
            w.unwrap_or_else(|| {
                Err(Error::Runtime(format!(
                    "{name}: a run was not made after another failed"
                )))
            })
        })
        .collect()
}

/// One job: its run (resumed, or made and its wall time recorded), then
/// its analysis.
fn one(job: &Job) -> Result<Done> {
    let dir = job.dir.as_path();
    let wall = match &job.run {
        None => None,
        Some((_, true, _)) => {
            driver::resume(dir, ())?;
            None
        }
        Some((config, false, base)) => {
            let started = Instant::now();
            let scene = Scene::from_config(config.clone(), &base.source, &base.base)?;
            driver::run(&scene, dir, RunOptions::default(), ())?;
            let wall = started.elapsed().as_secs_f64();
            std::fs::write(dir.join(WALL), format!("{wall}\n")).map_err(|err| Error::io(dir.join(WALL), err))?;
            Some(wall)
        }
    };
    Ok((wall, analyze(dir)?))
}
