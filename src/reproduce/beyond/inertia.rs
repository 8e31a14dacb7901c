//! Particle inertia: the side view at finite Stokes number against the
//! overdamped model (the frontal angle over long runs: `frontal.rs`).

use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{mean_sd, second_half_mean};
use crate::scenes::Scene;
use std::fmt::Write as _;
use std::path::Path;

/// The pile: spheres, the triangle's legs in radii (the paper's side view
/// at a quarter of its spheres).
pub(super) const COUNT: usize = 500;
const LEG: f64 = 90.0;
/// Flow times of the ensembles.
const FLOW_TIMES: f64 = 36.0;
/// Stands for the paper's side-small spheres' own St, 4 rho_p (rho_p -
/// rho_f) g a^3 / (81 mu^2) at a = 0.5 mm, which `paper_stokes` computes.
const PAPER: f64 = -1.0;
/// Each point: its Stokes number (0: overdamped) and samples.
const POINTS: [(f64, usize); 5] = [(0.0, 5), (0.1, 5), (1.0, 5), (10.0, 5), (PAPER, 5)];
/// The largest St `mts-inertial` runs, here and in the top view: at the
/// paper's St `exponential`'s own steps are longer than its outer step.
pub(super) const MTS_UP_TO: f64 = 10.0;
/// `mts-inertial`'s outer step, in flow times: the top-view presets' `mts`
/// step.
pub(super) const OUTER: f64 = 0.08;

/// The side-small spheres' St under the paper's parameters.
pub(super) fn paper_stokes() -> Result<f64> {
    let s = Scene::preset("side-small")?;
    let a = s.config.initial.radius;
    Ok(s.physics.stokes_number(s.plane, a, s.physics.particle_density))
}

/// The pile's scene at Stokes number `st` (0: overdamped, `implicit`;
/// else in the resistance form, `mts-inertial` up to `MTS_UP_TO`,
/// `exponential` above), its front at `front_deg` (None: the right
/// triangle's own 45 degrees).
pub(super) fn scene(st: f64, flow_times: f64, front_deg: Option<f64>) -> Result<Scene> {
    let (integrator, dynamics) = if st == 0.0 {
        ("kind = \"implicit\"\ntolerance = 0.1".to_string(), String::new())
    } else {
        let kind = if st <= MTS_UP_TO {
            format!("kind = \"mts-inertial\"\ndt = {OUTER:?}")
        } else {
            "kind = \"exponential\"".to_string()
        };
        (
            format!("{kind}\ntolerance = 0.01"),
            format!("[dynamics]\ninertia = true\nstokes = {st:?}\n"),
        )
    };
    let front = front_deg.map_or(String::new(), |d| format!("front_angle_deg = {d:?}\n"));
    let text = format!(
        "[units]\nreduced = true\n[scene]\nplane = \"side\"\n[initial]\nkind = \"triangle\"\ncount = {COUNT}\n\
         radius = 5e-4\npolydispersity = 0.05\ntriangle_base = {LEG:?}\ntriangle_height = {LEG:?}\n{front}\
         [integrator]\n{integrator}\n[run]\nt_end = {flow_times:?}\noutput_interval = 1.0\n{dynamics}"
    );
    Scene::from_toml(&text, Path::new("beyond-inertia"), Path::new("."))
}

/// A Stokes number's part of ensemble and file names: `od` (overdamped)
/// or `st` and the number.
pub(super) fn tag(st: f64) -> String {
    if st == 0.0 {
        "od".into()
    } else {
        format!("st{}", number(st))
    }
}

pub(super) fn label(st: f64) -> String {
    if st == 0.0 {
        "overdamped".into()
    } else {
        format!("St = {}", number(st))
    }
}

/// Mean over a run's second half of `f` per side frame.
fn late(r: &Findings, f: impl Fn(&crate::analysis::frames::SideFrame) -> f64) -> f64 {
    second_half_mean(&r.side, |s| s.time, f)
}

