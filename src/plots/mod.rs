//! PNG plots (charts, maps, pictures of the spheres), drawn with plotters and the DejaVu
//! Sans font shipped in `assets/fonts/` (no system font libraries needed).
//! Logarithmic axes are drawn as log10 of the values, and say so.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;
use ticks::{round_ticks, Ticked, Ticks};

mod maps;
pub mod render;
mod ticks;

pub use maps::{heatmap, panels};

pub(crate) const FONT: &str = "sans-serif";

pub(crate) fn register_font() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        )
        .map_err(|_| ())
        .expect("the shipped font parses");
    });
}

/// Twelve distinguishable colours (the Tableau palette and four darker
/// ones), so a chart of up to twelve series repeats none.
const COLORS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(120, 60, 0),
];

/// Width of a chart's plotting area and of its legend beside it (px): the
/// legend sits outside the data.
const CHART_PLOT: u32 = 900;
const CHART_LEGEND: u32 = 380;

/// One curve or set of markers.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Markers instead of a line.
    pub markers: bool,
    /// Error bars: the spread (half-length) of each point, or empty.
    pub errors: Vec<f64>,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            markers: false,
            errors: vec![],
        }
    }

    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            markers: true,
            ..Series::line(label, points)
        }
    }

    /// The same series with error bars of these half-lengths.
    pub fn with_errors(self, errors: Vec<f64>) -> Series {
        Series { errors, ..self }
    }
}

/// Axis description: label, and whether to plot log10 of the values.
pub struct Axis<'a> {
    pub label: &'a str,
    pub log: bool,
    /// Counts: ticks at whole numbers only.
    pub integer: bool,
}

pub(crate) fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Plot {
        path: path.into(),
        message: e.to_string(),
    }
}

