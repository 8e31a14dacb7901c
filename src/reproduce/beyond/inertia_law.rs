//! The linear starter's head-count law with inertia: the count against
//! the band's length at finite Stokes number beside the overdamped model
//! (section 1's law, fitted per Stokes number; the counts at one length
//! are `inertia_top.rs`'s).

use super::inertia::{label, tag};
use super::inertia_top::{ensemble_name, line_scene, line_what, onset, scene, LINE_SHARE};
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::{number, table, Row};
use crate::reproduce::stats::{fit, mean_sd, Fit};
use crate::reproduce::top::late_count;
use std::fmt::Write as _;

/// The figure of this part's rows in `results.csv`.
pub(super) const FIGURE: &str = "beyond-inertia-law";
/// Samples per point.
const SAMPLES: usize = 5;
/// The band's length over `line-small`'s (its spheres in proportion); the
/// top-view part's share among them, so its runs are these.
const SHARES: [f64; 3] = [0.25, LINE_SHARE, 1.0];
/// The Stokes numbers (0: overdamped); `LEFT_OUT` is not run: there the
/// front is still near free fall from rest at the run's end.
const ST: [f64; 3] = [0.0, 0.1, 1.0];
const LEFT_OUT: f64 = 10.0;

/// The ensemble's name: the top-view part's at its share.
fn name(share: f64, st: f64, length: f64) -> String {
    if share == LINE_SHARE {
        ensemble_name("line", st)
    } else {
        format!("beyond-inertia-law-L{length:.0}-{}", tag(st))
    }
}

/// One Stokes number's points: per length (radii), each run's late count
/// and when its first new head formed (flow times; NaN if none did).
struct Law {
    st: f64,
    counts: Vec<(f64, Vec<f64>)>,
    onsets: Vec<Vec<f64>>,
    fit: Fit,
}

fn run_law(ctx: &mut Context, st: f64) -> Result<Law> {
    let (mut counts, mut onsets) = (vec![], vec![]);
    for share in SHARES {
        let base = line_scene(share)?;
        let (l, _, _) = super::law::band(&base);
        let e: Ensemble = ctx.ensemble(&name(share, st, l), &scene(base, st)?, SAMPLES, &line_what(share, st))?;
        counts.push((l, e.runs.iter().map(late_count).collect::<Vec<f64>>()));
        let flow = e.flow_time();
        onsets.push(e.runs.iter().map(|r| onset(r) / flow).collect());
    }
    let logs: Vec<(f64, f64)> = counts
        .iter()
        .flat_map(|(l, c)| c.iter().filter(|&&c| c > 0.0).map(move |c| (l.ln(), c.ln())))
        .collect();
    Ok(Law {
        st,
        counts,
        onsets,
        fit: fit(&logs),
    })
}

/// The part: the count against the length at each St, fitted as a power,
/// its rows, a chart and the answer.
pub fn section(ctx: &mut Context) -> Result<String> {
    let full = line_scene(1.0)?;
    let (l0, w, n0) = super::law::band(&full);
    let flows = if full.config.units.reduced {
        full.config.run.t_end
    } else {
        full.config.run.t_end / full.flow_time()
    };
    let mut md = format!(
        "{}\n**Question.** Section 1 finds the overdamped line's head count close to proportional to its length. \
         Does that law hold with inertia?\n\n\
         **Runs.** `line-small` ({n0} spheres, L = {} a, W = {} a) at {} of its length (the spheres in proportion, \
         the thickness and area fraction kept), {SAMPLES} samples (seeds 1-{SAMPLES}) per length and St, set up as \
         the part above (its runs at {} of the length are these): overdamped and at St = {}. St = {} is left \
         out: free fall from rest, (t U0 / a)^2 / (2 St), carries the front only {} a in the {} flow times (the \
         part above has it near that), too short for heads to form. Each run's mean count over \
         its second half; the exponent is the least-squares slope of log count against log L over the runs, with \
         its standard error; the first new head's time where every sample formed one.\n\n",
        super::Question::InertiaLaw.start(),
        number(l0),
        number(w),
        SHARES.map(number).join(", "),
        number(LINE_SHARE),
        ST[1..].iter().map(|&s| number(s)).collect::<Vec<_>>().join(" and "),
        number(LEFT_OUT),
        number(flows * flows / (2.0 * LEFT_OUT)),
        number(flows),
    );
    let mut laws = vec![];
    for st in ST {
        laws.push(run_law(ctx, st)?);
    }
    let mut rows = vec![];
    for law in &laws {
        let reading = format!("line, {}", label(law.st));
        for ((l, c), t) in law.counts.iter().zip(&law.onsets) {
            rows.push(Row::measured(
                FIGURE,
                format!("head count (second half), L = {l:.0} a"),
                ("small", &reading),
                mean_sd(c),
                c.len(),
            ));
            let first = mean_sd(t);
            if first.0.is_finite() {
                rows.push(Row::measured(
                    FIGURE,
                    format!("first new head, t U0 / a, L = {l:.0} a"),
                    ("small", &reading),
                    first,
                    t.len(),
                ));
            }
        }
        rows.push(Row::measured(
            FIGURE,
            "exponent of the head count in L/a",
            ("small", &reading),
            (law.fit.slope, law.fit.slope_se),
            law.fit.points,
        ));
    }
    md.push_str(&table(&rows));
    md.push_str(&answer(&laws, flows));
    chart(ctx, &laws)?;
    md.push_str("\n![head count against the band's length](beyond-inertia-law.png)\n");
    ctx.rows.extend(rows);
    Ok(md)
}

