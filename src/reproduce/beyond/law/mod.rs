//! What sets the head count and size of the linear starter: the band's
//! length and thickness in radii, and alpha, each over a decade or more.

use crate::analysis::run::Findings;
use crate::error::Result;
use crate::measures::heads::{MIN_SPHERES, PROMINENCE};
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{fit, mean_sd, second_half, Fit};
use crate::reproduce::{preset_name, PAPER_PRESETS_ARE_RANDOM};
use crate::scenes::{Reading, Scene, Shape};
use std::fmt::Write as _;

/// Samples per point.
pub const SAMPLES: usize = 3;
/// The band's length over the preset's at the preset's thickness (its
/// sphere count in proportion, so the area fraction stays).
mod answer;
use answer::{answer, Facts};

const LENGTHS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];
/// The band's thickness over the preset's at the preset's length.
const THICKNESSES: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];
/// alpha over the preset's (the springs softer), at the preset's band.
const ALPHAS: [f64; 3] = [1.0, 10.0, 100.0];

/// One run's point: band length and thickness (radii), alpha, and its
/// heads over the second half: mean count, mean width and thickness (radii).
#[derive(Debug, Clone, Copy)]
struct Point {
    length: f64,
    thickness: f64,
    alpha: f64,
    count: f64,
    width: f64,
    depth: f64,
}

/// The preset's band: length and thickness in radii and its sphere count.
pub(super) fn band(base: &Scene) -> (f64, f64, usize) {
    let r = base.config.initial.random().expect(PAPER_PRESETS_ARE_RANDOM);
    let a = base.config.initial.radius;
    let k = if base.config.units.reduced { 1.0 } else { 1.0 / a };
    match r.shape {
        Shape::Line {
            band_length,
            band_thickness,
        } => (band_length * k, band_thickness * k, r.count),
        _ => panic!("{}: the linear starter's preset is not a band", base.source.display()),
    }
}

/// The heads of a run's second half: mean count, width and thickness in
/// radii (NaN without heads).
fn late_heads(r: &Findings) -> (f64, f64, f64) {
    let late: Vec<_> = second_half(&r.heads, |h| h.0).collect();
    let counts: Vec<f64> = late.iter().map(|(_, h)| h.len() as f64).collect();
    let widths: Vec<f64> = late
        .iter()
        .flat_map(|(_, h)| h.iter().map(|x| x.width / r.radius))
        .collect();
    let depths: Vec<f64> = late
        .iter()
        .flat_map(|(_, h)| h.iter().map(|x| x.thickness / r.radius))
        .collect();
    (mean_sd(&counts).0, mean_sd(&widths).0, mean_sd(&depths).0)
}

/// The runs of one point: the preset's band times (`fl`, `fw`), alpha
/// times `fa`.
fn point(ctx: &mut Context, base: &Scene, size: &str, fl: f64, fw: f64, fa: f64) -> Result<Vec<Point>> {
    let (l0, w0, n0) = band(base);
    let (l, w) = (l0 * fl, w0 * fw);
    let n = (n0 as f64 * fl * fw).round() as usize;
    let alpha0 = base.physics.alpha(base.config.initial.radius);
    let e: Ensemble = if (fl, fw, fa) == (1.0, 1.0, 1.0) {
        ctx.preset(&preset_name("line", size, Reading::Diameter), SAMPLES)?
    } else {
        let mut config = base.config.clone();
        let a = config.initial.radius;
        let si = if config.units.reduced { 1.0 } else { a };
        config.initial.set_random(
            n,
            Shape::Line {
                band_length: l * si,
                band_thickness: w * si,
            },
        );
        if fa != 1.0 {
            config.contact.stiffness = None;
            config.contact.alpha = Some(alpha0 * fa);
        }
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        // The names the report's scaling section gives the same runs.
        let name = if fa == 1.0 {
            format!("line-{size}-L{l:.0}-N{n}")
        } else {
            format!("line-{size}-alpha-{:.1e}", alpha0 * fa)
        };
        let what = format!(
            "line-{size} with L = {l:.0} a, N = {n}, band {w:.0} a thick, alpha = {:.2e}",
            alpha0 * fa
        );
        ctx.ensemble(&name, &scene, SAMPLES, &what)?
    };
    if fw < 1.0 {
        ctx.copy(
            &e.dirs[0].join("analysis/heads-last.png"),
            &format!("beyond-law-W{w:.0}-heads.png"),
        )?;
    }
    Ok(e.runs
        .iter()
        .map(|r| {
            let (count, width, depth) = late_heads(r);
            Point {
                length: l,
                thickness: w,
                alpha: alpha0 * fa,
                count,
                width,
                depth,
            }
        })
        .collect())
}

