//! What sets the head count of the linear starter (beyond the paper).

use super::{late_count, row};
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Planned};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{fit, mean_sd, Fit};
use crate::reproduce::{preset_name, Plan, PAPER_PRESETS_ARE_RANDOM};
use crate::scenes::{Reading, Scene, Shape};
use std::fmt::Write as _;

/// Samples per point of the plan.
const SAMPLES: usize = 3;
/// The plan, (L / L0, N / N0): the band's thickness follows so that the
/// area fraction stays.
const PLAN: [(f64, f64); 5] = [(0.5, 1.0), (1.0, 1.0), (2.0, 1.0), (1.0, 0.5), (1.0, 2.0)];

/// (L/a, N, heads) of each run.
type Point = (f64, f64, f64);

/// The preset's band the plan varies: length and thickness in radii, and
/// its sphere count.
fn band(base: &Scene) -> (f64, f64, usize) {
    let r = base.config.initial.random().expect(PAPER_PRESETS_ARE_RANDOM);
    match r.shape {
        Shape::Line {
            band_length,
            band_thickness,
        } => (band_length, band_thickness, r.count),
        _ => panic!("{}: the linear starter's preset is not a band", base.source.display()),
    }
}

/// The head count against the band's length in radii L/a and the sphere
/// count N (diameter reading, small spheres, the band's area fraction
/// kept): the paper lists what sets the head size as an open question.
pub fn scaling(ctx: &mut Context) -> Result<String> {
    let Some(&(size, _)) = ctx.plan.sizes().collect::<Vec<_>>().first() else {
        return Ok(String::new());
    };
    let base = Scene::preset(&preset_name("line", size, Reading::Diameter))?;
    let (l0, _, n0) = band(&base);
    let points = runs(ctx, &base)?;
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
    let (text, point_rows) = plan_points(&points, &base, size);
    md.push_str(&text);
    ctx.rows.extend(point_rows);
    charts(ctx, size, &base, &points, &by_l, &by_n)?;
    md.push_str("\n![scaling with length](scaling-length.png)\n\n![scaling with count](scaling-count.png)\n\n");
    ctx.rows.extend(rows);
    Ok(md)
}

/// The ensembles of the plan for the first of `plan`'s sizes, [`SAMPLES`]
/// runs at each point, with the point (L / L0, N / N0).
pub(crate) fn planned(plan: &Plan) -> Result<Vec<((f64, f64), Planned)>> {
    let Some((size, _)) = plan.sizes().next() else {
        return Ok(vec![]);
    };
    let preset = preset_name("line", size, Reading::Diameter);
    let base = Scene::preset(&preset)?;
    let (l0, w0, n0) = band(&base);
    let mut out = vec![];
    for (fl, fnn) in PLAN {
        // The preset itself is the middle of the plan: reuse its runs.
        if (fl, fnn) == (1.0, 1.0) {
            out.push(((fl, fnn), Planned::preset(&preset, SAMPLES)?));
            continue;
        }
        let mut config = base.config.clone();
        let n = (n0 as f64 * fnn) as usize;
        config.initial.set_random(
            n,
            Shape::Line {
                band_length: l0 * fl,
                band_thickness: w0 * fnn / fl,
            },
        );
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let what = format!(
            "line-{size} with L = {:.0} a, N = {n}, band {:.0} a thick",
            l0 * fl,
            w0 * fnn / fl
        );
        let name = format!("line-{size}-L{:.0}-N{n}", l0 * fl);
        out.push((
            (fl, fnn),
            Planned {
                name,
                scene,
                samples: SAMPLES,
                what,
            },
        ));
    }
    Ok(out)
}

/// The runs of the plan, [`SAMPLES`] at each point.
fn runs(ctx: &mut Context, base: &Scene) -> Result<Vec<Point>> {
    let (l0, _, n0) = band(base);
    let mut points = vec![];
    for ((fl, fnn), p) in planned(ctx.plan)? {
        let e = ctx.planned(&p)?;
        for r in &e.runs {
            points.push((l0 * fl, (n0 as f64 * fnn), late_count(r)));
        }
    }
    Ok(points)
}

/// The mean count at each point of the plan, as rows and as the heads'
/// spacing, so a reader sees where a power law holds and where it does
/// not.
fn plan_points(points: &[Point], base: &Scene, size: &str) -> (String, Vec<Row>) {
    let (l0, w0, n0) = band(base);
    let mut spacing =
        String::from("\n| L / a | N | band thickness / a | band length per head / a |\n|---|---|---|---|\n");
    let mut point_rows = vec![];
    let mut at = vec![];
    for &(fl, fnn) in &PLAN {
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
    let mut md = String::from("\nThe count at each point of the plan, and the heads' spacing:\n\n");
    md.push_str(&table(&point_rows));
    md.push_str(&spacing);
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
    (md, point_rows)
}

/// The count against L at the preset's N and against N at its L, on
/// logarithmic axes, with the power-law fits.
fn charts(ctx: &Context, size: &str, base: &Scene, points: &[Point], by_l: &Fit, by_n: &Fit) -> Result<()> {
    let (l0, _, n0) = band(base);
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
                by_l,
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
                by_n,
                &at_l,
            ),
        ],
    )
}
