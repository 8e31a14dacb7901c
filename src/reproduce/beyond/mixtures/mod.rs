//! Size mixtures: do the large spheres gather at the front, as in dry
//! granular fronts, or the small ones? A scan over size ratio and large
//! fraction in each view (`points.rs`), the segregation index of every run
//! against time (`series.rs`), pictures coloured by size (`pictures.rs`),
//! and the answer per view and ratio.

mod pictures;
mod points;
mod series;

use crate::error::Result;
use crate::mobility::MobilityKind;
use crate::plots::Series;
use crate::reproduce::context::Context;
use crate::reproduce::results::{number, Row};
use crate::scenes::Reading;
use points::{Point, View, CHECK, FRACTIONS, LONGER, RATIOS, SIDE_COUNT};
use series::{mean_series, Late, LEADING};
use std::fmt::Write as _;

/// Samples per point.
pub const SAMPLES: usize = 10;

/// What was found at one point.
struct Found {
    point: Point,
    late: Late,
    /// The runs' length in flow times of the small spheres.
    flow_times: f64,
}

/// The front part each view compares with the rest.
fn front_part(view: View) -> String {
    match view {
        View::Side => "head (the tail the rest, stragglers left out)".into(),
        _ => format!("leading {:.0} % of the spheres", 100.0 * LEADING),
    }
}

/// The rows of one point: the index, the radii, the drift.
fn rows(f: &Found) -> Vec<Row> {
    let p = &f.point;
    let at = format!(
        "last quarter of {:.0} flow times, ratio {}, large fraction {}",
        f.flow_times, p.ratio, p.fraction
    );
    let row =
        |quantity: String, v| Row::measured("beyond-mixture", quantity, ("small", &p.reading()), v, f.late.samples);
    let view = p.view.title();
    vec![
        row(
            format!("{view}: segregation index (large share of the front part less the rest's), {at}"),
            f.late.index,
        ),
        row(
            format!("{view}: mean radius of the front part over the rest's, {at}"),
            f.late.radii,
        ),
        row(
            format!("{view}: change of the index from the third quarter to the {at}"),
            f.late.drift,
        ),
    ]
}

/// Runs one view's points, draws its figures, and returns what it found.
fn view(ctx: &mut Context, view: View, md: &mut String) -> Result<Vec<Found>> {
    let mut found = vec![];
    let mut series = vec![];
    let mut end: f64 = 0.0;
    for point in Point::all(view) {
        let scene = point.scene()?;
        end = end.max(scene.t_end / scene.flow_time());
        let e = ctx.ensemble(&point.name(), &scene, SAMPLES, &point.what(&scene))?;
        let runs = series::runs(&point, &e)?;
        let at_check = (point.ratio, point.fraction) == CHECK;
        if point.fraction == FRACTIONS[0] && point.reading == Reading::Diameter {
            let (points, errors) = mean_series(&runs);
            // No comma: a curve's legend names one it hides by the words before one.
            let label = if point.mobility != MobilityKind::Rpy {
                format!("ratio {} with {}", point.ratio, point.mobility.name())
            } else if point.length != 1.0 {
                format!("ratio {} run {} x longer", point.ratio, point.length)
            } else {
                format!("ratio {}", point.ratio)
            };
            series.push(Series::line(label, points).with_errors(errors));
        }
        if at_check && point.is_scan() {
            pictures::draw(ctx, &point, &e, &format!("beyond-mixture-{}-pictures.png", view.name()))?;
        }
        found.push(Found {
            point,
            late: Late::of(&runs),
            flow_times: scene.t_end / scene.flow_time(),
        });
    }
    series.push(Series::line("no sorting", vec![(0.0, 0.0), (end, 0.0)]));
    let name = format!("beyond-mixture-{}.png", view.name());
    ctx.chart(
        &name,
        &format!(
            "{}, {:.0} % large: index, mean and spread of {SAMPLES}",
            capitalised(view.title()),
            100.0 * FRACTIONS[0]
        ),
        "t / (a/U0), a the small radius",
        "large share of the front part less the rest's",
        &series,
    )?;
    writeln!(
        md,
        "**{}** ({}). Front part: the {}.{}\n\n![{}]({name})\n\n![{} pictures](beyond-mixture-{}-pictures.png)\n",
        capitalised(view.title()),
        match view {
            View::Side => format!("side-small's pile cut to {SIDE_COUNT} spheres, `implicit` at 0.1, 36 flow times"),
            _ => format!("{}-small, 2000 spheres, `mts`, 32 flow times", view.name()),
        },
        front_part(view),
        match view {
            View::Side => {
                " In the pictures the thin layer behind the head is the tail (and a few stragglers), where the large \
                 spheres strung out along the slope count against the head."
            }
            _ => "",
        },
        view.title(),
        view.title(),
        view.name()
    )
    .unwrap();
    Ok(found)
}

