//! Size mixtures: do the large spheres gather at the front, as in dry
//! granular fronts, or the small ones?

use crate::analysis::run::Findings;
use crate::error::{Error, Result};
use crate::measures::side::Part;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::mean_sd;
use crate::reproduce::{preset_name, PAPER_PRESETS_ARE_RANDOM};
use crate::scenes::starters::Mixture;
use crate::scenes::{Reading, Scene, Shape};
use std::fmt::Write as _;

/// Samples per mixture.
pub const SAMPLES: usize = 3;
/// The large spheres' share of the count.
const FRACTION: f64 = 0.2;
/// Size ratios of the top view and of the side view.
const TOP_RATIOS: [f64; 3] = [1.5, 2.0, 3.0];
const SIDE_RATIOS: [f64; 2] = [1.5, 2.0];
/// The side view's pile: spheres, and its legs in small radii for the
/// one-size pile (scaled with the mixture so the area fraction stays).
const SIDE_COUNT: usize = 500;
const SIDE_TRIANGLE: f64 = 90.0;
/// The front band of the top view, in mean radii (segregation.csv's).
const BAND: f64 = 20.0;

/// The mean section of the mixture over one small sphere's.
fn sections(ratio: f64) -> f64 {
    1.0 - FRACTION + FRACTION * ratio * ratio
}

/// The large spheres' share in a band of mean radius `mean` (over all the
/// spheres' mean radius, as segregation.csv has it): the radii are
/// a (1 +- p) or r a (1 +- p), symmetric about their sizes, so a band's
/// mean is 1 + x (r - 1) small radii for a share x, and all the spheres'
/// 1 + f (r - 1).
fn large_share(mean: f64, ratio: f64) -> f64 {
    let small_radii = mean * (1.0 + FRACTION * (ratio - 1.0));
    (small_radii - 1.0) / (ratio - 1.0)
}

/// A run's front band over time: (time in flow times, large share), from
/// its segregation.csv.
fn front_share(r: &Findings, ratio: f64, flow: f64) -> Result<Vec<(f64, f64)>> {
    let path = r.out.join("segregation.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let mut out = vec![];
    for (k, line) in text.lines().skip(1).enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
        let bad = || Error::Data {
            path: path.clone(),
            message: format!(
                "row {}: expected time,from_front_over_a,spheres,mean_radius_over_a",
                k + 2
            ),
        };
        let [t, from, _, mean] = cells[..] else {
            return Err(bad());
        };
        if from == 0.0 {
            out.push((t / flow, large_share(mean, ratio)));
        }
    }
    Ok(out)
}

/// The top view: circle-small with a fifth of its spheres larger.
fn top(ctx: &mut Context, md: &mut String, rows: &mut Vec<Row>) -> Result<()> {
    let base = Scene::preset(&preset_name("circle", "small", Reading::Diameter))?;
    let mut series = vec![];
    for ratio in TOP_RATIOS {
        let mut config = base.config.clone();
        config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM).mixture = Some(Mixture {
            size_ratio: ratio,
            large_fraction: FRACTION,
        });
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let name = format!("circle-small-mix-{ratio}");
        let what = format!(
            "circle-small, {:.0} % of the spheres {ratio} times larger",
            100.0 * FRACTION
        );
        let e = ctx.ensemble(&name, &scene, SAMPLES, &what)?;
        let flow = e.flow_time();
        let per_run: Vec<Vec<(f64, f64)>> = e
            .runs
            .iter()
            .map(|r| front_share(r, ratio, flow))
            .collect::<Result<_>>()?;
        let last = mean_sd(&per_run.iter().map(|s| second_half(s, |p| p.1)).collect::<Vec<_>>());
        rows.push(Row::measured(
            "beyond-mixture",
            format!(
                "large share of the top view's front band (first {BAND:.0} mean radii), second half, ratio {ratio}"
            ),
            ("small", "diameter"),
            last,
            e.runs.len(),
        ));
        let frames = per_run.iter().map(|s| s.len()).min().unwrap_or(0);
        let (mut points, mut errors) = (vec![], vec![]);
        for k in 0..frames {
            let (m, sd) = mean_sd(&per_run.iter().map(|s| s[k].1).collect::<Vec<_>>());
            points.push((per_run[0][k].0, m));
            errors.push(sd);
        }
        series.push(Series::line(format!("size ratio {ratio}"), points).with_errors(errors));
    }
    series.push(Series::line(
        format!("no sorting ({:.0} %)", 100.0 * FRACTION),
        vec![(0.0, FRACTION), (32.0, FRACTION)],
    ));
    ctx.chart(
        "beyond-mixture-top.png",
        &format!("Top view (circle-small): large spheres' share of the front band (first {BAND:.0} mean radii)"),
        "t / (a/U0), a the small radius",
        "large share of the front band",
        &series,
    )?;
    writeln!(
        md,
        "**Top view.** circle-small (2000 spheres of the diameter reading, 32 flow times of the small spheres, `mts`) \
         with {:.0} % of its spheres (the first placed) {TOP_RATIOS:?} times larger, {SAMPLES} samples each. The \
         large spheres' share of the front band (the spheres within {BAND:.0} mean radii of the front, from \
         `segregation.csv`: a band's mean radius is 1 + x (r - 1) small radii for a share x) against time, mean and \
         spread over the samples:\n\n![mixtures, top view](beyond-mixture-top.png)\n",
        100.0 * FRACTION
    )
    .unwrap();
    Ok(())
}

