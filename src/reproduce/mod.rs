//! `nadare reproduce`: ensembles of the paper's presets under both readings
//! of its sizes, analysed, and a report of the paper's findings beside ours
//! (`REPORT.md` with its figures, and `results.csv`, one row per compared
//! number). Nothing is tuned to match: the presets are the paper's
//! parameters (where they differ, the preset says why), the criteria are
//! the ones `nadare analyze` documents.
//!
//! Runs already in the work folder are reused when their recorded scene is
//! the one planned and they finished, and resumed from their checkpoint
//! when they stopped; so an interrupted `reproduce` loses nothing, and a
//! report can be rewritten from its runs without running them again.

pub mod results;
pub mod stats;

mod side;
mod top;

use crate::analysis::run::{analyze, read_record, Findings};
use crate::driver::{self, RunOptions, CHECKPOINT, FINAL};
use crate::error::{Error, Result};
use crate::plots::{self, Axis, Series};
use crate::scenes::{Reading, Scene, SceneConfig, PRESETS};
use results::Row;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The paper's sizes: name and s.
pub const SIZES: [(&str, f64); 3] = [("small", 1.0), ("medium", 2.5), ("large", 5.0)];
/// The readings, the paper's presumed one first.
pub const READINGS: [Reading; 2] = [Reading::Diameter, Reading::Radius];
/// Length of the equal-alpha runs, in flow times a / U0.
const COLLAPSE_FLOW_TIMES: f64 = 10.0;
/// Where a run records its wall time (s), next to its output.
const WALL: &str = "wall_s";

/// How much to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Samples per size and reading of the circular and linear starters.
    pub samples: usize,
    /// Samples per size and reading of the side view (slow).
    pub side_samples: usize,
    /// Fraction of each preset's t_end to run (1 for the report).
    pub time_factor: f64,
    /// The sizes to run (names from [`SIZES`]).
    pub sizes: Vec<String>,
    /// Side presets run again with `adaptive` at 1e-2 to check `implicit`
    /// against (slow: hours for the small spheres).
    pub cross_check: Vec<String>,
}

impl Plan {
    fn sizes(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        SIZES.into_iter().filter(|(s, _)| self.sizes.iter().any(|x| x == s))
    }
}

/// The preset of a starter, size and reading.
pub fn preset_name(kind: &str, size: &str, reading: Reading) -> String {
    match reading {
        Reading::Diameter => format!("{kind}-{size}"),
        Reading::Radius => format!("{kind}-{size}-radius"),
    }
}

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
    /// What the ensemble is, for the table of runs.
    pub what: String,
}

impl Ensemble {
    /// The flow time a / U0 of the ensemble's scene (s).
    pub fn flow_time(&self) -> f64 {
        self.scene.flow_time()
    }

    pub fn radius(&self) -> f64 {
        self.scene.config.initial.radius
    }
}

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

/// Runs (or reuses) the ensembles and collects the report's parts.
pub(crate) struct Context<'a> {
    pub plan: &'a Plan,
    work: &'a Path,
    pub out: &'a Path,
    progress: &'a mut dyn FnMut(&str),
    /// Every ensemble run, for the table of costs.
    pub ran: Vec<(String, usize, f64, usize, usize, usize, String)>,
    pub rows: Vec<Row>,
}

