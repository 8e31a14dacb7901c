//! The `nadare` command line: parses arguments, calls the library, reports.
//! The arguments are here; what each subcommand does, in `commands.rs`.

mod commands;
mod progress;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use nadare::rundir::RunOptions;
use std::path::PathBuf;

/// Overdamped avalanches of light spheres in a viscous fluid, with
/// Rotne-Prager-Yamakawa hydrodynamics.
#[derive(Parser)]
#[command(name = "nadare", version, about, long_about = None)]
pub struct Cli {
    /// Worker threads for the pair sums (default: all cores): the same as
    /// the subcommand's own --threads, for those that take one.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

// `--threads`, only on the subcommands whose work rayon parallelises (runs
// and pair sums): on the others it would do nothing.
#[derive(Args, Clone, Copy)]
struct Threads {
    /// Worker threads for the pair sums (default: all cores). Results are
    /// bitwise identical for any count.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

/// `direct` or `fmm`, as a scene's `hydrodynamics.far_field` names them.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum FarFieldArg {
    Direct,
    Fmm,
}

impl FarFieldArg {
    /// With the accuracy, checked as a scene's is.
    fn with(self, accuracy: f64) -> anyhow::Result<nadare::mobility::FarField> {
        use nadare::mobility::{FarField, Mobility, MobilityKind};
        let far_field = match self {
            FarFieldArg::Direct => FarField::Direct,
            FarFieldArg::Fmm => FarField::Fmm { accuracy },
        };
        Mobility::new(MobilityKind::Rpy, 1.0).with_far_field(far_field)?;
        Ok(far_field)
    }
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
        plane: Option<nadare::state::Plane>,
        /// Mobility: rpy (default) or rpy-wall (the spheres then rest one
        /// radius above the wall).
        #[arg(long, value_name = "KIND", default_value = "rpy")]
        mobility: nadare::mobility::MobilityKind,
        /// Instead: the cost of one product (of --mobility) as N grows,
        /// direct and fmm, in 3d and top (3d and side for rpy-wall), with
        /// fmm's sampled error and memory per sphere; writes
        /// OUT/scaling.csv and OUT/scaling.png.
        #[arg(long)]
        scaling: bool,
        /// --scaling: the largest N (sizes 1e3, 3e3, ... up to it).
        #[arg(long, default_value_t = 1_000_000, value_name = "N")]
        max_n: usize,
        /// --scaling: fmm's accuracies, comma-separated.
        #[arg(long, default_value = "1e-3,1e-4,1e-6", value_name = "E,E")]
        accuracies: String,
        /// --scaling: output folder.
        #[arg(long, default_value = "bench-out", value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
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
        #[command(flatten)]
        threads: Threads,
    },
    /// The largest stable step of every fixed-step integrator (the mean
    /// step of the adaptive ones) against the contact stiffness (k x1, x10,
    /// x100) and the sphere size (s = 1, 2.5, 5), on 300 pressed spheres.
    /// Writes DIR/stability.csv.
    Stability {
        /// Output folder.
        #[arg(long, default_value = "bench-out", value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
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
        #[command(flatten)]
        threads: Threads,
    },
    /// Continue a stopped run from its last checkpoint.
    ///
    /// The output files are cut back to that checkpoint, so the finished
    /// trajectory is identical, bit for bit, to a run that never stopped.
    Resume {
        /// The run's output folder.
        dir: PathBuf,
        #[command(flatten)]
        threads: Threads,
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
        #[command(flatten)]
        threads: Threads,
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
    /// speed; a 3D run also from the side and obliquely from downslope.
    /// Writes into DIR/render.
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
        /// Colour by the along-slope velocity relative to the front's.
        #[arg(long)]
        relative: bool,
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
        /// Evaluate every pair sum (rpy, rpy-wall, rp-paper) by `fmm` (the
        /// fast multipole method) instead of `direct`.
        #[arg(long, default_value = "direct", value_name = "HOW")]
        far_field: FarFieldArg,
        /// The fast multipole method's accuracy (relative 2-norm error of the pair sum).
        #[arg(long, default_value_t = nadare::mobility::FarField::DEFAULT_ACCURACY, value_name = "E")]
        accuracy: f64,
        #[command(flatten)]
        threads: Threads,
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
        /// Samples per size and reading of the side view (slower: 15-20
        /// CPU seconds per 2000-sphere run, `implicit`; 10, as the committed
        /// report).
        #[arg(long, default_value_t = 10)]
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
        /// Also answer the paper's open questions (what sets the head size,
        /// size mixtures, a 3D avalanche, particle inertia): writes BEYOND.md beside the
        /// report (hours more of CPU time on 2 cores: its Runs table records each ensemble's).
        #[arg(long)]
        beyond: bool,
        /// Only the open questions: BEYOND.md and its rows of results.csv
        /// (the report's rows there are kept), without rerunning the report.
        #[arg(long, conflicts_with = "beyond")]
        beyond_only: bool,
        /// With --beyond-only, answer only these questions again (comma
        /// separated: law, mixtures, 3d, inertia, inertia-top, inertia-law, frontal, frontal-inertia); the others'
        /// text, rows and runs stay as OUT's BEYOND.md and results.csv have them.
        #[arg(long, default_value = "", value_name = "LIST", requires = "beyond_only")]
        question: String,
        /// Where the runs go.
        #[arg(long, default_value = "reproduce-runs", value_name = "DIR")]
        work: PathBuf,
        /// Where the report goes.
        #[arg(long, default_value = "validation/paper", value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
    },
}

