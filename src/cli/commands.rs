//! What each subcommand does: one function each, called by `main` with
//! the parsed arguments.

use super::progress::Progress;
use super::Bench;
use anyhow::{Context, Result};
use nadare::driver::{self, RunReport, Simulation, INITIAL_OVERLAP_LIMIT};
use nadare::integrators::REGISTRY;
use nadare::io::tables;
use nadare::rundir::RunOptions;
use nadare::scenes::Scene;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub(super) fn run(scene: Option<&Path>, preset: Option<&str>, out: &Path, opts: RunOptions) -> Result<()> {
    let scene = load(scene, preset)?;
    let a = scene.initial.radius.iter().sum::<f64>() / scene.initial.len() as f64;
    let ranks = nadare::ranks::world();
    if ranks.is_root() {
        let spread = match ranks.size() {
            1 => String::new(),
            n => format!(", {n} MPI ranks"),
        };
        eprintln!(
            "{}: {} spheres, plane {}, mobility {}, integrator {}, t_end {:e} s, alpha = F_g/(k a) = {:.3e}{spread}",
            scene.source.display(),
            scene.initial.len(),
            scene.plane.name(),
            scene.mobility.name(),
            scene.integrator.name,
            scene.t_end,
            scene.physics.alpha(a),
        );
    }
    let mut progress = Progress::new(Some(scene.t_end));
    let started = Instant::now();
    let report = driver::run(&scene, out, opts, &mut progress)?;
    progress.finish();
    report_run(&report, started, out);
    Ok(())
}

pub(super) fn resume(dir: &Path) -> Result<()> {
    let started = Instant::now();
    let mut progress = Progress::new(None);
    let report = driver::resume(dir, &mut progress)?;
    progress.finish();
    report_run(&report, started, dir);
    Ok(())
}

pub(super) fn velocities(scene: &Path, out: Option<&Path>) -> Result<()> {
    let scene = load(Some(scene), None)?;
    let overlap = scene.initial_overlap();
    if overlap > INITIAL_OVERLAP_LIMIT && nadare::ranks::world().is_root() {
        eprintln!(
            "warning: the spheres overlap each other or the slope by up to {overlap:.3} radii; evaluating them anyway"
        );
    }
    let mut sim = Simulation::new(&scene);
    let (obs, error) = sim.observe_checked()?;
    if !nadare::ranks::world().is_root() {
        return Ok(());
    }
    if let Some(e) = error {
        let rungs = match sim.system.far_field_rungs() {
            0 => String::new(),
            r => format!(
                ", after tightening {r} rung{} past the table's row",
                if r == 1 { "" } else { "s" }
            ),
        };
        eprintln!(
            "fmm: relative 2-norm error of the pair sum {e:.2e} on {} rows summed directly{rungs} (hydrodynamics.accuracy = {:e})",
            nadare::mobility::CHECK_ROWS,
            match scene.far_field {
                nadare::mobility::FarField::Fmm { accuracy } => accuracy,
                nadare::mobility::FarField::Direct => f64::NAN,
            }
        );
    }
    let mut text = Vec::new();
    tables::write_velocities(&mut text, &sim.system.radius, &obs.position, &obs.force, &obs.velocity)?;
    match out {
        Some(path) => std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?,
        None => std::io::stdout().write_all(&text)?,
    }
    Ok(())
}

pub(super) fn integrators() -> Result<()> {
    for s in REGISTRY {
        let dynamics = match s.dynamics {
            nadare::integrators::Dynamics::Overdamped => "overdamped",
            nadare::integrators::Dynamics::Inertial => "inertia",
            nadare::integrators::Dynamics::Both => "both",
        };
        println!("{:15} order {}  {:10}  {}", s.name, s.order, dynamics, s.summary);
    }
    Ok(())
}

/// The built-in scenes and their parameters, one row each.
pub(super) fn presets() -> Result<()> {
    println!(
        "{:22} {:9} {:>7} {:>5}  {:36} {:>5} {:>8} {:>9} {:>6}  {:10} description",
        "name", "reading", "a (mm)", "N", "starter", "phi", "alpha", "t_end (s)", "a/U0", "integrator"
    );
    for p in nadare::scenes::PRESETS {
        let scene = Scene::preset(p.name)?;
        let a = scene.config.initial.radius;
        let (starter, phi) = scene.starter().unwrap_or_else(|| ("file".into(), f64::NAN));
        println!(
            "{:22} {:9} {:>7.3} {:>5}  {:36} {:>5.2} {:>8.2e} {:>9.2e} {:>6.1}  {:10} {}",
            p.name,
            p.reading.map_or("-", |r| r.name()),
            a * 1e3,
            scene.initial.len(),
            starter,
            phi,
            scene.physics.alpha(a),
            scene.t_end,
            scene.t_end / scene.flow_time(),
            scene.integrator.name,
            p.summary
        );
    }
    Ok(())
}

