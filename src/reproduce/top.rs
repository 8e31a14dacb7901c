//! The top view's sections of the report: the circular starter (the
//! paper's Figs. 3 and 4b), the linear starter (Figs. 5, 6a, 6b) and the
//! scaling of the head count with the band.

use super::context::{Context, Ensemble};
use super::results::{number, table, Row};
use super::stats::{fit, fit_by_run, mean_sd, Fit};
use super::{preset_name, READINGS};
use crate::analysis::heads::Head;
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The paper's mean head counts of the linear starter (10 samples each).
const PAPER_HEADS: [f64; 3] = [17.6, 14.4, 14.6];

/// The frames of the second half of a run (the paper measures heads once
/// they have formed; for a 32 flow-time run, 16 to 32).
fn late(r: &Findings) -> impl Iterator<Item = &(f64, Vec<Head>)> {
    let end = r.heads.last().map_or(0.0, |h| h.0);
    r.heads.iter().filter(move |(t, _)| *t >= 0.5 * end * (1.0 - 1e-12))
}

fn last_count(r: &Findings) -> f64 {
    r.heads.last().map_or(0.0, |(_, h)| h.len() as f64)
}

/// Mean head count over the second half of a run.
fn late_count(r: &Findings) -> f64 {
    let counts: Vec<f64> = late(r).map(|(_, h)| h.len() as f64).collect();
    mean_sd(&counts).0
}

/// Mean over samples and its spread of a number per run.
fn per_run(e: &Ensemble, f: impl Fn(&Findings) -> f64) -> (f64, f64) {
    mean_sd(&e.runs.iter().map(f).collect::<Vec<_>>())
}

/// The first time (in the series' units) the mean head count rose above
/// 1.5, if it did.
fn split_time(s: &Series) -> Option<f64> {
    s.points.iter().find(|p| p.1 > 1.5).map(|p| p.0)
}

/// The mean head count against time in flow times, with its spread over
/// samples as error bars.
fn count_series(e: &Ensemble, label: String) -> Series {
    let frames = e.runs.iter().map(|r| r.heads.len()).min().unwrap_or(0);
    let flow = e.flow_time();
    let (mut points, mut errors) = (vec![], vec![]);
    for k in 0..frames {
        let counts: Vec<f64> = e.runs.iter().map(|r| r.heads[k].1.len() as f64).collect();
        let (m, sd) = mean_sd(&counts);
        points.push((e.runs[0].heads[k].0 / flow, m));
        errors.push(sd);
    }
    Series::line(label, points).with_errors(errors)
}

fn row(
    figure: &'static str,
    quantity: &str,
    size: &str,
    reading: &str,
    paper: Option<f64>,
    v: (f64, f64),
    n: usize,
) -> Row {
    Row {
        figure,
        quantity: quantity.into(),
        size: size.into(),
        reading: reading.into(),
        paper,
        ours: v.0,
        spread: v.1,
        samples: n,
    }
}

/// A fitted line as a series over the x range of `points`, its numbers in
/// the label.
fn fit_line(label: &str, f: &Fit, points: &[(f64, f64)]) -> Series {
    let (x0, x1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.min(p.0), m.1.max(p.0)));
    Series::line(
        format!(
            "{label}: {} (+-{}) x {} {} (+-{})",
            number(f.slope),
            number(f.slope_se),
            if f.intercept < 0.0 { "-" } else { "+" },
            number(f.intercept.abs()),
            number(f.intercept_se)
        ),
        vec![(x0, f.slope * x0 + f.intercept), (x1, f.slope * x1 + f.intercept)],
    )
}

