//! The side view's frontal angle over long runs, from the triangle's own
//! front and from steeper ones, overdamped and at the paper's St: does it
//! tend to the follow-up paper's ~60 degrees, and from which side?

use super::inertia::{label, scene, COUNT};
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
const WINDOWS: [(f64, f64); 4] = [(0.0, 0.0), (10.0, 20.0), (75.0, 150.0), (140.0, 150.0)];
/// The follow-up paper's frontal angle (Niiya, Awazu & Nishimori 2020).
const FOLLOW_UP: f64 = 60.0;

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

/// The section: the runs, their rows, a chart per dynamics, the answer.
pub fn section(ctx: &mut Context, paper: f64) -> Result<String> {
    let mut rows = vec![];
    let mut charts = vec![];
    for st in [0.0, paper] {
        let mut curves = vec![];
        for front in FRONTS {
            let base = if st == 0.0 {
                "od".to_string()
            } else {
                format!("st{}", number(st))
            };
            // The triangle's own front keeps its scene (no key), and so its runs.
            let (name, key) = if front == FRONTS[0] {
                (format!("beyond-inertia-long-{base}"), None)
            } else {
                (format!("beyond-inertia-long-{base}-f{front:.0}"), Some(front))
            };
            let what = format!(
                "{COUNT}-sphere side-view triangle, {}, {LONG:.0} flow times",
                reading(st, front)
            );
            let e = ctx.ensemble(&name, &scene(st, LONG, key)?, SAMPLES, &what)?;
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
        }
        curves.push(Series::line(
            format!("follow-up's {FOLLOW_UP:.0} deg"),
            vec![(0.0, FOLLOW_UP), (LONG, FOLLOW_UP)],
        ));
        let file = if st == 0.0 {
            "frontal-angle-long-od.png".to_string()
        } else {
            format!("frontal-angle-long-st{}.png", number(st))
        };
        ctx.chart(
            &file,
            &format!("Frontal angle (line fit), {}: mean of {SAMPLES} samples", label(st)),
            "t / (a/U0)",
            "frontal angle (deg)",
            &curves,
        )?;
        charts.push((st, file));
    }
    let mut md = question(paper);
    md.push_str(&table(&rows));
    md.push_str(&answer(&rows, paper));
    for (st, file) in charts {
        writeln!(md, "\n![{}]({file})", label(st)).unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

fn question(paper: f64) -> String {
    let start = super::Question::Frontal.start();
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

/// The answer in words from the rows: per dynamics, each starter's angle
/// at the start and the end, the starters' range, and which approach 60
/// from where.
fn answer(rows: &[Row], paper: f64) -> String {
    let get = |st: f64, front: f64, w: (f64, f64)| {
        rows.iter()
            .find(|r| r.reading == reading(st, front) && r.quantity == quantity(w))
            .map_or((f64::NAN, f64::NAN), |r| (r.ours, r.spread))
    };
    let (start, end) = (WINDOWS[0], WINDOWS[3]);
    let mut md = String::from("\n**Answer.** ");
    for st in [0.0, paper] {
        write!(md, "{}: ", label(st)).unwrap();
        let (mut from_above, mut from_below) = (vec![], vec![]);
        let (mut starts, mut ends) = (vec![], vec![]);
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
        // Forgotten: the starters' spread shrunk to under a quarter.
        let (r0, r1) = (range(&starts), range(&ends));
        let far = ends.iter().map(|e| (e - FOLLOW_UP).abs()).fold(0.0, f64::max);
        write!(
            md,
            "So under these dynamics the front {} its starter by {LONG:.0} flow times, and every starter ends within {} deg \
             of {FOLLOW_UP:.0}. ",
            if r1 < 0.25 * r0 { "forgets" } else { "keeps" },
            number(far),
        )
        .unwrap();
    }
    md.push('\n');
    md
}
