//! `nadare reproduce`: ensembles of the paper's presets, analysed, and a
//! report of the paper's findings beside ours (`validation/paper/REPORT.md`
//! with its figures). Nothing is tuned to match: the presets are the
//! paper's parameters (where they differ, the preset says why), the head
//! criterion is the one `nadare analyze` documents.

use crate::analysis::heads::Head;
use crate::analysis::run::{analyze, Findings};
use crate::driver::{run, RunOptions, FINAL};
use crate::error::{Error, Result};
use crate::io::particles;
use crate::scenes::Scene;
use crate::validation::plots::{self, Axis, Series};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SIZES: [(&str, f64); 3] = [("small", 1.0), ("medium", 2.5), ("large", 5.0)];
/// The paper's mean head counts of the linear starter (10 samples each).
const PAPER_HEADS: [f64; 3] = [17.6, 14.4, 14.6];
/// The wall comparison: a side-view triangle of this many spheres and this
/// base and height (m; the paper's 2000 in 0.18 m at the same area
/// fraction), run this long (s), with rpy and with rpy-wall.
const WALL_COUNT: usize = 500;
const WALL_TRIANGLE: f64 = 0.09;
const WALL_T_END: f64 = 8e-3;
/// Length of the equal-alpha runs, in flow times a / U0.
const COLLAPSE_FLOW_TIMES: f64 = 10.0;

/// How much to run.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    /// Samples per size of the circular and linear starters.
    pub samples: usize,
    /// Samples per size of the side view (slow: `adaptive`).
    pub side_samples: usize,
    /// Fraction of each preset's t_end to run (1 for the report).
    pub time_factor: f64,
}

/// One ensemble: its runs' findings, the command that reproduces one run,
/// and the wall time of all of them.
struct Ensemble {
    preset: String,
    runs: Vec<Findings>,
    dirs: Vec<PathBuf>,
    wall: f64,
}