impl Context<'_> {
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
            what: what.into(),
        };
        for k in 0..samples {
            let mut config = base.config.clone();
            config.initial.seed = 1 + k as u64;
            config.run.t_end *= self.plan.time_factor;
            config.run.output_interval = config.run.output_interval.map(|d| d * self.plan.time_factor);
            let dir = self.work.join(format!("{name}-{}", k + 1));
            let started = Instant::now();
            let (wall, status) = match previous(&dir, &config) {
                Previous::Done(wall) => {
                    e.reused += 1;
                    (wall, "reused".to_string())
                }
                Previous::Stopped => {
                    driver::resume(&dir, |_| {})?;
                    (None, format!("resumed, {:.1} s", started.elapsed().as_secs_f64()))
                }
                Previous::Nothing => {
                    let scene = Scene::from_config(config, &base.source, &base.base)?;
                    driver::run(&scene, &dir, RunOptions::default(), |_| {})?;
                    let wall = started.elapsed().as_secs_f64();
                    std::fs::write(dir.join(WALL), format!("{wall}\n"))
                        .map_err(|err| Error::io(dir.join(WALL), err))?;
                    (Some(wall), format!("{wall:.1} s"))
                }
            };
            if let Some(w) = wall {
                e.wall += w;
                e.timed += 1;
            }
            if let Ok(r) = read_record(&dir) {
                e.threads = r.nadare.threads;
            }
            e.runs.push(analyze(&dir)?);
            e.dirs.push(dir);
            (self.progress)(&format!("{name} sample {}/{samples} ({status})", k + 1));
        }
        // An ensemble asked for again (a section reading sample 1 of one
        // run before) is listed, and its cost counted, once: with the most
        // samples asked for.
        let entry = (
            e.name.clone(),
            samples,
            e.wall,
            e.timed,
            e.reused,
            e.threads,
            e.what.clone(),
        );
        match self.ran.iter_mut().find(|r| r.0 == e.name) {
            Some(r) if r.1 < samples => *r = entry,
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
        plots::chart(
            &self.out.join(name),
            title,
            Axis { label: x, log: false },
            Axis { label: y, log: false },
            series,
        )
    }

    /// A chart of `series` on logarithmic axes (both).
    pub fn log_chart(&self, name: &str, title: &str, x: &str, y: &str, series: &[Series]) -> Result<()> {
        plots::chart(
            &self.out.join(name),
            title,
            Axis { label: x, log: true },
            Axis { label: y, log: true },
            series,
        )
    }
}

/// Runs the ensembles in `work` and writes the report, its figures and
/// `results.csv` into `out`.
pub fn reproduce(plan: &Plan, work: &Path, out: &Path, progress: &mut dyn FnMut(&str)) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let started = Instant::now();
    let mut ctx = Context {
        plan,
        work,
        out,
        progress,
        ran: vec![],
        rows: vec![],
    };
    let mut md = intro(plan);
    md.push_str(&readings());
    md.push_str(&top::circle(&mut ctx)?);
    md.push_str(&top::line(&mut ctx)?);
    md.push_str(&top::scaling(&mut ctx)?);
    md.push_str(&side::side_view(&mut ctx)?);
    md.push_str(&side::hydrodynamics(&mut ctx)?);
    md.push_str(&side::alpha(&mut ctx)?);
    md.push_str(&side::cross_check(&mut ctx)?);
    md.push_str(&collapse_section(&mut ctx)?);
    md.push_str(&costs(&ctx, started.elapsed().as_secs_f64()));
    results::write(&out.join("results.csv"), &ctx.rows)?;
    let path = out.join("REPORT.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))
}

fn intro(plan: &Plan) -> String {
    let mut md = String::from(
        "# The paper's avalanches, reproduced\n\n\
         Made by `nadare reproduce`: the paper's runs as presets (`nadare presets`), sample k with seed k, \
         each run analysed as `nadare analyze` does (heads of the top view: `src/analysis/heads.rs`; the side \
         view's pile, head, tail and frontal angle: `src/analysis/side.rs`). Paper: Niiya, Awazu & Nishimori \
         (`../shared/seed/`). Every compared number is also in `results.csv` \
         (`figure,quantity,size,reading,paper,ours,spread,samples`; spread: the standard deviation over samples, \
         or the standard error of a fitted number), from the same rows as the tables below.\n\n",
    );
    writeln!(
        md,
        "Samples per size and reading: {} (circular and linear starters; the paper used 10), {} (side view). \
         Each run covers {} of its preset's t_end, with a frame every flow time a/U0 (U0: the Stokes speed of one \
         sphere of the mean radius).\n",
        plan.samples,
        plan.side_samples,
        if plan.time_factor == 1.0 {
            "all".to_string()
        } else {
            format!("a fraction {} ", plan.time_factor)
        }
    )
    .unwrap();
    md
}

