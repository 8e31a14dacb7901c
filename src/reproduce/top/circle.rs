//! The circular starter's section (the paper's Figs. 3 and 4b).

use super::{count_series, fit_line, last_count, late, per_run, row, split_time};
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble, Planned};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{fit_by_run, mean_sd, Fit};
use crate::reproduce::{preset_name, Plan, PAPER_PRESETS_ARE_RANDOM, READINGS};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;
use std::path::PathBuf;

/// One ensemble's head count, for the section's list.
struct Fact {
    name: String,
    /// Mean heads in the last frame.
    last: f64,
    /// When the mean count first passed 1.5 (flow times), if it did.
    split: Option<f64>,
    /// The starter's area fraction.
    phi: f64,
}

/// The run whose last frame Fig. 3 maps: its analysis folder, radius and
/// Stokes speed (SI), to show its vortices in reduced units.
struct Maps {
    name: String,
    dir: PathBuf,
    a: f64,
    u0: f64,
}

/// What the section's ensembles give it, in the order it shows them.
#[derive(Default)]
struct Circle {
    rows: Vec<Row>,
    /// The mean head count against time of each ensemble.
    counts: Vec<Series>,
    facts: Vec<Fact>,
    maps: Option<Maps>,
}

impl Circle {
    /// An ensemble's head count against time, and its fact.
    fn count(&mut self, e: &Ensemble, phi: f64) {
        let series = count_series(e, e.name.clone());
        self.facts.push(Fact {
            name: e.name.clone(),
            last: per_run(e, last_count).0,
            split: split_time(&series),
            phi,
        });
        self.counts.push(series);
    }
}

/// The circular starter under both readings: one head or several, and the
/// head's thickness against its width (Fig. 4b); maps of the last frame
/// (Fig. 3); and a control that separates the dilution of the diameter
/// reading's disk from its smaller alpha.
pub fn circle(ctx: &mut Context) -> Result<String> {
    let sizes: Vec<(&str, f64)> = ctx.plan.sizes().collect();
    let mut c = Circle::default();
    let mut fig4 = vec![];
    for reading in READINGS {
        let by_run = reading_runs(ctx, reading, &sizes, &mut c)?;
        fig4.push(fig4b(ctx, reading, &by_run, &mut c.rows)?);
    }
    let control = match sizes.first() {
        Some(&(size, _)) => control(ctx, size, &mut c)?,
        None => None,
    };
    ctx.count_chart(
        "circle-heads.png",
        "Circular starter: head count against time (mean and SD over samples, cut at 0)",
        "t U0 / a",
        "heads",
        &c.counts,
    )?;
    let mut md = String::from("## Circular starter (Figs. 3, 4b)\n\n");
    md.push_str(&table(&c.rows));
    md.push_str(&heads_text(&c.facts, control.as_ref()));
    md.push_str("\n\n![head count against time](circle-heads.png)\n\n");
    md.push_str(&pictures(&sizes, control.as_ref()));
    md.push_str(&fig4b_text(&fig4));
    if let Some(maps) = &c.maps {
        md.push_str(&fig3(ctx, maps)?);
    }
    ctx.rows.extend(c.rows);
    Ok(md)
}

