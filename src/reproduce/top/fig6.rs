//! The linear starter's Figs. 6a and 6b: particles per head against head
//! width, and mean head width against radius, fitted per reading.

use super::{fit_line, row};
use crate::error::Result;
use crate::plots::Series;
use crate::reproduce::context::Context;
use crate::reproduce::results::{number, Row};
use crate::reproduce::stats::{fit, fit_by_run, Fit};
use crate::scenes::Reading;
use std::fmt::Write as _;

/// Fig. 6a's readings in the order they are drawn: the radius reading's
/// many wide heads first, so the diameter reading's narrow ones are drawn
/// over them, not hidden.
const FIG6A_DRAW_ORDER: [Reading; 2] = [Reading::Radius, Reading::Diameter];

/// Fig. 6a's fit of one reading: particles per head against width / a.
struct Particles {
    reading: Reading,
    fit: Fit,
    /// (width / a, particles) of every head fitted.
    points: Vec<(f64, f64)>,
}

/// Fig. 6b's fit of one reading: mean head width against radius (mm).
struct Widths {
    reading: &'static str,
    fit: Fit,
    /// (radius, mean head width) of each run.
    points: Vec<(f64, f64)>,
    /// The smallest mean width fitted: the scale the offset is judged
    /// against.
    least: f64,
}

/// The fits of both figures, one per reading, in the order run.
#[derive(Default)]
pub(super) struct Fig6 {
    particles: Vec<Particles>,
    /// Fig. 6b's, where more than one size ran.
    widths: Vec<Widths>,
}

impl Fig6 {
    /// Fig. 6a of one reading: each run's heads as (width / a, particles),
    /// pooled over sizes and fitted with errors from a bootstrap over runs;
    /// its rows into `rows`.
    pub fn fit_particles(&mut self, reading: Reading, by_run: &[Vec<(f64, f64)>], rows: &mut Vec<Row>) {
        let r = reading.name();
        let f = fit_by_run(by_run);
        rows.push(row(
            "fig6a",
            "particles per head: slope per radius of width",
            "",
            r,
            None,
            (f.slope, f.slope_se),
            by_run.len(),
        ));
        rows.push(row(
            "fig6a",
            "particles per head: intercept",
            "",
            r,
            None,
            (f.intercept, f.intercept_se),
            by_run.len(),
        ));
        self.particles.push(Particles {
            reading,
            fit: f,
            points: by_run.concat(),
        });
    }

    /// Fig. 6b of one reading: mean head width against radius (mm), one
    /// point per run; its rows into `rows`.
    pub fn fit_widths(&mut self, reading: Reading, widths: Vec<(f64, f64)>, rows: &mut Vec<Row>) {
        let r = reading.name();
        let g = fit(&widths);
        rows.push(row(
            "fig6b",
            "mean head width against radius: slope",
            "",
            r,
            None,
            (g.slope, g.slope_se),
            widths.len(),
        ));
        rows.push(row(
            "fig6b",
            "mean head width against radius: offset (mm)",
            "",
            r,
            Some(0.0),
            (g.intercept, g.intercept_se),
            widths.len(),
        ));
        let least = widths.iter().map(|w| w.1).fold(f64::INFINITY, f64::min);
        self.widths.push(Widths {
            reading: r,
            fit: g,
            points: widths,
            least,
        });
    }

    /// Whether Fig. 6b was fitted (it needs more than one size).
    pub fn has_widths(&self) -> bool {
        !self.widths.is_empty()
    }

    /// Draws `fig6a.png` and, where fitted, `fig6b.png`.
    pub fn charts(&self, ctx: &Context) -> Result<()> {
        let fig6a: Vec<Series> = FIG6A_DRAW_ORDER
            .iter()
            .filter_map(|reading| self.particles.iter().find(|p| p.reading == *reading))
            .flat_map(|p| {
                let r = p.reading.name();
                [
                    Series::markers(format!("{r} reading"), p.points.clone()),
                    fit_line(&format!("{r} fit"), &p.fit, &p.points),
                ]
            })
            .collect();
        ctx.chart(
            "fig6a.png",
            "Linear starter: particles per head against head width (second halves)",
            "width / a",
            "particles",
            &fig6a,
        )?;
        if self.has_widths() {
            let fig6b: Vec<Series> = self
                .widths
                .iter()
                .flat_map(|w| {
                    let r = w.reading;
                    [
                        Series::markers(format!("{r} reading, one run each"), w.points.clone()),
                        fit_line(&format!("{r} fit"), &w.fit, &w.points),
                    ]
                })
                .collect();
            ctx.chart(
                "fig6b.png",
                "Linear starter: mean head width against radius",
                "radius (mm)",
                "mean head width (mm)",
                &fig6b,
            )?;
        }
        Ok(())
    }

    /// What the fits say of the paper's claims: particles per head linear
    /// in width, mean width proportional to radius.
    pub fn text(&self) -> String {
        let mut md = String::from(
            "\nFig. 6a: the paper finds particles per head linear in head width; the fits above give slope and \
             intercept with errors from a bootstrap over runs, and the correlation of the heads' counts with their \
             widths is:\n\n",
        );
        for Particles { reading, fit: f, .. } in &self.particles {
            writeln!(
                md,
                "- {} reading: r = {:.2} over {} heads",
                reading.name(),
                f.r,
                f.points
            )
            .unwrap();
        }
        md.push_str("\nFig. 6b: the paper finds mean width proportional to radius, i.e. an offset of zero:\n\n");
        for Widths {
            reading: r,
            fit: g,
            least,
            ..
        } in &self.widths
        {
            let verdict = if g.intercept.abs() > 2.0 * g.intercept_se {
                "an offset more than two standard errors from zero, so not proportional".to_string()
            } else if 2.0 * g.intercept_se > 0.25 * least {
                format!(
                    "an offset consistent with zero, but two standard errors are {:.0} % of the smallest width measured ({} mm): too loose a test to call it proportional",
                    100.0 * 2.0 * g.intercept_se / least,
                    number(*least)
                )
            } else {
                format!(
                    "an offset consistent with zero to within {:.0} % of the smallest width measured ({} mm), so proportional",
                    100.0 * 2.0 * g.intercept_se / least,
                    number(*least)
                )
            };
            writeln!(
                md,
                "- {r} reading: mean width = {} a {} {} mm (+-{} mm): {verdict}",
                number(g.slope),
                if g.intercept < 0.0 { "-" } else { "+" },
                number(g.intercept.abs()),
                number(g.intercept_se),
            )
            .unwrap();
        }
        md
    }
}