/// A line/marker chart of several series. The axes run over the data
/// and a margin, out to the round ticks that cover the data (so that the
/// last label is at or past the last point).
pub fn chart(path: &Path, title: &str, x: Axis, y: Axis, series: &[Series]) -> Result<()> {
    register_font();
    let data = Plotted::of(series, &x, &y);
    let ((x0, x1), (y0, y1)) = data.range();
    let xt = round_ticks(x0, x1, 5, x.integer).covering(x0, x1);
    let yt = round_ticks(y0, y1, 5, y.integer).covering(y0, y1);
    let (px, py) = (0.05 * (x1 - x0), 0.08 * (y1 - y0));
    let reach = |t: &Ticks, lo: f64, hi: f64, pad: f64| {
        let (a, b) = t.span().unwrap_or((lo, hi));
        (a.min(lo - pad), b.max(hi + pad))
    };
    let ((x0, x1), (y0, y1)) = (reach(&xt, x0, x1, px), reach(&yt, y0, y1, py));
    let root = BitMapBackend::new(path, (CHART_PLOT + CHART_LEGEND, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (root, legend) = root.split_horizontally(CHART_PLOT);
    let mut c = ChartBuilder::on(&root)
        .caption(title, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(Ticked::new(x0..x1, &xt), Ticked::new(y0..y1, &yt))
        .map_err(|e| plot_error(path, e))?;
    c.configure_mesh()
        .x_desc(axis_label(&x))
        .y_desc(axis_label(&y))
        .x_label_formatter(&|v| xt.label(*v))
        .y_label_formatter(&|v| yt.label(*v))
        .label_style((FONT, 16))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    data.draw(&mut c, series, path)?;
    // About a line's width (1.5 px) in data units, for the plot area's
    // ~800 x 480 pixels.
    let width = (1.5 * (x1 - x0) / 800.0, 1.5 * (y1 - y0) / 480.0);
    let labels: Vec<String> = series
        .iter()
        .enumerate()
        .map(|(k, s)| match data.covered_by(series, k, width) {
            Some(j) => format!("{} (under {})", s.label, short(&series[j].label)),
            None => s.label.clone(),
        })
        .collect();
    chart_legend(&legend, series, &labels, path)?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A label up to its first parenthesis or comma: the series' name.
fn short(label: &str) -> &str {
    label.split([',', '(']).next().unwrap_or(label).trim_end()
}

/// An axis's label, saying when it shows log10 of the values.
fn axis_label(axis: &Axis) -> String {
    if axis.log {
        format!("log10 {}", axis.label)
    } else {
        axis.label.to_string()
    }
}

/// A chart's series in the plotted coordinates (log10 where the axis is
/// logarithmic), points that cannot be drawn left out.
struct Plotted {
    points: Vec<Vec<(f64, f64)>>,
    /// Error bars as (x, low, high).
    bars: Vec<Vec<(f64, f64, f64)>>,
}

impl Plotted {
    fn of(series: &[Series], x: &Axis, y: &Axis) -> Plotted {
        let tx = |v: f64| if x.log { v.log10() } else { v };
        let ty = |v: f64| if y.log { v.log10() } else { v };
        let points = series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .map(|&(a, b)| (tx(a), ty(b)))
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect()
            })
            .collect();
        let bars = series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .zip(&s.errors)
                    .map(|(&(a, b), &e)| (tx(a), ty(b - e), ty(b + e)))
                    .filter(|(a, lo, hi)| a.is_finite() && lo.is_finite() && hi.is_finite())
                    .collect()
            })
            .collect();
        Plotted { points, bars }
    }

    /// The range of the points and the bars' ends, ((x0, x1), (y0, y1)):
    /// the unit range for an empty chart, widened by one either side where
    /// all values are equal.
    fn range(&self) -> ((f64, f64), (f64, f64)) {
        let all = self
            .points
            .iter()
            .flatten()
            .cloned()
            .chain(self.bars.iter().flatten().flat_map(|&(a, lo, hi)| [(a, lo), (a, hi)]));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (a, b) in all {
            x0 = x0.min(a);
            x1 = x1.max(a);
            y0 = y0.min(b);
            y1 = y1.max(b);
        }
        if !(x0.is_finite() && y0.is_finite()) {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x0 >= x1 {
            (x0, x1) = (x0 - 1.0, x0 + 1.0);
        }
        if y0 >= y1 {
            (y0, y1) = (y0 - 1.0, y0 + 1.0);
        }
        ((x0, x1), (y0, y1))
    }

    /// A later series drawn over every point of series `k` (within
    /// `width` in x and y), which then hides it; markers hide markers only
    /// (a line shows between them).
    fn covered_by(&self, series: &[Series], k: usize, width: (f64, f64)) -> Option<usize> {
        let p = &self.points[k];
        let near = |q: &Vec<(f64, f64)>| {
            !p.is_empty()
                && q.len() == p.len()
                && p.iter()
                    .zip(q)
                    .all(|(a, b)| (a.0 - b.0).abs() <= width.0 && (a.1 - b.1).abs() <= width.1)
        };
        (k + 1..self.points.len()).find(|&j| (series[k].markers || !series[j].markers) && near(&self.points[j]))
    }

    /// Each series' error bars, then its markers or line, in its colour.
    fn draw<DB: DrawingBackend>(
        &self,
        c: &mut ChartContext<'_, DB, Cartesian2d<Ticked, Ticked>>,
        series: &[Series],
        path: &Path,
    ) -> Result<()> {
        for (k, (s, p)) in series.iter().zip(&self.points).enumerate() {
            let color = COLORS[k % COLORS.len()];
            c.draw_series(
                self.bars[k]
                    .iter()
                    .map(|&(a, lo, hi)| PathElement::new(vec![(a, lo), (a, hi)], color.stroke_width(1))),
            )
            .map_err(|e| plot_error(path, e))?;
            if s.markers {
                c.draw_series(p.iter().map(|&q| Circle::new(q, 4, color.filled())))
            } else {
                c.draw_series(LineSeries::new(p.iter().cloned(), color.stroke_width(2)))
            }
            .map_err(|e| plot_error(path, e))?;
        }
        Ok(())
    }
}

/// A chart's legend, outside the data: a marker or a line, and the label
/// (long labels wrapped at the panel's width).
fn chart_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, plotters::coord::Shift>,
    series: &[Series],
    labels: &[String],
    path: &Path,
) -> Result<()> {
    let mut row = 60;
    for (k, s) in series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let mid = row + 8;
        if s.markers {
            legend
                .draw(&Circle::new((22, mid), 4, color.filled()))
                .map_err(|e| plot_error(path, e))?;
        } else {
            legend
                .draw(&PathElement::new(vec![(10, mid), (34, mid)], color.stroke_width(3)))
                .map_err(|e| plot_error(path, e))?;
        }
        for line in wrap(&labels[k], 44) {
            legend
                .draw(&Text::new(line, (42, row), (FONT, 14)))
                .map_err(|e| plot_error(path, e))?;
            row += 18;
        }
        row += 6;
    }
    Ok(())
}

/// Splits `text` into lines of at most `width` characters at spaces.
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("one line at least");
        if !last.is_empty() && last.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}