/// The argument for reading the paper's sizes as diameters, and the
/// presets of both readings.
fn readings() -> String {
    let mut md = String::from(
        "## Two readings of the paper's sizes\n\n\
         The paper gives the particle size as \"(1 +- 0.05) s x 1e-3 m\" (s = 1, 2.5, 5) and calls it the radius. \
         It also says that its linear starter holds 2000 particles in a band 0.35 / 0.85 / 1.7 m long and \
         \"10 particles thick\", placed without touching. Read as a radius, that band is 20 s mm thick and its \
         spheres would cover 2000 pi (s mm)^2 / (L x 20 s mm) = 0.90 of it: above the densest random packing \
         of disks (about 0.82-0.84) and near hexagonal packing (0.91), so the placement the paper states is \
         impossible with 5 % polydispersity. Read as a diameter (radius 0.5 s mm), the band is 10 s mm thick \
         and the spheres cover 0.45 of it, which random placement reaches. So the diameter reading is the only \
         one in which the paper's stated geometry is possible, and it is the reading of the presets without \
         suffix; the literal reading keeps its presets as `*-radius`, with a band 20 diameters thick (area \
         fraction 0.45; the paper's 10 cannot hold the spheres). The choice rests on the geometry alone, not on \
         which reading matches the paper's results; both are run and shown below.\n\n\
         | preset | reading | radius (mm) | spheres | starter | area fraction | alpha = F_g/(k a) | t_end (flow times) | integrator |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for p in PRESETS.iter().filter(|p| p.reading.is_some()) {
        let Ok(scene) = Scene::preset(p.name) else { continue };
        let a = scene.config.initial.radius;
        let (starter, phi) = scene.starter().unwrap_or_default();
        writeln!(
            md,
            "| `{}` | {} | {:.3} | {} | {starter} | {phi:.2} | {:.2e} | {:.0} | `{}` |",
            p.name,
            p.reading.map_or("", |r| r.name()),
            a * 1e3,
            scene.initial.len(),
            scene.physics.alpha(a),
            scene.t_end / scene.flow_time(),
            scene.integrator.name
        )
        .unwrap();
    }
    md.push_str(
        "\nIn units of the radius the two readings' starters differ only in the band thickness (20 against 40 \
         radii) and the disk radius (130 against 65 radii); the side view's triangle is 180 radii in both (the \
         paper gives no size). The readings also differ in alpha, by a factor 4.\n\n",
    );
    md
}

/// One reduced-unit scene run at radius a and 2 a: the same seed, so the
/// same starter in units of a; Euler at one contact time. Their
/// stiffnesses, fronts in radii against time in flow times, and the
/// largest difference of any sphere's position in radii at the end.
pub struct Collapse {
    pub alpha: [f64; 2],
    pub stiffness: [f64; 2],
    pub fronts: [Vec<(f64, f64)>; 2],
    pub deviation: f64,
}

/// Runs the two scenes of [`Collapse`] for `flow_times` flow times.
pub fn collapse(flow_times: f64) -> Result<Collapse> {
    // The paper's spring at 1 mm, and one contact time in flow times.
    let (paper, a) = (crate::physics::Physics::default(), 1e-3);
    let tau = paper.contact_time(a) * paper.stokes_speed(crate::state::Plane::Top, a) / a;
    let text = |radius: f64| {
        format!(
            "[units]\nreduced = true\n[contact]\nalpha = {:e}\n[initial]\ncount = 300\nradius = {radius:e}\ndisk_radius = 30.0\n[integrator]\nkind = \"euler\"\ndt = {tau:e}\n[run]\nt_end = {flow_times:e}\noutput_interval = {:e}\n",
            paper.alpha(a),
            flow_times / 10.0
        )
    };
    let mut c = Collapse {
        alpha: [0.0; 2],
        stiffness: [0.0; 2],
        fronts: Default::default(),
        deviation: 0.0,
    };
    let mut reduced: [Vec<f64>; 2] = Default::default();
    for (k, radius) in [a, 2.0 * a].into_iter().enumerate() {
        let scene = Scene::from_toml(&text(radius), Path::new("<collapse>"), Path::new("."))?;
        let flow = scene.flow_time();
        (c.alpha[k], c.stiffness[k]) = (scene.physics.alpha(radius), scene.physics.stiffness);
        let mut sim = driver::Simulation::new(&scene);
        let n = scene.initial.len();
        for frame in 0..=10 {
            sim.advance_to(frame as f64 * scene.output_interval)?;
            let pos: Vec<[f64; 3]> = (0..n)
                .map(|i| crate::state::expand(scene.plane, &sim.coords, n, i))
                .collect();
            c.fronts[k].push((sim.time / flow, crate::analysis::front_mean(&pos, 0.01) / radius));
        }
        reduced[k] = sim.coords.iter().map(|x| x / radius).collect();
    }
    c.deviation = reduced[0]
        .iter()
        .zip(&reduced[1])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    Ok(c)
}