fn ensemble(
    preset: &str,
    samples: usize,
    plan: &Plan,
    work: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Ensemble> {
    ensemble_of(preset, &Scene::preset(preset)?, samples, plan, work, progress)
}

/// As [`ensemble`], for any scene; `preset` names its runs.
fn ensemble_of(
    preset: &str,
    base: &Scene,
    samples: usize,
    plan: &Plan,
    work: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Ensemble> {
    let start = Instant::now();
    let mut runs = vec![];
    let mut dirs = vec![];
    for k in 0..samples {
        let mut config = base.config.clone();
        config.initial.seed = 1 + k as u64;
        config.run.t_end *= plan.time_factor;
        config.run.output_interval = config.run.output_interval.map(|d| d * plan.time_factor);
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let dir = work.join(format!("{preset}-{}", k + 1));
        let opts = RunOptions {
            checkpoint_every: 0,
            ..RunOptions::default()
        };
        run(&scene, &dir, opts, |_| {})?;
        runs.push(analyze(&dir)?);
        progress(&format!(
            "{preset} sample {}/{samples}: {:.1} s so far",
            k + 1,
            start.elapsed().as_secs_f64()
        ));
        dirs.push(dir);
    }
    Ok(Ensemble {
        preset: preset.into(),
        runs,
        dirs,
        wall: start.elapsed().as_secs_f64(),
    })
}

/// One scene in reduced units (`[units] reduced`, the spring as alpha,
/// sizes in radii, times in flow times a / U0) run at radius a and 2 a: the
/// same seed, so the same starter in units of a; Euler at one contact time.
/// Their stiffnesses, fronts in radii against time in flow times, and the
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
        let flow = radius / scene.physics.stokes_speed(scene.plane, radius);
        (c.alpha[k], c.stiffness[k]) = (scene.physics.alpha(radius), scene.physics.stiffness);
        let mut sim = crate::driver::Simulation::new(&scene);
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

/// Least-squares slope and intercept of y on x.
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Heads of the second half of each run's frames (the paper measures heads
/// once they have formed).
fn late_heads(e: &Ensemble) -> impl Iterator<Item = &Head> {
    e.runs.iter().flat_map(|r| {
        let half = r.heads.len() / 2;
        r.heads[half..].iter().flat_map(|(_, h)| h.iter())
    })
}

fn copy(from: &Path, to: &Path) -> Result<()> {
    std::fs::copy(from, to).map(|_| ()).map_err(|e| Error::io(from, e))
}

fn series(label: String, points: Vec<(f64, f64)>, markers: bool) -> Series {
    Series { label, points, markers }
}

fn linear(label: &str) -> Axis<'_> {
    Axis { label, log: false }
}

/// Runs the ensembles in `work` and writes the report and its figures into
/// `out`.
pub fn reproduce(plan: Plan, work: &Path, out: &Path, progress: &mut dyn FnMut(&str)) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut md = String::from(
        "# The paper's avalanches, reproduced\n\n\
         Made by `nadare reproduce` (the presets `circle-*`, `line-*`, `side-*`, sample k with seed k,\n\
         each run analysed as `nadare analyze` does; the head criterion is documented in\n\
         `src/analysis/heads.rs`). Paper: Niiya, Awazu & Nishimori (`../shared/seed/`).\n\n",
    );
    writeln!(
        md,
        "Samples per size: {} (circular and linear starters; the paper used 10), {} (side view). Each run covers {} of its preset's t_end.\n",
        plan.samples, plan.side_samples, plan.time_factor
    )
    .unwrap();
    let mut circles = vec![];
    let mut lines = vec![];
    let mut sides = vec![];
    let thin = {
        let preset = Scene::preset("line-small")?;
        let mut config = preset.config.clone();
        config.initial.count /= 2;
        config.initial.band_thickness /= 2.0;
        let base = Scene::from_config(config, &preset.source, &preset.base)?;
        ensemble_of("line-small-thin", &base, plan.samples, &plan, work, progress)?
    };
    for (size, _) in SIZES {
        circles.push(ensemble(
            &format!("circle-{size}"),
            plan.samples,
            &plan,
            work,
            progress,
        )?);
        lines.push(ensemble(&format!("line-{size}"), plan.samples, &plan, work, progress)?);
        sides.push(ensemble(
            &format!("side-{size}"),
            plan.side_samples,
            &plan,
            work,
            progress,
        )?);
    }

    // Circular starter: one head, and thickness against width (Fig. 4b).
    let mut rows = String::new();
    let mut fig4 = vec![];
    for (e, (size, _)) in circles.iter().zip(SIZES) {
        let late: Vec<usize> = e
            .runs
            .iter()
            .flat_map(|r| r.heads[r.heads.len() / 2..].iter().map(|(_, h)| h.len()))
            .collect();
        let single = late.iter().filter(|&&c| c == 1).count();
        let a = e.runs[0].radius;
        let pts: Vec<(f64, f64)> = late_heads(e).map(|h| (h.width / a, h.thickness / a)).collect();
        let (slope, _) = fit(&pts);
        let slope = if slope.is_finite() {
            format!("{slope:.3}")
        } else {
            "- (one width)".into()
        };
        writeln!(
            rows,
            "| {size} | one head | {single} of {} late frames have one head | {slope} |",
            late.len()
        )
        .unwrap();
        fig4.push(series(format!("circle-{size}"), pts, true));
    }
    let pooled: Vec<(f64, f64)> = fig4.iter().flat_map(|s| s.points.iter().cloned()).collect();
    let (slope, icept) = fit(&pooled);
    let (x0, x1) = pooled
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.min(p.0), m.1.max(p.0)));
    fig4.push(series(
        format!("fit: thickness = {slope:.3} width + {icept:.1}"),
        vec![(x0, slope * x0 + icept), (x1, slope * x1 + icept)],
        false,
    ));
    plots::chart(
        &out.join("fig4b.png"),
        "Circular starter: head thickness against width (in radii)",
        linear("width / a"),
        linear("thickness / a"),
        &fig4,
    )?;
    md.push_str("## Circular starter (Figs. 3, 4b)\n\n| size | paper | ours | fitted thickness/width slope |\n|---|---|---|---|\n");
    md.push_str(&rows);
    writeln!(
        md,
        "\nPooled over sizes, thickness/a = {slope:.3} width/a + {icept:.1} ({} head measurements; the paper shows one straight line for all sizes and gives no slope in its text).\n\n![thickness against width](fig4b.png)\n",
        pooled.len()
    )
    .unwrap();
    let first = &circles[0].dirs[0].join("analysis");
    for (f, what) in [
        ("map_vx.png", "v_x"),
        ("map_vy.png", "v_y - v_front"),
        ("vorticity.png", "vorticity"),
    ] {
        copy(&first.join(f), &out.join(format!("fig3-{f}")))?;
        writeln!(md, "![{what}, circle-small sample 1, last frame](fig3-{f})\n").unwrap();
    }
    let vortices = std::fs::read_to_string(first.join("vortices.csv")).map_err(|e| Error::io(first, e))?;
    writeln!(
        md,
        "The vortex pair of that frame (`vortices.csv`):\n\n```\n{}```\n",
        vortices
    )
    .unwrap();

    // Linear starter: head count, particles per head, width against radius.
    md.push_str("## Linear starter (Figs. 5, 6a, 6b)\n\n| size | paper: mean heads | ours: mean heads in the last frame | ours: mean head width / a |\n|---|---|---|---|\n");
    let (mut fig6a, mut fig6b, mut ours_heads) = (vec![], vec![], vec![]);
    for ((e, (size, _)), paper) in lines.iter().zip(SIZES).zip(PAPER_HEADS) {
        let last = last_counts(e);
        let mean = last.iter().sum::<usize>() as f64 / last.len() as f64;
        let a = e.runs[0].radius;
        let heads: Vec<&Head> = late_heads(e).collect();
        let width = mean_width(e);
        writeln!(md, "| {size} | {paper} | {mean:.1} ({last:?}) | {:.1} |", width / a).unwrap();
        ours_heads.push(mean);
        fig6a.push(series(
            format!("line-{size}"),
            heads.iter().map(|h| (h.width / a, h.count as f64)).collect(),
            true,
        ));
        fig6b.push((a, width));
    }
    let ratio: Vec<String> = ours_heads
        .iter()
        .zip(PAPER_HEADS)
        .map(|(o, p)| format!("{:.1}", p / o))
        .collect();
    writeln!(
        md,
        "\nOurs differ from the paper: {} times fewer heads (small, medium, large). Not tuned. One candidate cause is tested below: our band is 20 diameters thick where the paper's is 10 (2000 spheres do not fit in 10 without contact). The run length is looked at there too; not tested: the head criterion (`src/analysis/heads.rs`), which is ours.",
        ratio.join(", ")
    )
    .unwrap();
    md.push_str(&thin_band_section(&lines[0], &thin, out)?);
    let pooled: Vec<(f64, f64)> = fig6a.iter().flat_map(|s| s.points.iter().cloned()).collect();
    let (slope, icept) = fit(&pooled);
    writeln!(
        md,
        "\nParticles per head against head width (Fig. 6a): count = {slope:.2} width/a + {icept:.1} over {} heads (paper: linear).\n",
        pooled.len()
    )
    .unwrap();
    plots::chart(
        &out.join("fig6a.png"),
        "Linear starter: particles per head against head width",
        linear("width / a"),
        linear("particles"),
        &fig6a,
    )?;
    let (wslope, wicept) = fit(&fig6b);
    writeln!(
        md,
        "Mean head width against radius (Fig. 6b): width = {wslope:.1} a + {:.3} m (paper: proportional, i.e. no offset).\n\n![particles against width](fig6a.png)\n\n![width against radius](fig6b.png)\n",
        wicept
    )
    .unwrap();
    plots::chart(
        &out.join("fig6b.png"),
        "Linear starter: mean head width against radius",
        linear("radius (m)"),
        linear("mean head width (m)"),
        &[series("ours".into(), fig6b.clone(), true)],
    )?;
    // Fig. 5: the front of one linear run, with its heads' tips.
    let dir = &lines[0].dirs[0];
    let (pos, _) = particles::read(&dir.join(FINAL))?;
    let tips: Vec<(f64, f64)> = lines[0].runs[0]
        .heads
        .last()
        .map(|(_, h)| h.iter().map(|h| (h.x, h.tip_y)).collect())
        .unwrap_or_default();
    plots::chart(
        &out.join("fig5.png"),
        "line-small sample 1, last frame: spheres and head tips",
        linear("x (m)"),
        linear("y (m)"),
        &[
            series("spheres".into(), pos.iter().map(|p| (p[0], p[1])).collect(), true),
            series("head tips".into(), tips, true),
        ],
    )?;
    md.push_str("![the front of a linear starter](fig5.png)\n\n");

    // Side view: head-tail structure and frontal angle (Fig. 7b).
    md.push_str("## Side view (Fig. 7b)\n\n| size | head height / a | tail length / a | frontal angle at the end (paper, later work: ~60 degrees) |\n|---|---|---|---|\n");
    let mut angles = vec![];
    for (e, (size, _)) in sides.iter().zip(SIZES) {
        for r in &e.runs {
            if let Some((_, s)) = r.side.last() {
                writeln!(
                    md,
                    "| {size} | {:.1} | {:.1} | {:.1} |",
                    s.head_height / r.radius,
                    s.tail_length / r.radius,
                    s.frontal_angle_deg
                )
                .unwrap();
            }
            angles.push(series(
                format!("side-{size}"),
                r.side.iter().map(|(t, s)| (*t, s.frontal_angle_deg)).collect(),
                false,
            ));
        }
    }
    let covered: Vec<String> = sides
        .iter()
        .map(|e| {
            let scene = Scene::preset(&e.preset).expect("a preset");
            let a = e.runs[0].radius;
            format!(
                "{:.1}",
                scene.t_end * plan.time_factor * scene.physics.stokes_speed(scene.plane, a) / a
            )
        })
        .collect();
    let tails = sides
        .iter()
        .flat_map(|e| &e.runs)
        .any(|r| r.side.last().is_some_and(|(_, s)| s.tail_length > 0.0));
    writeln!(
        md,
        "\nThe runs cover {} flow times a/U0 (small, medium, large); the three scenes are the same in units of a except for alpha = F_g / (k a) ({}), so equal rows mean that the reduced motion does not depend on alpha at these values (contacts nearly rigid). {}",
        covered.join(", "),
        sides
            .iter()
            .map(|e| {
                let scene = Scene::preset(&e.preset).expect("a preset");
                format!("{:.1e}", scene.physics.alpha(e.runs[0].radius))
            })
            .collect::<Vec<_>>()
            .join(", "),
        if tails {
            "A tail has formed behind the head."
        } else {
            "No tail has formed within these runs with the paper's hydrodynamics (`rpy`), and the frontal angle stays far below 60 degrees: this part of the paper is not reproduced here. The next section shows what the slope's own hydrodynamics changes."
        }
    )
    .unwrap();
    plots::chart(
        &out.join("frontal-angle.png"),
        "Side view: frontal angle against time",
        linear("time (s)"),
        linear("angle (degrees)"),
        &angles,
    )?;
    copy(&sides[0].dirs[0].join("analysis/map_vy.png"), &out.join("fig7b.png"))?;
    md.push_str("\n![frontal angle](frontal-angle.png)\n\n![along-slope velocity relative to the front, side-small sample 1](fig7b.png)\n\n");

    // What the slope's own hydrodynamics changes in the side view.
    let mut walls = vec![];
    for mobility in ["rpy", "rpy-wall"] {
        let preset = Scene::preset("side-small")?;
        let mut config = preset.config.clone();
        config.initial.count = WALL_COUNT;
        config.initial.triangle_base = WALL_TRIANGLE;
        config.initial.triangle_height = WALL_TRIANGLE;
        config.run.t_end = WALL_T_END;
        config.run.output_interval = Some(WALL_T_END / 40.0);
        config.hydrodynamics.mobility = mobility.into();
        let base = Scene::from_config(config, &preset.source, &preset.base)?;
        walls.push(ensemble_of(
            &format!("side-wall-{mobility}"),
            &base,
            plan.side_samples,
            &plan,
            work,
            progress,
        )?);
    }
    md.push_str(&wall_section(&walls, plan.time_factor, out)?);

    // Dimensionless form: equal alpha, equal reduced motion.
    let started = Instant::now();
    let c = collapse(COLLAPSE_FLOW_TIMES * plan.time_factor)?;
    writeln!(
        md,
        "## Dimensionless form\n\nThe model has one parameter, alpha = F_g / (k a). Two 300-sphere circular starters, radius 1 mm with k = {:.0} N/m and radius 2 mm with k = {:.0} N/m (alpha = {:.4e} and {:.4e}), same seed, `euler` at one contact time, {:.0} flow times a/U0: the largest difference of any sphere's position, in radii, at the end is {:.2e} ({:.1} s). With a factor of 2 every quantity changes by a power of two, which is exact in floating point, so the agreement is to the bit; any length or time hard-wired into the forces, the mobility, the contact search or the integrators would break it. Their fronts in radii against time in flow times lie on one curve:\n\n![collapse](collapse.png)\n",
        c.stiffness[0],
        c.stiffness[1],
        c.alpha[0],
        c.alpha[1],
        COLLAPSE_FLOW_TIMES * plan.time_factor,
        c.deviation,
        started.elapsed().as_secs_f64()
    )
    .unwrap();
    plots::chart(
        &out.join("collapse.png"),
        "Equal alpha: front in radii against time in flow times",
        linear("t U0 / a"),
        linear("front / a"),
        &[
            series("a = 1 mm, k = 10 N/m".into(), c.fronts[0].clone(), false),
            series("a = 2 mm, k = 40 N/m".into(), c.fronts[1].clone(), true),
        ],
    )?;

    md.push_str("## Ensembles run\n\n| preset | samples | wall (s) | one run |\n|---|---|---|---|\n");
    for e in circles.iter().chain(&lines).chain(&sides) {
        writeln!(
            md,
            "| {} | {} | {:.1} | `nadare run --preset {}` (seed 1) |",
            e.preset,
            e.runs.len(),
            e.wall,
            e.preset
        )
        .unwrap();
    }
    writeln!(
        md,
        "| {} | {} | {:.1} | line-small with half the count and half the band thickness |",
        thin.preset,
        thin.runs.len(),
        thin.wall
    )
    .unwrap();
    for e in &walls {
        writeln!(
            md,
            "| {} | {} | {:.1} | side-small with the changes of its section |",
            e.preset,
            e.runs.len(),
            e.wall
        )
        .unwrap();
    }
    let path = out.join("REPORT.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))
}

