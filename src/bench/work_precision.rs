//! `nadare bench work-precision`: wall time against error for every
//! integrator on a benchmark scene, against a converged reference run.

use crate::driver::Simulation;
use crate::error::{Error, Result};
use crate::integrators::{Spec, Trial, TrialStep, REGISTRY};
use crate::measures::front_mean;
use crate::plots::{self, Axis, Series};
use crate::scenes::Scene;
use crate::state::expand;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Centroid and front of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Marks {
    time: f64,
    centroid: [f64; 3],
    front: f64,
}

fn marks(sim: &Simulation) -> Marks {
    let n = sim.system.len();
    let pos: Vec<[f64; 3]> = (0..n)
        .map(|i| expand(sim.system.plane, sim.positions(), n, i))
        .collect();
    let (centroid, _) = crate::measures::centroid_and_front(&pos);
    Marks {
        time: sim.time,
        centroid,
        front: front_mean(&pos, 0.01),
    }
}

/// Runs `scene` to its end, marking every output time; wall seconds, or
/// the error that stopped it.
fn marked_run(scene: &Scene) -> (std::result::Result<Vec<Marks>, String>, f64, crate::integrators::Stats) {
    let mut sim = Simulation::new(scene);
    let frames = (scene.t_end / scene.output_interval).round() as usize;
    let start = Instant::now();
    let mut out = vec![marks(&sim)];
    for k in 1..=frames {
        if let Err(e) = sim.advance_to(k as f64 * scene.output_interval) {
            return (Err(e.to_string()), start.elapsed().as_secs_f64(), sim.stats());
        }
        out.push(marks(&sim));
    }
    (Ok(out), start.elapsed().as_secs_f64(), sim.stats())
}