pub(super) fn analyze(dir: &Path) -> Result<()> {
    let f = nadare::analysis::run::analyze(dir)?;
    if let Some(note) = &f.skipped {
        eprintln!("warning: {note}");
    }
    let what = match (f.heads.last(), f.side.last()) {
        (Some((_, h)), _) => format!("{} heads in the last frame", h.len()),
        (None, Some(s)) => format!(
            "last frame: head {:.1} a high and {:.0} a long, tail {:.0} a ({} spheres), frontal angle {:.1} degrees (line fit) / {:.1} (chord)",
            s.pile.head_height / f.radius,
            s.pile.head_length / f.radius,
            s.pile.tail_length / f.radius,
            s.pile.tail_count,
            s.pile.angle_fit_deg,
            s.pile.angle_chord_deg
        ),
        (None, None) => "no side profile".into(),
    };
    println!(
        "{} frames analysed; {what}; tables and figures in {}",
        f.frames,
        f.out.display()
    );
    Ok(())
}

pub(super) fn render(dir: &Path, frames: Vec<i64>, moving: bool, animate: bool, relative: bool) -> Result<()> {
    let opts = nadare::analysis::render::Options {
        frames,
        moving,
        animate,
        relative,
    };
    let r = nadare::analysis::render::render(dir, &opts)?;
    if let Some(note) = &r.skipped {
        eprintln!("warning: {note}");
    }
    for p in &r.pictures {
        println!("{}", p.display());
    }
    Ok(())
}

pub(super) fn bench(what: Bench) -> Result<()> {
    use nadare::bench;
    match what {
        Bench::Mobility {
            scaling: true,
            mobility,
            max_n,
            accuracies,
            out,
            ..
        } => {
            let accuracies = accuracies
                .split(',')
                .map(|e| {
                    e.trim()
                        .parse::<f64>()
                        .map_err(|_| anyhow::anyhow!("--accuracies: `{e}` is not a number"))
                })
                .collect::<Result<Vec<f64>>>()?;
            let points = bench::scaling::write(&out, mobility, max_n, &accuracies, &mut |line| eprintln!("{line}"))?;
            println!("{} rows; table in {}", points.len(), out.join("scaling.csv").display());
            Ok(())
        }
        Bench::Mobility { n, plane, mobility, .. } => {
            use nadare::mobility::MobilityKind;
            use nadare::state::Plane;
            let kind = mobility;
            let mobility = kind.name();
            anyhow::ensure!(
                matches!(kind, MobilityKind::Rpy | MobilityKind::RpyWall),
                "the benchmark times rpy or rpy-wall, not `{mobility}`"
            );
            let sizes = n.map_or(vec![500, 2000, 8000], |n| vec![n]);
            let planes = match (plane, kind.needs_wall()) {
                (None, false) => vec![Plane::Top, Plane::ThreeD],
                (None, true) => vec![Plane::Side, Plane::ThreeD],
                (Some(Plane::Top), true) => {
                    anyhow::bail!("plane `top` for the {mobility} benchmark; valid: side, 3d")
                }
                (Some(p), _) => vec![p],
            };
            println!("mobility,plane,n,fast_pairs_per_s,plain_pairs_per_s,max_relative_difference");
            for plane in planes {
                for &n in &sizes {
                    anyhow::ensure!(n >= 2, "--n must be at least 2");
                    let r = bench::mobility(plane, n, kind)?;
                    println!(
                        "{mobility},{},{n},{:.4e},{:.4e},{:.2e}",
                        plane.name(),
                        r.fast,
                        r.plain,
                        r.difference
                    );
                }
            }
            Ok(())
        }
        Bench::Stability { out, .. } => {
            let rows = bench::stability::write(&out, &mut |line| eprintln!("{line}"))?;
            println!("{rows} rows; table in {}", out.join("stability.csv").display());
            Ok(())
        }
        Bench::WorkPrecision {
            scene,
            t_end,
            out,
            only,
            ..
        } => {
            let only: Option<Vec<String>> = only.map(|s| s.split(',').map(|x| x.trim().to_string()).collect());
            let rows = bench::work_precision(&scene, t_end, &out, only.as_deref(), &mut |line| eprintln!("{line}"))?;
            println!("{} runs; table in {}", rows, out.join("work-precision.csv").display());
            Ok(())
        }
    }
}

