//! The `nadare` command line: parses arguments, calls the library, reports.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nadare::driver::{self, RunReport, Simulation, INITIAL_OVERLAP_LIMIT};
use nadare::integrators::REGISTRY;
use nadare::io::tables;
use nadare::rundir::RunOptions;
use nadare::scenes::Scene;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Overdamped avalanches of light spheres in a viscous fluid, with
/// Rotne-Prager-Yamakawa hydrodynamics.
#[derive(Parser)]
#[command(name = "nadare", version, about, long_about = None)]
pub struct Cli {
    /// Worker threads for the pair sums (default: all cores). Results are
    /// bitwise identical for any count.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Bench {
    /// Pairs per second of the RPY pair sum: nadare's kernel and the plain sum.
    Mobility {
        /// Number of spheres (default: 500, 2000 and 8000).
        #[arg(long, value_name = "N")]
        n: Option<usize>,
        /// Plane: top, side or 3d (default: top and 3d; side and 3d for
        /// rpy-wall).
        #[arg(long, value_name = "P")]
        plane: Option<String>,
        /// Mobility: rpy (default) or rpy-wall (the spheres then rest one
        /// radius above the wall).
        #[arg(long, value_name = "KIND", default_value = "rpy")]
        mobility: String,
    },
    /// Wall time against error for every integrator on a benchmark scene.
    ///
    /// Error: the largest deviation, over the frames, of the centroid and of
    /// the front (mean y of the 1 % most downslope spheres) from a converged
    /// reference run, in mean radii. Writes DIR/work-precision.csv and
    /// DIR/work-precision.png.
    WorkPrecision {
        /// bench-circle-small (top view, 1 ms) or bench-side (the pressed
        /// pile, 6 flow times).
        #[arg(long, default_value = "bench-circle-small", value_name = "NAME")]
        scene: String,
        /// Simulated time, in the scene's units (default: its own).
        #[arg(long, value_name = "T")]
        t_end: Option<f64>,
        /// Output folder.
        #[arg(long, default_value = "bench-out", value_name = "DIR")]
        out: PathBuf,
        /// Only these integrators (comma separated; default: all).
        #[arg(long, value_name = "LIST")]
        only: Option<String>,
    },
    /// The largest stable step of every fixed-step integrator (the mean
    /// step of the adaptive ones) against the contact stiffness (k x1, x10,
    /// x100) and the sphere size (s = 1, 2.5, 5), on 300 pressed spheres.
    /// Writes DIR/stability.csv.
    Stability {
        /// Output folder.
        #[arg(long, default_value = "bench-out", value_name = "DIR")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write its trajectory, summary and final state.
    ///
    /// Writes DIR/trajectory.lammpstrj (LAMMPS dump with ITEM: TIME; open it
    /// in OVITO), DIR/summary.csv (one row per frame) and DIR/final.csv.
    Run {
        /// Scene file (TOML). Without one (and without --preset), runs the
        /// embedded demo: 300 spheres sliding in the top view.
        #[arg(conflicts_with = "preset")]
        scene: Option<PathBuf>,
        /// A built-in scene instead of a file (`nadare presets` lists them).
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
        /// Output folder (created if missing).
        #[arg(long, default_value = "out", value_name = "DIR")]
        out: PathBuf,
        /// Run even if the initial spheres overlap by more than 1 % of a radius.
        #[arg(long)]
        allow_overlap: bool,
        /// Write DIR/checkpoint.bin every N frames, atomically (0: never).
        /// `nadare resume DIR` continues from it.
        #[arg(long, default_value_t = 1, value_name = "N")]
        checkpoint_every: u64,
    },
    /// Continue a stopped run from its last checkpoint.
    ///
    /// The output files are cut back to that checkpoint, so the finished
    /// trajectory is identical, bit for bit, to a run that never stopped.
    Resume {
        /// The run's output folder.
        dir: PathBuf,
    },
    /// Evaluate forces and velocities once, at the initial configuration.
    ///
    /// CSV columns id,x,y,z,radius,fx,fy,fz,vx,vy,vz with 17 significant digits.
    Velocities {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output CSV file (default: standard output).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// List the integrators `[integrator] kind` accepts.
    Integrators,
    /// List the built-in scenes `run --preset` accepts.
    Presets,
    /// Analyse a run's output folder: front, centroid and spread against
    /// time, heads (top view) or the head-tail structure and frontal angle
    /// (side view), velocity maps in the frame moving with the front. Writes
    /// CSV and PNG into DIR/analysis.
    Analyze {
        /// The folder `nadare run` wrote.
        dir: PathBuf,
    },
    /// Pictures of a run: chosen frames as PNG snapshots and the whole run
    /// as an animated GIF, spheres to scale at true aspect, coloured by
    /// speed. Writes into DIR/render.
    Render {
        /// The folder `nadare run` wrote.
        dir: PathBuf,
        /// Frames to draw, comma separated (0 the first, -1 the last;
        /// default: first, middle, last).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        frames: Vec<i64>,
        /// In the frame moving with the front.
        #[arg(long)]
        moving: bool,
        /// Also write the whole run as animation.gif.
        #[arg(long)]
        animate: bool,
    },
    /// Measure speed: the pair sum, or run time against error.
    Bench {
        #[command(subcommand)]
        what: Bench,
    },
    /// Run every validation case and write a report with plots.
    ///
    /// Analytic laws, energy relaxation, integrator convergence, LAMMPS,
    /// pystokes and exact hydrodynamics, the sedimenting cloud. Writes
    /// DIR/REPORT.md and its PNG figures; exits non-zero if any case fails.
    Validate {
        /// A smaller run that finishes within a few minutes on 2 cores.
        #[arg(long)]
        quick: bool,
        /// Output folder; a fresh one by default, so the committed report
        /// (`--out validation`) is only rewritten when asked for.
        #[arg(long, default_value = "validate-out", value_name = "DIR")]
        out: PathBuf,
        /// Folder with the reference data (default: the source tree's reference/).
        #[arg(long, value_name = "DIR")]
        reference: Option<PathBuf>,
    },
    /// Run ensembles of the paper's presets and write a report of the
    /// paper's findings beside ours, with figures, into OUT/REPORT.md and
    /// OUT/results.csv.
    ///
    /// Both readings of the paper's sizes (as diameters: the presets without
    /// suffix; as radii: `*-radius`). Finished runs in the work folder with
    /// the planned scene are reused and stopped ones resumed, so an
    /// interrupted reproduce loses nothing.
    Reproduce {
        /// Samples per size and reading of the circular and linear starters.
        #[arg(long, default_value_t = 10)]
        samples: usize,
        /// Samples per size and reading of the side view (slower: `adaptive`).
        #[arg(long, default_value_t = 1)]
        side_samples: usize,
        /// Fraction of each preset's t_end to run.
        #[arg(long, default_value_t = 1.0, value_name = "F")]
        time_factor: f64,
        /// The sizes to run, comma separated.
        #[arg(long, default_value = "small,medium,large", value_name = "LIST")]
        sizes: String,
        /// Also run these side presets with `adaptive` at 1e-2 and compare
        /// (comma separated; slow: hours for small spheres).
        #[arg(long, default_value = "", value_name = "LIST")]
        cross_check: String,
        /// Where the runs go.
        #[arg(long, default_value = "reproduce-runs", value_name = "DIR")]
        work: PathBuf,
        /// Where the report goes.
        #[arg(long, default_value = "validation/paper", value_name = "DIR")]
        out: PathBuf,
    },
}

pub fn main() -> Result<()> {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        anyhow::ensure!(n >= 1, "--threads must be at least 1");
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("setting up the thread pool")?;
    }
    match cli.command {
        Command::Run {
            scene,
            preset,
            out,
            allow_overlap,
            checkpoint_every,
        } => run(
            scene.as_deref(),
            preset.as_deref(),
            &out,
            RunOptions {
                allow_overlap,
                checkpoint_every,
            },
        ),
        Command::Resume { dir } => {
            let started = Instant::now();
            let mut progress = Progress::new();
            let report = driver::resume(&dir, |row| progress.update(row.time, None, row.dt))?;
            progress.finish();
            report_run(&report, started, &dir);
            Ok(())
        }
        Command::Velocities { scene, out } => velocities(&scene, out.as_deref()),
        Command::Reproduce {
            samples,
            side_samples,
            time_factor,
            sizes,
            cross_check,
            work,
            out,
        } => {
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
                sizes: list("--sizes", &sizes)?,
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
            };
            nadare::reproduce::reproduce(&plan, &work, &out, &mut |line| eprintln!("{line}"))?;
            println!("report in {}", out.join("REPORT.md").display());
            Ok(())
        }
        Command::Validate { quick, out, reference } => {
            let reference = reference.unwrap_or_else(nadare::validation::references::default_dir);
            let report = nadare::validation::report::validate(
                nadare::validation::report::Options { quick },
                &out,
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
        Command::Presets => presets(),
        Command::Render {
            dir,
            frames,
            moving,
            animate,
        } => {
            let opts = nadare::analysis::render::Options {
                frames,
                moving,
                animate,
            };
            let r = nadare::analysis::render::render(&dir, &opts)?;
            if let Some(note) = &r.skipped {
                eprintln!("warning: {note}");
            }
            for p in &r.pictures {
                println!("{}", p.display());
            }
            Ok(())
        }
        Command::Analyze { dir } => {
            let f = nadare::analysis::run::analyze(&dir)?;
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
        Command::Bench { what } => bench(what),
        Command::Integrators => {
            for s in REGISTRY {
                println!("{:10} order {}  {}", s.name, s.order, s.summary);
            }
            Ok(())
        }
    }
}

fn load(scene: Option<&Path>, preset: Option<&str>) -> Result<Scene> {
    let scene = match (scene, preset) {
        (Some(path), _) => Scene::from_file(path)?,
        (None, Some(name)) => Scene::preset(name)?,
        (None, None) => Scene::demo(),
    };
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// A run's progress: a bar on a terminal; otherwise (a batch job, a log
/// file) a line on stderr every [`Progress::EVERY`] seconds.
struct Progress {
    bar: ProgressBar,
    terminal: bool,
    started: Instant,
    last: Instant,
}

impl Progress {
    const EVERY: f64 = 10.0;

    fn new() -> Progress {
        let now = Instant::now();
        Progress {
            bar: progress_bar(),
            terminal: std::io::stderr().is_terminal(),
            started: now,
            last: now,
        }
    }

    /// At simulated time `t` of `t_end` (when known), with step `dt`.
    fn update(&mut self, t: f64, t_end: Option<f64>, dt: f64) {
        if let Some(end) = t_end {
            self.bar.set_position((1000.0 * t / end) as u64);
        }
        self.bar.set_message(format!("t = {t:.3e} s, dt = {dt:.2e} s"));
        if !self.terminal && self.last.elapsed().as_secs_f64() >= Self::EVERY {
            self.last = Instant::now();
            let share = t_end.map_or(String::new(), |end| format!("{:.0} %: ", 100.0 * t / end));
            eprintln!(
                "progress: {share}t = {t:.3e} s, dt = {dt:.2e} s, {:.0} s elapsed",
                self.started.elapsed().as_secs_f64()
            );
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// A progress bar on a terminal, hidden otherwise.
fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} [{elapsed_precise}, eta {eta}]")
            .expect("valid template"),
    );
    bar
}

fn report_run(report: &RunReport, started: Instant, out: &Path) {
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

fn run(scene: Option<&Path>, preset: Option<&str>, out: &Path, opts: RunOptions) -> Result<()> {
    let scene = load(scene, preset)?;
    let a = scene.initial.radius.iter().sum::<f64>() / scene.initial.len() as f64;
    eprintln!(
        "{}: {} spheres, plane {}, mobility {}, integrator {}, t_end {:e} s, alpha = F_g/(k a) = {:.3e}",
        scene.source.display(),
        scene.initial.len(),
        scene.plane.name(),
        scene.mobility.name(),
        scene.integrator.name,
        scene.t_end,
        scene.physics.alpha(a),
    );
    let mut progress = Progress::new();
    let started = Instant::now();
    let report = driver::run(&scene, out, opts, |row| {
        progress.update(row.time, Some(scene.t_end), row.dt)
    })?;
    progress.finish();
    report_run(&report, started, out);
    Ok(())
}

/// The built-in scenes and their parameters, one row each.
fn presets() -> Result<()> {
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

fn velocities(scene: &Path, out: Option<&Path>) -> Result<()> {
    let scene = load(Some(scene), None)?;
    let overlap = scene.initial_overlap();
    if overlap > INITIAL_OVERLAP_LIMIT {
        eprintln!("warning: the spheres overlap by up to {overlap:.3} radii; evaluating them anyway");
    }
    let mut sim = Simulation::new(&scene);
    let obs = sim.observe();
    let mut text = Vec::new();
    tables::write_velocities(&mut text, &sim.system.radius, &obs.position, &obs.force, &obs.velocity)?;
    match out {
        Some(path) => std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?,
        None => std::io::stdout().write_all(&text)?,
    }
    Ok(())
}

fn bench(what: Bench) -> Result<()> {
    use nadare::bench;
    match what {
        Bench::Mobility { n, plane, mobility } => {
            use nadare::state::Plane;
            let kind = nadare::mobility::MobilityKind::from_name(&mobility)?;
            anyhow::ensure!(
                matches!(kind.name(), "rpy" | "rpy-wall"),
                "the benchmark times rpy or rpy-wall, not `{mobility}`"
            );
            let sizes = n.map_or(vec![500, 2000, 8000], |n| vec![n]);
            let planes = match (plane.as_deref(), kind.needs_wall()) {
                (None, false) => vec![Plane::Top, Plane::ThreeD],
                (None, true) => vec![Plane::Side, Plane::ThreeD],
                (Some("top"), false) => vec![Plane::Top],
                (Some("side"), _) => vec![Plane::Side],
                (Some("3d"), _) => vec![Plane::ThreeD],
                (Some(other), _) => anyhow::bail!(
                    "plane `{other}` for the {mobility} benchmark; valid: {}",
                    if kind.needs_wall() { "side, 3d" } else { "top, side, 3d" }
                ),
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
        Bench::Stability { out } => {
            let rows = bench::stability::write(&out, &mut |line| eprintln!("{line}"))?;
            println!("{rows} rows; table in {}", out.join("stability.csv").display());
            Ok(())
        }
        Bench::WorkPrecision {
            scene,
            t_end,
            out,
            only,
        } => {
            let only: Option<Vec<String>> = only.map(|s| s.split(',').map(|x| x.trim().to_string()).collect());
            let rows = bench::work_precision(&scene, t_end, &out, only.as_deref(), &mut |line| eprintln!("{line}"))?;
            println!("{} runs; table in {}", rows, out.join("work-precision.csv").display());
            Ok(())
        }
    }
}
