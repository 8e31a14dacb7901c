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
                    // A count is never negative: its bars stop at 0.
                    .map(|(&(a, b), &e)| (tx(a), ty(if y.integer { (b - e).max(0.0) } else { b - e }), ty(b + e)))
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

    /// The later series drawn over most of series `k`, which it then
    /// hides there, and the share of `k` it hides: of a line the share of
    /// its length on screen (so that points crowded where it is hidden do
    /// not outweigh a long stretch where it shows), of markers the share of
    /// them. A place is hidden where a later line passes within `width` (in
    /// x and y) of it, or a later marker sits there. Lines hide lines and
    /// markers markers only: a line shows between markers, and markers,
    /// wider than a line, show around one (fig6b's fit lines through their
    /// points). The series hiding the largest share, if any.
    fn hidden_by(&self, series: &[Series], k: usize, width: (f64, f64)) -> Option<(usize, f64)> {
        // In units of `width`, so that "near" is a distance of at most 1.
        let unit = |q: &(f64, f64)| (q.0 / width.0, q.1 / width.1);
        // A line at the screen's resolution (its points half a width
        // apart at least), so that a series of 10^5 points costs what its
        // picture does.
        let line = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
            let mut out: Vec<(f64, f64)> = vec![];
            for (i, q) in pts.iter().map(unit).enumerate() {
                let far = out
                    .last()
                    .is_none_or(|l: &(f64, f64)| (q.0 - l.0).hypot(q.1 - l.1) >= 0.5);
                if far || i + 1 == pts.len() {
                    out.push(q);
                }
            }
            out
        };
        let p: Vec<(f64, f64)> = if series[k].markers {
            self.points[k].iter().map(unit).collect()
        } else {
            line(&self.points[k])
        };
        let mut places: Vec<((f64, f64), f64)> = if series[k].markers || p.len() == 1 {
            p.iter().map(|&a| (a, 1.0)).collect()
        } else {
            // About one place per unit of length, each weighing its share.
            p.windows(2)
                .flat_map(|w| {
                    let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                    let len = dx.hypot(dy);
                    let n = len.ceil().clamp(1.0, 1e4) as usize;
                    (0..n).map(move |i| {
                        let t = (i as f64 + 0.5) / n as f64;
                        ((w[0].0 + t * dx, w[0].1 + t * dy), len / n as f64)
                    })
                })
                .collect()
        };
        if places.iter().map(|q| q.1).sum::<f64>() <= 0.0 {
            // A line that does not move on screen: its points count alike.
            places.iter_mut().for_each(|q| q.1 = 1.0);
        }
        let total: f64 = places.iter().map(|q| q.1).sum();
        if places.is_empty() {
            return None;
        }
        (k + 1..self.points.len())
            .filter(|&j| series[k].markers == series[j].markers)
            .map(|j| {
                let q: Vec<(f64, f64)> = if series[j].markers {
                    self.points[j].iter().map(unit).collect()
                } else {
                    line(&self.points[j])
                };
                let near = |a: (f64, f64)| {
                    if series[j].markers || q.len() == 1 {
                        q.iter().any(|&b| (a.0 - b.0).hypot(a.1 - b.1) <= 1.0)
                    } else {
                        q.windows(2).any(|w| segment_distance(a, w[0], w[1]) <= 1.0)
                    }
                };
                let hidden: f64 = places.iter().filter(|q| near(q.0)).map(|q| q.1).sum();
                (j, hidden / total)
            })
            .filter(|&(_, share)| share > 0.0)
            .fold(None, |best: Option<(usize, f64)>, c| match best {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            })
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
                // A cloud of many points is drawn small and see-through, so
                // that where it is dense, and what lies under it, show.
                let (r, alpha) = if p.len() > CLOUD { (2, 0.35) } else { (4, 1.0) };
                c.draw_series(p.iter().map(|&q| Circle::new(q, r, color.mix(alpha).filled())))
            } else {
                c.draw_series(LineSeries::new(p.iter().cloned(), color.stroke_width(2)))
            }
            .map_err(|e| plot_error(path, e))?;
        }
        Ok(())
    }
}

/// The distance from `a` to the segment from `b` to `c`.
fn segment_distance(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    let (dx, dy) = (c.0 - b.0, c.1 - b.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((a.0 - b.0) * dx + (a.1 - b.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.0 - b.0 - t * dx).hypot(a.1 - b.1 - t * dy)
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