/// The side view: the 500-sphere pile with a fifth of its spheres larger,
/// its triangle grown so its area fraction stays the one-size pile's.
fn side(ctx: &mut Context, md: &mut String, rows: &mut Vec<Row>) -> Result<()> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let mut series = vec![];
    for ratio in SIDE_RATIOS {
        let legs = SIDE_TRIANGLE * sections(ratio).sqrt();
        let mut config = base.config.clone();
        config.initial.set_random(
            SIDE_COUNT,
            Shape::Triangle {
                triangle_base: legs
                    * if config.units.reduced {
                        1.0
                    } else {
                        config.initial.radius
                    },
                triangle_height: legs
                    * if config.units.reduced {
                        1.0
                    } else {
                        config.initial.radius
                    },
            },
        );
        config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM).mixture = Some(Mixture {
            size_ratio: ratio,
            large_fraction: FRACTION,
        });
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let name = format!("side-mix-{ratio}");
        let what = format!(
            "side-small-radius, {SIDE_COUNT} spheres in {legs:.0} radii, {:.0} % of them {ratio} times larger",
            100.0 * FRACTION
        );
        let e = ctx.ensemble(&name, &scene, SAMPLES, &what)?;
        let shares = head_and_tail(&e, ratio)?;
        for (k, part) in ["head", "tail"].iter().enumerate() {
            let v = mean_sd(&shares.iter().map(|s| second_half(s, |p| p.1[k])).collect::<Vec<_>>());
            rows.push(Row::measured(
                "beyond-mixture",
                format!("large share of the side view's {part}, second half, ratio {ratio}"),
                ("small", "radius"),
                v,
                e.runs.len(),
            ));
        }
        let frames = shares.iter().map(|s| s.len()).min().unwrap_or(0);
        for (k, part) in ["head", "tail"].iter().enumerate() {
            let (mut points, mut errors) = (vec![], vec![]);
            for f in 0..frames {
                let (m, sd) = mean_sd(&shares.iter().map(|s| s[f].1[k]).collect::<Vec<_>>());
                points.push((shares[0][f].0, m));
                errors.push(sd);
            }
            series.push(Series::line(format!("{part}, size ratio {ratio}"), points).with_errors(errors));
        }
        ctx.copy(
            &e.dirs[0].join("analysis/side-pile.png"),
            &format!("beyond-{name}-pile.png"),
        )?;
    }
    series.push(Series::line(
        format!("no sorting ({:.0} %)", 100.0 * FRACTION),
        vec![(0.0, FRACTION), (36.0, FRACTION)],
    ));
    ctx.chart(
        "beyond-mixture-side.png",
        "Side view (500-sphere pile): large spheres' share of the head and of the tail",
        "t / (a/U0), a the small radius",
        "large share",
        &series,
    )?;
    writeln!(
        md,
        "**Side view.** The {SIDE_COUNT}-sphere pile of the report's hydrodynamics section (side-small-radius, `rpy`, \
         36 flow times, `implicit` at 0.1), {:.0} % of its spheres {SIDE_RATIOS:?} times larger, its triangle's legs \
         grown by the square root of the mixture's mean section so that its area fraction stays the one-size pile's, \
         {SAMPLES} samples each. The large spheres' share of the head and of the tail (the side view's parts, \
         `src/measures/side/`), mean and spread over the samples:\n\n![mixtures, side view](beyond-mixture-side.png)\n\n\
         Sample 1 of ratio 2, its pile at true aspect:\n\n![mixture pile](beyond-side-mix-2-pile.png)\n",
        100.0 * FRACTION
    )
    .unwrap();
    Ok(())
}

/// Per frame: time in flow times, and the large spheres' share of the
/// head and of the tail.
type Shares = Vec<(f64, [f64; 2])>;

