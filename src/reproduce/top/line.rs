//! The linear starter's section (the paper's Figs. 5, 6a and 6b).

use super::fig6::Fig6;
use super::{count_series, last_count, late, late_count, per_run, row};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::Context;
use crate::reproduce::results::{table, Row};
use crate::reproduce::stats::mean_sd;
use crate::reproduce::{preset_name, Plan, READINGS};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The paper's mean head counts of the linear starter (10 samples each).
const PAPER_HEADS: [f64; 3] = [17.6, 14.4, 14.6];

/// Points of a chart or a fit, (x, y).
type Points = Vec<(f64, f64)>;

/// One ensemble's head count against the paper's.
struct Count {
    reading: &'static str,
    size: &'static str,
    paper: f64,
    /// Ours: the mean over the second half, in the last frame, and at the
    /// second half's start.
    window: f64,
    last: f64,
    start: f64,
}

/// What the section's ensembles give it, in the order it shows them.
#[derive(Default)]
struct Line {
    rows: Vec<Row>,
    /// The mean head count against time of each ensemble.
    counts: Vec<Series>,
    summary: Vec<Count>,
    fig6: Fig6,
}

/// The linear starter under both readings: head counts against the
/// paper's (Fig. 5), particles per head against width (Fig. 6a), mean
/// width against radius (Fig. 6b).
pub fn line(ctx: &mut Context) -> Result<String> {
    let sizes: Vec<(usize, &str)> = crate::reproduce::SIZES
        .iter()
        .enumerate()
        .filter(|(_, (s, _))| ctx.plan.sizes.iter().any(|x| x == s))
        .map(|(k, (s, _))| (k, *s))
        .collect();
    let mut c = Line::default();
    for reading in READINGS {
        let (by_run, widths) = reading_runs(ctx, reading, &sizes, &mut c)?;
        c.fig6.fit_particles(reading, &by_run, &mut c.rows);
        if sizes.len() > 1 {
            c.fig6.fit_widths(reading, widths, &mut c.rows);
        }
    }
    ctx.count_chart(
        "line-heads.png",
        "Linear starter: head count against time (mean and SD over samples, cut at 0)",
        "t U0 / a",
        "heads",
        &c.counts,
    )?;
    c.fig6.charts(ctx)?;
    let mut md = String::from("## Linear starter (Figs. 5, 6a, 6b)\n\n");
    md.push_str(&table(&c.rows));
    md.push_str(&counts_text(ctx.plan, sizes[0].1, &c.summary)?);
    md.push_str(&c.fig6.text());
    md.push_str("\n![head count against time](line-heads.png)\n\n![particles against width](fig6a.png)\n\n");
    if c.fig6.has_widths() {
        md.push_str("![width against radius](fig6b.png)\n\n");
    }
    md.push_str(&the_run(ctx, sizes[0].1)?);
    md.push_str("**Fig. 5**, the last frame of sample 1 of each size, the heads found outlined:\n\n");
    for reading in READINGS {
        for &(_, size) in &sizes {
            let name = preset_name("line", size, reading);
            writeln!(md, "![{name}]({name}-heads.png)\n").unwrap();
        }
    }
    ctx.rows.extend(c.rows);
    Ok(md)
}

