//! The side view's sections of the report: the head-tail structure and the
//! frontal angle (the paper's Fig. 7 and its follow-up's ~60 degrees) under
//! both readings, and what the slope's own hydrodynamics changes.

use super::context::{Context, Ensemble};
use super::results::{number, table, Row};
use super::stats::mean_sd;
use super::{preset_name, READINGS};
use crate::analysis::run::{Findings, SideFrame};
use crate::error::Result;
use crate::plots::Series;
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The follow-up paper's frontal angle (degrees).
const PAPER_ANGLE: f64 = 60.0;
/// The hydrodynamics comparison: a triangle of this many spheres with legs
/// of this many radii (side-small-radius's area fraction).
const WALL_COUNT: usize = 500;
const WALL_TRIANGLE: f64 = 90.0;

fn last(r: &Findings) -> Option<&SideFrame> {
    r.side.last()
}

/// A head-tail structure: in the last frame, the head's top lies in the
/// front half of the pile, and behind it a tail at least as long as the
/// head and at most half as thick as the head is high.
pub fn head_tail(s: &SideFrame) -> bool {
    let p = &s.pile;
    p.head_y - p.front_y < 0.5 * (p.rear_y - p.front_y)
        && p.tail_length >= p.head_length
        && p.tail_thickness <= 0.5 * p.head_height
}

/// The last frame's measures of an ensemble, as rows: mean and spread over
/// samples.
fn rows_of(e: &Ensemble, figure: &'static str, size: &str, reading: &str) -> Vec<Row> {
    let a = e.radius();
    let n = e.spheres() as f64;
    let each = |f: &dyn Fn(&SideFrame) -> f64| -> (f64, f64) {
        mean_sd(&e.runs.iter().filter_map(last).map(f).collect::<Vec<_>>())
    };
    let row = |quantity: &str, paper: Option<f64>, v: (f64, f64)| Row {
        figure,
        quantity: quantity.into(),
        size: size.into(),
        reading: reading.into(),
        paper,
        ours: v.0,
        spread: v.1,
        samples: e.runs.len(),
    };
    vec![
        row(
            "head-tail present (share of samples)",
            Some(1.0),
            each(&|s| f64::from(head_tail(s))),
        ),
        row("head height / a", None, each(&|s| s.pile.head_height / a)),
        row("head length / a", None, each(&|s| s.pile.head_length / a)),
        row("tail length / a", None, each(&|s| s.pile.tail_length / a)),
        row(
            "tail fraction of spheres",
            None,
            each(&|s| s.pile.tail_count as f64 / n),
        ),
        row("tail thickness / a", None, each(&|s| s.pile.tail_thickness / a)),
        row(
            "frontal angle, line fit (degrees)",
            Some(PAPER_ANGLE),
            each(&|s| s.pile.angle_fit_deg),
        ),
        row(
            "frontal angle, chord (degrees)",
            Some(PAPER_ANGLE),
            each(&|s| s.pile.angle_chord_deg),
        ),
        row(
            "share of the 5 % fastest spheres in the head",
            None,
            each(&|s| s.fastest_in_head),
        ),
    ]
}

impl Ensemble {
    fn spheres(&self) -> usize {
        self.runs.first().map_or(0, |r| r.spheres)
    }

    /// CPU seconds per flow time of one run (wall time times threads).
    fn cost_per_flow_time(&self) -> f64 {
        let flow_times = self.scene.t_end / self.flow_time();
        self.wall * self.threads as f64 / (self.timed as f64 * flow_times)
    }
}

fn angle_series(e: &Ensemble, label: &str) -> [Series; 2] {
    let flow = e.flow_time();
    let r = &e.runs[0];
    let pts = |f: &dyn Fn(&SideFrame) -> f64| r.side.iter().map(|s| (s.time / flow, f(s))).collect();
    [
        Series::line(format!("{label}, fit"), pts(&|s| s.pile.angle_fit_deg)),
        Series::markers(format!("{label}, chord"), pts(&|s| s.pile.angle_chord_deg)),
    ]
}