/// The ensembles of one reading, one per size: their rows, head counts and
/// pictures of sample 1's last frame. Returns each run's heads of its
/// second half as (width, thickness) / a, for Fig. 4b.
fn reading_runs(
    ctx: &mut Context,
    reading: Reading,
    sizes: &[(&str, f64)],
    c: &mut Circle,
) -> Result<Vec<Vec<(f64, f64)>>> {
    let mut by_run = vec![];
    for &(size, _) in sizes {
        let name = preset_name("circle", size, reading);
        let e = ctx.preset(&name, ctx.plan.samples)?;
        let n = e.runs.len();
        let r = reading.name();
        c.rows.push(row(
            "fig3",
            "head count (last frame)",
            size,
            r,
            Some(1.0),
            per_run(&e, last_count),
            n,
        ));
        c.rows.push(row(
            "fig3",
            "share of second-half frames with one head",
            size,
            r,
            Some(1.0),
            per_run(&e, |f| {
                let one: Vec<f64> = late(f).map(|(_, h)| f64::from(h.len() == 1)).collect();
                mean_sd(&one).0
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
        c.count(&e, e.scene.starter().map_or(f64::NAN, |s| s.1));
        ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
        if c.maps.is_none() && reading == Reading::Radius {
            c.maps = Some(Maps {
                name: name.clone(),
                dir: e.dirs[0].join("analysis"),
                a: e.radius(),
                u0: e.radius() / e.flow_time(),
            });
        }
    }
    Ok(by_run)
}

/// Fig. 4b of one reading: the heads' thickness against width, pooled over
/// sizes, its fit's rows and its chart. Returns the reading, the chart's
/// file and the fit.
fn fig4b(
    ctx: &Context,
    reading: Reading,
    by_run: &[Vec<(f64, f64)>],
    rows: &mut Vec<Row>,
) -> Result<(&'static str, String, Fit)> {
    let f = fit_by_run(by_run);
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
    Ok((r, name, f))
}

/// The control's ensemble: the diameter reading's spheres of the first of
/// `plan`'s sizes in the radius reading's disk (in radii), so at its area
/// fraction.
pub(crate) fn control_planned(plan: &Plan) -> Result<Option<Planned>> {
    let Some((size, s)) = plan.sizes().next() else {
        return Ok(None);
    };
    let base = Scene::preset(&preset_name("circle", size, Reading::Diameter))?;
    let dense = Scene::preset(&preset_name("circle", size, Reading::Radius))?;
    let mut config = base.config.clone();
    config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM).shape =
        dense.config.initial.random().expect(PAPER_PRESETS_ARE_RANDOM).shape;
    Ok(Some(Planned {
        name: format!("circle-{size}-dense"),
        scene: Scene::from_config(config, &base.source, &base.base)?,
        samples: plan.samples,
        what: format!("circle-{size} in circle-{size}-radius's disk (in radii), s = {s}"),
    }))
}

/// Control: [`control_planned`]'s runs, which separate the dilution of the
/// diameter reading's disk from its smaller alpha. Returns its name and
/// area fraction.
fn control(ctx: &mut Context, size: &str, c: &mut Circle) -> Result<Option<(String, f64)>> {
    let Some(p) = control_planned(ctx.plan)? else {
        return Ok(None);
    };
    let e = ctx.planned(&p)?;
    let (name, scene) = (p.name, p.scene);
    let dense_disk = scene.config.initial.random().expect(PAPER_PRESETS_ARE_RANDOM).shape;
    let r = format!("diameter, disk {:.0} a", dense_disk.sizes()[0].1);
    c.rows.push(row(
        "fig3",
        "head count (last frame)",
        size,
        &r,
        Some(1.0),
        per_run(&e, last_count),
        e.runs.len(),
    ));
    let phi = scene.starter().map_or(f64::NAN, |s| s.1);
    c.count(&e, phi);
    ctx.copy(&e.dirs[0].join("analysis/heads-last.png"), &format!("{name}-heads.png"))?;
    Ok(Some((name, phi)))
}

/// The head count of every ensemble against the paper's one head, and what
/// the control says of it.
fn heads_text(facts: &[Fact], control: Option<&(String, f64)>) -> String {
    let mut md = String::from("\nThe paper reports one head for every size. Ours, by ensemble (mean heads in the last frame; when the mean count first rose above 1.5):\n\n");
    for Fact { name, last, split, phi } in facts {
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
    if let Some((name, phi)) = control {
        let dense = facts.iter().find(|f| &f.name == name);
        let dilute = facts.iter().find(|f| f.name == name.trim_end_matches("-dense"));
        if let (Some(d), Some(l)) = (dense, dilute) {
            writeln!(
                md,
                "\nThe control `{name}` is the diameter reading's scene (its radius and alpha) in the literal reading's disk in radii (area fraction {phi:.2}); it {} where `{}` at area fraction {:.2} {}. So {}.",
                if d.split.is_none() { "keeps one head" } else { "splits as well" },
                l.name,
                l.phi,
                if l.split.is_none() { "keeps one too" } else { "splits" },
                if d.split.is_none() && l.split.is_some() {
                    "the dilution of the paper's disk under the diameter reading, not its smaller alpha, makes the fingers: the diameter reading, right for the band, leaves the disk too dilute to move as one body"
                } else {
                    "the dilution alone does not decide it"
                }
            )
            .unwrap();
        }
    }
    md
}

/// Sample 1's last frame of every ensemble, its heads outlined.
fn pictures(sizes: &[(&str, f64)], control: Option<&(String, f64)>) -> String {
    let mut md = String::new();
    for reading in READINGS {
        for &(size, _) in sizes {
            let name = preset_name("circle", size, reading);
            writeln!(
                md,
                "![{name}, sample 1, last frame, heads outlined]({name}-heads.png)\n"
            )
            .unwrap();
        }
    }
    if let Some((name, _)) = control {
        writeln!(md, "![{name}, sample 1, last frame]({name}-heads.png)\n").unwrap();
    }
    md
}

/// Fig. 4b's fits, one per reading, with their charts.
fn fig4b_text(fig4: &[(&str, String, Fit)]) -> String {
    let mut md = String::from("**Fig. 4b.** The paper shows one straight line for all sizes and gives no slope. Ours, pooled over sizes, the errors from a bootstrap over runs (a run's frames are not independent):\n\n");
    for (r, name, f) in fig4 {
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
    md
}

/// Fig. 3: the maps of one run's last frame and its vortex pair.
fn fig3(ctx: &Context, maps: &Maps) -> Result<String> {
    let &Maps {
        ref name,
        ref dir,
        a,
        u0,
    } = maps;
    let mut md = String::new();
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
    Ok(md)
}