/// The circular starter under both readings: one head or several, and the
/// head's thickness against its width (Fig. 4b); maps of the last frame
/// (Fig. 3); and a control that separates the dilution of the diameter
/// reading's disk from its smaller alpha.
pub fn circle(ctx: &mut Context) -> Result<String> {
    let mut md = String::from("## Circular starter (Figs. 3, 4b)\n\n");
    let sizes: Vec<(&str, f64)> = ctx.plan.sizes().collect();
    let (mut rows, mut counts, mut fig4) = (vec![], vec![], vec![]);
    let mut first: Option<(String, std::path::PathBuf, (f64, f64))> = None;
    // (ensemble, mean heads in the last frame, when the mean count first
    // passed 1.5, area fraction)
    let mut facts: Vec<(String, f64, Option<f64>, f64)> = vec![];
    for reading in READINGS {
        let mut by_run = vec![];
        for &(size, _) in &sizes {
            let name = preset_name("circle", size, reading);
            let e = ctx.preset(&name, ctx.plan.samples)?;
            let n = e.runs.len();
            let r = reading.name();
            rows.push(row(
                "fig3",
                "head count (last frame)",
                size,
                r,
                Some(1.0),
                per_run(&e, last_count),
                n,
            ));
            rows.push(row(
                "fig3",
                "share of second-half frames with one head",
                size,
                r,
                Some(1.0),
                per_run(&e, |f| {
                    let c: Vec<f64> = late(f).map(|(_, h)| f64::from(h.len() == 1)).collect();
                    mean_sd(&c).0
                }),
                n,
            ));
            let a = e.radius();
            for run in &e.runs {
                by_run.push(
                    late(run)
                        .flat_map(|(_, h)| h.iter().map(|h| (h.width / a, h.thickness / a)))
                        .collect(),
                );
            }
            let series = count_series(&e, name.clone());
            facts.push((
                name.clone(),
                per_run(&e, last_count).0,
                split_time(&series),
                e.scene.starter().map_or(f64::NAN, |s| s.1),
            ));
            counts.push(series);
            ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
            if first.is_none() && reading == Reading::Radius {
                first = Some((
                    name.clone(),
                    e.dirs[0].join("analysis"),
                    (e.radius(), e.radius() / e.flow_time()),
                ));
            }
        }
        let f = fit_by_run(&by_run);
        let r = reading.name();
        rows.push(row(
            "fig4b",
            "thickness / width slope",
            "",
            r,
            None,
            (f.slope, f.slope_se),
            by_run.len(),
        ));
        rows.push(row(
            "fig4b",
            "thickness intercept / a",
            "",
            r,
            None,
            (f.intercept, f.intercept_se),
            by_run.len(),
        ));
        let pts: Vec<(f64, f64)> = by_run.concat();
        let name = format!("fig4b-{r}.png");
        ctx.chart(
            &name,
            &format!("Circular starter, {r} reading: head thickness against width (second halves)"),
            "width / a",
            "thickness / a",
            &[Series::markers("heads", pts.clone()), fit_line("fit", &f, &pts)],
        )?;
        fig4.push((r, name, f));
    }

    // Control: the diameter reading's spheres in the radius reading's
    // disk (in radii), so at its area fraction.
    let control = if let Some(&(size, s)) = sizes.first() {
        let base = Scene::preset(&preset_name("circle", size, Reading::Diameter))?;
        let dense = Scene::preset(&preset_name("circle", size, Reading::Radius))?;
        let mut config = base.config.clone();
        config.initial.disk_radius = dense.config.initial.disk_radius;
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let name = format!("circle-{size}-dense");
        let what = format!("circle-{size} in circle-{size}-radius's disk (in radii), s = {s}");
        let e = ctx.ensemble(&name, &scene, ctx.plan.samples, &what)?;
        let r = format!("diameter, disk {:.0} a", dense.config.initial.disk_radius);
        rows.push(row(
            "fig3",
            "head count (last frame)",
            size,
            &r,
            Some(1.0),
            per_run(&e, last_count),
            e.runs.len(),
        ));
        let series = count_series(&e, name.clone());
        let phi = scene.starter().map_or(f64::NAN, |s| s.1);
        facts.push((name.clone(), per_run(&e, last_count).0, split_time(&series), phi));
        counts.push(series);
        ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
        Some((name, phi))
    } else {
        None
    };
    ctx.chart(
        "circle-heads.png",
        "Circular starter: head count against time (mean and spread over samples)",
        "t U0 / a",
        "heads",
        &counts,
    )?;
    md.push_str(&table(&rows));
    md.push_str("\nThe paper reports one head for every size. Ours, by ensemble (mean heads in the last frame; when the mean count first rose above 1.5):\n\n");
    for (name, last, split, phi) in &facts {
        let when = match split {
            Some(t) => format!("split into several heads by {t:.0} flow times"),
            None => "one head throughout".into(),
        };
        writeln!(
            md,
            "- `{name}` (area fraction {phi:.2}): a mean of {last:.1} heads; {when}"
        )
        .unwrap();
    }
    if let Some((name, phi)) = &control {
        let dense = facts.iter().find(|f| &f.0 == name);
        let dilute = facts.iter().find(|f| f.0 == name.trim_end_matches("-dense"));
        if let (Some(d), Some(l)) = (dense, dilute) {
            writeln!(
                md,
                "\nThe control `{name}` is the diameter reading's scene (its radius and alpha) in the literal reading's disk in radii (area fraction {phi:.2}); it {} where `{}` at area fraction {:.2} {}. So {}.",
                if d.2.is_none() { "keeps one head" } else { "splits as well" },
                l.0,
                l.3,
                if l.2.is_none() { "keeps one too" } else { "splits" },
                if d.2.is_none() && l.2.is_some() {
                    "the dilution of the paper's disk under the diameter reading, not its smaller alpha, makes the fingers: the diameter reading, right for the band, leaves the disk too dilute to move as one body"
                } else {
                    "the dilution alone does not decide it"
                }
            )
            .unwrap();
        }
    }
    md.push_str("\n\n![head count against time](circle-heads.png)\n\n");
    for reading in READINGS {
        for &(size, _) in &sizes {
            let name = preset_name("circle", size, reading);
            writeln!(
                md,
                "![{name}, sample 1, last frame, heads outlined]({name}-heads.png)\n"
            )
            .unwrap();
        }
    }
    if let Some((name, _)) = &control {
        writeln!(md, "![{name}, sample 1, last frame]({name}-heads.png)\n").unwrap();
    }
    md.push_str("**Fig. 4b.** The paper shows one straight line for all sizes and gives no slope. Ours, pooled over sizes, the errors from a bootstrap over runs (a run's frames are not independent):\n\n");
    for (r, name, f) in &fig4 {
        if f.points < 3 {
            writeln!(
                md,
                "- {r} reading: too few heads to fit ({}).\n\n![{r}]({name})\n",
                f.points
            )
            .unwrap();
            continue;
        }
        writeln!(
            md,
            "- {r} reading: thickness/a = {} (+-{}) width/a + {} (+-{}), r = {:.2} over {} heads: the line accounts for {:.0} % of the thickness's variance{}.\n\n![{r}]({name})\n",
            number(f.slope),
            number(f.slope_se),
            number(f.intercept),
            number(f.intercept_se),
            f.r,
            f.points,
            100.0 * f.r * f.r,
            if f.r.abs() < 0.5 { ", so thickness and width are only weakly related, not one straight line" } else { "" }
        )
        .unwrap();
    }
    if let Some((name, dir, first_scale)) = first {
        writeln!(
            md,
            "**Fig. 3**, {name} sample 1, last frame, in the frame moving with the front:\n"
        )
        .unwrap();
        for (f, what) in [
            ("map_vx.png", "v_x"),
            ("map_vy.png", "v_y - v_front"),
            ("vorticity.png", "vorticity"),
        ] {
            ctx.copy(&dir.join(f), &format!("fig3-{f}"))?;
            writeln!(md, "![{what}](fig3-{f})\n").unwrap();
        }
        // vortices.csv in SI (sign, x, y_rel (m), peak vorticity (1/s),
        // circulation (m^2/s)), shown in the maps' reduced units.
        let vortices = std::fs::read_to_string(dir.join("vortices.csv")).unwrap_or_default();
        let (a, u0) = (first_scale.0, first_scale.1);
        md.push_str(
            "The vortex pair of that frame (`vortices.csv`, in SI there), where the vorticity map peaks on either side:\n\n\
             | sign | x / a | (y - y_front) / a | peak vorticity a / U0 | circulation / (a U0) |\n|---|---|---|---|---|\n",
        );
        for line in vortices.lines().skip(1) {
            let v: Vec<&str> = line.split(',').collect();
            let num = |k: usize| v.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(f64::NAN);
            writeln!(
                md,
                "| {} | {:.1} | {:.1} | {:.3} | {:.2} |",
                v.first().unwrap_or(&"?"),
                num(1) / a,
                num(2) / a,
                num(3) * a / u0,
                num(4) / (a * u0)
            )
            .unwrap();
        }
        md.push('\n');
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The linear starter under both readings: head counts against the
/// paper's (Fig. 5), particles per head against width (Fig. 6a), mean
/// width against radius (Fig. 6b).
pub fn line(ctx: &mut Context) -> Result<String> {
    let mut md = String::from("## Linear starter (Figs. 5, 6a, 6b)\n\n");
    let sizes: Vec<(usize, &str)> = super::SIZES
        .iter()
        .enumerate()
        .filter(|(_, (s, _))| ctx.plan.sizes.iter().any(|x| x == s))
        .map(|(k, (s, _))| (k, *s))
        .collect();
    let (mut rows, mut counts, mut fig6a, mut fig6b) = (vec![], vec![], vec![], vec![]);
    let mut summary = vec![];
    let mut proportional = vec![];
    let mut linear = vec![];
    for reading in READINGS {
        let (mut by_run, mut widths) = (vec![], vec![]);
        for &(k, size) in &sizes {
            let name = preset_name("line", size, reading);
            let e = ctx.preset(&name, ctx.plan.samples)?;
            let (n, r, a) = (e.runs.len(), reading.name(), e.radius());
            let last = per_run(&e, last_count);
            let window = per_run(&e, late_count);
            rows.push(row(
                "fig5",
                "head count (last frame)",
                size,
                r,
                Some(PAPER_HEADS[k]),
                last,
                n,
            ));
            rows.push(row(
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
            rows.push(row(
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
            summary.push((r, size, PAPER_HEADS[k], window.0, last.0, start.0));
            counts.push(count_series(&e, name.clone()));
            ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
        }
        let r = reading.name();
        let f = fit_by_run(&by_run);
        rows.push(row(
            "fig6a",
            "particles per head: slope per radius of width",
            "",
            r,
            None,
            (f.slope, f.slope_se),
            by_run.len(),
        ));
        rows.push(row(
            "fig6a",
            "particles per head: intercept",
            "",
            r,
            None,
            (f.intercept, f.intercept_se),
            by_run.len(),
        ));
        let pts = by_run.concat();
        fig6a.push(Series::markers(format!("{r} reading"), pts.clone()));
        fig6a.push(fit_line(&format!("{r} fit"), &f, &pts));
        linear.push((r, f.r, f.points));
        if sizes.len() > 1 {
            let g = fit(&widths);
            rows.push(row(
                "fig6b",
                "mean head width against radius: slope",
                "",
                r,
                None,
                (g.slope, g.slope_se),
                widths.len(),
            ));
            rows.push(row(
                "fig6b",
                "mean head width against radius: offset (mm)",
                "",
                r,
                Some(0.0),
                (g.intercept, g.intercept_se),
                widths.len(),
            ));
            // The smallest mean width fitted: the scale the offset is
            // judged against.
            let least = widths.iter().map(|w| w.1).fold(f64::INFINITY, f64::min);
            proportional.push((r, g, least));
            fig6b.push(Series::markers(format!("{r} reading, one run each"), widths.clone()));
            fig6b.push(fit_line(&format!("{r} fit"), &g, &widths));
        }
    }
    ctx.chart(
        "line-heads.png",
        "Linear starter: head count against time (mean and spread over samples)",
        "t U0 / a",
        "heads",
        &counts,
    )?;
    // The radius reading's many wide heads first, so the diameter
    // reading's narrow ones are drawn over them, not hidden.
    if fig6a.len() == 4 {
        fig6a.rotate_left(2);
    }
    ctx.chart(
        "fig6a.png",
        "Linear starter: particles per head against head width (second halves)",
        "width / a",
        "particles",
        &fig6a,
    )?;
    if !fig6b.is_empty() {
        ctx.chart(
            "fig6b.png",
            "Linear starter: mean head width against radius",
            "radius (mm)",
            "mean head width (mm)",
            &fig6b,
        )?;
    }
    md.push_str(&table(&rows));
    let t_end = Scene::preset(&preset_name("line", sizes[0].1, Reading::Diameter))?.t_end * ctx.plan.time_factor;
    let flow = Scene::preset(&preset_name("line", sizes[0].1, Reading::Diameter))?.flow_time();
    writeln!(
        md,
        "\nWhich reading matches the paper's head counts (mean over the second half of each run, {:.0}-{:.0} flow times):\n",
        0.5 * t_end / flow,
        t_end / flow
    )
    .unwrap();
    for (r, size, paper, ours, last, start) in &summary {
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
            .filter(|s| s.0 == reading)
            .flat_map(|s| [s.3 / s.2, s.4 / s.2])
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
    md.push_str(
        "\nFig. 6a: the paper finds particles per head linear in head width; the fits above give slope and \
         intercept with errors from a bootstrap over runs, and the correlation of the heads' counts with their \
         widths is:\n\n",
    );
    for (r, corr, points) in &linear {
        writeln!(md, "- {r} reading: r = {corr:.2} over {points} heads").unwrap();
    }
    md.push_str("\nFig. 6b: the paper finds mean width proportional to radius, i.e. an offset of zero:\n\n");
    for (r, g, least) in &proportional {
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
    md.push_str("\n![head count against time](line-heads.png)\n\n![particles against width](fig6a.png)\n\n");
    if !fig6b.is_empty() {
        md.push_str("![width against radius](fig6b.png)\n\n");
    }
    // The run itself, as `nadare render` draws it: the small diameter
    // reading's sample 1 at its start, middle and end.
    let name = preset_name("line", sizes[0].1, Reading::Diameter);
    let e = ctx.preset(&name, 1)?;
    let drawn = crate::analysis::render::render(&e.dirs[0], &crate::analysis::render::Options::default())?;
    md.push_str(&format!(
        "**The run**, `{name}` sample 1 at its start, middle and end (`nadare render`, spheres to scale, coloured by speed):\n\n"
    ));
    for p in &drawn.pictures {
        let stem = p
            .file_stem()
            .map_or("frame".into(), |s| s.to_string_lossy().into_owned());
        let file = format!("{name}-render-{stem}.png");
        ctx.copy(p, &file)?;
        writeln!(md, "![{name}, {stem}]({file})\n").unwrap();
    }
    md.push_str("**Fig. 5**, the last frame of sample 1 of each size, the heads found outlined:\n\n");
    for reading in READINGS {
        for &(_, size) in &sizes {
            let name = preset_name("line", size, reading);
            writeln!(md, "![{name}]({name}-heads.png)\n").unwrap();
        }
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The head count against the band's length in radii L/a and the sphere
/// count N (diameter reading, small spheres, the band's area fraction
/// kept): the paper lists what sets the head size as an open question.
pub fn scaling(ctx: &mut Context) -> Result<String> {
    const SAMPLES: usize = 3;
    let Some(&(size, _)) = ctx.plan.sizes().collect::<Vec<_>>().first() else {
        return Ok(String::new());
    };
    let base = Scene::preset(&preset_name("line", size, Reading::Diameter))?;
    let (l0, w0, n0) = (
        base.config.initial.band_length,
        base.config.initial.band_thickness,
        base.config.initial.count,
    );
    // (L / L0, N / N0): the band's thickness follows so that the area
    // fraction stays.
    let plan = [(0.5, 1.0), (1.0, 1.0), (2.0, 1.0), (1.0, 0.5), (1.0, 2.0)];
    let mut points = vec![];
    for (fl, fnn) in plan {
        let mut config = base.config.clone();
        config.initial.band_length = l0 * fl;
        config.initial.count = (n0 as f64 * fnn) as usize;
        config.initial.band_thickness = w0 * fnn / fl;
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let name = format!("line-{size}-L{:.0}-N{}", l0 * fl, (n0 as f64 * fnn) as usize);
        let what = format!(
            "line-{size} with L = {:.0} a, N = {}, band {:.0} a thick",
            l0 * fl,
            (n0 as f64 * fnn) as usize,
            w0 * fnn / fl
        );
        // The preset itself is the middle of the plan: reuse its runs.
        let e = if (fl, fnn) == (1.0, 1.0) {
            ctx.preset(&preset_name("line", size, Reading::Diameter), SAMPLES)?
        } else {
            ctx.ensemble(&name, &scene, SAMPLES, &what)?
        };
        for r in &e.runs {
            points.push((l0 * fl, (n0 as f64 * fnn), late_count(r)));
        }
    }
    // (L/a, N, heads) of each run.
    type Point = (f64, f64, f64);
    let log_fit = |pick: &dyn Fn(&Point) -> Option<f64>| {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter_map(|p| pick(p).map(|x| (x.ln(), p.2.ln())))
            .collect();
        fit(&pts)
    };
    let by_l = log_fit(&|p| (p.1 == n0 as f64).then_some(p.0));
    let by_n = log_fit(&|p| (p.0 == l0).then_some(p.1));
    let prefactor: Vec<f64> = points.iter().map(|p| p.2 * p.1 / (p.0 * p.0)).collect();
    let pf = mean_sd(&prefactor);
    let rows = vec![
        row(
            "scaling",
            &format!("exponent of L/a at N = {n0}"),
            size,
            "diameter",
            None,
            (by_l.slope, by_l.slope_se),
            3 * SAMPLES,
        ),
        row(
            "scaling",
            &format!("exponent of N at L/a = {l0:.0}"),
            size,
            "diameter",
            None,
            (by_n.slope, by_n.slope_se),
            3 * SAMPLES,
        ),
        row(
            "scaling",
            "heads N / (L/a)^2",
            size,
            "diameter",
            None,
            pf,
            prefactor.len(),
        ),
    ];
    let mut md = format!(
        "## What sets the head count (beyond the paper)\n\n\
         The paper lists what sets the head size as open. The diameter reading's {size} spheres, band length L and \
         sphere count N varied by 2 each way with the band's area fraction kept (so its thickness is N / L in \
         proportion), 3 samples each; the head count is the mean over each run's second half. Power-law fits of \
         the count against L/a at fixed N and against N at fixed L/a (in logarithms; errors: the standard errors \
         of the fits over the runs):\n\n",
    );
    md.push_str(&table(&rows));
    let within = |f: &Fit, want: f64| (f.slope - want).abs() <= 2.0 * f.slope_se;
    writeln!(
        md,
        "\nA count proportional to (L/a)^2 / N (exponents 2 and -1: at a fixed area fraction, heads proportional to the \
         band's length over its thickness, a finger spacing set by the thickness) is {} by these runs: the exponents \
         are {} +- {} and {} +- {}.\n",
        if within(&by_l, 2.0) && within(&by_n, -1.0) { "consistent with" } else { "not supported" },
        number(by_l.slope),
        number(by_l.slope_se),
        number(by_n.slope),
        number(by_n.slope_se),
    )
    .unwrap();
    // The mean count of each point of the plan, so a reader sees where a
    // power law holds and where it does not.
    let mut spacing =
        String::from("\n| L / a | N | band thickness / a | band length per head / a |\n|---|---|---|---|\n");
    let mut point_rows = vec![];
    let mut at = vec![];
    for &(fl, fnn) in &plan {
        let (l, n) = (l0 * fl, n0 as f64 * fnn);
        let counts: Vec<f64> = points.iter().filter(|p| p.0 == l && p.1 == n).map(|p| p.2).collect();
        let (m, sd) = mean_sd(&counts);
        writeln!(spacing, "| {l:.0} | {n:.0} | {:.0} | {:.0} |", w0 * fnn / fl, l / m).unwrap();
        point_rows.push(row(
            "scaling",
            &format!("heads (second half) at L/a = {l:.0}, N = {n:.0}"),
            size,
            "diameter",
            None,
            (m, sd),
            counts.len(),
        ));
        at.push((l, n, m));
    }
    md.push_str("\nThe count at each point of the plan, and the heads' spacing:\n\n");
    md.push_str(&table(&point_rows));
    md.push_str(&spacing);
    ctx.rows.extend(point_rows);
    // At fixed L, is the count monotonic in N? A power law needs it.
    let mut by_count: Vec<(f64, f64)> = at.iter().filter(|p| p.0 == l0).map(|p| (p.1, p.2)).collect();
    by_count.sort_by(|p, q| p.0.total_cmp(&q.0));
    let monotonic = by_count.windows(2).all(|w| w[1].1 <= w[0].1) || by_count.windows(2).all(|w| w[1].1 >= w[0].1);
    if !monotonic {
        md.push_str(
            "\nAt a fixed band length the count is not monotonic in N (above), so no power law in N describes it and \
             the fitted exponent of N only averages over a curved dependence; the spacing of the heads (band length \
             per head, above) is the more direct measure.\n",
        );
    }
    let power = |label: String, f: &Fit, pts: &[(f64, f64)]| {
        let (x0, x1) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.min(p.0), m.1.max(p.0)));
        Series::line(
            label,
            vec![
                (x0, (f.intercept + f.slope * x0.ln()).exp()),
                (x1, (f.intercept + f.slope * x1.ln()).exp()),
            ],
        )
    };
    let at_n: Vec<(f64, f64)> = points.iter().filter(|p| p.1 == n0 as f64).map(|p| (p.0, p.2)).collect();
    let at_l: Vec<(f64, f64)> = points.iter().filter(|p| p.0 == l0).map(|p| (p.1, p.2)).collect();
    ctx.log_chart(
        "scaling-length.png",
        &format!("Linear starter ({size}, diameter reading): head count against band length, N = {n0}"),
        "L / a",
        "heads (second half)",
        &[
            Series::markers("runs", at_n.clone()),
            power(
                format!("fit: (L/a)^{} (+-{})", number(by_l.slope), number(by_l.slope_se)),
                &by_l,
                &at_n,
            ),
        ],
    )?;
    ctx.log_chart(
        "scaling-count.png",
        &format!("Linear starter ({size}, diameter reading): head count against sphere count, L = {l0:.0} a"),
        "N",
        "heads (second half)",
        &[
            Series::markers("runs", at_l.clone()),
            power(
                format!("fit: N^{} (+-{})", number(by_n.slope), number(by_n.slope_se)),
                &by_n,
                &at_l,
            ),
        ],
    )?;
    md.push_str("\n![scaling with length](scaling-length.png)\n\n![scaling with count](scaling-count.png)\n\n");
    ctx.rows.extend(rows);
    Ok(md)
}