/// Mean and spread per length, each St a series, on logarithmic axes.
fn chart(ctx: &Context, laws: &[Law]) -> Result<()> {
    let series: Vec<Series> = laws
        .iter()
        .map(|law| {
            let (points, errors): (Vec<_>, Vec<_>) = law
                .counts
                .iter()
                .map(|(l, c)| {
                    let (m, sd) = mean_sd(c);
                    ((*l, m), sd)
                })
                .unzip();
            Series::line(format!("{}: exponent {}", label(law.st), number(law.fit.slope)), points).with_errors(errors)
        })
        .collect();
    ctx.log_chart(
        "beyond-inertia-law.png",
        &format!("The line's head count against its length (mean and SD of {SAMPLES} samples)"),
        "L / a",
        "heads (second half)",
        &series,
    )
}

/// The answer in words: each St's exponent against the overdamped one,
/// its counts against the overdamped counts length by length, and when
/// its first heads came, then a verdict per St.
fn answer(laws: &[Law], flows: f64) -> String {
    let od = &laws[0];
    let mut md = format!(
        "\n**Answer.** Overdamped, the count goes as L^{} +- {} over these lengths. ",
        number(od.fit.slope),
        number(od.fit.slope_se)
    );
    for law in &laws[1..] {
        let (b, se) = (law.fit.slope, law.fit.slope_se);
        let bar = 2.0 * (se * se + od.fit.slope_se * od.fit.slope_se).sqrt();
        let same = (b - od.fit.slope).abs() <= bar;
        let mut near = true;
        let each: Vec<String> = law
            .counts
            .iter()
            .zip(&od.counts)
            .map(|((l, c), (_, c0))| {
                let ((m, s), (m0, s0)) = (mean_sd(c), mean_sd(c0));
                let within = (m - m0).abs() <= 2.0 * (s * s + s0 * s0).sqrt();
                near &= within;
                format!(
                    "{} against {} at L = {l:.0} a ({})",
                    number(m),
                    number(m0),
                    if within { "within two spreads" } else { "apart" }
                )
            })
            .collect();
        // The latest length's first head: the run's time left to the law.
        let first = law.onsets.iter().map(|t| mean_sd(t).0).fold(f64::NAN, f64::max);
        let verdict = match (same, near) {
            (true, true) => "the line keeps the overdamped law, its exponent and its counts alike".to_string(),
            (true, false) => "the count keeps its power of the length, not its overdamped counts".to_string(),
            // Heads after the second half began: its count is read before them.
            (false, _) if first > 0.5 * flows => format!(
                "the count over the second half is read mostly before the heads formed (they came after flow time \
                 {}), so runs of {} flow times do not measure its law; a longer run would",
                number(0.5 * flows),
                number(flows)
            ),
            (false, _) => format!(
                "the count's power of the length is not the overdamped one: {}",
                number(b)
            ),
        };
        write!(
            md,
            "At {} the exponent is {} +- {}, {} the overdamped one (two standard errors combined: {}); its counts: \
             {}; its first new heads came by {} of the {} flow times (the latest of the lengths' means). So at {} {}. ",
            label(law.st),
            number(b),
            number(se),
            if same { "within" } else { "beyond" },
            number(bar),
            each.join(", "),
            number(first),
            number(flows),
            label(law.st),
            verdict,
        )
        .unwrap();
    }
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_top_views_length_reads_its_runs_and_the_others_are_the_laws() {
        assert_eq!(name(LINE_SHARE, 1.0, 350.0), "beyond-inertia-top-line-st1.000");
        assert_eq!(name(LINE_SHARE, 0.0, 350.0), "beyond-inertia-top-line-od");
        assert_eq!(name(0.25, 0.1, 175.0), "beyond-inertia-law-L175-st0.1000");
        assert_eq!(name(1.0, 0.0, 700.0), "beyond-inertia-law-L700-od");
        // Each length its own band, at the preset's thickness and spheres per length.
        let bands: Vec<_> = SHARES
            .iter()
            .map(|&s| super::super::law::band(&line_scene(s).unwrap()))
            .collect();
        for (s, (l, w, n)) in SHARES.iter().zip(&bands) {
            assert!((l / bands[2].0 - s).abs() < 1e-12 && *w == bands[2].1, "{s}: {l} {w}");
            assert_eq!(*n, (bands[2].2 as f64 * s).round() as usize);
        }
    }
}
