//! The side view's frontal angle over long runs, from the triangle's own
//! front and from steeper ones, overdamped and at the paper's St, and (a
//! part of its own) at St = 0.1, 1 and 10: does it tend to the follow-up
//! paper's ~60 degrees, and from which side?

use super::inertia::{label, scene, tag, COUNT, OUTER};
use super::Question;
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{mean_sd, mean_where};
use std::fmt::Write as _;

/// Flow times of each run, and samples of each starter and dynamics.
const LONG: f64 = 150.0;
const SAMPLES: usize = 5;
/// The starters' fronts (deg): the right triangle's own, one between, and
/// a vertical one (the triangle mirrored).
const FRONTS: [f64; 3] = [45.0, 70.0, 90.0];
/// The windows (flow times) a row averages the angle over: the start (the
/// starter's front as measured), early, the second half, the end.
const WINDOWS: [(f64, f64); 4] = [(0.0, 0.0), (10.0, 20.0), LATE, (140.0, 150.0)];
/// The second half.
const LATE: (f64, f64) = (75.0, 150.0);
/// The follow-up paper's frontal angle (Niiya, Awazu & Nishimori 2020).
const FOLLOW_UP: f64 = 60.0;
/// The finite Stokes numbers of the second part, between the overdamped
/// model and the paper's (all run by `mts-inertial`).
pub(super) const FINITE: [f64; 3] = [0.1, 1.0, 10.0];

/// An ensemble's name: its dynamics, and its front unless the triangle's own.
fn name(st: f64, front: f64) -> String {
    let base = tag(st);
    if front == FRONTS[0] {
        format!("beyond-inertia-long-{base}")
    } else {
        format!("beyond-inertia-long-{base}-f{front:.0}")
    }
}

/// Whether a long run's ensemble (by name) is the finite-St part's.
pub(super) fn finite_ensemble(ensemble: &str) -> bool {
    FINITE.iter().any(|&st| {
        let base = name(st, FRONTS[0]);
        ensemble == base || ensemble.strip_prefix(&base).is_some_and(|r| r.starts_with("-f"))
    })
}

/// Whether a row's reading is the finite-St part's.
pub(super) fn finite_reading(reading: &str) -> bool {
    FINITE
        .iter()
        .any(|&st| reading.starts_with(&format!("{}, ", label(st))))
}

fn reading(st: f64, front: f64) -> String {
    format!("{}, {front:.0} deg front", label(st))
}

fn quantity((lo, hi): (f64, f64)) -> String {
    if lo == hi {
        format!("frontal angle, line fit (deg, at flow time {lo:.0})")
    } else {
        format!("frontal angle, line fit (deg, flow times {lo:.0}-{hi:.0})")
    }
}

/// A run's mean line-fit angle over flow times `lo..=hi`.
fn window(r: &Findings, flow: f64, (lo, hi): (f64, f64)) -> f64 {
    mean_where(
        &r.side,
        |s| (lo..=hi).contains(&(s.time / flow)),
        |s| s.pile.angle_fit_deg,
    )
}

/// The samples' mean angle against time, frame by frame (the runs share
/// their output times), with the spread drawn every tenth frame.
fn mean_curve(e: &Ensemble, front: f64) -> Series {
    let flow = e.flow_time();
    let frames = e.runs.iter().map(|r| r.side.len()).min().unwrap_or(0);
    let (mut points, mut errors) = (vec![], vec![]);
    for k in 0..frames {
        let v: Vec<f64> = e
            .runs
            .iter()
            .map(|r| r.side[k].pile.angle_fit_deg)
            .filter(|v| v.is_finite())
            .collect();
        let (m, sd) = mean_sd(&v);
        points.push((e.runs[0].side[k].time / flow, m));
        errors.push(if k % 10 == 5 { sd } else { f64::NAN });
    }
    Series::line(format!("{front:.0} deg front"), points).with_errors(errors)
}

/// The overdamped and paper-St part: the runs, their rows, a chart per
/// dynamics, the answer.
pub fn section(ctx: &mut Context, paper: f64) -> Result<String> {
    part(ctx, &[0.0, paper], question(paper), false)
}

/// The finite-St part, as the first, its answer with each mean curve's
/// lowest angle on the way (its fronts fall below 60 and may come back)
/// and the late share of frames with a head and tail.
pub fn finite(ctx: &mut Context) -> Result<String> {
    part(ctx, &FINITE, question_finite(), true)
}