fn rows_of(e: &Ensemble, st: f64) -> Vec<Row> {
    let a = e.radius();
    let u0 = e.runs.first().map_or(f64::NAN, |r| r.stokes_speed);
    let each = |f: &dyn Fn(&Findings) -> f64| mean_sd(&e.runs.iter().map(f).collect::<Vec<_>>());
    let reading = label(st);
    let measures: [(&str, (f64, f64)); 6] = [
        (
            "frames with a head and tail (second half)",
            each(&|r| late(r, |s| f64::from(crate::reproduce::side::head_tail(s)))),
        ),
        (
            "tail share of the spheres (second half)",
            each(&|r| late(r, |s| s.pile.tail_count as f64 / r.spheres as f64)),
        ),
        (
            "head height / a (second half)",
            each(&|r| late(r, |s| s.pile.head_height / a)),
        ),
        (
            "frontal angle, line fit (deg, second half)",
            each(&|r| late(r, |s| s.pile.angle_fit_deg)),
        ),
        (
            "front speed / U0 (second half)",
            each(&|r| late(r, |s| s.front_speed.abs() / u0)),
        ),
        (
            "front travel / a (whole run)",
            each(&|r| {
                let (first, last) = (r.side.first(), r.side.last());
                first
                    .zip(last)
                    .map_or(f64::NAN, |(f, l)| (l.pile.front_y - f.pile.front_y).abs() / a)
            }),
        ),
    ];
    measures
        .into_iter()
        .map(|(q, v)| Row::measured("beyond-inertia", q, ("small", &reading), v, e.runs.len()))
        .collect()
}

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let paper = paper_stokes()?;
    let points: Vec<(f64, usize)> = POINTS
        .iter()
        .map(|&(st, n)| (if st == PAPER { paper } else { st }, n))
        .collect();
    let mut md = question(paper);
    let mut rows = vec![];
    let mut travel = vec![];
    for &(st, samples) in &points {
        let name = format!("beyond-inertia-{}", tag(st));
        let what = format!(
            "{COUNT}-sphere side-view triangle, {}, {FLOW_TIMES:.0} flow times",
            label(st)
        );
        let e = ctx.ensemble(&name, &scene(st, FLOW_TIMES, None)?, samples, &what)?;
        let (a, flow) = (e.radius(), e.flow_time());
        rows.extend(rows_of(&e, st));
        let r0 = &e.runs[0];
        travel.push(Series::line(
            label(st),
            r0.side
                .iter()
                .map(|s| (s.time / flow, (s.pile.front_y - r0.side[0].pile.front_y).abs() / a))
                .collect(),
        ));
        if st == 0.0 || st == paper {
            ctx.copy(&e.dirs[0].join("analysis/side-pile.png"), &format!("{name}-side.png"))?;
        }
    }
    ctx.chart(
        "beyond-inertia-travel.png",
        "Side view with inertia: the front's travel, sample 1",
        "t / (a/U0)",
        "front travel / a",
        &travel,
    )?;
    md.push_str(&table(&rows));
    md.push_str(&answer(&rows, paper));
    md.push_str(
        "\n![front travel](beyond-inertia-travel.png)\n\n\
         The last frame of sample 1, overdamped and at the paper's St:\n\n\
         ![overdamped](beyond-inertia-od-side.png)\n\n",
    );
    writeln!(
        md,
        "![St = {}](beyond-inertia-st{}-side.png)\n",
        number(paper),
        number(paper)
    )
    .unwrap();
    md.push_str(&super::presets_stokes()?);
    ctx.rows.extend(rows);
    Ok(md)
}