/// `a`'s late index against `b`'s: "below", "above" or "not apart from",
/// by the difference against its standard error.
fn compared(a: &Late, b: &Late) -> &'static str {
    let d = a.index.0 - b.index.0;
    let se = (a.se(a.index.1).powi(2) + b.se(b.index.1).powi(2)).sqrt();
    if d < -2.0 * se {
        "below"
    } else if d > 2.0 * se {
        "above"
    } else {
        "not apart from"
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

/// The top view's largest index at large fraction `f`: its front part
/// all large, the rest holding the large spheres left over.
fn ceiling(f: f64) -> f64 {
    1.0 - (f - LEADING) / (1.0 - LEADING)
}

/// `m +- se` of a late number.
fn pm(late: &Late, v: (f64, f64)) -> String {
    format!("{} +- {}", number(v.0), number(late.se(v.1)))
}

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let start = super::Question::Mixtures.start();
    let mut md = format!(
        "{start}\n\
         **Question.** Dry granular fronts collect the large particles. Do these overdamped fronts, where a larger \
         sphere also falls faster on its own (its Stokes speed grows as a^2), sort by size, and which way? And if they \
         do, is it the fluid (the large spheres' own speed through it) or the contacts?\n\n\
         **Runs.** Each view's small spheres of the diameter reading, a share f = {FRACTIONS:?} of them R = {RATIOS:?} \
         times larger (the first placed), the starter grown in every length by the square root of the mixture's mean \
         section so that its area fraction stays the preset's; {SAMPLES} samples (seeds 1-{SAMPLES}) at every point. \
         Three checks at R = {}, f = {}: the radius reading (`*-small-radius`), no hydrodynamic interaction \
         (`stokes-drag`, each sphere at its own Stokes speed), and a run {LONGER} times as long. A sphere is large \
         above the geometric mean of the two sizes.\n\n\
         **Measure.** The segregation index of a frame: the large spheres' share of the front part less their share \
         of the rest; 0 mixed, positive when the large lead. In the top view it is at most {} (f = {}) and {} \
         (f = {}), where the front part holds large spheres only: the two fractions' values are on different scales. \
         The top view's front part is its leading {:.0} % of the spheres by count (a part measured from the \
         most downslope sphere would be its stragglers alone: `src/measures/segregation.rs` holds it on a sorted, a \
         mixed, a rear-sorted pile and a front with stragglers); the side view's is its head, against its tail. \
         Each run's index is averaged over its last quarter; the tables give the mean over the samples +- its \
         standard error, and the change from the third quarter to the last (the drift) the same way. Time is in \
         flow times of the small spheres.\n\n",
        CHECK.0,
        CHECK.1,
        number(ceiling(FRACTIONS[0])),
        FRACTIONS[0],
        number(ceiling(FRACTIONS[1])),
        FRACTIONS[1],
        100.0 * LEADING
    );
    let mut all = vec![];
    for v in View::ALL {
        all.extend(view(ctx, v, &mut md)?);
    }
    index_chart(ctx, &all)?;
    md.push_str("![the index at the end against the size ratio](beyond-mixture-index.png)\n\n");
    md.push_str(
        "| view | R | f | reading | t (a/U0) | index | front / rest mean radius | drift | sorted beyond 2 SE |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for f in &all {
        let p = &f.point;
        writeln!(
            md,
            "| {} | {} | {} | {} | {:.0} | {} | {} | {}{} | {} |",
            p.view.title(),
            p.ratio,
            p.fraction,
            p.label(),
            f.flow_times,
            pm(&f.late, f.late.index),
            pm(&f.late, f.late.radii),
            pm(&f.late, f.late.drift),
            if f.late.drifting() { " (still changing)" } else { "" },
            ["large trail", "no", "large lead"][(f.late.verdict() + 1) as usize]
        )
        .unwrap();
        ctx.rows.extend(rows(f));
    }
    md.push_str(&answer(&all));
    Ok(md)
}