/// The ensembles of one reading, one per size (with its index in
/// [`crate::reproduce::SIZES`]): their rows, head counts and pictures of
/// sample 1's last frame. Returns each run's heads of its second half as
/// (width / a, particles), for Fig. 6a, and each run's radius and mean head
/// width (mm), for Fig. 6b.
fn reading_runs(
    ctx: &mut Context,
    reading: Reading,
    sizes: &[(usize, &'static str)],
    c: &mut Line,
) -> Result<(Vec<Points>, Points)> {
    let (mut by_run, mut widths) = (vec![], vec![]);
    for &(k, size) in sizes {
        let name = preset_name("line", size, reading);
        let e = ctx.preset(&name, ctx.plan.samples)?;
        let (n, r, a) = (e.runs.len(), reading.name(), e.radius());
        let last = per_run(&e, last_count);
        let window = per_run(&e, late_count);
        c.rows.push(row(
            "fig5",
            "head count (last frame)",
            size,
            r,
            Some(PAPER_HEADS[k]),
            last,
            n,
        ));
        c.rows.push(row(
            "fig5",
            "head count (second half)",
            size,
            r,
            Some(PAPER_HEADS[k]),
            window,
            n,
        ));
        let width = |f: &Findings| {
            let w: Vec<f64> = late(f).flat_map(|(_, h)| h.iter().map(|h| h.width / a)).collect();
            mean_sd(&w).0
        };
        c.rows.push(row(
            "fig6b",
            "mean head width / a",
            size,
            r,
            None,
            per_run(&e, width),
            n,
        ));
        for run in &e.runs {
            by_run.push(
                late(run)
                    .flat_map(|(_, h)| h.iter().map(|h| (h.width / a, h.count as f64)))
                    .collect(),
            );
            widths.push((a * 1e3, width(run) * a * 1e3));
        }
        let start = per_run(&e, |f: &Findings| {
            late(f).next().map_or(f64::NAN, |(_, h)| h.len() as f64)
        });
        c.summary.push(Count {
            reading: r,
            size,
            paper: PAPER_HEADS[k],
            window: window.0,
            last: last.0,
            start: start.0,
        });
        c.counts.push(count_series(&e, name.clone()));
        ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
    }
    Ok((by_run, widths))
}

/// Which reading matches the paper's head counts, `size` being the first
/// size run.
fn counts_text(plan: &Plan, size: &str, summary: &[Count]) -> Result<String> {
    let first = Scene::preset(&preset_name("line", size, Reading::Diameter))?;
    let (t_end, flow) = (first.t_end * plan.time_factor, first.flow_time());
    let mut md = String::new();
    writeln!(
        md,
        "\nWhich reading matches the paper's head counts (mean over the second half of each run, {:.0}-{:.0} flow times):\n",
        0.5 * t_end / flow,
        t_end / flow
    )
    .unwrap();
    for Count {
        reading: r,
        size,
        paper,
        window: ours,
        last,
        start,
    } in summary
    {
        writeln!(
            md,
            "- {size}, {r} reading: {ours:.1} against {paper} ({:+.0} %); the mean count {} from {start:.1} at the window's start to {last:.1} in the last frame ({:+.0} % from the paper's)",
            100.0 * (ours / paper - 1.0),
            if last < start { "falls" } else { "rises" },
            100.0 * (last / paper - 1.0)
        )
        .unwrap();
    }
    // The largest departure of each reading from the paper's counts, over
    // sizes and over both ways of taking the count.
    let worst = |reading: &str| {
        summary
            .iter()
            .filter(|s| s.reading == reading)
            .flat_map(|s| [s.window / s.paper, s.last / s.paper])
            .fold((f64::INFINITY, 0.0f64), |m, q| (m.0.min(q), m.1.max(q)))
    };
    let (d, l) = (worst(Reading::Diameter.name()), worst(Reading::Radius.name()));
    writeln!(
        md,
        "\nThe counts still change as heads merge or split, so the number compared depends on when it is taken; the paper does \
         not say when its counts were taken. Over both ways, the diameter reading's counts are {:.2} to {:.2} times \
         the paper's, the radius reading's {:.2} to {:.2} times.",
        d.0, d.1, l.0, l.1
    )
    .unwrap();
    Ok(md)
}

/// The run itself, as `nadare render` draws it: the diameter reading's
/// sample 1 of `size` at its start, middle and end.
fn the_run(ctx: &mut Context, size: &str) -> Result<String> {
    let name = preset_name("line", size, Reading::Diameter);
    let e = ctx.preset(&name, 1)?;
    let drawn = crate::analysis::render::render(&e.dirs[0], &crate::analysis::render::Options::default())?;
    let mut md = format!(
        "**The run**, `{name}` sample 1 at its start, middle and end (`nadare render`, spheres to scale, coloured by speed):\n\n"
    );
    for p in &drawn.pictures {
        let stem = p
            .file_stem()
            .map_or("frame".into(), |s| s.to_string_lossy().into_owned());
        let file = format!("{name}-render-{stem}.png");
        ctx.copy(p, &file)?;
        writeln!(md, "![{name}, {stem}]({file})\n").unwrap();
    }
    Ok(md)
}
