//! A chart's series in plotted coordinates, and its legend: placed in the
//! corner its curves leave free, or beside the chart.

use super::*;

/// A chart's series in the plotted coordinates (log10 where the axis is
/// logarithmic), points that cannot be drawn left out.
pub(super) struct Plotted {
    pub(super) points: Vec<Vec<(f64, f64)>>,
    /// Error bars as (x, low, high).
    pub(super) bars: Vec<Vec<(f64, f64, f64)>>,
}

impl Plotted {
    pub(super) fn of(series: &[Series], x: &Axis, y: &Axis) -> Plotted {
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
    pub(super) fn range(&self) -> ((f64, f64), (f64, f64)) {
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
    pub(super) fn hidden_by(&self, series: &[Series], k: usize, width: (f64, f64)) -> Option<(usize, f64)> {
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
    pub(super) fn draw<DB: DrawingBackend>(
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
pub(super) fn segment_distance(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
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
pub(super) fn chart_legend<DB: DrawingBackend>(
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
