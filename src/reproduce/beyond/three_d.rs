//! A three-dimensional avalanche on a no-slip slope: ridges across it 222,
//! 667 and 2000 radii wide, of 3333, 10^4 and 3x10^4 spheres, and layers
//! of the 10^4 ridge's spheres at half its height or half its length
//! (section 3), their measures in `three_d_rows.rs`, its answer in
//! `three_d_answer.rs`.

use super::three_d_answer::answer;
use super::three_d_rows::{rows, Start};
use crate::analysis::render::{render, Options};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::table;
use crate::reproduce::stats::{mean_sd, mean_where};
use std::fmt::Write as _;

const fn ridge(preset: &'static str, samples: usize, spheres: usize, width: f64, animate: bool) -> Start {
    Start {
        preset,
        samples,
        spheres,
        layer: false,
        diameter: false,
        length: 40.0,
        height: 12.0,
        width,
        animate,
    }
}

/// The ensembles, in the text's order.
pub(super) const ENSEMBLES: [Start; 7] = [
    ridge("3d-wedge-narrow-small-radius", 5, 3333, 222.0, false),
    Start {
        diameter: true,
        ..ridge("3d-wedge-narrow-small", 5, 3333, 222.0, false)
    },
    ridge("3d-wedge-small-radius", 5, 10_000, 667.0, true),
    Start {
        diameter: true,
        ..ridge("3d-wedge-small", 5, 10_000, 667.0, false)
    },
    Start {
        preset: "3d-layer-small-radius",
        samples: 5,
        spheres: 10_000,
        layer: true,
        diameter: false,
        length: 40.0,
        height: 6.0,
        width: 667.0,
        animate: false,
    },
    Start {
        preset: "3d-layer-short-small-radius",
        samples: 5,
        spheres: 10_000,
        layer: true,
        diameter: false,
        length: 20.0,
        height: 12.0,
        width: 667.0,
        animate: false,
    },
    ridge("3d-wedge-3e4-small-radius", 3, 30_000, 2000.0, false),
];
/// The top view's law for the heads' spacing, in band thicknesses W
/// (BEYOND.md section 1).
pub(super) const TOP_VIEW_SPACING: (f64, f64) = (2.1, 2.3);
/// The follow-up's frontal angle (degrees).
pub(super) const FOLLOW_UP_ANGLE: f64 = 60.0;

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let start = super::Question::ThreeD.start();
    let mut md = format!(
        "{start}\n\
         **Question.** Does a 3D front on a no-slip slope break into fingers across the slope and a head and tail \
         along it at once? Do the fingers follow the top view's law (count ~ L / W, spacing {:.1}-{:.1} W) with W \
         the layer's thickness, and does the frontal angle approach the follow-up's ~{FOLLOW_UP_ANGLE:.0} degrees?\n\n\
         **Runs.** Ridges across the slope (`initial.kind = \"wedge\"`: 40 a along the slope, 12 a high at their \
         upslope side, volume fraction 0.26) and layers (`initial.kind = \"layer\"`, the line's band extruded) of \
         the 10^4 ridge's spheres and volume, one 40 a along the slope and 6 a high (the ridge's length, half its \
         height), one 20 a along it and 12 a high (its height, half its length), of the paper's small spheres \
         read as radii (a = 1 mm, k = 10 N/m, alpha = 7.7e-5; the 3333 and 10^4 ridges also as diameters, a = \
         0.5 mm and alpha = 1.93e-5, a quarter, since alpha = F_g / (k a) goes as a^2), resting on the slope \
         (`plane = \"3d\"`, the slope a contact wall and, by `rpy-wall`, a no-slip wall of the fluid), the far \
         field by the fast method to 1e-2, `implicit` at tolerance 0.1, 36 \
         flow times, a frame every flow time: ",
        TOP_VIEW_SPACING.0, TOP_VIEW_SPACING.1
    );
    let listed: Vec<String> = ENSEMBLES
        .iter()
        .map(|e| {
            format!(
                "`{}` ({} of {} spheres{}, {:.0} a across, {} samples)",
                e.preset,
                if e.layer { "a layer" } else { "a ridge" },
                e.spheres,
                if e.diameter { " read as diameters" } else { "" },
                e.width,
                e.samples
            )
        })
        .collect();
    writeln!(
        md,
        "{}. `nadare reproduce --beyond-only --question 3d` runs them; the Runs table gives their cost. \
         Measures from the 3D state, every frame, each run's mean over its second half: the fingers are the top \
         view's heads on the projection onto the slope (`src/measures/heads.rs`), the head and tail the side \
         view's on the projection onto the side, the layer's height the highest sphere top over cells of 4 a \
         (`src/measures/height.rs`), and slices 4 a thick along the slope, each measured as a side-view pile \
         (`src/measures/slices.rs`), give the frontal angle across the slope and the head's height profile \
         behind each slice's own front.\n",
        listed.join(", ")
    )
    .unwrap();
    let mut all = vec![];
    let (mut charts, mut pictures) = (Charts::default(), String::new());
    for s in &ENSEMBLES {
        let e = ctx.preset(s.preset, s.samples)?;
        all.extend(rows(&e, s));
        charts.add(&e, s);
        pictures.push_str(&figures(ctx, &e, s)?);
    }
    charts.draw(ctx)?;
    md.push_str(&table(&all));
    md.push_str(&answer(&all));
    md.push_str(
        "\n![fingers over time](beyond-3d-fingers.png)\n\n![front speed](beyond-3d-front.png)\n\n\
         ![frontal angle](beyond-3d-frontal.png)\n\n![head profile](beyond-3d-profile.png)\n\n",
    );
    md.push_str(&pictures);
    ctx.rows.extend(all);
    Ok(md)
}