fn collapse_section(ctx: &mut Context) -> Result<String> {
    let started = Instant::now();
    let flow_times = COLLAPSE_FLOW_TIMES * ctx.plan.time_factor;
    let c = collapse(flow_times)?;
    let wall = started.elapsed().as_secs_f64();
    ctx.ran.push((
        "collapse".into(),
        2,
        wall,
        2,
        0,
        rayon::current_num_threads(),
        "the equal-alpha pair below".into(),
    ));
    ctx.chart(
        "collapse.png",
        "Equal alpha: front in radii against time in flow times",
        "t U0 / a",
        "front / a",
        &[
            Series::line("a = 1 mm, k = 10 N/m", c.fronts[0].clone()),
            Series::markers("a = 2 mm, k = 40 N/m", c.fronts[1].clone()),
        ],
    )?;
    Ok(format!(
        "## Dimensionless form\n\nThe model has one parameter, alpha = F_g / (k a). Two 300-sphere circular starters, \
         radius 1 mm with k = {:.0} N/m and radius 2 mm with k = {:.0} N/m (alphas {:.4e} and {:.4e}: the same), same \
         seed, `euler` at one contact time, {flow_times:.0} flow times a/U0: the largest difference of any sphere's \
         position, in radii, at the end is {:.2e} (the two runs took {wall:.1} s of wall time). With a factor of 2 every quantity changes by a power of two, \
         which is exact in floating point, so the agreement is to the bit; any length or time hard-wired into the \
         forces, the mobility, the contact search or the integrators would break it. Their fronts in radii against \
         time in flow times lie on one curve:\n\n![collapse](collapse.png)\n\n",
        c.stiffness[0], c.stiffness[1], c.alpha[0], c.alpha[1], c.deviation
    ))
}

/// The table of what every ensemble cost.
fn costs(ctx: &Context, total: f64) -> String {
    // CPU seconds recorded, by kind of ensemble.
    let cpu =
        |pick: &dyn Fn(&str) -> bool| -> f64 { ctx.ran.iter().filter(|r| pick(&r.0)).map(|r| r.2 * r.5 as f64).sum() };
    let adaptive = cpu(&|n| n.ends_with("-adaptive"));
    let side = cpu(&|n| n.starts_with("side") && !n.ends_with("-adaptive"));
    let top = cpu(&|n| n.starts_with("circle") || n.starts_with("line"));
    let mut md = format!(
        "## Ensembles run\n\nThis `reproduce` took {total:.0} s of wall time; runs reused from its work folder \
         (made earlier, by `reproduce` or by hand with the same scene) are counted with the wall time recorded \
         when they were made, where it was. The recorded runs took {:.0} CPU seconds (wall time times threads) for \
         the top view, {:.0} for the side view and {:.0} for the `adaptive` cross-check; on this 2-core machine a \
         regeneration from an empty work folder without the cross-check takes about half their sum in wall time.\n\n\
         | ensemble | samples | wall (s) | runs timed | runs reused | threads | what |\n|---|---|---|---|---|---|---|\n",
        top, side, adaptive
    );
    for (name, samples, wall, timed, reused, threads, what) in &ctx.ran {
        writeln!(
            md,
            "| {name} | {samples} | {wall:.1} | {timed} | {reused} | {threads} | {what} |"
        )
        .unwrap();
    }
    md
}
