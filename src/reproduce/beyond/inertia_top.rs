//! Particle inertia in the top view: whether the circular starter keeps
//! one head, and the linear starter's head count, at finite Stokes number
//! against the overdamped model (the side view: `inertia.rs`).

use super::inertia::{label, tag, MTS_UP_TO, OUTER};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{mean_sd, second_half_mean};
use crate::reproduce::top::{count_series, last_count, late_count};
use crate::scenes::{Scene, Shape};
use std::fmt::Write as _;

/// The figure of this part's rows in `results.csv`.
pub(super) const FIGURE: &str = "beyond-inertia-top";
/// Samples per point.
const SAMPLES: usize = 5;
/// The finite Stokes numbers beside the overdamped model and the paper's;
/// up to `MTS_UP_TO` run by `mts-inertial`.
const ST: [f64; 3] = [0.1, 1.0, 10.0];
/// The finite St whose last frames are shown beside the paper's.
const PICTURED: f64 = 1.0;
/// The two starters, by the paper's preset (their spheres, sizes and 32
/// flow times).
const STARTERS: [(&str, &str); 2] = [("circle", "circle-small"), ("line", "line-small")];
/// The line's share of its preset's band length and spheres: half, at its
/// thickness and area fraction (section 1: the count is in proportion to
/// the length), so that its inertial samples cost what the circle's do.
pub(super) const LINE_SHARE: f64 = 0.5;

/// The starter's overdamped scene: the preset, the line at its share.
fn starter_scene(starter: &str, preset: &str) -> Result<Scene> {
    if starter == "line" {
        line_scene(LINE_SHARE)
    } else {
        Scene::preset(preset)
    }
}

/// A starter's ensemble at Stokes number `st` (0: overdamped).
pub(super) fn ensemble_name(starter: &str, st: f64) -> String {
    format!("beyond-inertia-top-{starter}-{}", tag(st))
}

/// What the line's ensemble at `share` and `st` is, for the Runs table.
pub(super) fn line_what(share: f64, st: f64) -> String {
    format!("`line-small` at {} of its length, {}", number(share), label(st))
}

/// `line-small` at `share` of its band's length and spheres, at its
/// thickness and area fraction.
pub(super) fn line_scene(share: f64) -> Result<Scene> {
    let base = Scene::preset("line-small")?;
    let (l, w, n) = super::law::band(&base);
    let mut config = base.config.clone();
    let si = if config.units.reduced {
        1.0
    } else {
        config.initial.radius
    };
    config.initial.set_random(
        (n as f64 * share).round() as usize,
        Shape::Line {
            band_length: l * share * si,
            band_thickness: w * si,
        },
    );
    Scene::from_config(config, &base.source, &base.base)
}

/// The starter's scene at Stokes number `st` (0: overdamped, as it is;
/// else with inertia, mass from `[dynamics] stokes`, error per step 0.01
/// radii as the side view's inertial runs: `mts-inertial` at the side
/// view's outer step, the presets' `mts` step, up to `MTS_UP_TO`,
/// `exponential` above).
pub(super) fn scene(base: Scene, st: f64) -> Result<Scene> {
    if st == 0.0 {
        return Ok(base);
    }
    let mut config = base.config.clone();
    config.dynamics.inertia = true;
    config.dynamics.stokes = Some(st);
    if st <= MTS_UP_TO {
        config.integrator.kind = "mts-inertial".into();
        config.integrator.dt = Some(OUTER);
    } else {
        config.integrator.kind = "exponential".into();
        config.integrator.dt = None;
    }
    config.integrator.tolerance = 0.01;
    Scene::from_config(config, &base.source, &base.base)
}

/// The paper's own St of a top-view preset's spheres (tau_p U0 / a in
/// the top view's plane).
fn paper_stokes(preset: &str) -> Result<f64> {
    let s = Scene::preset(preset)?;
    let a = s.config.initial.radius;
    Ok(s.physics.stokes_number(s.plane, a, s.physics.particle_density))
}

/// When the head count first rises above the first frame's (s); NaN
/// if it never does.
pub(super) fn onset(r: &Findings) -> f64 {
    let first = r.heads.first().map_or(0, |h| h.1.len());
    r.heads.iter().find(|h| h.1.len() > first).map_or(f64::NAN, |h| h.0)
}

