//! PNG plots (charts, maps, pictures of the spheres), drawn with plotters and the DejaVu
//! Sans font shipped in `assets/fonts/` (no system font libraries needed).
//! Logarithmic axes are drawn as log10 of the values, and say so.

use crate::error::{Error, Result};
use plotted::{chart_legend, Plotted};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;
use ticks::{round_ticks, Ticked, Ticks};

mod maps;
mod plotted;
pub mod render;
mod ticks;

pub use maps::{heatmap, panels, positive_map};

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

/// Markers beyond which a series is drawn as a cloud (small, see-through).
const CLOUD: usize = 300;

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
    /// Counts: ticks at whole numbers only, and error bars that stop at 0
    /// (a count is never negative).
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
        .map(|(k, s)| match data.hidden_by(series, k, width) {
            // All of it, but for the rounding of the shares' sum.
            Some((j, share)) if share >= 1.0 - 1e-9 => format!("{} (under {})", s.label, short(&series[j].label)),
            // Hidden over most of its length: say so, so that the reader
            // looks for it where it shows.
            Some((j, share)) if share > 0.5 => {
                format!("{} (partly under {})", s.label, short(&series[j].label))
            }
            _ => s.label.clone(),
        })
        .collect();
    chart_legend(&legend, series, &labels, path)?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A label up to its first parenthesis, comma or colon: the series' name.
fn short(label: &str) -> &str {
    label.split([',', '(', ':']).next().unwrap_or(label).trim_end()
}

/// An axis's label, saying when it shows log10 of the values.
fn axis_label(axis: &Axis) -> String {
    if axis.log {
        format!("log10 {}", axis.label)
    } else {
        axis.label.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(integer: bool) -> Axis<'static> {
        Axis {
            label: "",
            log: false,
            integer,
        }
    }

    /// Which series of `series` the legend says are hidden, and how far:
    /// the share of each one's points under the series named.
    fn hidden(series: &[Series]) -> Vec<Option<(usize, f64)>> {
        let data = Plotted::of(series, &axis(false), &axis(false));
        (0..series.len())
            .map(|k| data.hidden_by(series, k, (0.1, 0.1)))
            .collect()
    }

    #[test]
    fn a_series_under_another_over_part_of_its_length() {
        let line = |label: &str, f: &dyn Fn(f64) -> f64| {
            Series::line(label, (0..10).map(|k| (k as f64, f(k as f64))).collect())
        };
        // b equals a up to x = 6 (two thirds of its length) then parts:
        // partly under c, which equals b throughout, b fully; a is on no
        // later line past x = 6.
        let a = line("a", &|x| x);
        let b = line("b", &|x| if x <= 6.0 { x } else { 2.0 * x });
        let c = line("c", &|x| if x <= 6.0 { x } else { 2.0 * x });
        let h = hidden(&[a.clone(), b, c]);
        assert_eq!(h[0].map(|(j, _)| j), Some(1));
        assert!((0.66..0.7).contains(&h[0].unwrap().1), "{h:?}");
        assert!(h[1].is_some_and(|(j, share)| j == 2 && share > 1.0 - 1e-9), "{h:?}");
        assert_eq!(h[2], None);
        // A later line sampled elsewhere still hides where it passes: the
        // same straight line through 3 points hides all of a's 10.
        let sparse = Series::line("d", vec![(0.0, 0.0), (4.5, 4.5), (9.0, 9.0)]);
        let h = hidden(&[a.clone(), sparse]);
        assert!(h[0].is_some_and(|(j, share)| j == 1 && share > 1.0 - 1e-9), "{h:?}");
        // Many points where a line is hidden do not outweigh the long
        // stretch where it shows (the relaxation chart's adaptive, under
        // implicit over its first 100 of 400 tau_c).
        let mut crowded: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 / 100.0, 0.0)).collect();
        crowded.push((9.0, 5.0));
        let h = hidden(&[
            Series::line("crowded", crowded),
            Series::line("early", vec![(0.0, 0.0), (1.0, 0.0)]),
        ]);
        assert!((0.05..0.15).contains(&h[0].unwrap().1), "{h:?}");
        // A line crossing a once hides one point: too little to say.
        let across = line("e", &|x| 9.0 - x);
        let h = hidden(&[a, across]);
        assert!(h[0].is_none_or(|(_, s)| s <= 0.5), "{h:?}");
    }

    /// A legend names the series hiding another by its name alone.
    #[test]
    fn the_hiding_series_by_its_name() {
        assert_eq!(short("top-disk: identical in every frame (drawn at 1e-18)"), "top-disk");
        assert_eq!(short("side-large, fit"), "side-large");
        assert_eq!(short("implicit"), "implicit");
    }

    /// Markers hide markers and lines lines: markers over a line do not
    /// hide it (the line shows between them), a line over markers does not
    /// hide them (they show around it).
    #[test]
    fn lines_hide_lines_and_markers_markers() {
        let pts: Vec<(f64, f64)> = (0..4).map(|k| (k as f64, 1.0)).collect();
        let h = hidden(&[
            Series::line("line", pts.clone()),
            Series::markers("m1", pts.clone()),
            Series::markers("m2", pts[..3].to_vec()),
            Series::line("fit", pts.clone()),
        ]);
        assert_eq!(h[0].map(|(j, _)| j), Some(3), "a line under a line");
        assert_eq!(h[1], Some((2, 0.75)));
        assert_eq!(h[2], None, "markers under a line");
    }

    /// Error bars of a count stop at 0; of other values they do not.
    #[test]
    fn count_bars_stop_at_zero() {
        let s = [Series::line("n", vec![(0.0, 0.5), (1.0, 3.0)]).with_errors(vec![1.0, 1.0])];
        let counts = Plotted::of(&s, &axis(false), &axis(true));
        assert_eq!(counts.bars[0], vec![(0.0, 0.0, 1.5), (1.0, 2.0, 4.0)]);
        let values = Plotted::of(&s, &axis(false), &axis(false));
        assert_eq!(values.bars[0][0], (0.0, -0.5, 1.5));
    }
}