/// One run of a sweep: integrator, dt (or first trial step), tolerance.
pub type Setting = (&'static str, Option<f64>, Option<f64>);

/// A work-precision benchmark: its preset, end time and frames (in the
/// preset's units: seconds, or flow times for a reduced scene), and the
/// sweep of (integrator, dt, tolerance) from coarse to fine, dt in the same
/// units.
pub struct Benchmark {
    pub preset: &'static str,
    pub t_end: f64,
    pub frames: usize,
    pub sweep: fn() -> Vec<Setting>,
}

/// The benchmarks `nadare bench work-precision --scene` runs.
pub const BENCHMARKS: [Benchmark; 2] = [
    Benchmark {
        preset: "bench-circle-small",
        t_end: 1e-3,
        frames: 10,
        sweep: sweep_circle,
    },
    Benchmark {
        preset: "bench-side",
        t_end: 6.0,
        frames: 12,
        sweep: sweep_side,
    },
];

/// The benchmark's scene with another integrator and end time.
fn variant(b: &Benchmark, t_end: f64, kind: &str, dt: Option<f64>, tolerance: Option<f64>) -> Result<Scene> {
    let base = Scene::preset(b.preset)?;
    let mut config = base.config.clone();
    config.run.t_end = t_end;
    config.run.output_interval = Some(t_end / b.frames as f64);
    config.integrator.kind = kind.into();
    config.integrator.dt = dt;
    if let Some(t) = tolerance {
        config.integrator.tolerance = t;
    }
    Scene::from_config(config, &base.source, &base.base)
}

/// The top-view sweep, in seconds: every registered integrator's
/// `bench_circle` trials.
pub fn sweep_circle() -> Vec<Setting> {
    sweep(
        |s| s.trials.bench_circle,
        |step| match step {
            TrialStep::Seconds(dt) => dt,
            other => panic!("bench-circle-small trials are in seconds, not {other:?}"),
        },
    )
}

/// The side-view sweep, in flow times (a contact time is 7.7e-5 of one
/// for these spheres): every registered integrator's `bench_side` trials.
/// `imex` and `mts` are listed to show their refusal.
pub fn sweep_side() -> Vec<Setting> {
    let tau = 7.7e-5;
    sweep(
        |s| s.trials.bench_side,
        |step| match step {
            TrialStep::ContactTimes(k) => k * tau,
            TrialStep::FlowTimes(t) => t,
            other => panic!("bench-side trials are in contact or flow times, not {other:?}"),
        },
    )
}

/// The trials `which` picks from every registered integrator of the
/// overdamped model, in registry order, with their steps through `dt`.
fn sweep(which: fn(&Spec) -> &'static [Trial], dt: impl Fn(TrialStep) -> f64) -> Vec<Setting> {
    REGISTRY
        .iter()
        .filter(|s| s.overdamped())
        .flat_map(|s| which(s).iter().map(move |t| (s.name, t)))
        .map(|(name, t)| (name, Some(dt(t.step)), t.tolerance))
        .collect()
}

const REFERENCE_TOLERANCE: f64 = 1e-5;

/// Reference marks for `t_end`: read from `benches/reference/` if there,
/// else computed with `adaptive` at a tolerance of 1e-5 radii (explicit,
/// its steps far below the stability limit) and written there.
fn reference(b: &Benchmark, t_end: f64, progress: &mut dyn FnMut(&str)) -> Result<Vec<Marks>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/reference");
    let dir = if dir.is_dir() {
        dir
    } else {
        Path::new("benches/reference").to_path_buf()
    };
    let path = dir.join(format!("{}-{t_end:e}.csv", b.preset));
    if let Ok(text) = std::fs::read_to_string(&path) {
        let rows: Option<Vec<Marks>> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("time"))
            .map(|l| {
                let v: Vec<f64> = l.split(',').filter_map(|c| c.parse().ok()).collect();
                (v.len() == 5).then(|| Marks {
                    time: v[0],
                    centroid: [v[1], v[2], v[3]],
                    front: v[4],
                })
            })
            .collect();
        return rows.ok_or_else(|| Error::Parse {
            path: path.clone(),
            message: "malformed reference".into(),
        });
    }
    progress(&format!(
        "computing the reference (adaptive, tolerance {REFERENCE_TOLERANCE}) into {}",
        path.display()
    ));
    let base = Scene::preset(b.preset)?;
    let first = 0.1 * base.physics.contact_time(base.config.initial.radius)
        / if base.config.units.reduced {
            base.flow_time()
        } else {
            1.0
        };
    let scene = variant(b, t_end, "adaptive", Some(first), Some(REFERENCE_TOLERANCE))?;
    let (marks, wall, stats) = marked_run(&scene);
    let marks = marks.map_err(Error::Runtime)?;
    let mut text = format!(
        "# {} reference: adaptive at tolerance {REFERENCE_TOLERANCE} radii, {} steps, {} rejected, {wall:.1} s wall\n# made by `nadare bench work-precision --scene {}`\ntime,centroid_x,centroid_y,centroid_z,front\n",
        b.preset, stats.steps, stats.rejected, b.preset
    );
    for m in &marks {
        writeln!(
            text,
            "{:e},{:e},{:e},{:e},{:e}",
            m.time, m.centroid[0], m.centroid[1], m.centroid[2], m.front
        )
        .unwrap();
    }
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    Ok(marks)
}

/// Largest deviation of the centroid and of the front from the reference,
/// over all frames, in mean radii.
fn deviation(run: &[Marks], reference: &[Marks], a: f64) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for (m, r) in run.iter().zip(reference) {
        let dc = (0..3)
            .map(|d| (m.centroid[d] - r.centroid[d]).powi(2))
            .sum::<f64>()
            .sqrt();
        worst.0 = worst.0.max(dc / a);
        worst.1 = worst.1.max((m.front - r.front).abs() / a);
    }
    worst
}