/// The charts over the ensembles: the mean over samples with their
/// spread.
#[derive(Default)]
struct Charts {
    fingers: Vec<Series>,
    front: Vec<Series>,
    frontal: Vec<Series>,
    profile: Vec<Series>,
}

impl Charts {
    fn add(&mut self, e: &Ensemble, s: &Start) {
        let (a, label) = (e.radius(), s.label());
        let width = s.width * a;
        let heads = |r: &Findings| r.heads.len();
        self.fingers.push(e.over_samples(
            Series::line(label.clone(), vec![]),
            heads,
            |r, k| r.heads[k].0,
            |r, k| r.heads[k].1.len() as f64 / (width / (100.0 * a)),
        ));
        self.front.push(e.over_samples(
            Series::line(label.clone(), vec![]),
            |r| r.front.len(),
            |r, k| r.front[k].0,
            |r, k| -r.front[k].2 / r.stokes_speed,
        ));
        let angle = |what: &str, f: fn(&crate::analysis::run::SliceRow) -> f64| {
            e.over_samples(
                Series::line(format!("{what}, {label}"), vec![]),
                |r| r.slices.len(),
                |r, k| r.slices[k].0,
                move |r, k| mean_where(&r.slices[k].1, |_| true, f),
            )
        };
        self.frontal.push(angle("slices' fit", |s| s.angle_fit_deg));
        self.frontal.push(angle("slices' chord", |s| s.angle_chord_deg));
        // The profiles' bins are the same in every run: the mean at each
        // bin all runs reach.
        let bins = e.runs.iter().map(|r| r.head_profile.len()).min().unwrap_or(0);
        let (mut points, mut errors) = (vec![], vec![]);
        for k in 0..bins {
            let (m, sd) = mean_sd(&e.runs.iter().map(|r| r.head_profile[k].1 / a).collect::<Vec<_>>());
            points.push((e.runs[0].head_profile[k].0 / a, m));
            errors.push(sd);
        }
        self.profile.push(Series::line(label, points).with_errors(errors));
    }

    fn draw(&self, ctx: &Context) -> Result<()> {
        let t = "t / (a/U0)";
        ctx.chart(
            "beyond-3d-fingers.png",
            "3D: fingers per 100 a across the slope (mean over samples, spread as bars)",
            t,
            "fingers per 100 a",
            &self.fingers,
        )?;
        ctx.chart(
            "beyond-3d-front.png",
            "3D: front speed (the 1 % most downslope spheres; mean over samples)",
            t,
            "front speed / U0",
            &self.front,
        )?;
        ctx.chart(
            "beyond-3d-frontal.png",
            "3D: frontal angle of slices 4 a thick (mean over slices, then samples)",
            t,
            "frontal angle (degrees)",
            &self.frontal,
        )?;
        ctx.chart(
            "beyond-3d-profile.png",
            "3D: the head's height behind its local front (second half; mean over samples)",
            "distance behind the slice's front / a",
            "mean outline height / a",
            &self.profile,
        )
    }
}

/// Sample 1's pictures of ensemble `e`: the analysis' figures and the 3D
/// state rendered in the frame moving with the front, coloured by the
/// along-slope velocity relative to the front's; with `animate`, also as
/// an animation seen obliquely.
fn figures(ctx: &Context, e: &Ensemble, s: &Start) -> Result<String> {
    let (dir, label, tag) = (&e.dirs[0], s.label(), s.tag());
    let mut md = format!(
        "The {} of {} spheres{} (`{}`), sample 1, last frame: from above with the fingers outlined, the side \
         projection with head and tail, the layer's height, the frontal angle across the slope, and the 3D state \
         from above, from the side and from downslope 30 degrees above the slope, coloured by the along-slope \
         velocity relative to the front's (blue ahead of it, red falling behind).\n\n",
        s.starter(),
        s.spheres,
        if s.diameter { " read as diameters" } else { "" },
        s.preset
    );
    for (from, to) in [
        ("heads-last.png", "top"),
        ("side-pile.png", "side"),
        ("height.png", "height"),
        ("frontal-across.png", "frontal-across"),
    ] {
        let name = format!("beyond-3d-{tag}-{to}.png");
        ctx.copy(&dir.join("analysis").join(from), &name)?;
        writeln!(md, "![{label}, {to}]({name})\n").unwrap();
    }
    let drawn = render(
        dir,
        &Options {
            frames: vec![-1],
            moving: true,
            animate: s.animate,
            relative: true,
        },
    )?;
    for p in &drawn.pictures {
        let file = p.file_name().and_then(|f| f.to_str()).unwrap_or("frame.png");
        // Of the animations, only the oblique view's goes in the report.
        if file.ends_with(".gif") && !file.starts_with("oblique") {
            continue;
        }
        let to = format!("beyond-3d-{tag}-render-{file}");
        ctx.copy(p, &to)?;
        writeln!(md, "![{to}]({to})\n").unwrap();
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_ensemble_has_its_own_reading_and_file_names() {
        let tags: Vec<String> = ENSEMBLES.iter().map(Start::tag).collect();
        assert_eq!(
            tags,
            [
                "3333",
                "diameter-3333",
                "10000",
                "diameter-10000",
                "layer-40-10000",
                "layer-20-10000",
                "30000"
            ]
        );
        assert_eq!(ENSEMBLES[4].reading(), "rpy-wall, layer 40 a long, N = 10000");
        assert_eq!(ENSEMBLES[2].reading(), "rpy-wall, N = 10000");
        assert_eq!(ENSEMBLES.iter().filter(|e| e.animate).count(), 1);
    }
}