fn part(ctx: &mut Context, dynamics: &[f64], mut md: String, finite: bool) -> Result<String> {
    let mut shares = String::new();
    let mut rows = vec![];
    let mut charts = vec![];
    let mut lows = String::new();
    for &st in dynamics {
        let mut curves = vec![];
        for front in FRONTS {
            // The triangle's own front keeps its scene (no key), and so its runs.
            let key = (front != FRONTS[0]).then_some(front);
            let what = format!(
                "{COUNT}-sphere side-view triangle, {}, {LONG:.0} flow times",
                reading(st, front)
            );
            let e = ctx.ensemble(&name(st, front), &scene(st, LONG, key)?, SAMPLES, &what)?;
            let flow = e.flow_time();
            for w in WINDOWS {
                let each: Vec<f64> = e.runs.iter().map(|r| window(r, flow, w)).collect();
                rows.push(Row::measured(
                    "frontal-angle-long",
                    quantity(w),
                    ("small", &reading(st, front)),
                    mean_sd(&each),
                    e.runs.len(),
                ));
            }
            curves.push(mean_curve(&e, front));
            if finite {
                let share = head_tail_share(&e);
                write!(shares, "{} from {front:.0} deg {}, ", label(st), number(share.0)).unwrap();
                rows.push(Row::measured(
                    "frontal-angle-long",
                    format!("frames with a head and tail (flow times {:.0}-{:.0})", LATE.0, LATE.1),
                    ("small", &reading(st, front)),
                    share,
                    e.runs.len(),
                ));
            }
        }
        if finite {
            lows.push_str(&lowest(st, &curves));
        }
        curves.push(Series::line(
            format!("follow-up's {FOLLOW_UP:.0} deg"),
            vec![(0.0, FOLLOW_UP), (LONG, FOLLOW_UP)],
        ));
        let file = format!("frontal-angle-long-{}.png", tag(st));
        ctx.chart(
            &file,
            &format!("Frontal angle (line fit), {}: mean of {SAMPLES} samples", label(st)),
            "t / (a/U0)",
            "frontal angle (deg)",
            &curves,
        )?;
        charts.push((st, file));
    }
    md.push_str(&table(&rows));
    md.push_str(&answer(&rows, dynamics));
    if finite {
        writeln!(
            md,
            "\nOn the way, the mean angle's lowest (the charts): {}\n\nThe share of frames with a head and tail \
             over flow times {:.0}-{:.0} (section 4's criterion): {}.",
            lows.trim_end(),
            LATE.0,
            LATE.1,
            shares.trim_end().trim_end_matches(','),
        )
        .unwrap();
    }
    for (st, file) in charts {
        writeln!(md, "\n![{}]({file})", label(st)).unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The samples' share of frames with a head and tail over `LATE`: whether
/// they come once the common motion has relaxed (section 4's 36 flow
/// times end before it does at St >= 1).
fn head_tail_share(e: &Ensemble) -> (f64, f64) {
    let flow = e.flow_time();
    let each: Vec<f64> = e
        .runs
        .iter()
        .map(|r| {
            mean_where(
                &r.side,
                |s| (LATE.0..=LATE.1).contains(&(s.time / flow)),
                |s| f64::from(crate::reproduce::side::head_tail(s)),
            )
        })
        .collect();
    mean_sd(&each)
}

/// Each starter's mean curve's lowest angle and when, at `st`.
fn lowest(st: f64, curves: &[Series]) -> String {
    let each: Vec<String> = curves
        .iter()
        .zip(FRONTS)
        .map(|(c, front)| {
            let low = c
                .points
                .iter()
                .filter(|p| p.1.is_finite())
                .fold((f64::NAN, f64::INFINITY), |m, p| if p.1 < m.1 { *p } else { m });
            format!("from {front:.0} deg {} deg at flow time {:.0}", number(low.1), low.0)
        })
        .collect();
    format!("{}, {}. ", label(st), each.join(", "))
}

fn question(paper: f64) -> String {
    let start = Question::Frontal.start();
    format!(
        "{start}{LONG:.0} flow times\n\n\
         **Question.** The follow-up paper (Niiya, Awazu & Nishimori 2020) reports that the side view's frontal angle \
         approaches about {FOLLOW_UP:.0} degrees from a larger angle. Does it here, from which starter, and under which \
         dynamics?\n\n\
         **Runs.** The same {COUNT}-sphere pile, {LONG:.0} flow times, {SAMPLES} samples (seeds 1-{SAMPLES}) per \
         starter and dynamics: the right triangle (a 45 degree front) and the same triangle with its apex moved \
         downslope (`initial.front_angle_deg` = 70, and 90: the triangle mirrored, a vertical front); overdamped \
         (`implicit` at 0.1) and at the paper's St = {} (`exponential` at 0.01 radii). Each row: the line-fit angle \
         (`src/measures/side/`) averaged over its window in each run, then mean and spread over the samples.\n\n",
        number(paper)
    )
}

fn question_finite() -> String {
    let st: Vec<String> = FINITE.iter().map(|&s| number(s)).collect();
    format!(
        "{}\n\n\
         **Question.** Between the overdamped model and the paper's St (the part above), where does the frontal angle \
         go: toward the overdamped front's ~60 degrees, or the paper-St front's flat one, and from which side?\n\n\
         **Runs.** The same {COUNT}-sphere pile, starters, {LONG:.0} flow times and {SAMPLES} samples (seeds \
         1-{SAMPLES}) as the part above, at St = {} by `mts-inertial` (the fluid's pair terms frozen over {} flow \
         times, inner steps at 0.01 radii, as section 4's side view). Each row as the part above.\n\n",
        Question::FrontalInertia.start().trim_end(),
        st.join(", "),
        number(OUTER),
    )
}

/// The answer in words from the rows: per dynamics, each starter's angle
/// at the start and the end, the starters' range, and which approach 60
/// from where.
fn answer(rows: &[Row], dynamics: &[f64]) -> String {
    let get = |st: f64, front: f64, w: (f64, f64)| {
        rows.iter()
            .find(|r| r.reading == reading(st, front) && r.quantity == quantity(w))
            .map_or((f64::NAN, f64::NAN), |r| (r.ours, r.spread))
    };
    let (start, end) = (WINDOWS[0], WINDOWS[3]);
    let mut md = String::from("\n**Answer.** ");
    for &st in dynamics {
        write!(md, "{}: ", label(st)).unwrap();
        let (mut from_above, mut from_below) = (vec![], vec![]);
        let (mut starts, mut ends, mut end_sd) = (vec![], vec![], vec![]);
        for front in FRONTS {
            let ((a, sa), (b, sb)) = (get(st, front, start), get(st, front, end));
            write!(
                md,
                "from {front:.0} deg, {} +- {} at the start and {} +- {} at flow times {:.0}-{:.0}; ",
                number(a),
                number(sa),
                number(b),
                number(sb),
                end.0,
                end.1,
            )
            .unwrap();
            // Toward 60: nearer it at the end than at the start.
            if (b - FOLLOW_UP).abs() < (a - FOLLOW_UP).abs() {
                if a > FOLLOW_UP {
                    from_above.push(format!("{front:.0}"));
                } else {
                    from_below.push(format!("{front:.0}"));
                }
            }
            starts.push(a);
            ends.push(b);
            end_sd.push(sb);
        }
        let range = |v: &[f64]| {
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
        };
        let list = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                format!("{} deg", v.join(", "))
            }
        };
        write!(
            md,
            "the starters' angles span {} deg at the start and {} deg at the end, {} to {} deg. Nearer \
             {FOLLOW_UP:.0} at the end than at the start, from above: {}; from below: {}. ",
            number(range(&starts)),
            number(range(&ends)),
            number(ends.iter().cloned().fold(f64::INFINITY, f64::min)),
            number(ends.iter().cloned().fold(f64::NEG_INFINITY, f64::max)),
            list(&from_above),
            list(&from_below),
        )
        .unwrap();
        // Forgotten: the starters' spread shrunk to under a quarter; kept:
        // the highest and lowest ends apart by more than two spreads.
        let (r0, r1) = (range(&starts), range(&ends));
        let far = ends.iter().map(|e| (e - FOLLOW_UP).abs()).fold(0.0, f64::max);
        let at = |best: fn(f64, f64) -> bool| (0..ends.len()).reduce(|i, j| if best(ends[j], ends[i]) { j } else { i });
        let bar = match (at(|x, y| x > y), at(|x, y| x < y)) {
            (Some(hi), Some(lo)) => 2.0 * (end_sd[hi].powi(2) + end_sd[lo].powi(2)).sqrt(),
            _ => f64::NAN,
        };
        let verdict = if r1 < 0.25 * r0 {
            format!("the front forgets its starter by {LONG:.0} flow times")
        } else if r1 > bar {
            format!("the front keeps its starter by {LONG:.0} flow times")
        } else {
            format!(
                "these samples do not tell whether the front keeps its starter by {LONG:.0} flow times (the ends' \
                 range is within two spreads combined, {} deg)",
                number(bar)
            )
        };
        write!(
            md,
            "So under these dynamics {verdict}, and every starter ends within {} deg of {FOLLOW_UP:.0}. ",
            number(far),
        )
        .unwrap();
    }
    md.push('\n');
    md
}
