//! A three-dimensional avalanche: a ridge of spheres across the slope.

use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::Context;
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{mean_sd, second_half_mean as late};
use crate::scenes::Scene;
use std::fmt::Write as _;
use std::path::Path;

/// Samples per mobility.
pub const SAMPLES: usize = 1;
/// The ridge: spheres, and the wedge's legs and width in radii.
const COUNT: usize = 3000;
const BASE: f64 = 40.0;
const HEIGHT: f64 = 12.0;
const WIDTH: f64 = 200.0;
/// Flow times run.
const FLOW_TIMES: f64 = 20.0;
const MOBILITIES: [&str; 2] = ["rpy", "rpy-wall"];

/// The ridge's scene with `mobility` (the paper's small spheres, radius
/// reading: a = 1 mm, k = 10 N/m).
fn scene(mobility: &str) -> Result<Scene> {
    let text = format!(
        "[units]\nreduced = true\n[scene]\nplane = \"3d\"\n[hydrodynamics]\nmobility = \"{mobility}\"\n\
         [initial]\nkind = \"wedge\"\ncount = {COUNT}\nwedge_base = {BASE:?}\nwedge_height = {HEIGHT:?}\nwedge_width = {WIDTH:?}\n\
         [integrator]\nkind = \"implicit\"\ntolerance = 0.1\n[run]\nt_end = {FLOW_TIMES:?}\noutput_interval = 1.0\n"
    );
    Scene::from_toml(&text, Path::new("beyond-3d"), Path::new("."))
}