impl Bench {
    fn threads(&self) -> Threads {
        match self {
            Bench::Mobility { threads, .. }
            | Bench::WorkPrecision { threads, .. }
            | Bench::Stability { threads, .. } => *threads,
        }
    }
}

impl Command {
    /// Whether the subcommand runs one simulation, which several MPI ranks
    /// can share; the others would repeat their work on every rank.
    fn spreads(&self) -> bool {
        matches!(
            self,
            Command::Run { .. } | Command::Resume { .. } | Command::Velocities { .. }
        )
    }

    /// The subcommand's own `--threads`, or its name where it takes none.
    fn threads(&self) -> std::result::Result<Threads, &'static str> {
        match self {
            Command::Run { threads, .. }
            | Command::Resume { threads, .. }
            | Command::Velocities { threads, .. }
            | Command::Validate { threads, .. }
            | Command::Reproduce { threads, .. } => Ok(*threads),
            Command::Bench { what } => Ok(what.threads()),
            Command::Integrators => Err("integrators"),
            Command::Presets => Err("presets"),
            Command::Analyze { .. } => Err("analyze"),
            Command::Render { .. } => Err("render"),
        }
    }
}

/// Sizes the thread pool from `--threads`, given before the subcommand
/// (`nadare --threads N run`, as scripts do) or after it.
fn set_threads(before: Option<usize>, own: std::result::Result<Threads, &str>) -> Result<()> {
    let n = match (before, own) {
        (Some(_), Err(name)) => anyhow::bail!("--threads: `nadare {name}` runs no pair sums"),
        (Some(_), Ok(Threads { threads: Some(_) })) => {
            anyhow::bail!("--threads given twice, before and after the subcommand")
        }
        (Some(n), Ok(_)) => Some(n),
        (None, own) => own.ok().and_then(|t| t.threads),
    };
    if let Some(n) = n {
        anyhow::ensure!(n >= 1, "--threads must be at least 1");
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("setting up the thread pool")?;
    }
    Ok(())
}

/// An error every rank meets alike, before any work: the ranks end
/// together rather than by an abort (which can lose their messages).
#[derive(Debug)]
pub struct OnEveryRank(&'static str);

impl std::fmt::Display for OnEveryRank {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

impl std::error::Error for OnEveryRank {}

pub fn main() -> Result<()> {
    let cli = Cli::parse();
    set_threads(cli.threads, cli.command.threads())?;
    if nadare::ranks::world().size() > 1 && !cli.command.spreads() {
        return Err(OnEveryRank(
            "only `nadare run`, `resume` and `velocities` spread over MPI ranks; run this one without mpiexec",
        )
        .into());
    }
    match cli.command {
        Command::Run {
            scene,
            preset,
            out,
            allow_overlap,
            checkpoint_every,
            ..
        } => commands::run(
            scene.as_deref(),
            preset.as_deref(),
            &out,
            RunOptions {
                allow_overlap,
                checkpoint_every,
            },
        ),
        Command::Resume { dir, .. } => commands::resume(&dir),
        Command::Velocities { scene, out, .. } => commands::velocities(&scene, out.as_deref()),
        Command::Reproduce {
            samples,
            side_samples,
            time_factor,
            sizes,
            cross_check,
            beyond,
            beyond_only,
            question,
            work,
            out,
            ..
        } => commands::reproduce(
            commands::Planned {
                samples,
                side_samples,
                time_factor,
                sizes: &sizes,
                cross_check: &cross_check,
                questions: &question,
                beyond: match (beyond, beyond_only) {
                    (_, true) => nadare::reproduce::Beyond::Only,
                    (true, false) => nadare::reproduce::Beyond::Also,
                    (false, false) => nadare::reproduce::Beyond::No,
                },
            },
            &work,
            &out,
        ),
        Command::Validate {
            quick,
            out,
            reference,
            far_field,
            accuracy,
            ..
        } => commands::validate(quick, far_field.with(accuracy)?, &out, reference),
        Command::Presets => commands::presets(),
        Command::Render {
            dir,
            frames,
            moving,
            animate,
            relative,
        } => commands::render(&dir, frames, moving, animate, relative),
        Command::Analyze { dir } => commands::analyze(&dir),
        Command::Bench { what } => commands::bench(what),
        Command::Integrators => commands::integrators(),
    }
}