/// The front's travel over the whole run, in radii.
fn travel(r: &Findings, a: f64) -> f64 {
    let (first, last) = (r.front.first(), r.front.last());
    first.zip(last).map_or(f64::NAN, |(f, l)| (l.1 - f.1).abs() / a)
}

fn rows_of(e: &Ensemble, starter: &str, st: f64) -> Vec<Row> {
    let a = e.radius();
    let u0 = e.runs.first().map_or(f64::NAN, |r| r.stokes_speed);
    let each = |f: &dyn Fn(&Findings) -> f64| mean_sd(&e.runs.iter().map(f).collect::<Vec<_>>());
    let reading = format!("{starter}, {}", label(st));
    let one = |r: &Findings| second_half_mean(&r.heads, |h| h.0, |h| f64::from(u8::from(h.1.len() == 1)));
    let mut measures: Vec<(&str, (f64, f64))> = vec![
        ("head count (last frame)", each(&last_count)),
        ("head count (second half)", each(&late_count)),
    ];
    if starter == "circle" {
        measures.push(("frames with one head (second half)", each(&one)));
    }
    measures.push((
        "front speed / U0 (second half)",
        each(&|r| second_half_mean(&r.front, |f| f.0, |f| f.2.abs() / u0)),
    ));
    measures.push(("front travel / a (whole run)", each(&|r| travel(r, a))));
    let flow = e.flow_time();
    // Only where every sample formed one: a mean over some would hide the rest.
    let first = each(&|r| onset(r) / flow);
    if first.0.is_finite() {
        measures.push(("first new head, t U0 / a", first));
    }
    measures
        .into_iter()
        .map(|(q, v)| Row::measured(FIGURE, q, ("small", &reading), v, e.runs.len()))
        .collect()
}