/// The late index against the size ratio, a line per view and fraction,
/// error bars two standard errors; the checks as markers.
fn index_chart(ctx: &Context, all: &[Found]) -> Result<()> {
    let mut series = vec![];
    for view in View::ALL {
        for fraction in FRACTIONS {
            let at: Vec<&Found> = all
                .iter()
                .filter(|f| f.point.view == view && f.point.fraction == fraction && f.point.is_scan())
                .collect();
            series.push(
                Series::line(
                    format!("{}, f = {fraction}", view.title()),
                    at.iter().map(|f| (f.point.ratio, f.late.index.0)).collect(),
                )
                .with_errors(at.iter().map(|f| 2.0 * f.late.se(f.late.index.1)).collect()),
            );
        }
        for f in all.iter().filter(|f| f.point.view == view && !f.point.is_scan()) {
            series.push(
                Series::markers(
                    format!("{}, {}", view.title(), f.point.label()),
                    vec![(f.point.ratio, f.late.index.0)],
                )
                .with_errors(vec![2.0 * f.late.se(f.late.index.1)]),
            );
        }
    }
    ctx.chart(
        "beyond-mixture-index.png",
        &format!("Index over the last quarter, mean +- 2 SE of {SAMPLES} samples"),
        "size ratio R (large radius / small radius)",
        "large share of the front part less the rest's",
        &series,
    )
}

/// The answer per view and ratio, and the mechanism from the checks.
fn answer(all: &[Found]) -> String {
    let mut md = String::from("\n**Answer.**\n\n");
    for view in View::ALL {
        let at = |pred: &dyn Fn(&Point) -> bool| -> Vec<&Found> {
            all.iter().filter(|f| f.point.view == view && pred(&f.point)).collect()
        };
        let verdicts: Vec<String> = at(&|p| p.is_scan())
            .iter()
            .map(|f| {
                let word = ["large trail", "not sorted", "large lead"][(f.late.verdict() + 1) as usize];
                format!(
                    "R = {}, f = {}: {word} ({})",
                    f.point.ratio,
                    f.point.fraction,
                    pm(&f.late, f.late.index)
                )
            })
            .collect();
        let drifting = at(&|p| p.is_scan()).iter().filter(|f| f.late.drifting()).count();
        write!(md, "- {}: {}", capitalised(view.title()), verdicts.join("; ")).unwrap();
        if drifting > 0 {
            write!(
                md,
                ". At {drifting} of these points the index still changed over the last half beyond two standard errors"
            )
            .unwrap();
        }
        let found = |reading, mobility| {
            at(&move |p: &Point| (p.ratio, p.fraction) == CHECK && p.reading == reading && p.mobility == mobility)
                .first()
                .copied()
        };
        let long = at(&|p: &Point| p.length != 1.0).first().copied();
        let (Some(rpy), Some(radius), Some(drag)) = (
            at(&|p: &Point| p.is_scan() && (p.ratio, p.fraction) == CHECK)
                .first()
                .copied(),
            found(Reading::Radius, MobilityKind::Rpy),
            found(Reading::Diameter, MobilityKind::StokesDrag),
        ) else {
            md.push('\n');
            continue;
        };
        // The two means' difference against its standard error.
        let d = drag.late.index.0 - rpy.late.index.0;
        let se = (rpy.late.se(rpy.late.index.1).powi(2) + drag.late.se(drag.late.index.1).powi(2)).sqrt();
        writeln!(
            md,
            ". At R = {}, f = {}: {} with `rpy`, {} in the radius reading ({} the diameter reading's, by two standard \
             errors), {} with `stokes-drag`: {}.",
            CHECK.0,
            CHECK.1,
            pm(&rpy.late, rpy.late.index),
            pm(&radius.late, radius.late.index),
            compared(&radius.late, &rpy.late),
            pm(&drag.late, drag.late.index),
            if d > 2.0 * se {
                "without the hydrodynamic interaction the large spheres lead more beyond two standard errors: the \
                 fluid's collective flow, which carries small and large together, damps the sorting their own Stokes \
                 speeds give (what sorts them under `rpy`, those speeds or the contacts, these runs do not separate)"
            } else if d < -2.0 * se {
                "the hydrodynamic interaction makes the large spheres lead more than their own Stokes speeds do"
            } else {
                "the same within two standard errors with and without the hydrodynamic interaction"
            }
        )
        .unwrap();
        if let Some(l) = long {
            writeln!(
                md,
                "  Run {} times as long ({:.0} flow times) at R = {}, f = {}: the index over its last quarter is {}, its change \
                 from the third quarter {}: {}.",
                l.point.length,
                l.flow_times,
                CHECK.0,
                CHECK.1,
                pm(&l.late, l.late.index),
                pm(&l.late, l.late.drift),
                if l.late.drifting() {
                    "still changing beyond two standard errors, so the values at the presets' length are not yet where \
                     the sorting goes"
                } else {
                    "a change not beyond two standard errors"
                }
            )
            .unwrap();
        }
    }
    md.push_str(
        "\n\"Sorted\" means the index's mean lies more than two standard errors (of the mean over samples) from \
         zero; the comparison of `rpy` and `stokes-drag` is by the two means' difference against its standard \
         error.\n\n",
    );
    md
}