/// The fit of log(y) against log(x) over the points `pick` gives.
fn power_fit(points: &[Point], pick: impl Fn(&Point) -> Option<(f64, f64)>) -> Fit {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| {
            pick(p)
                .filter(|(x, y)| *x > 0.0 && *y > 0.0)
                .map(|(x, y)| (x.ln(), y.ln()))
        })
        .collect();
    fit(&pts)
}

/// The section: the head count and width against the band's length,
/// thickness and alpha, fitted as powers.
pub fn section(ctx: &mut Context) -> Result<String> {
    let size = "small";
    let base = Scene::preset(&preset_name("line", size, Reading::Diameter))?;
    let (l0, w0, n0) = band(&base);
    let alpha0 = base.physics.alpha(base.config.initial.radius);
    let mut points = vec![];
    for fl in LENGTHS {
        points.extend(point(ctx, &base, size, fl, 1.0, 1.0)?);
    }
    for fw in THICKNESSES.into_iter().filter(|&f| f != 1.0) {
        points.extend(point(ctx, &base, size, 1.0, fw, 1.0)?);
    }
    for fa in ALPHAS.into_iter().filter(|&f| f != 1.0) {
        points.extend(point(ctx, &base, size, 1.0, 1.0, fa)?);
    }
    let base_alpha = |p: &Point| (p.alpha / alpha0 - 1.0).abs() < 1e-9;
    let (thick, long) = (
        |p: &Point| (p.thickness - w0).abs() < 1e-6 * w0,
        |p: &Point| (p.length - l0).abs() < 1e-6 * l0,
    );
    // The three sweeps: L at the preset's W and alpha, W at its L and
    // alpha, alpha at its band.
    let at_w0 = |p: &Point| thick(p) && base_alpha(p);
    let at_l0 = |p: &Point| long(p) && base_alpha(p);
    let at_band = |p: &Point| thick(p) && long(p);
    let count_l = power_fit(&points, |p| at_w0(p).then_some((p.length, p.count)));
    let count_w = power_fit(&points, |p| at_l0(p).then_some((p.thickness, p.count)));
    // The preset's band and thicker ones: where a spacing set by the
    // thickness would show.
    let count_thick = power_fit(&points, |p| {
        (at_l0(p) && p.thickness >= w0 * (1.0 - 1e-9)).then_some((p.thickness, p.count))
    });
    let count_a = power_fit(&points, |p| at_band(p).then_some((p.alpha, p.count)));
    let width_l = power_fit(&points, |p| at_w0(p).then_some((p.length, p.width)));
    let width_w = power_fit(&points, |p| at_l0(p).then_some((p.thickness, p.width)));
    let width_a = power_fit(&points, |p| at_band(p).then_some((p.alpha, p.width)));
    let samples = |pick: &dyn Fn(&Point) -> bool| points.iter().filter(|p| pick(p)).count();
    let fitted = |quantity: &str, f: &Fit, n: usize| {
        Row::measured("beyond-law", quantity, (size, "diameter"), (f.slope, f.slope_se), n)
    };
    let rows = vec![
        fitted(
            "exponent of the head count in L/a (band thickness fixed)",
            &count_l,
            samples(&at_w0),
        ),
        fitted(
            "exponent of the head count in the band thickness (L fixed)",
            &count_w,
            samples(&at_l0),
        ),
        fitted(
            &format!("exponent of the head count in the band thickness, W >= {w0:.0} a (L fixed)"),
            &count_thick,
            samples(&|p| at_l0(p) && p.thickness >= w0 * (1.0 - 1e-9)),
        ),
        fitted(
            "exponent of the head count in alpha (band fixed)",
            &count_a,
            samples(&at_band),
        ),
        fitted("exponent of the head width in L/a", &width_l, samples(&at_w0)),
        fitted(
            "exponent of the head width in the band thickness",
            &width_w,
            samples(&at_l0),
        ),
        fitted("exponent of the head width in alpha", &width_a, samples(&at_band)),
    ];
    let mut md = question((l0, w0, n0), alpha0);
    md.push_str(&table(&rows));
    let (point_rows, spacing) = per_point(&points, size, (l0, w0, n0));
    md.push_str("\nThe head count at each point (mean and spread over its samples):\n\n");
    md.push_str(&table(&point_rows));
    md.push_str("\nThe heads' spacing, width and thickness at each point (mean and spread over all heads of the second halves):\n");
    md.push_str(&spacing);
    ctx.rows.extend(point_rows);
    let (spacing, per_thickness) = spacings(&points, (l0, w0), &at_w0, &at_l0);
    let facts = Facts {
        count_l,
        count_thick,
        count_a,
        width_w,
        width_a,
        w0,
        spacing,
        per_thickness,
        thinnest: THICKNESSES[0] * w0,
    };
    md.push_str(&answer(&facts));
    charts(ctx, &points, w0, at_w0, at_l0)?;
    md.push_str("\n![head count against band length](beyond-law-length.png)\n\n![head count and width against band thickness](beyond-law-thickness.png)\n\n");
    for f in THICKNESSES.iter().filter(|&&f| f < 1.0) {
        let w = w0 * f;
        writeln!(md, "The band {w:.0} a thick, sample 1, last frame, the heads the criterion found outlined:\n\n![W = {w:.0} a](beyond-law-W{w:.0}-heads.png)\n").unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}

/// The heads' spacing L / count: at the shortest and longest band (at the
/// preset's thickness, `at_w0`) and at each thickness (`at_l0`).
fn spacings(
    points: &[Point],
    (l0, w0): (f64, f64),
    at_w0: &dyn Fn(&Point) -> bool,
    at_l0: &dyn Fn(&Point) -> bool,
) -> ([(f64, f64); 2], Vec<(f64, f64)>) {
    let spacing_at = |pick: &dyn Fn(&Point) -> bool| {
        let at: Vec<&Point> = points.iter().filter(|p| pick(p)).collect();
        let c = mean_sd(&at.iter().map(|p| p.count).collect::<Vec<_>>()).0;
        at.first().map_or(f64::NAN, |p| p.length / c)
    };
    let at_length = |f: f64| {
        (
            l0 * f,
            spacing_at(&|p| at_w0(p) && (p.length - l0 * f).abs() < 1e-6 * l0),
        )
    };
    let per_thickness = THICKNESSES
        .iter()
        .map(|f| {
            (
                w0 * f,
                spacing_at(&|p| at_l0(p) && (p.thickness - w0 * f).abs() < 1e-6 * w0),
            )
        })
        .collect();
    ([at_length(LENGTHS[0]), at_length(LENGTHS[4])], per_thickness)
}

/// The section's question and runs, before its fits.
fn question((l0, w0, n0): (f64, f64, usize), alpha0: f64) -> String {
    let start = super::Question::Law.start();
    format!(
        "{start}\n\
         **Question.** The paper leaves open what sets the mean head size. In the overdamped model with linear springs \
         the only dimensionless group besides the geometry is alpha = F_g / (k a): viscosity, the density difference \
         and g act through alpha and the flow time alone, and so does the slope angle in the top view through the \
         along-slope weight (tests `viscosity_density_and_g_act_only_through_alpha_and_the_flow_time` and \
         `the_slope_angle_acts_through_the_along_slope_weight` in `tests/paper.rs`: equal to the bit, and to 1e-11 \
         radii). What is left: the band's length L and thickness W in radii (with the area fraction fixed, the sphere \
         count N is proportional to L W) and alpha.\n\n\
         **Runs.** The linear starter of the paper's small spheres (diameter reading: L = {l0:.0} a, W = {w0:.0} a, \
         N = {n0}, alpha = {alpha0:.2e}), {SAMPLES} samples per point, 32 flow times each (`mts`, the preset's \
         setting): L times {LENGTHS:?} at W fixed (N in proportion), W times {THICKNESSES:?} at L fixed, alpha times \
         {ALPHAS:?} (softer springs) at the preset's band. Counts, widths and thicknesses are the means over each \
         run's second half (16 to 32 flow times), as the paper's report section measures them.\n\n\
         **Fits.** Powers, fitted in logarithms over the runs (errors: standard errors of the fit):\n\n"
    )
}

/// The head count at each point of the plan as rows, and a table of the
/// heads' spacing, width and thickness there.
fn per_point(points: &[Point], size: &str, (l0, w0, n0): (f64, f64, usize)) -> (Vec<Row>, String) {
    let mut point_rows = vec![];
    let mut spacing = String::from(
        "\n| L / a | W / a | N | alpha | L / heads (a) | head width / a | head thickness / a |\n|---|---|---|---|---|---|---|\n",
    );
    let mut keys: Vec<(f64, f64, f64)> = vec![];
    for p in points {
        if !keys.contains(&(p.length, p.thickness, p.alpha)) {
            keys.push((p.length, p.thickness, p.alpha));
        }
    }
    for &(l, w, alpha) in &keys {
        let at: Vec<&Point> = points
            .iter()
            .filter(|p| (p.length, p.thickness, p.alpha) == (l, w, alpha))
            .collect();
        let stat = |f: &dyn Fn(&Point) -> f64| mean_sd(&at.iter().map(|p| f(p)).collect::<Vec<_>>());
        let (c, cs) = stat(&|p| p.count);
        let (wd, wds) = stat(&|p| p.width);
        let (d, ds) = stat(&|p| p.depth);
        let n = (n0 as f64 * (l / l0) * (w / w0)).round();
        writeln!(
            spacing,
            "| {l:.0} | {w:.0} | {n:.0} | {alpha:.2e} | {} | {} +- {} | {} +- {} |",
            number(l / c),
            number(wd),
            number(wds),
            number(d),
            number(ds)
        )
        .unwrap();
        point_rows.push(Row::measured(
            "beyond-law",
            format!("heads (second half) at L/a = {l:.0}, W/a = {w:.0}, alpha = {alpha:.2e}"),
            (size, "diameter"),
            (c, cs),
            at.len(),
        ));
    }
    (point_rows, spacing)
}

/// The count against L at W fixed, and the count and width against W at L
/// fixed, on logarithmic axes with their fits.
fn charts(
    ctx: &Context,
    points: &[Point],
    w0: f64,
    at_w0: impl Fn(&Point) -> bool,
    at_l0: impl Fn(&Point) -> bool,
) -> Result<()> {
    let by_l: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| at_w0(p))
        .map(|p| (p.length, p.count))
        .collect();
    let by_w: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| at_l0(p))
        .map(|p| (p.thickness, p.count))
        .collect();
    // The count's fit from the preset's thickness up, where the law is
    // tested (below it the criterion misses thin fingers).
    let thick_w: Vec<(f64, f64)> = by_w.iter().filter(|p| p.0 >= w0 * (1.0 - 1e-9)).cloned().collect();
    let width_w: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| at_l0(p))
        .map(|p| (p.thickness, p.width))
        .collect();
    let power = |label: &str, pts: &[(f64, f64)]| {
        let logs: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| p.0 > 0.0 && p.1 > 0.0)
            .map(|p| (p.0.ln(), p.1.ln()))
            .collect();
        let f = fit(&logs);
        let (x0, x1) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.min(p.0), m.1.max(p.0)));
        Series::line(
            format!("{label} fit: exponent {} (+-{})", number(f.slope), number(f.slope_se)),
            vec![
                (x0, (f.intercept + f.slope * x0.ln()).exp()),
                (x1, (f.intercept + f.slope * x1.ln()).exp()),
            ],
        )
    };
    ctx.log_chart(
        "beyond-law-length.png",
        "Linear starter (small, diameter reading): head count against band length, thickness fixed",
        "L / a",
        "heads (second half)",
        &[Series::markers("runs", by_l.clone()), power("count", &by_l)],
    )?;
    ctx.log_chart(
        "beyond-law-thickness.png",
        "Linear starter (small, diameter reading): heads against band thickness, length fixed",
        "W / a",
        "heads (second half); head width / a",
        &[
            Series::markers("head count, runs", by_w.clone()),
            power(&format!("count from W = {w0:.0} a"), &thick_w),
            Series::markers("head width / a, runs", width_w.clone()),
            power("width", &width_w),
        ],
    )
}