/// The part: both starters at each Stokes number, their rows, head counts
/// against time, the last frames at the paper's St, and the answer.
pub fn section(ctx: &mut Context) -> Result<String> {
    let line = super::law::band(&starter_scene("line", "line-small")?);
    let mut md = format!(
        "{}\n**Question.** Does the top view keep the paper's patterns with its spheres' inertia: one head from \
         the circular starter, and the linear starter's head count?\n\n\
         **Runs.** The paper's `circle-small` (2000 spheres) and `line-small` at {} of its length ({} spheres in a \
         band {} a by {} a, its thickness and area fraction; section 1 has the count in proportion to the length), \
         a = 0.5 mm, 32 flow times, RPY, {SAMPLES} samples (seeds 1-{SAMPLES}) each: overdamped (the presets' `mts`), \
         and with inertia at St = {} and at the spheres' own St, the mass set by `[dynamics] stokes` so that alpha \
         and the flow time stay, the drag in the resistance form -R v. Up to St = {} `mts-inertial` (the fluid's \
         pair terms frozen over the presets' outer step, {} flow times, inner steps at 0.01 radii); at the \
         spheres' own St `exponential` at 0.01 radii, whose own steps are longer there. On a held-out circle (seed \
         7, St = 1, 3 flow times) `mts-inertial`'s frozen terms put the centroid 0.11 a behind its run at a \
         quarter of the step, first order in the step (docs/performance.md). Heads by the report's measure \
         (`src/measures/heads.rs`); each run's value, then mean and spread over the samples.\n\n",
        super::Question::InertiaTop.start(),
        number(LINE_SHARE),
        line.2,
        number(line.0),
        number(line.1),
        ST.map(number).join(", "),
        number(MTS_UP_TO),
        number(OUTER)
    );
    let (mut rows, mut facts) = (vec![], vec![]);
    for (starter, preset) in STARTERS {
        let paper = paper_stokes(preset)?;
        let mut series = vec![];
        for st in std::iter::once(0.0).chain(ST).chain([paper]) {
            let name = ensemble_name(starter, st);
            let base = starter_scene(starter, preset)?;
            let what = match starter {
                "line" => line_what(LINE_SHARE, st),
                _ => format!("`{preset}`, {}", label(st)),
            };
            let e = ctx.ensemble(&name, &scene(base, st)?, SAMPLES, &what)?;
            let shown = st == paper || st == PICTURED;
            if shown {
                ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
            }
            series.push(count_series(&e, label(st)));
            let r = rows_of(&e, starter, st);
            facts.push(Fact {
                starter,
                st,
                last: pick(&r, "head count (last frame)"),
                late: pick(&r, "head count (second half)"),
                one: pick(&r, "frames with one head").0,
                travel: pick(&r, "front travel").0,
                onset: pick(&r, "first new head"),
                png: shown.then_some(name),
            });
            rows.extend(r);
        }
        ctx.count_chart(
            &format!("beyond-inertia-top-{starter}-counts.png"),
            &format!("Top view with inertia, the {starter}: head count against time (mean and SD over samples)"),
            "t U0 / a",
            "heads",
            &series,
        )?;
    }
    md.push_str(&table(&rows));
    md.push_str(&answer(&facts));
    for (starter, _) in STARTERS {
        writeln!(
            md,
            "\n![the {starter}: head count against time](beyond-inertia-top-{starter}-counts.png)"
        )
        .unwrap();
    }
    md.push('\n');
    writeln!(
        md,
        "The last frame of sample 1 at St = {} and at the spheres' own St, the heads found outlined:\n",
        number(PICTURED)
    )
    .unwrap();
    for f in facts.iter().filter(|f| f.png.is_some()) {
        let name = f.png.as_deref().unwrap_or_default();
        writeln!(md, "![{}, {}]({name}-heads.png)\n", f.starter, label(f.st)).unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// One ensemble's numbers for the answer.
struct Fact {
    starter: &'static str,
    st: f64,
    last: (f64, f64),
    late: (f64, f64),
    /// The share of the second half's frames with one head (NaN for the line).
    one: f64,
    travel: f64,
    /// When a head first formed, in flow times (mean, spread).
    onset: (f64, f64),
    /// The name of its last frame's picture, if shown.
    png: Option<String>,
}

fn pick(rows: &[Row], q: &str) -> (f64, f64) {
    rows.iter()
        .find(|r| r.quantity.starts_with(q))
        .map_or((f64::NAN, f64::NAN), |r| (r.ours, r.spread))
}

/// How `x` stands against `base` (mean, spread): beyond their two
/// spreads combined, or within.
fn against((x, sx): (f64, f64), (b, sb): (f64, f64)) -> &'static str {
    let bar = 2.0 * (sx * sx + sb * sb).sqrt();
    if x > b + bar {
        "more than"
    } else if x < b - bar {
        "fewer than"
    } else {
        WITHIN
    }
}

/// [`against`]'s word for a value within two spreads.
const WITHIN: &str = "within two spreads of";

/// The answer in words from the facts.
fn answer(facts: &[Fact]) -> String {
    let mut md = String::from("\n**Answer.** ");
    let mut verdicts: Vec<(f64, &str, &str)> = vec![];
    for starter in ["circle", "line"] {
        let of: Vec<&Fact> = facts.iter().filter(|f| f.starter == starter).collect();
        let Some(od) = of.iter().find(|f| f.st == 0.0) else {
            continue;
        };
        write!(
            md,
            "The {starter}, overdamped: {} +- {} heads in the last frame ({} over the second half{}), {}, the front \
             {} a on. ",
            number(od.last.0),
            number(od.last.1),
            number(od.late.0),
            one_head(od),
            first_head(od),
            number(od.travel)
        )
        .unwrap();
        for f in of.iter().filter(|f| f.st != 0.0) {
            let verdict = against(f.last, od.last);
            verdicts.push((f.st, starter, verdict));
            // From rest a sphere falls freely until drag matters: x / a =
            // (t / t_f)^2 / (2 St) over the run's 32 flow times; said where
            // it bounds the travel below the overdamped front's.
            let fall = 0.5 * 32.0 * 32.0 / f.st;
            let bound = if fall < od.travel {
                format!(" (free fall from rest: {} a)", number(fall))
            } else {
                String::new()
            };
            write!(
                md,
                "{}: {} +- {} heads, {verdict} the overdamped ({} over the second half{}), {}, the front {} a \
                 on{bound}. ",
                label(f.st),
                number(f.last.0),
                number(f.last.1),
                number(f.late.0),
                one_head(f),
                first_head(f),
                number(f.travel),
            )
            .unwrap();
        }
    }
    md.push_str(&verdict(&verdicts));
    md.push_str(
        " Where an inertial front has moved less than the overdamped one, its heads have had less of the flow to \
         form in: the counts compare piles at the same time, not at the same travel.\n",
    );
    md
}

/// When the first new head formed, or that none did.
fn first_head(f: &Fact) -> String {
    if f.onset.0.is_finite() {
        format!(
            "a new head first at {} +- {} flow times",
            number(f.onset.0),
            number(f.onset.1)
        )
    } else {
        "not a new head in every sample".into()
    }
}

/// ", one head in x of its frames" for the circle.
fn one_head(f: &Fact) -> String {
    if f.one.is_finite() {
        format!(", one head in {} of its frames", number(f.one))
    } else {
        String::new()
    }
}

/// Where the paper's counts hold: the Stokes numbers at which both
/// starters' last-frame counts are within two spreads of the overdamped,
/// and those at which one is not.
fn verdict(v: &[(f64, &str, &str)]) -> String {
    let mut sts: Vec<f64> = v.iter().map(|x| x.0).collect();
    sts.sort_by(f64::total_cmp);
    sts.dedup();
    let (mut hold, mut differ) = (vec![], vec![]);
    for st in sts {
        let here: Vec<&(f64, &str, &str)> = v.iter().filter(|x| x.0 == st).collect();
        let off: Vec<String> = here
            .iter()
            .filter(|x| x.2 != WITHIN)
            .map(|x| format!("the {} {} the overdamped heads", x.1, x.2))
            .collect();
        if off.is_empty() {
            hold.push(label(st));
        } else {
            differ.push(format!("{} ({})", label(st), off.join(", ")));
        }
    }
    let list = |l: &[String]| if l.is_empty() { "none".to_string() } else { l.join("; ") };
    format!(
        "The paper's head counts hold, both starters within two spreads of the overdamped, at: {}. They differ at: {}.",
        list(&hold),
        list(&differ)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_is_compared_beyond_two_spreads() {
        assert_eq!(against((5.0, 0.5), (3.0, 0.5)), "more than");
        assert_eq!(against((3.0, 0.5), (3.0, 0.5)), "within two spreads of");
        assert_eq!(against((1.0, 0.2), (3.0, 0.5)), "fewer than");
        // 2 sqrt(0.5^2 + 0.5^2) = 1.41: 1.4 apart is within.
        assert_eq!(against((4.4, 0.5), (3.0, 0.5)), "within two spreads of");
    }

    #[test]
    fn the_verdict_lists_where_both_starters_hold() {
        let w = "within two spreads of";
        let v = [
            (1.0, "circle", w),
            (1.0, "line", w),
            (10.0, "circle", w),
            (10.0, "line", "fewer than"),
        ];
        assert_eq!(
            verdict(&v),
            "The paper's head counts hold, both starters within two spreads of the overdamped, at: St = 1.000. \
             They differ at: St = 10.00 (the line fewer than the overdamped heads)."
        );
    }

    #[test]
    fn the_inertial_scene_keeps_the_presets_flow_and_sets_its_st() {
        let od = starter_scene("circle", "circle-small").unwrap();
        assert!(od.config.dynamics.is_overdamped());
        let paper = paper_stokes("circle-small").unwrap();
        assert!((paper - 49.0).abs() < 0.5, "{paper}");
        for (st, kind) in [
            (ST[0], "mts-inertial"),
            (MTS_UP_TO, "mts-inertial"),
            (paper, "exponential"),
        ] {
            let s = scene(od.clone(), st).unwrap();
            assert_eq!(s.config.dynamics.stokes, Some(st));
            assert_eq!(s.config.integrator.kind, kind);
            assert_eq!(s.flow_time(), od.flow_time());
            assert_eq!(s.physics.alpha(5e-4), od.physics.alpha(5e-4));
        }
        for (_, preset) in STARTERS {
            assert_eq!(
                Scene::preset(preset).unwrap().config.integrator.dt,
                Some(OUTER),
                "{preset}"
            );
        }
        // The line at half its preset's length keeps its thickness.
        let preset = super::super::law::band(&Scene::preset("line-small").unwrap());
        let half = super::super::law::band(&starter_scene("line", "line-small").unwrap());
        assert_eq!((half.0, half.1, half.2), (preset.0 / 2.0, preset.1, preset.2 / 2));
    }
}