/// Each run's (time in flow times, [large share of the head, of the tail])
/// over its frames with a pile; a sphere is large above the geometric
/// mean of the two sizes.
fn head_and_tail(e: &Ensemble, ratio: f64) -> Result<Vec<Shares>> {
    let flow = e.flow_time();
    let mut all = vec![];
    for (k, r) in e.runs.iter().enumerate() {
        // The run's radii: its scene with its seed.
        let mut config = e.scene.config.clone();
        config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM).seed = 1 + k as u64;
        let scene = Scene::from_config(config, &e.scene.source, &e.scene.base)?;
        let threshold = scene.config.initial.radius * ratio.sqrt();
        let radius = &scene.initial.radius;
        let share = |parts: &[Part], part: Part| {
            let (mut large, mut all) = (0usize, 0usize);
            for (p, r) in parts.iter().zip(radius) {
                if *p == part {
                    all += 1;
                    large += usize::from(*r > threshold);
                }
            }
            if all == 0 {
                f64::NAN
            } else {
                large as f64 / all as f64
            }
        };
        all.push(
            r.side
                .iter()
                .map(|s| {
                    (
                        s.time / flow,
                        [share(&s.pile.parts, Part::Head), share(&s.pile.parts, Part::Tail)],
                    )
                })
                .collect(),
        );
    }
    Ok(all)
}

/// The mean of `value` over the second half of a series of (time, ...)
/// (NaN values left out).
fn second_half<T>(series: &[(f64, T)], value: impl Fn(&(f64, T)) -> f64) -> f64 {
    let end = series.last().map_or(0.0, |p| p.0);
    let v: Vec<f64> = series
        .iter()
        .filter(|p| p.0 >= 0.5 * end * (1.0 - 1e-12))
        .map(value)
        .filter(|v| v.is_finite())
        .collect();
    mean_sd(&v).0
}

/// The section.
pub fn section(ctx: &mut Context) -> Result<String> {
    let mut md = String::from(
        "## 2. Size mixtures: which spheres lead?\n\n\
         **Question.** Dry granular fronts collect the large particles. Do these overdamped fronts, where a larger \
         sphere also falls faster on its own (its Stokes speed grows as a^2), sort by size, and which way?\n\n",
    );
    let mut rows = vec![];
    top(ctx, &mut md, &mut rows)?;
    side(ctx, &mut md, &mut rows)?;
    md.push_str(
        "\nEach run's mean over its second half (16 to 32 flow times in the top view, 18 to 36 in the side view), then \
         the mean and spread over the samples:\n\n",
    );
    md.push_str(&table(&rows));
    md.push_str(&answer(&rows));
    ctx.rows.extend(rows);
    Ok(md)
}

/// The answer, from the second halves' shares against the mixture's own.
fn answer(rows: &[Row]) -> String {
    let mut md = String::from("\n**Answer.** ");
    let sorted = |r: &Row| (r.ours - FRACTION) > 2.0 * r.spread.max(0.0) && r.ours > FRACTION;
    let front: Vec<&Row> = rows.iter().filter(|r| r.quantity.contains("front band")).collect();
    let heads: Vec<&Row> = rows.iter().filter(|r| r.quantity.contains("'s head")).collect();
    write!(
        md,
        "In the top view the front band holds {} large spheres where the mixture holds {:.0} % ({}); ",
        front
            .iter()
            .map(|r| format!("{} +- {}", number(r.ours), number(r.spread)))
            .collect::<Vec<_>>()
            .join(", "),
        100.0 * FRACTION,
        if front.iter().all(|r| sorted(r)) {
            "more, beyond two spreads, at every ratio: the front collects the large spheres"
        } else if front.iter().any(|r| sorted(r)) {
            "more beyond two spreads only at some ratios"
        } else {
            "not more beyond two spreads: no sorting shown by these runs"
        }
    )
    .unwrap();
    write!(
        md,
        "in the side view the head holds {} ({}). ",
        heads
            .iter()
            .map(|r| format!("{} +- {}", number(r.ours), number(r.spread)))
            .collect::<Vec<_>>()
            .join(", "),
        if heads.iter().all(|r| sorted(r)) {
            "more than the mixture at every ratio: the head collects the large spheres"
        } else {
            "not clearly more than the mixture at every ratio"
        }
    )
    .unwrap();
    md.push_str(
        "How the sorting depends on the size ratio is read from the rows above; with 3 samples per ratio, a \
         dependence smaller than the spreads is not settled by these runs.\n",
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A band as mixed as the whole (its mean radius the whole's) holds
    /// the mixture's share of large spheres; one of large spheres only
    /// holds all, one of small spheres none.
    #[test]
    fn the_large_share_follows_from_a_bands_mean_radius() {
        for ratio in [1.5, 2.0, 3.0] {
            let whole = 1.0 + FRACTION * (ratio - 1.0);
            assert!((large_share(1.0, ratio) - FRACTION).abs() < 1e-12);
            assert!((large_share(ratio / whole, ratio) - 1.0).abs() < 1e-12);
            assert!(large_share(1.0 / whole, ratio).abs() < 1e-12);
        }
    }
}