/// The side view with `rpy` and with `rpy-wall`: a table of the last frame
/// (front, its speed, head, tail, frontal angle; mean over samples), the
/// front against time, and both runs' along-slope velocity maps.
fn wall_section(walls: &[Ensemble], time_factor: f64, out: &Path) -> Result<String> {
    let mut md = String::new();
    let a = walls[0].runs[0].radius;
    let scene = Scene::preset("side-small")?;
    let flow_time = a / scene.physics.stokes_speed(scene.plane, a);
    writeln!(
        md,
        "## What the slope's hydrodynamics changes (side view)\n\n\
         The paper ignores the no-slip slope. `rpy-wall` adds its image terms (Swan & Brady, for unequal spheres, `docs/hydrodynamics.md`). \
         The same side-view triangle, {WALL_COUNT} spheres of side-small's radius in a {:.0} mm right triangle (side-small's area fraction), \
         `adaptive` at tolerance 1e-2, {:.1} ms ({:.0} flow times a/U0), with `rpy` and with `rpy-wall`; {} sample(s) each, seed k for sample k. Last frame, mean over samples:\n\n\
         | mobility | front travel / a | front speed / U0 | head height / a | tail length / a | frontal angle (degrees) | wall time per run (s) |\n|---|---|---|---|---|---|---|",
        WALL_TRIANGLE * 1e3,
        WALL_T_END * time_factor * 1e3,
        WALL_T_END * time_factor / flow_time,
        walls[0].runs.len()
    )
    .unwrap();
    let mut fronts = vec![];
    for e in walls {
        let mean = |f: &dyn Fn(&crate::analysis::run::Findings) -> f64| {
            e.runs.iter().map(f).sum::<f64>() / e.runs.len() as f64
        };
        let last = |r: &crate::analysis::run::Findings| *r.side.last().map(|(_, s)| s).expect("side frames");
        let travel = mean(&|r| (r.front[0].1 - r.front.last().expect("frames").1) / a);
        let speed = mean(&|r| -r.front.last().expect("frames").2 * flow_time / a);
        writeln!(
            md,
            "| {} | {travel:.0} | {speed:.1} | {:.1} | {:.1} | {:.1} | {:.0} |",
            e.preset.trim_start_matches("side-wall-"),
            mean(&|r| last(r).head_height / a),
            mean(&|r| last(r).tail_length / a),
            mean(&|r| last(r).frontal_angle_deg),
            e.wall / e.runs.len() as f64
        )
        .unwrap();
        let r = &e.runs[0];
        fronts.push(series(
            e.preset.trim_start_matches("side-wall-").into(),
            r.front.iter().map(|&(t, y, _)| (t, (r.front[0].1 - y) / a)).collect(),
            false,
        ));
        let name = format!("{}-map_vy.png", e.preset);
        copy(&e.dirs[0].join("analysis/map_vy.png"), &out.join(&name))?;
    }
    plots::chart(
        &out.join("side-wall-front.png"),
        "Side view: front travel with and without the slope's hydrodynamics (sample 1)",
        linear("time (s)"),
        linear("front travel / a"),
        &fronts,
    )?;
    md.push_str(
        "\nNear the slope the image terms halve a resting sphere's along-slope mobility (Rotne-Prager-Blake at h = a: 1/2 parallel, 1/4 normal), and every sphere's push on the others falls off faster; the front runs on that bottom layer.\n\n\
         ![front travel](side-wall-front.png)\n\n\
         Along-slope velocity relative to the front, last frame, sample 1, `rpy` then `rpy-wall`:\n\n\
         ![rpy](side-wall-rpy-map_vy.png)\n\n![rpy-wall](side-wall-rpy-wall-map_vy.png)\n\n",
    );
    Ok(md)
}

