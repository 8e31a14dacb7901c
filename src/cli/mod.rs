//! The `nadare` command line: parses arguments, calls the library, reports.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nadare::driver::{self, Simulation};
use nadare::integrators::REGISTRY;
use nadare::io::tables;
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
enum Command {
    /// Run a scene and write its trajectory, summary and final state.
    ///
    /// Writes DIR/trajectory.lammpstrj (LAMMPS dump with ITEM: TIME; open it
    /// in OVITO), DIR/summary.csv (one row per frame) and DIR/final.csv.
    Run {
        /// Scene file (TOML). Without one, runs the embedded demo: 300
        /// spheres sliding in the top view.
        scene: Option<PathBuf>,
        /// Output folder (created if missing).
        #[arg(long, default_value = "out", value_name = "DIR")]
        out: PathBuf,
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
        Command::Run { scene, out } => run(scene.as_deref(), &out),
        Command::Velocities { scene, out } => velocities(&scene, out.as_deref()),
        Command::Integrators => {
            for s in REGISTRY {
                println!("{:10} order {}  {}", s.name, s.order, s.summary);
            }
            Ok(())
        }
    }
}

fn load(scene: Option<&Path>) -> Result<Scene> {
    Ok(match scene {
        Some(path) => Scene::from_file(path)?,
        None => Scene::demo(),
    })
}

fn run(scene: Option<&Path>, out: &Path) -> Result<()> {
    let scene = load(scene)?;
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
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} [{elapsed_precise}, eta {eta}]")
            .expect("valid template"),
    );
    let started = Instant::now();
    let report = driver::run(&scene, out, |row| {
        bar.set_position((1000.0 * row.time / scene.t_end) as u64);
        bar.set_message(format!("t = {:.3e} s, dt = {:.2e} s", row.time, row.dt));
    })?;
    bar.finish_and_clear();
    let s = report.stats;
    println!(
        "{} frames, {} steps, {} rejected, {} evaluations in {:.2} s; front y = {:.6e} m; output in {}",
        report.frames,
        s.steps,
        s.rejected,
        s.evaluations,
        started.elapsed().as_secs_f64(),
        report.last.front_y,
        out.display()
    );
    Ok(())
}

fn velocities(scene: &Path, out: Option<&Path>) -> Result<()> {
    let scene = load(Some(scene))?;
    let mut sim = Simulation::new(&scene);
    let obs = sim.observe();
    let mut text = Vec::new();
    tables::write_velocities(
        &mut text,
        &sim.system.radius,
        &obs.position,
        &obs.force,
        &obs.velocity,
    )?;
    match out {
        Some(path) => {
            std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?
        }
        None => std::io::stdout().write_all(&text)?,
    }
    Ok(())
}
