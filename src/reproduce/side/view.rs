//! The side view's section (the paper's Fig. 7).

use super::{rows_of, PAPER_ANGLE};
use crate::analysis::run::SideFrame;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{table, Row};
use crate::reproduce::stats::mean_sd;
use crate::reproduce::{preset_name, READINGS};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// Sample 1's frontal angle against time in flow times, by the line fit
/// and by the chord.
fn angle_series(e: &Ensemble, label: &str) -> [Series; 2] {
    [
        over_samples(e, Series::line(format!("{label}, fit"), vec![]), &|s| {
            s.pile.angle_fit_deg
        }),
        over_samples(e, Series::markers(format!("{label}, chord"), vec![]), &|s| {
            s.pile.angle_chord_deg
        }),
    ]
}

/// `f` of every frame, mean and spread over the ensemble's samples, into
/// `series`.
fn over_samples(e: &Ensemble, series: Series, f: &dyn Fn(&SideFrame) -> f64) -> Series {
    e.over_samples(series, |r| r.side.len(), |r, k| r.side[k].time, |r, k| f(&r.side[k]))
}

/// What the section's ensembles give it, in the order it shows them.
#[derive(Default)]
struct View {
    rows: Vec<Row>,
    /// The frontal angles, head height and tail length against time, mean
    /// and spread over samples.
    angles: Vec<Series>,
    heights: Vec<Series>,
    /// The line-fit angle at three quarters of each run and at its end,
    /// and the runs' folders (a scene under two names counted once).
    trend: Vec<(f64, f64)>,
    trend_runs: Vec<std::path::PathBuf>,
    /// (preset, CPU seconds per flow time, alpha, `implicit`'s tolerance)
    /// of the ensembles timed.
    costs: Vec<(String, f64, f64, f64)>,
    /// The presets run, in order, for their pictures, each with the
    /// earlier preset that is the same scene, if one is (its pictures are
    /// that one's, written once).
    pictures: Vec<(String, Option<String>)>,
}

/// The paper's side view under both readings.
pub fn side_view(ctx: &mut Context) -> Result<String> {
    let mut md = String::from(
        "## Side view (Fig. 7)\n\n\
         The pile is measured from its smoothed area fraction (`src/measures/side/`): its outline, the head as the \
         most downslope prominent maximum of the outline, the tail behind it to the pile's rear end, spheres outside \
         the pile counted as stragglers apart. A head-tail structure is counted as present when, in the last frame, \
         the head's top lies in the front half of the pile and behind it a tail at least as long as the head and at \
         most half as thick as the head is high. The frontal angle has two definitions: a line fitted to the front \
         contour between 15 and 60 % of the head's height (`fit`), and the chord from the pile's front on the slope \
         to the head's top (`chord`); the follow-up paper (arXiv 1302.0572) says only that the angle approaches 60 \
         degrees from above, without its definition. Values of the last frame, mean and spread over samples:\n\n",
    );
    let sizes: Vec<&str> = ctx.plan.sizes().map(|s| s.0).collect();
    let mut v = View::default();
    for reading in READINGS {
        for &size in &sizes {
            ensemble(ctx, reading, size, &mut v)?;
        }
    }
    md.push_str(&table(&v.rows));
    let names: Vec<String> = v.pictures.iter().map(|p| p.0.clone()).collect();
    md.push_str(&same_scenes(&names)?);
    md.push_str(&angle_text(&v.rows, &v.trend));
    md.push_str(&costs_text(&v.costs));
    charts(ctx, &v)?;
    md.push_str("![frontal angle](frontal-angle.png)\n\n![head and tail](side-head-tail.png)\n\n");
    md.push_str(&pictures(&v.pictures));
    ctx.rows.extend(v.rows);
    Ok(md)
}

/// One preset's ensemble: its rows, sample 1's series, its cost and
/// pictures.
fn ensemble(ctx: &mut Context, reading: Reading, size: &str, v: &mut View) -> Result<()> {
    let name = preset_name("side", size, reading);
    let e = ctx.preset(&name, ctx.plan.side_samples)?;
    v.rows.extend(rows_of(&e, "fig7", size, reading.name()));
    v.angles.extend(angle_series(&e, &name));
    // The line-fit angle at three quarters of each run and at its
    // end: is it still moving?
    for (run, dir) in e.runs.iter().zip(&e.dirs) {
        if v.trend_runs.contains(dir) {
            continue;
        }
        v.trend_runs.push(dir.clone());
        if let (Some(q), Some(z)) = (run.side.get(3 * run.side.len() / 4), run.side.last()) {
            v.trend.push((q.pile.angle_fit_deg, z.pile.angle_fit_deg));
        }
    }
    let a = e.radius();
    v.heights.push(over_samples(
        &e,
        Series::line(format!("{name}, head height"), vec![]),
        &|s| s.pile.head_height / a,
    ));
    v.heights.push(over_samples(
        &e,
        Series::markers(format!("{name}, tail length / 10"), vec![]),
        &|s| 0.1 * s.pile.tail_length / a,
    ));
    if e.timed > 0 {
        v.costs.push((
            name.clone(),
            e.cost_per_flow_time(),
            e.scene.physics.alpha(a),
            e.scene.config.integrator.tolerance,
        ));
    }
    let same = same_scene(&v.pictures, &name)?;
    if same.is_none() {
        for f in ["side-pile.png", "side-head.png"] {
            ctx.copy(&e.dirs[0].join("analysis").join(f), &format!("{name}-{f}"))?;
        }
    }
    v.pictures.push((name, same));
    Ok(())
}