pub(super) fn validate(
    quick: bool,
    far_field: nadare::mobility::FarField,
    out: &Path,
    reference: Option<PathBuf>,
) -> Result<()> {
    let reference = reference.unwrap_or_else(nadare::validation::references::default_dir);
    let report = nadare::validation::report::validate(
        nadare::validation::report::Options { quick, far_field },
        out,
        &reference,
        &mut |section| eprintln!("validate: {section}"),
    )?;
    let failures = report.failures();
    println!(
        "{} cases, {} failed; report in {}",
        report.cases.len(),
        failures.len(),
        out.join("REPORT.md").display()
    );
    for c in &failures {
        eprintln!("FAIL {}: measured {:e} {}, bound {}", c.id, c.measured, c.unit, c.bound);
    }
    anyhow::ensure!(failures.is_empty(), "{} validation cases failed", failures.len());
    Ok(())
}

/// `reproduce`'s options that make its plan.
pub(super) struct Planned<'a> {
    pub samples: usize,
    pub side_samples: usize,
    pub time_factor: f64,
    pub sizes: &'a str,
    pub cross_check: &'a str,
    pub questions: &'a str,
    pub beyond: nadare::reproduce::Beyond,
}

pub(super) fn reproduce(p: Planned, work: &Path, out: &Path) -> Result<()> {
    let Planned {
        samples,
        side_samples,
        time_factor,
        sizes,
        cross_check,
        questions,
        beyond,
    } = p;
    anyhow::ensure!(
        samples >= 1 && side_samples >= 1,
        "--samples and --side-samples must be at least 1"
    );
    anyhow::ensure!(
        time_factor > 0.0 && time_factor <= 1.0,
        "--time-factor must lie in (0, 1], got {time_factor}"
    );
    let list = |arg: &str, text: &str| -> Result<Vec<String>> {
        let v: Vec<String> = text
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect();
        for s in &v {
            anyhow::ensure!(
                nadare::reproduce::SIZES.iter().any(|(n, _)| n == s),
                "{arg}: unknown size `{s}`; valid: small, medium, large"
            );
        }
        Ok(v)
    };
    let plan = nadare::reproduce::Plan {
        samples,
        side_samples,
        time_factor,
        sizes: list("--sizes", sizes)?,
        cross_check: {
            let v: Vec<String> = cross_check
                .split(',')
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect();
            for p in &v {
                anyhow::ensure!(
                    p.starts_with("side-") && nadare::scenes::PRESETS.iter().any(|q| q.name == p),
                    "--cross-check: `{p}` is not a side preset (side-small, side-large-radius, ...)"
                );
            }
            v
        },
        beyond,
        questions: questions
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect(),
    };
    nadare::reproduce::reproduce(&plan, work, out, &mut |line| eprintln!("{line}"))?;
    if beyond != nadare::reproduce::Beyond::Only {
        println!("report in {}", out.join("REPORT.md").display());
    }
    if beyond != nadare::reproduce::Beyond::No {
        println!("beyond the paper in {}", out.join("BEYOND.md").display());
    }
    Ok(())
}

fn load(scene: Option<&Path>, preset: Option<&str>) -> Result<Scene> {
    let scene = match (scene, preset) {
        (Some(path), _) => Scene::from_file(path)?,
        (None, Some(name)) => Scene::preset(name)?,
        (None, None) => Scene::demo(),
    };
    if nadare::ranks::world().is_root() {
        for w in &scene.warnings {
            eprintln!("warning: {w}");
        }
    }
    Ok(scene)
}

fn report_run(report: &RunReport, started: Instant, out: &Path) {
    if !nadare::ranks::world().is_root() {
        return;
    }
    let s = report.stats;
    let inner = if s.substeps > 0 {
        format!(" ({} inner)", s.substeps)
    } else {
        String::new()
    };
    println!(
        "{} frames, {} steps{inner}, {} rejected, {} evaluations in {:.2} s; front y = {:.6e} m; output in {}",
        report.frames,
        s.steps,
        s.rejected,
        s.evaluations,
        started.elapsed().as_secs_f64(),
        report.last.front_y,
        out.display()
    );
}