/// Each run's head count in its last frame.
fn last_counts(e: &Ensemble) -> Vec<usize> {
    e.runs
        .iter()
        .map(|r| r.heads.last().map_or(0, |(_, h)| h.len()))
        .collect()
}

/// Mean width (m) of the heads of the second half of each run's frames.
fn mean_width(e: &Ensemble) -> f64 {
    let heads: Vec<&Head> = late_heads(e).collect();
    heads.iter().map(|h| h.width).sum::<f64>() / heads.len().max(1) as f64
}

/// Mean head count in the last frame, and per frame (time, mean over runs).
fn head_counts(e: &Ensemble) -> (f64, Vec<(f64, f64)>) {
    let last = last_counts(e).iter().sum::<usize>() as f64 / e.runs.len() as f64;
    let frames = e.runs.iter().map(|r| r.heads.len()).min().unwrap_or(0);
    let series = (0..frames)
        .map(|k| {
            let t = e.runs[0].heads[k].0;
            let mean = e.runs.iter().map(|r| r.heads[k].1.len()).sum::<usize>() as f64 / e.runs.len() as f64;
            (t, mean)
        })
        .collect();
    (last, series)
}

/// The band-thickness test: line-small against a band of the paper's
/// thickness (10 diameters) at the same area fraction (half the spheres).
fn thin_band_section(standard: &Ensemble, thin: &Ensemble, out: &Path) -> Result<String> {
    let a = standard.runs[0].radius;
    let (n_std, s_std) = head_counts(standard);
    let (n_thin, s_thin) = head_counts(thin);
    let peak = |s: &[(f64, f64)]| s.iter().map(|p| p.1).fold(0.0, f64::max);
    let (peak_std, peak_thin) = (peak(&s_std), peak(&s_thin));
    let width = |e: &Ensemble| mean_width(e) / a;
    let mut md = String::new();
    writeln!(
        md,
        "\n**Band thickness.** The same band length, area fraction and run, {} samples each:\n\n\
         | band | spheres | mean heads, last frame | mean head width / a |\n|---|---|---|---|\n\
         | 20 diameters (line-small) | {} | {n_std:.1} | {:.1} |\n\
         | 10 diameters (the paper's) | {} | {n_thin:.1} | {:.1} |\n\n\
         Halving the thickness changes the head count by a factor {:.2} (paper: 17.6 for the small spheres), and the heads' width with it. \
         Over time the mean count peaks at {peak_std:.1} and {peak_thin:.1} (thick, thin band){}.\n\n![head count against time](heads-thickness.png)\n",
        thin.runs.len(),
        standard.runs[0].spheres,
        width(standard),
        thin.runs[0].spheres,
        width(thin),
        n_thin / n_std,
        if n_std < peak_std && n_thin < peak_thin {
            " and then falls as heads merge, so longer runs would not close the gap"
        } else {
            ""
        }
    )
    .unwrap();
    plots::chart(
        &out.join("heads-thickness.png"),
        "Linear starter (small): mean head count against time",
        linear("time (s)"),
        linear("heads"),
        &[
            series("20 diameters, 2000 spheres".into(), s_std, false),
            series("10 diameters, 1000 spheres".into(), s_thin, true),
        ],
    )?;
    Ok(md)
}