/// The first of the `earlier` presets that is the same scene as `name`:
/// its sample 1 is the same run, its pictures the same pictures.
fn same_scene(earlier: &[(String, Option<String>)], name: &str) -> Result<Option<String>> {
    let this = Scene::preset(name)?.config;
    for (other, _) in earlier {
        if Scene::preset(other)?.config == this {
            return Ok(Some(other.clone()));
        }
    }
    Ok(None)
}

/// Which of the presets run are the same scene.
fn same_scenes(presets: &[String]) -> Result<String> {
    let mut md = String::new();
    // The two readings can name the same scene (the diameter reading's
    // large spheres are the radius reading's medium ones): say so, so that
    // equal rows are not read as agreement.
    let scenes: Vec<(String, Scene)> = presets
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
    Ok(md)
}

/// The frontal angle's two definitions against the follow-up's, and
/// whether it still moves at the runs' end.
fn angle_text(rows: &[Row], trend: &[(f64, f64)]) -> String {
    let mut md = String::new();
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
    // Each run against itself: the scenes differ in their angles, so the
    // spread over scenes would hide a rise that every run shows.
    let rise: Vec<f64> = trend.iter().map(|(q, z)| z - q).collect();
    let (dm, ds) = mean_sd(&rise);
    let se = ds / (rise.len().max(1) as f64).sqrt();
    let rising = rise.iter().filter(|d| **d > 0.0).count();
    writeln!(
        md,
        "\nNeither definition reaches the follow-up's ~60 degrees. Over all side runs (a scene under two names \
         counted once) the line-fit angle is \
         {qm:.1} +- {qs:.1} degrees at three quarters of the runs and {zm:.1} +- {zs:.1} at their end; run by run it \
         changes by {dm:+.1} +- {se:.1} degrees (mean and standard error; {rising} of {} runs rise): {}, and from \
         below, where the follow-up has it approach 60 degrees from above.\n",
        rise.len(),
        if dm > 2.0 * se {
            "still rising at the end of the runs"
        } else {
            "not clearly still moving"
        }
    )
    .unwrap();
    md
}

/// The cost per flow time of the ensembles timed, against alpha.
fn costs_text(costs: &[(String, f64, f64, f64)]) -> String {
    let mut md = String::new();
    if !costs.is_empty() {
        md.push_str("Cost per flow time of one run (`implicit` at the preset's tolerance; CPU seconds: wall time times threads, of the fastest run of each preset), against alpha:\n\n| preset | alpha | tolerance (radii) | CPU s per flow time |\n|---|---|---|---|\n");
        for (name, cost, alpha, tolerance) in costs {
            writeln!(md, "| {name} | {alpha:.2e} | {tolerance} | {cost:.1} |").unwrap();
        }
        md.push('\n');
    }
    md
}

/// The frontal angle, head height and tail length against time, mean and
/// spread over samples; the follow-up's 60 degrees drawn.
fn charts(ctx: &Context, v: &View) -> Result<()> {
    // The reference first, so that it has a colour of its own (the 13
    // series would wrap the palette).
    let end = v
        .angles
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(0.0, f64::max);
    let mut angles = vec![Series::line(
        "follow-up (arXiv 1302.0572): ~60",
        vec![(0.0, PAPER_ANGLE), (end, PAPER_ANGLE)],
    )];
    angles.extend(v.angles.iter().cloned());
    ctx.chart(
        "frontal-angle.png",
        "Side view: frontal angle against time (mean and spread over samples)",
        "t U0 / a",
        "angle (degrees)",
        &angles,
    )?;
    ctx.chart(
        "side-head-tail.png",
        "Side view: head height and tail length / 10, in radii (mean and spread over samples)",
        "t U0 / a",
        "radii",
        &v.heights,
    )
}

/// Sample 1 of every preset at true aspect: the pile, then its head; a
/// preset that is an earlier one's scene points at that one's pictures.
fn pictures(presets: &[(String, Option<String>)]) -> String {
    let mut md = String::new();
    for (name, same) in presets {
        match same {
            Some(other) => writeln!(
                md,
                "{name} is the same scene as {other}, its sample 1 the same run: its pictures are {other}'s above.\n"
            ),
            None => writeln!(
                md,
                "{name}, sample 1, in the frame moving with the front at true aspect: the whole pile, then its head.\n\n\
                 ![{name} pile]({name}-side-pile.png)\n\n![{name} head]({name}-side-head.png)\n"
            ),
        }
        .unwrap();
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The diameter reading's large spheres are the radius reading's
    /// medium ones: one scene, its pictures written once, the second
    /// preset pointing at the first's.
    #[test]
    fn a_scene_run_twice_is_pictured_once() {
        let first = vec![("side-large".to_string(), None)];
        assert_eq!(
            same_scene(&first, "side-medium-radius").unwrap().as_deref(),
            Some("side-large")
        );
        assert_eq!(same_scene(&first, "side-small-radius").unwrap(), None);
        let md = pictures(&[
            ("side-large".into(), None),
            ("side-medium-radius".into(), Some("side-large".into())),
        ]);
        assert!(md.contains("![side-large pile](side-large-side-pile.png)"), "{md}");
        assert!(!md.contains("side-medium-radius-side-pile.png"), "{md}");
        assert!(
            md.contains("side-medium-radius is the same scene as side-large"),
            "{md}"
        );
    }
}