/// The section's question and runs.
fn question(paper: f64) -> String {
    let start = super::Question::Inertia.start();
    format!(
        "{start}\n\
         **Question.** The model is overdamped. With inertia (`[dynamics] inertia = true`, docs/inertia.md: \
         m dv/dt = F - M^-1 v, the fluid's force by conjugate gradients on the RPY mobility, contacts with a dashpot \
         of restitution 0.5) the Stokes number St = tau_p U0 / a, tau_p = m / (6 pi mu a), is the second \
         dimensionless group beside alpha. The paper's own spheres in air are far from overdamped: \
         St = 4 rho_p (rho_p - rho_f) g a^3 / (81 mu^2) is {} for its side view's small spheres (a = 0.5 mm) and grows \
         as a^3 ({} presets' values below). Do the head and tail survive inertia, and does the frontal angle move \
         toward the follow-up paper's ~60 degrees?\n\n\
         **Runs.** The side view's triangle at a quarter of the paper's spheres: {COUNT} spheres (a = 0.5 mm, \
         diameter reading, alpha = 1.93e-5) in a right triangle {LEG:.0} a by {LEG:.0} a, RPY, {FLOW_TIMES:.0} flow \
         times; overdamped (`implicit` at 0.1) and at St = 0.1, 1, 10 (`mts-inertial`, the fluid's pair terms \
         frozen over {OUTER} flow times, inner steps at 0.01 radii) and the paper's {} (`exponential` at 0.01 \
         radii), the mass set by `[dynamics] stokes` so alpha and the flow time stay. The side view's measures \
         (`src/measures/side/`), each run's mean over its second half, then mean and spread over the samples.\n\n",
        number(paper),
        "the paper's",
        number(paper),
    )
}

/// The answer in words from the rows.
fn answer(rows: &[Row], paper: f64) -> String {
    let get = |q: &str, st: f64| {
        rows.iter()
            .find(|r| r.reading == label(st) && r.quantity.starts_with(q))
            .map_or(f64::NAN, |r| r.ours)
    };
    let mut md = String::from("\n**Answer.** ");
    let sts: Vec<f64> = POINTS.iter().map(|p| if p.0 == PAPER { paper } else { p.0 }).collect();
    for &st in &sts {
        write!(
            md,
            "{}: the front travels {} a in {FLOW_TIMES:.0} flow times, a head and tail in {} of the second half's \
             frames, the tail {} of the spheres, the angle {} deg. ",
            label(st),
            number(get("front travel", st)),
            number(get("frames with a head and tail", st)),
            number(get("tail share", st)),
            number(get("frontal angle, line fit (deg, second half)", st)),
        )
        .unwrap();
    }
    for &st in sts
        .iter()
        .filter(|&&st| 0.5 * FLOW_TIMES * FLOW_TIMES / st < get("front travel", 0.0))
    {
        // From rest a sphere falls as if free until drag matters: x / a =
        // (t / t_f)^2 / (2 St); and the pile's common motion relaxes in
        // tau_p U / U0 (its mass over the drag of the whole at speed U).
        write!(
            md,
            "At St = {}, free fall from rest would carry the front {} a in {FLOW_TIMES:.0} flow times (x / a = (t / t_f)^2 / (2 St)), \
             and the pile's common motion, at the overdamped pile's {} U0, would relax in St U / U0 = {} flow times. ",
            number(st),
            number(0.5 * FLOW_TIMES * FLOW_TIMES / st),
            number(get("front speed", 0.0)),
            number(st * get("front speed", 0.0)),
        )
        .unwrap();
    }
    let with: Vec<f64> = sts
        .iter()
        .copied()
        .filter(|&st| get("frames with a head and tail", st) >= 0.5)
        .collect();
    let without: Vec<f64> = sts.iter().copied().filter(|st| !with.contains(st)).collect();
    let list = |l: &[f64]| {
        if l.is_empty() {
            "none".to_string()
        } else {
            l.iter().map(|&st| label(st)).collect::<Vec<_>>().join(", ")
        }
    };
    writeln!(
        md,
        "A head and tail in at least half of the second half's frames: {}; in fewer: {}. Where the common motion \
         relaxes slower than the run, the pile is still accelerating from rest, near free fall, and the paper's head \
         and tail belong on its time scale to the faster-relaxing piles. Whether they form once the common motion has \
         relaxed, hundreds of flow times on, these runs do not settle, nor the paper's 2000 spheres (the top view's \
         circle and line: below).",
        list(&with),
        list(&without)
    )
    .unwrap();
    md
}