/// The paper's side view under both readings.
pub fn side_view(ctx: &mut Context) -> Result<String> {
    let mut md = String::from(
        "## Side view (Fig. 7)\n\n\
         The pile is measured from its smoothed area fraction (`src/analysis/side.rs`): its outline, the head as the \
         most downslope prominent maximum of the outline, the tail behind it to the pile's rear end, spheres outside \
         the pile counted as stragglers apart. A head-tail structure is counted as present when, in the last frame, \
         the head's top lies in the front half of the pile and behind it a tail at least as long as the head and at \
         most half as thick as the head is high. The frontal angle has two definitions: a line fitted to the front \
         contour between 15 and 60 % of the head's height (`fit`), and the chord from the pile's front on the slope \
         to the head's top (`chord`); the follow-up paper (arXiv 1302.0572) says only that the angle approaches 60 \
         degrees from above, without its definition. Values of the last frame, mean and spread over samples:\n\n",
    );
    let sizes: Vec<&str> = ctx.plan.sizes().map(|s| s.0).collect();
    let (mut rows, mut angles, mut costs, mut heights) = (vec![], vec![], vec![], vec![]);
    let mut pictures = vec![];
    let mut trend: Vec<(f64, f64)> = vec![];
    for reading in READINGS {
        for &size in &sizes {
            let name = preset_name("side", size, reading);
            let e = ctx.preset(&name, ctx.plan.side_samples)?;
            rows.extend(rows_of(&e, "fig7", size, reading.name()));
            angles.extend(angle_series(&e, &name));
            // The line-fit angle at three quarters of each run and at its
            // end: is it still moving?
            for run in &e.runs {
                if let (Some(q), Some(z)) = (run.side.get(3 * run.side.len() / 4), run.side.last()) {
                    trend.push((q.pile.angle_fit_deg, z.pile.angle_fit_deg));
                }
            }
            let (flow, a) = (e.flow_time(), e.radius());
            let r = &e.runs[0];
            heights.push(Series::line(
                format!("{name}, head height"),
                r.side.iter().map(|s| (s.time / flow, s.pile.head_height / a)).collect(),
            ));
            heights.push(Series::markers(
                format!("{name}, tail length / 10"),
                r.side
                    .iter()
                    .map(|s| (s.time / flow, 0.1 * s.pile.tail_length / a))
                    .collect(),
            ));
            if e.timed > 0 {
                costs.push((name.clone(), e.cost_per_flow_time(), e.scene.physics.alpha(a)));
            }
            for f in ["side-pile.png", "side-head.png"] {
                ctx.copy(&e.dirs[0].join("analysis").join(f), &format!("{name}-{f}"))?;
            }
            pictures.push(name);
        }
    }
    md.push_str(&table(&rows));
    // The two readings can name the same scene (the diameter reading's
    // large spheres are the radius reading's medium ones): say so, so that
    // equal rows are not read as agreement.
    let scenes: Vec<(String, Scene)> = pictures
        .iter()
        .map(|n| Ok((n.clone(), Scene::preset(n)?)))
        .collect::<Result<_>>()?;
    for (k, (a, sa)) in scenes.iter().enumerate() {
        for (b, sb) in &scenes[k + 1..] {
            if sa.config == sb.config {
                writeln!(
                    md,
                    "\n`{a}` and `{b}` are the same scene (the same radius, count, starter, physics and seeds), so their rows are the same runs twice, not two results."
                )
                .unwrap();
            }
        }
    }
    let fits: Vec<f64> = rows
        .iter()
        .filter(|r| r.quantity.starts_with("frontal angle, line"))
        .map(|r| r.ours)
        .collect();
    let chords: Vec<f64> = rows
        .iter()
        .filter(|r| r.quantity.starts_with("frontal angle, chord"))
        .map(|r| r.ours)
        .collect();
    let gap = |v: &[f64]| mean_sd(&v.iter().map(|x| (x - PAPER_ANGLE).abs()).collect::<Vec<_>>()).0;
    writeln!(
        md,
        "\nAgainst the follow-up's ~60 degrees, the line fit is on average {:.0} degrees away and the chord {:.0}: \
         the {} is closer. The paper's other side-view findings, the head-tail structure for every size and the \
         along-slope velocity largest inside the head, are in the rows above and in the pictures below (spheres \
         coloured by their along-slope velocity relative to the front's: a head moving with the front is grey, the \
         tail falling behind is red).\n",
        gap(&fits),
        gap(&chords),
        if gap(&fits) <= gap(&chords) {
            "line fit"
        } else {
            "chord"
        }
    )
    .unwrap();
    let (q, z): (Vec<f64>, Vec<f64>) = trend.iter().cloned().unzip();
    let ((qm, qs), (zm, zs)) = (mean_sd(&q), mean_sd(&z));
    writeln!(
        md,
        "\nNeither definition reaches the follow-up's ~60 degrees. Over all side runs the line-fit angle is \
         {qm:.1} +- {qs:.1} degrees at three quarters of the runs and {zm:.1} +- {zs:.1} at their end: {}, and from \
         below, where the follow-up has it approach 60 degrees from above.\n",
        if zm - qm > 2.0 * ((qs * qs + zs * zs) / q.len().max(1) as f64).sqrt() {
            "still rising at the end of the runs"
        } else {
            "within the spread of where it was, so not clearly still moving"
        }
    )
    .unwrap();
    if !costs.is_empty() {
        md.push_str("Cost per flow time of one run (`implicit` at tolerance 0.1 radii; CPU seconds: wall time times threads), against alpha:\n\n| preset | alpha | CPU s per flow time |\n|---|---|---|\n");
        for (name, cost, alpha) in &costs {
            writeln!(md, "| {name} | {alpha:.2e} | {cost:.1} |").unwrap();
        }
        md.push('\n');
    }
    ctx.chart(
        "frontal-angle.png",
        "Side view: frontal angle against time (sample 1)",
        "t U0 / a",
        "angle (degrees)",
        &angles,
    )?;
    ctx.chart(
        "side-head-tail.png",
        "Side view: head height and tail length / 10, in radii (sample 1)",
        "t U0 / a",
        "radii",
        &heights,
    )?;
    md.push_str("![frontal angle](frontal-angle.png)\n\n![head and tail](side-head-tail.png)\n\n");
    for name in &pictures {
        writeln!(
            md,
            "{name}, sample 1, in the frame moving with the front at true aspect: the whole pile, then its head.\n\n\
             ![{name} pile]({name}-side-pile.png)\n\n![{name} head]({name}-side-head.png)\n"
        )
        .unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The same side-view triangle (smaller, for the cost of `rpy-wall`) with
/// the paper's hydrodynamics, the slope's images added, and none.
pub fn hydrodynamics(ctx: &mut Context) -> Result<String> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let mut md = format!(
        "## What the slope's hydrodynamics changes (side view)\n\n\
         The paper ignores the no-slip slope. `rpy-wall` adds its image terms (Swan & Brady, for unequal spheres, \
         `docs/hydrodynamics.md`); `stokes-drag` drops all hydrodynamic interaction. The side-small-radius triangle \
         scaled down to {WALL_COUNT} spheres in a right triangle of {WALL_TRIANGLE:.0} radii (its area fraction), \
         its {} flow times, `implicit` at tolerance 0.1, {} samples each. Last frame:\n\n",
        (base.t_end / base.flow_time() * ctx.plan.time_factor).round(),
        ctx.plan.side_samples
    );
    let (mut rows, mut fronts, mut pictures) = (vec![], vec![], vec![]);
    for mobility in ["rpy", "rpy-wall", "stokes-drag"] {
        let mut config = base.config.clone();
        config.initial.count = WALL_COUNT;
        config.initial.triangle_base = WALL_TRIANGLE;
        config.initial.triangle_height = WALL_TRIANGLE;
        config.hydrodynamics.mobility = mobility.into();
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let name = format!("side-{mobility}");
        let what = format!("side-small-radius, {WALL_COUNT} spheres in {WALL_TRIANGLE:.0} radii, mobility {mobility}");
        let e = ctx.ensemble(&name, &scene, ctx.plan.side_samples, &what)?;
        let (a, flow) = (e.radius(), e.flow_time());
        let u0 = e.runs[0].stokes_speed;
        let mut r = rows_of(&e, "side-hydrodynamics", "small", mobility);
        let travel = |f: &Findings| -> f64 {
            match (f.side.first(), f.side.last()) {
                (Some(s0), Some(s1)) => (s0.pile.front_y - s1.pile.front_y) / a,
                _ => f64::NAN,
            }
        };
        let speed = |f: &Findings| f.side.last().map_or(f64::NAN, |s| s.front_speed / u0);
        let each = |g: &dyn Fn(&Findings) -> f64| mean_sd(&e.runs.iter().map(g).collect::<Vec<_>>());
        for (q, v) in [("front travel / a", each(&travel)), ("front speed / U0", each(&speed))] {
            r.insert(
                0,
                Row {
                    figure: "side-hydrodynamics",
                    quantity: q.into(),
                    size: "small".into(),
                    reading: mobility.into(),
                    paper: None,
                    ours: v.0,
                    spread: v.1,
                    samples: e.runs.len(),
                },
            );
        }
        rows.extend(r);
        let f0 = &e.runs[0];
        fronts.push(Series::line(
            mobility,
            f0.side
                .iter()
                .map(|s| (s.time / flow, (f0.side[0].pile.front_y - s.pile.front_y) / a))
                .collect(),
        ));
        ctx.copy(&e.dirs[0].join("analysis/side-head.png"), &format!("{name}-head.png"))?;
        pictures.push(name);
    }
    md.push_str("(The reading column holds the mobility here.)\n\n");
    md.push_str(&table(&rows));
    ctx.chart(
        "side-hydrodynamics-front.png",
        "Side view: front travel with the paper's, the slope's and no hydrodynamics (sample 1)",
        "t U0 / a",
        "front travel / a",
        &fronts,
    )?;
    md.push_str(
        "\nNear the slope the image terms halve a resting sphere's along-slope mobility (Rotne-Prager-Blake at h = a: \
         1/2 parallel, 1/4 normal), and every sphere's push on the others falls off faster. Without hydrodynamic \
         interaction no sphere is carried by the flow the others make: the pile only slumps under its contacts.\n\n\
         ![front travel](side-hydrodynamics-front.png)\n\n",
    );
    for name in &pictures {
        writeln!(md, "![{name}]({name}-head.png)\n").unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The last frame's measures a cross-check compares: front travel, head
/// height, head length, tail length (radii), tail fraction, frontal angle
/// by the fit (degrees).
fn measures(r: &Findings, a: f64) -> [f64; 6] {
    let (Some(s0), Some(s1)) = (r.side.first(), r.side.last()) else {
        return [f64::NAN; 6];
    };
    let p = &s1.pile;
    [
        (s0.pile.front_y - p.front_y) / a,
        p.head_height / a,
        p.head_length / a,
        p.tail_length / a,
        p.tail_count as f64 / r.spheres as f64,
        p.angle_fit_deg,
    ]
}

const MEASURES: [&str; 6] = [
    "front travel / a",
    "head height / a",
    "head length / a",
    "tail length / a",
    "tail fraction",
    "frontal angle, fit (degrees)",
];

/// The side presets' `implicit` runs against `adaptive` at tolerance 1e-2
/// (the integrator the side view used before `implicit`; its steps held
/// near the contact time): sample 1 of each, last frame.
pub fn cross_check(ctx: &mut Context) -> Result<String> {
    let presets = ctx.plan.cross_check.clone();
    if presets.is_empty() {
        return Ok(String::new());
    }
    let mut md = String::from(
        "## The side view's integrator, checked\n\n\
         The side presets run `implicit` (contact-implicit Euler, `docs/model.md`). The same scenes with `adaptive` at \
         tolerance 1e-2, sample 1, last frame (`implicit` / `adaptive`), and their cost (wall time of one run, its threads):\n\n\
         | preset | ",
    );
    md.push_str(&MEASURES.join(" | "));
    md.push_str(" | wall (s), implicit / adaptive |\n|---|---|---|---|---|---|---|---|\n");
    // Per measure: the largest implicit-adaptive difference, and the
    // largest spread of the implicit samples, to judge the one by the other.
    let (mut gaps, mut spreads) = (vec![0.0f64; MEASURES.len()], vec![0.0f64; MEASURES.len()]);
    {
        for name in &presets {
            let name = name.as_str();
            let samples = ctx.preset(name, ctx.plan.side_samples)?;
            let per_sample: Vec<[f64; 6]> = samples.runs.iter().map(|r| measures(r, samples.radius())).collect();
            for (m, spread) in spreads.iter_mut().enumerate() {
                let v: Vec<f64> = per_sample.iter().map(|x| x[m]).collect();
                *spread = spread.max(mean_sd(&v).1);
            }
            let fast = ctx.preset(name, 1)?;
            let base = Scene::preset(name)?;
            let mut config = base.config.clone();
            config.integrator.kind = "adaptive".into();
            config.integrator.tolerance = 1e-2;
            config.integrator.dt = None;
            let scene = Scene::from_config(config, &base.source, &base.base)?;
            let slow = ctx.ensemble(
                &format!("{name}-adaptive"),
                &scene,
                1,
                &format!("{name} with adaptive at 1e-2"),
            )?;
            let a = fast.radius();
            let (f, s) = (measures(&fast.runs[0], a), measures(&slow.runs[0], a));
            for (m, gap) in gaps.iter_mut().enumerate() {
                *gap = gap.max((f[m] - s[m]).abs());
            }
            let cells: Vec<String> = f.iter().zip(&s).map(|(f, s)| format!("{f:.3} / {s:.3}")).collect();
            let wall = |e: &Ensemble| {
                if e.timed > 0 {
                    format!(
                        "{:.0} ({} thread{})",
                        e.wall / e.timed as f64,
                        e.threads,
                        if e.threads == 1 { "" } else { "s" }
                    )
                } else {
                    "-".into()
                }
            };
            writeln!(
                md,
                "| {name} | {} | {} / {} |",
                cells.join(" | "),
                wall(&fast),
                wall(&slow)
            )
            .unwrap();
        }
    }
    md.push_str(&format!(
        "\nThe largest difference between the two integrators over these presets, against the largest spread \
         (standard deviation) of the `implicit` runs over their {} samples, measure by measure:\n\n",
        ctx.plan.side_samples
    ));
    for ((m, gap), spread) in MEASURES.iter().zip(&gaps).zip(&spreads) {
        writeln!(
            md,
            "- {m}: {} against {} ({})",
            number(*gap),
            number(*spread),
            if gap <= &(2.0 * spread) {
                "within two spreads: the integrators agree as well as samples do"
            } else {
                "beyond two spreads: the integrator changes it"
            }
        )
        .unwrap();
    }
    md.push('\n');
    Ok(md)
}

/// The side view as alpha = F_g / (k a) falls to the hard-sphere limit: the
/// hydrodynamics section's pile with the paper's spring at several alphas
/// and with `contact.rigid`.
pub fn alpha(ctx: &mut Context) -> Result<String> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let a = base.config.initial.radius;
    let alphas = [1e-2, 1e-3, base.physics.alpha(a), 1e-5];
    let mut md = format!(
        "## The side view against alpha, down to hard spheres\n\n\
         The model's one parameter is alpha = F_g / (k a); the paper's runs have 1.9e-5 to 1.9e-3. The pile of the \
         section above ({WALL_COUNT} spheres, `rpy`, `implicit`) with alpha from 1e-2 to 1e-5 and with hard spheres \
         (`contact.rigid`, the limit alpha -> 0), {} samples, last frame:\n\n| contact | ",
        ctx.plan.side_samples
    );
    md.push_str(&MEASURES.join(" | "));
    md.push_str(" |\n|---|---|---|---|---|---|---|\n");
    let mut runs = vec![];
    for alpha in alphas.iter().map(|&x| Some(x)).chain([None]) {
        let mut config = base.config.clone();
        config.initial.count = WALL_COUNT;
        config.initial.triangle_base = WALL_TRIANGLE;
        config.initial.triangle_height = WALL_TRIANGLE;
        config.contact.stiffness = None;
        config.contact.alpha = alpha;
        config.contact.rigid = alpha.is_none();
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let label = alpha.map_or("hard spheres".to_string(), |x| format!("alpha = {x:.1e}"));
        let name = alpha.map_or("side-rigid".to_string(), |x| format!("side-alpha-{x:.0e}"));
        let e = ctx.ensemble(
            &name,
            &scene,
            ctx.plan.side_samples,
            &format!("the {WALL_COUNT}-sphere pile, {label}"),
        )?;
        let m: Vec<[f64; 6]> = e.runs.iter().map(|r| measures(r, a)).collect();
        let mean: Vec<f64> = (0..6)
            .map(|k| mean_sd(&m.iter().map(|x| x[k]).collect::<Vec<_>>()).0)
            .collect();
        writeln!(
            md,
            "| {label} | {} |",
            mean.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(" | ")
        )
        .unwrap();
        runs.push((label, mean));
    }
    let hard = runs.last().map(|r| r.1.clone()).unwrap_or_default();
    md.push_str(
        "\nLargest relative difference from hard spheres over these measures (the angle's in degrees over 60):\n\n",
    );
    for (label, mean) in &runs[..runs.len() - 1] {
        let d = mean
            .iter()
            .zip(&hard)
            .enumerate()
            .map(|(k, (m, h))| {
                if k == 5 {
                    (m - h).abs() / 60.0
                } else {
                    (m - h).abs() / h.abs().max(1e-9)
                }
            })
            .fold(0.0, f64::max);
        writeln!(md, "- {label}: {:.1} %", 100.0 * d).unwrap();
    }
    md.push('\n');
    Ok(md)
}
