//! `run` and `resume`: the driver on a thread of its own while the caller's
//! thread, the GIL released between looks, watches for Ctrl-C and prints
//! the progress. Ctrl-C stops the run after its current step; the last
//! frame's checkpoint is on disk, and `resume` continues from it.

use crate::{error, released, warn};
use nadare::driver::{self, RunReport, Watch};
use nadare::measures::Summary;
use nadare::rundir::RunOptions;
use nadare::scenes::Scene;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Seconds between progress lines.
const EVERY: f64 = 10.0;
/// How often the caller's thread looks for Ctrl-C.
const LOOK: Duration = Duration::from_millis(50);

/// Where the run is, as its watch last saw it.
#[derive(Default)]
struct Shared {
    stop: AtomicBool,
    /// Time (s), last step (s), steps taken.
    at: Mutex<(f64, f64, u64)>,
    /// Whether the run's thread is done, and its signal.
    done: Mutex<bool>,
    wake: Condvar,
}

impl Shared {
    /// Waits up to [`LOOK`] for the run to end; whether it has.
    fn wait(&self) -> bool {
        let done = self.done.lock().expect("not poisoned");
        *self
            .wake
            .wait_timeout_while(done, LOOK, |d| !*d)
            .expect("not poisoned")
            .0
    }
}

/// The run's watch: records where it is, and stops it when asked.
struct Relay(Arc<Shared>);

impl Watch for Relay {
    fn frame(&mut self, row: &Summary) {
        let mut at = self.0.at.lock().expect("not poisoned");
        (at.0, at.1) = (row.time, row.dt);
    }

    fn step(&mut self, time: f64, dt: f64) {
        let mut at = self.0.at.lock().expect("not poisoned");
        *at = (time, dt, at.2 + 1);
    }

    fn stop(&mut self) -> bool {
        self.0.stop.load(Ordering::Relaxed)
    }
}

type Work = Box<dyn FnOnce(Relay) -> nadare::Result<RunReport> + Send>;

/// Runs `work` on its own thread (in a pool of `threads`, or the global
/// one), printing progress to `sys.stderr` every [`EVERY`] seconds when
/// `progress`, and turning Ctrl-C into a clean stop and a
/// `KeyboardInterrupt`.
fn drive(
    py: Python<'_>,
    out: &Path,
    threads: Option<i64>,
    progress: bool,
    t_end: Option<f64>,
    work: Work,
) -> PyResult<RunReport> {
    let pool = match threads {
        Some(n) if n < 1 => return Err(crate::Error::new_err(format!("threads: must be at least 1, got {n}"))),
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n as usize)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("threads: {e}")))?,
        ),
        None => None,
    };
    let shared = Arc::new(Shared::default());
    let relay = Relay(shared.clone());
    let signal = shared.clone();
    let handle = std::thread::spawn(move || {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match pool {
            Some(p) => p.install(|| work(relay)),
            None => work(relay),
        }));
        *signal.done.lock().expect("not poisoned") = true;
        signal.wake.notify_all();
        outcome
    });
    let started = Instant::now();
    let mut last = started;
    let mut interrupt = None;
    while !py.detach(|| shared.wait()) {
        if interrupt.is_none() {
            if let Err(e) = py.check_signals() {
                shared.stop.store(true, Ordering::Relaxed);
                interrupt = Some(e);
            }
        }
        if progress && last.elapsed().as_secs_f64() >= EVERY {
            last = Instant::now();
            let (t, dt, steps) = *shared.at.lock().expect("not poisoned");
            let share = t_end.map_or(String::new(), |end| format!("{:.1} %: ", 100.0 * t / end));
            let line = format!(
                "nadare: {share}t = {t:.3e} s, dt = {dt:.2e} s, {steps} steps, {:.0} s elapsed\n",
                started.elapsed().as_secs_f64()
            );
            stderr(py, &line)?;
        }
    }
    let outcome = py
        .detach(|| handle.join())
        .expect("the run's thread catches its panics")
        .map_err(|_| PyRuntimeError::new_err("nadare: internal error in the run (a bug; please report it)"))?;
    if let Some(e) = interrupt {
        if let Err(nadare::Error::Interrupted { time, .. }) = &outcome {
            let line = format!(
                "nadare: interrupted at t = {time:e} s; nadare.resume({:?}) continues from the last checkpoint\n",
                out.display().to_string()
            );
            stderr(py, &line)?;
        }
        return Err(e);
    }
    let report = outcome.map_err(error)?;
    if progress {
        let s = report.stats;
        let line = format!(
            "nadare: {} frames, {} steps, {} rejected, {} evaluations in {:.2} s; front y = {:.6e} m\n",
            report.frames,
            s.steps,
            s.rejected,
            s.evaluations,
            started.elapsed().as_secs_f64(),
            report.last.front_y
        );
        stderr(py, &line)?;
    }
    Ok(report)
}