/// The ensemble's measures, each run's mean over its second half, then
/// their mean and spread over the samples.
fn rows_of(e: &crate::reproduce::context::Ensemble, mobility: &str) -> Vec<Row> {
    let a = e.radius();
    let each = |f: &dyn Fn(&Findings) -> f64| mean_sd(&e.runs.iter().map(f).collect::<Vec<_>>());
    let measures: [(&str, (f64, f64)); 8] = [
        (
            "heads across the slope (second half)",
            each(&|r| late(&r.heads, |h| h.0, |h| h.1.len() as f64)),
        ),
        (
            "heads across the slope (last frame)",
            each(&|r| r.heads.last().map_or(f64::NAN, |h| h.1.len() as f64)),
        ),
        (
            "side projection: frames with a head and tail (second half, the side view's criterion)",
            each(&|r| late(&r.side, |s| s.time, |s| f64::from(crate::reproduce::side::head_tail(s)))),
        ),
        (
            "head width / a (second half)",
            each(&|r| {
                late(
                    &r.heads,
                    |h| h.0,
                    |h| mean_sd(&h.1.iter().map(|x| x.width / a).collect::<Vec<_>>()).0,
                )
            }),
        ),
        (
            "side projection: head height / a (second half)",
            each(&|r| late(&r.side, |s| s.time, |s| s.pile.head_height / a)),
        ),
        (
            "side projection: tail length / a (second half)",
            each(&|r| late(&r.side, |s| s.time, |s| s.pile.tail_length / a)),
        ),
        (
            "side projection: tail share of the spheres (second half)",
            each(&|r| late(&r.side, |s| s.time, |s| s.pile.tail_count as f64 / r.spheres as f64)),
        ),
        (
            "layer crest height / a (second half)",
            each(&|r| late(&r.height, |h| h.0, |h| h.1 / a)),
        ),
    ];
    measures
        .into_iter()
        .map(|(q, v)| Row::measured("beyond-3d", q, ("small", mobility), v, e.runs.len()))
        .collect()
}

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let start = super::Question::ThreeD.start();
    let mut md = format!(
        "{start}\n\
         **Question.** Does a 3D front form heads across the slope and a head and tail along it at once?\n\n\
         **Runs.** A ridge across the slope: {COUNT} spheres of the paper's small size (radius reading, a = 1 mm, \
         k = 10 N/m, alpha = 7.7e-5) in a wedge (`initial.kind = \"wedge\"`) {BASE:.0} a along the slope, \
         {HEIGHT:.0} a high at its upslope side and {WIDTH:.0} a across, resting on the slope (`plane = \"3d\"`, the \
         slope a contact wall), `implicit` at tolerance 0.1, {FLOW_TIMES:.0} flow times, with `rpy` (the paper's \
         hydrodynamics, no slope in the fluid) and `rpy-wall` (the no-slip slope's images), {SAMPLES} sample each. \
         Measures from the 3D state: the top view's heads on its projection onto the slope, the side view's head \
         and tail on its projection onto the side, and the height of the layer (the highest sphere top over cells \
         of 4 a of the slope, `src/measures/height.rs`).\n\n"
    );
    let mut rows = vec![];
    let (mut heads, mut crest, mut renders) = (vec![], vec![], vec![]);
    for mobility in MOBILITIES {
        let base = scene(mobility)?;
        let name = format!("beyond-3d-{mobility}");
        let what = format!("{COUNT}-sphere ridge in 3D, {mobility}");
        let e = ctx.ensemble(&name, &base, SAMPLES, &what)?;
        let a = e.radius();
        let flow = e.flow_time();
        rows.extend(rows_of(&e, mobility));
        let r0 = &e.runs[0];
        heads.push(Series::line(
            format!("heads, {mobility}"),
            r0.heads.iter().map(|(t, h)| (t / flow, h.len() as f64)).collect(),
        ));
        crest.push(Series::line(
            format!("crest height / a, {mobility}"),
            r0.height.iter().map(|h| (h.0 / flow, h.1 / a)).collect(),
        ));
        crest.push(Series::line(
            format!("mean height / a, {mobility}"),
            r0.height.iter().map(|h| (h.0 / flow, h.3 / a)).collect(),
        ));
        let dir = &e.dirs[0];
        ctx.copy(&dir.join("analysis/heads-last.png"), &format!("{name}-top.png"))?;
        ctx.copy(&dir.join("analysis/side-pile.png"), &format!("{name}-side.png"))?;
        ctx.copy(&dir.join("analysis/height.png"), &format!("{name}-height.png"))?;
        let pictures = crate::analysis::render::render(
            dir,
            &crate::analysis::render::Options {
                frames: vec![-1],
                ..Default::default()
            },
        )?;
        let mut copied = vec![];
        for p in &pictures.pictures {
            let file = p.file_name().and_then(|f| f.to_str()).unwrap_or("frame.png");
            let to = format!("{name}-render-{file}");
            ctx.copy(p, &to)?;
            copied.push(to);
        }
        renders.push(copied);
    }
    ctx.count_chart(
        "beyond-3d-heads.png",
        "3D ridge: heads across the slope (projection onto the slope), sample 1",
        "t / (a/U0)",
        "heads",
        &heads,
    )?;
    ctx.chart(
        "beyond-3d-height.png",
        "3D ridge: height of the layer, sample 1",
        "t / (a/U0)",
        "height / a",
        &crest,
    )?;
    md.push_str(&table(&rows));
    md.push_str(&answer(&rows));
    md.push_str("\n![heads over time](beyond-3d-heads.png)\n\n![height over time](beyond-3d-height.png)\n\n");
    for (mobility, copied) in MOBILITIES.iter().zip(&renders) {
        let name = format!("beyond-3d-{mobility}");
        writeln!(
            md,
            "`{mobility}`, last frame: from above with the heads outlined, the side projection with head and tail, \
             the layer's height, and the 3D state rendered from above and from the side.\n\n\
             ![{name} top]({name}-top.png)\n\n![{name} side]({name}-side.png)\n\n![{name} height]({name}-height.png)\n"
        )
        .unwrap();
        for c in copied {
            writeln!(md, "![{c}]({c})\n").unwrap();
        }
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The answer from the rows: heads across (more than one) and a tail
/// along (a share of the spheres) at once?
fn answer(rows: &[Row]) -> String {
    let mut md = String::from("\n**Answer.** ");
    for mobility in MOBILITIES {
        let get = |q: &str| {
            rows.iter()
                .find(|r| r.reading == mobility && r.quantity.starts_with(q))
                .map_or(f64::NAN, |r| r.ours)
        };
        let (h, last, tail, both) = (
            get("heads across the slope (second half)"),
            get("heads across the slope (last frame)"),
            get("side projection: tail share"),
            get("side projection: frames with a head and tail"),
        );
        write!(
            md,
            "With `{mobility}` the front holds {} heads across the slope over the second half ({} in the last frame) \
             and the side projection a tail of {} of the spheres, with a head and tail by the side view's criterion \
             (a tail at least as long as the head and at most half its height) in {} of the second half's frames: {}. ",
            number(h),
            number(last),
            number(tail),
            number(both),
            match (h > 1.5, both >= 0.5) {
                (true, true) => "heads across and a head and tail along, at once",
                (true, false) => "heads across, but no steady head and tail along",
                (false, true) => "a head and tail along, but one head across",
                (false, false) => "neither heads across nor a steady head and tail along",
            }
        )
        .unwrap();
    }
    writeln!(
        md,
        "One sample per mobility and {FLOW_TIMES:.0} flow times: whether the heads' spacing across the slope follows \
         the top view's law, and how the ridge's width sets it, is not settled by these runs."
    )
    .unwrap();
    md
}
