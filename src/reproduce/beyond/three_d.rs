//! A three-dimensional avalanche on a no-slip slope: ridges across it 222
//! and 667 radii wide, of 3333 and 10^4 spheres (section 3), their
//! measures in `three_d_rows.rs`.

use super::three_d_rows::{rows, RIDGE};
use crate::analysis::render::{render, Options};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{mean_sd, mean_where};
use std::fmt::Write as _;

/// The ensembles: preset, samples, spheres, and the ridge's width across
/// the slope in radii (its other legs: 40 a along the slope, 12 a high).
const ENSEMBLES: [(&str, usize, usize, f64); 2] = [
    ("3d-wedge-narrow-small-radius", 5, 3333, 222.0),
    ("3d-wedge-small-radius", 5, 10_000, 667.0),
];
/// The top view's law for the heads' spacing, in band thicknesses W
/// (BEYOND.md section 1).
const TOP_VIEW_SPACING: (f64, f64) = (2.1, 2.3);
/// The follow-up's frontal angle (degrees).
const FOLLOW_UP_ANGLE: f64 = 60.0;

fn reading(n: usize) -> String {
    format!("rpy-wall, N = {n}")
}

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let start = super::Question::ThreeD.start();
    let mut md = format!(
        "{start}\n\
         **Question.** Does a 3D front on a no-slip slope break into fingers across the slope and a head and tail \
         along it at once? Do the fingers follow the top view's law (count ~ L / W, spacing {:.1}-{:.1} W) with W \
         the layer's thickness, and does the frontal angle approach the follow-up's ~{FOLLOW_UP_ANGLE:.0} degrees?\n\n\
         **Runs.** A ridge across the slope (`initial.kind = \"wedge\"`: 40 a along the slope, 12 a high at its \
         upslope side, volume fraction 0.26) of the paper's small spheres read as radii (a = 1 mm, k = 10 N/m, \
         alpha = 7.7e-5), resting on the slope (`plane = \"3d\"`, the slope a contact wall and, by `rpy-wall`, a \
         no-slip wall of the fluid), the far field by the fast method to 1e-2, `implicit` at tolerance 0.1, 36 \
         flow times, a frame every flow time: ",
        TOP_VIEW_SPACING.0, TOP_VIEW_SPACING.1
    );
    let listed: Vec<String> = ENSEMBLES
        .iter()
        .map(|(p, s, n, w)| format!("`{p}` ({n} spheres, {w:.0} a across, {s} samples)"))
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
        listed.join(" and ")
    )
    .unwrap();
    let mut all = vec![];
    let (mut charts, mut pictures) = (Charts::default(), String::new());
    for (preset, samples, n, width) in ENSEMBLES {
        let e = ctx.preset(preset, samples)?;
        let width = width * e.radius();
        all.extend(rows(&e, &reading(n), width));
        charts.add(&e, n, width);
        pictures.push_str(&figures(ctx, &e, preset, n)?);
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

/// The charts over both ensembles: the mean over samples with their
/// spread.
#[derive(Default)]
struct Charts {
    fingers: Vec<Series>,
    front: Vec<Series>,
    frontal: Vec<Series>,
    profile: Vec<Series>,
}

impl Charts {
    fn add(&mut self, e: &Ensemble, n: usize, width: f64) {
        let a = e.radius();
        let heads = |r: &Findings| r.heads.len();
        self.fingers.push(e.over_samples(
            Series::line(format!("N = {n}"), vec![]),
            heads,
            |r, k| r.heads[k].0,
            |r, k| r.heads[k].1.len() as f64 / (width / (100.0 * a)),
        ));
        self.front.push(e.over_samples(
            Series::line(format!("N = {n}"), vec![]),
            |r| r.front.len(),
            |r, k| r.front[k].0,
            |r, k| -r.front[k].2 / r.stokes_speed,
        ));
        let angle = |label: &str, f: fn(&crate::analysis::run::SliceRow) -> f64| {
            e.over_samples(
                Series::line(format!("{label}, N = {n}"), vec![]),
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
        self.profile
            .push(Series::line(format!("N = {n}"), points).with_errors(errors));
    }

    fn draw(&self, ctx: &Context) -> Result<()> {
        let t = "t / (a/U0)";
        ctx.chart(
            "beyond-3d-fingers.png",
            "3D ridge: fingers per 100 a across the slope (mean over samples, spread as bars)",
            t,
            "fingers per 100 a",
            &self.fingers,
        )?;
        ctx.chart(
            "beyond-3d-front.png",
            "3D ridge: front speed (the 1 % most downslope spheres; mean over samples)",
            t,
            "front speed / U0",
            &self.front,
        )?;
        ctx.chart(
            "beyond-3d-frontal.png",
            "3D ridge: frontal angle of slices 4 a thick (mean over slices, then samples)",
            t,
            "frontal angle (degrees)",
            &self.frontal,
        )?;
        ctx.chart(
            "beyond-3d-profile.png",
            "3D ridge: the head's height behind its local front (second half; mean over samples)",
            "distance behind the slice's front / a",
            "mean outline height / a",
            &self.profile,
        )
    }
}

/// Sample 1's pictures of ensemble `e`: the analysis' figures and the 3D
/// state rendered in the frame moving with the front, coloured by the
/// along-slope velocity relative to the front's; the largest ensemble
/// also as an animation seen obliquely.
fn figures(ctx: &Context, e: &Ensemble, preset: &str, n: usize) -> Result<String> {
    let dir = &e.dirs[0];
    let mut md = format!(
        "N = {n} (`{preset}`), sample 1, last frame: from above with the fingers outlined, the side projection \
         with head and tail, the layer's height, the frontal angle across the slope, and the 3D state from above, \
         from the side and from downslope 30 degrees above the slope, coloured by the along-slope velocity \
         relative to the front's (blue ahead of it, red falling behind).\n\n"
    );
    for (from, to) in [
        ("heads-last.png", "top"),
        ("side-pile.png", "side"),
        ("height.png", "height"),
        ("frontal-across.png", "frontal-across"),
    ] {
        let name = format!("beyond-3d-{n}-{to}.png");
        ctx.copy(&dir.join("analysis").join(from), &name)?;
        writeln!(md, "![N = {n}, {to}]({name})\n").unwrap();
    }
    let largest = preset == ENSEMBLES[ENSEMBLES.len() - 1].0;
    let drawn = render(
        dir,
        &Options {
            frames: vec![-1],
            moving: true,
            animate: largest,
            relative: true,
        },
    )?;
    for p in &drawn.pictures {
        let file = p.file_name().and_then(|f| f.to_str()).unwrap_or("frame.png");
        // Of the animations, only the oblique view's goes in the report.
        if file.ends_with(".gif") && !file.starts_with("oblique") {
            continue;
        }
        let to = format!("beyond-3d-{n}-render-{file}");
        ctx.copy(p, &to)?;
        writeln!(md, "![{to}]({to})\n").unwrap();
    }
    Ok(md)
}

/// The answer from the rows.
fn answer(rows: &[Row]) -> String {
    // A quantity by its name, less what its name adds in parentheses.
    let get = |q: &str, n: usize| {
        rows.iter()
            .find(|r| r.reading == reading(n) && (r.quantity == q || r.quantity.starts_with(&format!("{q} ("))))
            .map_or((f64::NAN, f64::NAN), |r| (r.ours, r.spread))
    };
    // Each quantity at every N, as "v +- s (N = n)", joined.
    let each = |q: &str| {
        ENSEMBLES
            .iter()
            .map(|e| {
                let (v, s) = get(q, e.2);
                format!("{} +- {} (N = {})", number(v), number(s), e.2)
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let per: Vec<(f64, f64)> = ENSEMBLES
        .iter()
        .map(|e| get("fingers per 100 a across the slope", e.2))
        .collect();
    let same = per.iter().all(|p| per.iter().all(|q| (p.0 - q.0).abs() <= p.1 + q.1));
    // How many widths put the spacing over `q`'s length within the top
    // view's law.
    let within = |q: &str| {
        ENSEMBLES
            .iter()
            .map(|e| get(q, e.2))
            .filter(|r| r.0 + r.1 >= TOP_VIEW_SPACING.0 && r.0 - r.1 <= TOP_VIEW_SPACING.1)
            .count()
    };
    let (thick, high, long) = (
        "finger spacing / mean layer height",
        "finger spacing / the ridge's starting height",
        "finger spacing / the ridge's starting length along the slope",
    );
    let below = ENSEMBLES.iter().all(|e| {
        let (v, s) = get("slices: frontal angle, chord", e.2);
        v + s < FOLLOW_UP_ANGLE
    });
    // Slowing: every width's front in the last frame below 0.8 of its
    // second half's mean speed.
    let slowing = ENSEMBLES
        .iter()
        .all(|e| get("front speed / U0, last frame", e.2).0 < 0.8 * get("front speed / U0", e.2).0);
    let mut md = String::from("\n**Answer.** ");
    writeln!(
        md,
        "Fingers per 100 a across the slope: {}; {}. Their spacing over the layer's mean height: {} ({} of {} \
         widths within the top view's {:.1}-{:.1} W); over the ridge's starting height: {} ({} within); over its \
         starting length along the slope, the top view's W: {} ({} within). {}: the front's speed is {} U0 \
         over the second half and {} in the last frame, and the fingers per 100 a {} and {}. Along the slope, \
         the side projection holds a head and tail by the side view's criterion in {} of the second half's \
         frames. The frontal angle of slices 4 a thick is {} degrees by the fit and {} by the chord, {} the \
         follow-up's ~{FOLLOW_UP_ANGLE:.0} degrees, on heads {} a high in the slices over a layer {} a thick on \
         average. Every ridge here starts {:.0} a long and {:.0} a high: ridges of other starting lengths and \
         heights would tell which of them the fingers' spacing follows.",
        each("fingers per 100 a across the slope"),
        if same {
            "the same within their spreads at every width: the count grows in proportion to the ridge's width L, \
             as the top view's count ~ L / W"
        } else {
            "not all the same within their spreads: the count does not grow in proportion to the ridge's width, \
             or these samples cannot tell (more samples would)"
        },
        each(thick),
        within(thick),
        ENSEMBLES.len(),
        TOP_VIEW_SPACING.0,
        TOP_VIEW_SPACING.1,
        each(high),
        within(high),
        each(long),
        within(long),
        if slowing {
            "The flow is not steady by 36 flow times"
        } else {
            "The front holds its speed"
        },
        each("front speed / U0"),
        each("front speed / U0, last frame"),
        each("fingers per 100 a across the slope"),
        each("fingers per 100 a across the slope, last frame"),
        each("side projection: frames with a head and tail"),
        each("slices: frontal angle, fit"),
        each("slices: frontal angle, chord"),
        if below { "all below" } else { "not all below" },
        each("slices: head height / a"),
        each("layer mean height / a"),
        RIDGE.0,
        RIDGE.1,
    )
    .unwrap();
    md
}
