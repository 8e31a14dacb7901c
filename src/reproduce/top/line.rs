//! The linear starter's section (the paper's Figs. 5, 6a and 6b).

use super::{count_series, fit_line, last_count, late, late_count, per_run, row};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::Context;
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{fit, fit_by_run, mean_sd, Fit};
use crate::reproduce::{preset_name, Plan, READINGS};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The paper's mean head counts of the linear starter (10 samples each).
const PAPER_HEADS: [f64; 3] = [17.6, 14.4, 14.6];

/// Fig. 6a's readings in the order they are drawn: the radius reading's
/// many wide heads first, so the diameter reading's narrow ones are drawn
/// over them, not hidden.
const FIG6A_DRAW_ORDER: [Reading; 2] = [Reading::Radius, Reading::Diameter];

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

/// Fig. 6b's fit of one reading: mean head width against radius (mm).
struct Widths {
    reading: &'static str,
    fit: Fit,
    /// (radius, mean head width) of each run.
    points: Vec<(f64, f64)>,
    /// The smallest mean width fitted: the scale the offset is judged
    /// against.
    least: f64,
}

/// What the section's ensembles give it, in the order it shows them.
#[derive(Default)]
struct Line {
    rows: Vec<Row>,
    /// The mean head count against time of each ensemble.
    counts: Vec<Series>,
    summary: Vec<Count>,
    /// Fig. 6a's fit of each reading, with its points: particles per head
    /// against width / a.
    fig6a: Vec<(Reading, Fit, Vec<(f64, f64)>)>,
    /// Fig. 6b's, where more than one size ran.
    fig6b: Vec<Widths>,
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
        fig6a(reading, &by_run, &mut c);
        if sizes.len() > 1 {
            fig6b(reading, widths, &mut c);
        }
    }
    charts(ctx, &c)?;
    let mut md = String::from("## Linear starter (Figs. 5, 6a, 6b)\n\n");
    md.push_str(&table(&c.rows));
    md.push_str(&counts_text(ctx.plan, sizes[0].1, &c.summary)?);
    md.push_str(&fig6_text(&c));
    md.push_str("\n![head count against time](line-heads.png)\n\n![particles against width](fig6a.png)\n\n");
    if !c.fig6b.is_empty() {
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
) -> Result<(Vec<Vec<(f64, f64)>>, Vec<(f64, f64)>)> {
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

/// Fig. 6a of one reading: particles per head against width, pooled over
/// sizes, fitted with errors from a bootstrap over runs.
fn fig6a(reading: Reading, by_run: &[Vec<(f64, f64)>], c: &mut Line) {
    let r = reading.name();
    let f = fit_by_run(by_run);
    c.rows.push(row(
        "fig6a",
        "particles per head: slope per radius of width",
        "",
        r,
        None,
        (f.slope, f.slope_se),
        by_run.len(),
    ));
    c.rows.push(row(
        "fig6a",
        "particles per head: intercept",
        "",
        r,
        None,
        (f.intercept, f.intercept_se),
        by_run.len(),
    ));
    c.fig6a.push((reading, f, by_run.concat()));
}

/// Fig. 6b of one reading: mean head width against radius, one point per
/// run.
fn fig6b(reading: Reading, widths: Vec<(f64, f64)>, c: &mut Line) {
    let r = reading.name();
    let g = fit(&widths);
    c.rows.push(row(
        "fig6b",
        "mean head width against radius: slope",
        "",
        r,
        None,
        (g.slope, g.slope_se),
        widths.len(),
    ));
    c.rows.push(row(
        "fig6b",
        "mean head width against radius: offset (mm)",
        "",
        r,
        Some(0.0),
        (g.intercept, g.intercept_se),
        widths.len(),
    ));
    let least = widths.iter().map(|w| w.1).fold(f64::INFINITY, f64::min);
    c.fig6b.push(Widths {
        reading: r,
        fit: g,
        points: widths,
        least,
    });
}

/// The head counts against time, and Figs. 6a and 6b.
fn charts(ctx: &Context, c: &Line) -> Result<()> {
    ctx.chart(
        "line-heads.png",
        "Linear starter: head count against time (mean and spread over samples)",
        "t U0 / a",
        "heads",
        &c.counts,
    )?;
    let fig6a: Vec<Series> = FIG6A_DRAW_ORDER
        .iter()
        .filter_map(|reading| c.fig6a.iter().find(|f| f.0 == *reading))
        .flat_map(|(reading, f, pts)| {
            let r = reading.name();
            [
                Series::markers(format!("{r} reading"), pts.clone()),
                fit_line(&format!("{r} fit"), f, pts),
            ]
        })
        .collect();
    ctx.chart(
        "fig6a.png",
        "Linear starter: particles per head against head width (second halves)",
        "width / a",
        "particles",
        &fig6a,
    )?;
    if !c.fig6b.is_empty() {
        let fig6b: Vec<Series> = c
            .fig6b
            .iter()
            .flat_map(|w| {
                let r = w.reading;
                [
                    Series::markers(format!("{r} reading, one run each"), w.points.clone()),
                    fit_line(&format!("{r} fit"), &w.fit, &w.points),
                ]
            })
            .collect();
        ctx.chart(
            "fig6b.png",
            "Linear starter: mean head width against radius",
            "radius (mm)",
            "mean head width (mm)",
            &fig6b,
        )?;
    }
    Ok(())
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

/// What Figs. 6a and 6b say of the paper's claims: particles per head
/// linear in width, mean width proportional to radius.
fn fig6_text(c: &Line) -> String {
    let mut md = String::from(
        "\nFig. 6a: the paper finds particles per head linear in head width; the fits above give slope and \
         intercept with errors from a bootstrap over runs, and the correlation of the heads' counts with their \
         widths is:\n\n",
    );
    for (reading, f, _) in &c.fig6a {
        writeln!(
            md,
            "- {} reading: r = {:.2} over {} heads",
            reading.name(),
            f.r,
            f.points
        )
        .unwrap();
    }
    md.push_str("\nFig. 6b: the paper finds mean width proportional to radius, i.e. an offset of zero:\n\n");
    for Widths {
        reading: r,
        fit: g,
        least,
        ..
    } in &c.fig6b
    {
        let verdict = if g.intercept.abs() > 2.0 * g.intercept_se {
            "an offset more than two standard errors from zero, so not proportional".to_string()
        } else if 2.0 * g.intercept_se > 0.25 * least {
            format!(
                "an offset consistent with zero, but two standard errors are {:.0} % of the smallest width measured ({} mm): too loose a test to call it proportional",
                100.0 * 2.0 * g.intercept_se / least,
                number(*least)
            )
        } else {
            format!(
                "an offset consistent with zero to within {:.0} % of the smallest width measured ({} mm), so proportional",
                100.0 * 2.0 * g.intercept_se / least,
                number(*least)
            )
        };
        writeln!(
            md,
            "- {r} reading: mean width = {} a {} {} mm (+-{} mm): {verdict}",
            number(g.slope),
            if g.intercept < 0.0 { "-" } else { "+" },
            number(g.intercept.abs()),
            number(g.intercept_se),
        )
        .unwrap();
    }
    md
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
