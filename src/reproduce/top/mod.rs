//! The top view's sections of the report: the circular starter (the
//! paper's Figs. 3 and 4b), the linear starter (Figs. 5, 6a, 6b) and the
//! scaling of the head count with the band.

mod circle;
mod fig6;
mod line;
mod scaling;

pub use circle::circle;
pub(crate) use circle::control_planned;
pub use line::line;
pub(crate) use scaling::planned as scaling_planned;
pub use scaling::scaling;

use super::context::Ensemble;
use super::results::{number, Row};
use super::stats::{mean_sd, second_half, Fit};
use crate::analysis::run::Findings;
use crate::measures::heads::Head;
use crate::plots::Series;

/// The frames of the second half of a run.
fn late(r: &Findings) -> impl Iterator<Item = &(f64, Vec<Head>)> {
    second_half(&r.heads, |h| h.0)
}

pub(in crate::reproduce) fn last_count(r: &Findings) -> f64 {
    r.heads.last().map_or(0.0, |(_, h)| h.len() as f64)
}

/// Mean head count over the second half of a run.
pub(in crate::reproduce) fn late_count(r: &Findings) -> f64 {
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
pub(in crate::reproduce) fn count_series(e: &Ensemble, label: String) -> Series {
    e.over_samples(
        Series::line(label, vec![]),
        |r| r.heads.len(),
        |r, k| r.heads[k].0,
        |r, k| r.heads[k].1.len() as f64,
    )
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
        paper,
        ..Row::measured(figure, quantity, (size, reading), v, n)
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