/// Runs the sweep of the benchmark on `scene` and writes
/// `work-precision.csv` and `.png` into `out`; returns the number of runs.
pub fn work_precision(
    scene: &str,
    t_end: Option<f64>,
    out: &Path,
    only: Option<&[String]>,
    progress: &mut dyn FnMut(&str),
) -> Result<usize> {
    let Some(b) = BENCHMARKS.iter().find(|b| b.preset == scene) else {
        return Err(Error::Unknown {
            what: "benchmark scene",
            name: scene.into(),
            valid: BENCHMARKS.iter().map(|b| b.preset).collect::<Vec<_>>().join(", "),
        });
    };
    let t_end = t_end.unwrap_or(b.t_end);
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let reference = reference(b, t_end, progress)?;
    let a = {
        let s = Scene::preset(b.preset)?;
        s.initial.radius.iter().sum::<f64>() / s.initial.len() as f64
    };
    let mut csv = String::from(
        "integrator,dt,tolerance,wall_s,steps,rejected,evaluations,substeps,error_centroid,error_front,error,status\n",
    );
    let mut series: Vec<Series> = vec![];
    let mut runs = 0;
    for (kind, dt, tol) in (b.sweep)() {
        if only.is_some_and(|o| !o.iter().any(|k| k == kind)) {
            continue;
        }
        let (result, wall, stats) = match variant(b, t_end, kind, dt, tol) {
            Ok(scene) => marked_run(&scene),
            // An integrator the scene refuses (unfit for it): say so.
            Err(e @ Error::Invalid { .. }) => (Err(format!("refused: {e}")), 0.0, Default::default()),
            Err(e) => return Err(e),
        };
        runs += 1;
        let (ec, ef, status) = match &result {
            Ok(m) if m.len() == reference.len() => {
                let (ec, ef) = deviation(m, &reference, a);
                (ec, ef, "ok".to_string())
            }
            Ok(_) => (f64::NAN, f64::NAN, "frames differ from the reference".into()),
            Err(e) => (
                f64::INFINITY,
                f64::INFINITY,
                format!("stopped: {}", e.replace(',', ";")),
            ),
        };
        let err = ec.max(ef);
        let dt_s = dt.map_or(String::new(), |d| format!("{d:e}"));
        let tol_s = tol.map_or(String::new(), |t| format!("{t:e}"));
        writeln!(
            csv,
            "{kind},{dt_s},{tol_s},{wall:.3},{},{},{},{},{ec:.4e},{ef:.4e},{err:.4e},{status}",
            stats.steps, stats.rejected, stats.evaluations, stats.substeps
        )
        .unwrap();
        progress(&format!(
            "{kind:10} dt {dt_s:8} tol {tol_s:6}: {wall:8.2} s, {} steps, error {err:.3e} radii ({status})",
            stats.steps
        ));
        if err.is_finite() {
            match series.iter_mut().find(|s| s.label == kind) {
                Some(s) => s.points.push((wall, err)),
                None => series.push(Series::line(kind, vec![(wall, err)])),
            }
        }
    }
    let path = out.join("work-precision.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    draw(b, t_end, out, series)?;
    Ok(runs)
}

/// `work-precision.png`: each integrator's runs, and the target error of
/// half a radius.
fn draw(b: &Benchmark, t_end: f64, out: &Path, mut series: Vec<Series>) -> Result<()> {
    for s in &mut series {
        s.points.sort_by(|p, q| p.0.total_cmp(&q.0));
    }
    // The target line across the runs' wall times only.
    let (t0, t1) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, 0.0f64), |m, t| (m.0.min(t), m.1.max(t)));
    let (t0, t1) = if t1 > t0 { (t0, t1) } else { (0.1, 5000.0) };
    series.push(Series::line("0.5 radius", vec![(t0, 0.5), (t1, 0.5)]));
    plots::chart(
        &out.join("work-precision.png"),
        &format!("{}, t_end = {t_end:e}: wall time against error", b.preset),
        Axis {
            label: "wall time (s)",
            log: true,
            integer: false,
        },
        Axis {
            label: "error (radii)",
            log: true,
            integer: false,
        },
        &series,
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_sweeps_measure_every_registered_integrator() {
        for b in super::BENCHMARKS {
            let sweep = (b.sweep)();
            for spec in crate::integrators::REGISTRY.iter().filter(|s| s.overdamped()) {
                assert!(
                    sweep.iter().any(|s| s.0 == spec.name),
                    "{} is not in the work-precision sweep of {}",
                    spec.name,
                    b.preset
                );
            }
        }
    }

    #[test]
    fn the_front_is_the_mean_of_the_most_downslope_spheres() {
        let pos: Vec<[f64; 3]> = (0..200).map(|i| [0.0, i as f64, 0.0]).collect();
        assert_eq!(super::front_mean(&pos, 0.01), 0.5);
        assert_eq!(super::front_mean(&pos[..10], 0.01), 0.0);
    }
}