fn stderr(py: Python<'_>, line: &str) -> PyResult<()> {
    py.import("sys")?.getattr("stderr")?.call_method1("write", (line,))?;
    Ok(())
}

/// Runs a scene into the folder `out`, as `nadare run` does, and returns
/// the folder. `scene` is TOML text (a particle file's path is relative
/// to the working directory), or `preset` names a built-in scene
/// (`presets()`); with neither, the embedded demo. `threads` sizes the
/// pool (results are the same on any number); `progress` prints a line to
/// `sys.stderr` every 10 s and one at the end; `allow_overlap` runs
/// initial spheres that overlap by more than 1 % of a radius;
/// `checkpoint_every` frames a checkpoint (0: none). A folder that holds
/// a run is written over. The GIL is released during
/// the run. Ctrl-C stops it after its current step and raises
/// `KeyboardInterrupt`; `resume(out)` continues it, to the same bits.
#[pyfunction]
#[pyo3(signature = (scene=None, *, preset=None, out, threads=None, progress=true, allow_overlap=false, checkpoint_every=1))]
#[allow(clippy::too_many_arguments)] // Python's keywords, one each.
pub(crate) fn run(
    py: Python<'_>,
    scene: Option<String>,
    preset: Option<String>,
    out: PathBuf,
    threads: Option<i64>,
    progress: bool,
    allow_overlap: bool,
    checkpoint_every: u64,
) -> PyResult<String> {
    if out.as_os_str().is_empty() {
        return Err(crate::Error::new_err("out: must name a folder"));
    }
    let scene = released(py, move || match (scene, preset) {
        (Some(_), Some(name)) => Err(nadare::Error::Argument {
            option: "preset",
            message: format!("give a scene or a preset, not both (preset `{name}`)"),
        }),
        (Some(text), None) => Scene::from_toml(&text, Path::new("<scene>"), Path::new(".")),
        (None, Some(name)) => Scene::preset(&name),
        (None, None) => Ok(Scene::demo()),
    })?
    .map_err(error)?;
    for w in &scene.warnings {
        warn(py, w, 2)?;
    }
    let t_end = scene.t_end;
    let opts = RunOptions {
        allow_overlap,
        checkpoint_every,
    };
    let dir = out.clone();
    drive(
        py,
        &out,
        threads,
        progress,
        Some(t_end),
        Box::new(move |relay| driver::run(&scene, &dir, opts, relay)),
    )?;
    Ok(out.display().to_string())
}

/// Continues the stopped run in `out` from its last checkpoint, as
/// `nadare resume` does; the finished output is the same, bit for bit, as
/// a run never stopped. Returns the folder.
#[pyfunction]
#[pyo3(signature = (out, *, threads=None, progress=true))]
pub(crate) fn resume(py: Python<'_>, out: PathBuf, threads: Option<i64>, progress: bool) -> PyResult<String> {
    let dir = out.clone();
    drive(
        py,
        &out,
        threads,
        progress,
        None,
        Box::new(move |relay| driver::resume(&dir, relay)),
    )?;
    Ok(out.display().to_string())
}
