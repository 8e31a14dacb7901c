//! PNG plots (charts, maps, pictures of the spheres), drawn with plotters and the DejaVu
//! Sans font shipped in `assets/fonts/` (no system font libraries needed).
//! Logarithmic axes are drawn as log10 of the values, and say so.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

pub mod render;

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

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// One curve or set of markers.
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
}

pub(crate) fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Runtime(format!("{}: drawing failed: {e}", path.display()))
}

/// A line/marker chart of several series.
pub fn chart(path: &Path, title: &str, x: Axis, y: Axis, series: &[Series]) -> Result<()> {
    register_font();
    let tx = |v: f64| if x.log { v.log10() } else { v };
    let ty = |v: f64| if y.log { v.log10() } else { v };
    let pts: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .map(|&(a, b)| (tx(a), ty(b)))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect()
        })
        .collect();
    // Error bars as (x, low, high), in the plotted coordinates.
    let bars: Vec<Vec<(f64, f64, f64)>> = series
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
    let all = pts
        .iter()
        .flatten()
        .cloned()
        .chain(bars.iter().flatten().flat_map(|&(a, lo, hi)| [(a, lo), (a, hi)]));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in all {
        x0 = x0.min(a);
        x1 = x1.max(a);
        y0 = y0.min(b);
        y1 = y1.max(b);
    }
    // An empty chart (infinite bounds) gets the unit range.
    if !(x0.is_finite() && y0.is_finite()) {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x0 >= x1 {
        (x0, x1) = (x0 - 1.0, x0 + 1.0);
    }
    if y0 >= y1 {
        (y0, y1) = (y0 - 1.0, y0 + 1.0);
    }
    let (px, py) = (0.05 * (x1 - x0), 0.08 * (y1 - y0));
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let xl = if x.log {
        format!("log10 {}", x.label)
    } else {
        x.label.to_string()
    };
    let yl = if y.log {
        format!("log10 {}", y.label)
    } else {
        y.label.to_string()
    };
    let mut c = ChartBuilder::on(&root)
        .caption(title, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0 - px..x1 + px, y0 - py..y1 + py)
        .map_err(|e| plot_error(path, e))?;
    c.configure_mesh()
        .x_desc(xl)
        .y_desc(yl)
        .label_style((FONT, 16))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    for (k, (s, p)) in series.iter().zip(&pts).enumerate() {
        let color = COLORS[k % COLORS.len()];
        c.draw_series(
            bars[k]
                .iter()
                .map(|&(a, lo, hi)| PathElement::new(vec![(a, lo), (a, hi)], color.stroke_width(1))),
        )
        .map_err(|e| plot_error(path, e))?;
        let anno = if s.markers {
            c.draw_series(p.iter().map(|&q| Circle::new(q, 4, color.filled())))
        } else {
            c.draw_series(LineSeries::new(p.iter().cloned(), color.stroke_width(2)))
        }
        .map_err(|e| plot_error(path, e))?;
        anno.label(s.label.clone())
            .legend(move |(lx, ly)| Rectangle::new([(lx, ly - 5), (lx + 16, ly + 5)], color.filled()));
    }
    c.configure_series_labels()
        .label_font((FONT, 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A row-major grid of scatter panels sharing the square range
/// [-extent, extent]^2.
pub fn panels(
    path: &Path,
    title: &str,
    cols: usize,
    extent: f64,
    labels: (&str, &str),
    panels: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    register_font();
    let rows = panels.len().div_ceil(cols);
    let root = BitMapBackend::new(path, (300 * cols as u32, 300 * rows as u32 + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (head, body) = root.split_vertically(40);
    head.titled(title, (FONT, 22)).map_err(|e| plot_error(path, e))?;
    for (area, (label, pts)) in body.split_evenly((rows, cols)).iter().zip(panels) {
        let mut c = ChartBuilder::on(area)
            .caption(label, (FONT, 15))
            .margin(8)
            .x_label_area_size(25)
            .y_label_area_size(35)
            .build_cartesian_2d(-extent..extent, -extent..extent)
            .map_err(|e| plot_error(path, e))?;
        c.configure_mesh()
            .x_desc(labels.0)
            .y_desc(labels.1)
            .label_style((FONT, 11))
            .x_labels(5)
            .y_labels(5)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        c.draw_series(pts.iter().map(|&q| Circle::new(q, 1, COLORS[0].filled())))
            .map_err(|e| plot_error(path, e))?;
    }
    root.present().map_err(|e| plot_error(path, e))
}

/// A map of a grid's values in a diverging palette symmetric about zero
/// (blue negative, red positive, white zero; grey where there is no data),
/// with the scale in the title.
pub fn heatmap(path: &Path, title: &str, grid: &crate::analysis::grid::Grid, labels: (&str, &str)) -> Result<()> {
    register_font();
    let scale = grid
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if scale > 0.0 { scale } else { 1.0 };
    let (x0, y0) = (grid.x0, grid.y0);
    let (x1, y1) = (x0 + grid.nx as f64 * grid.h, y0 + grid.ny as f64 * grid.h);
    let aspect = (y1 - y0) / (x1 - x0);
    let w = 900u32;
    let hgt = ((w as f64 - 100.0) * aspect + 120.0).clamp(300.0, 1400.0) as u32;
    let root = BitMapBackend::new(path, (w, hgt)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut c = ChartBuilder::on(&root)
        .caption(format!("{title} (colour scale +-{scale:.3e})"), (FONT, 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| plot_error(path, e))?;
    c.configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style((FONT, 14))
        .disable_mesh()
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let colour = |v: f64| -> RGBColor {
        if !v.is_finite() {
            return RGBColor(220, 220, 220);
        }
        let t = (v / scale).clamp(-1.0, 1.0);
        let fade = |c: u8| (255.0 - (255.0 - c as f64) * t.abs()) as u8;
        let (r, g, b) = if t >= 0.0 { (214, 39, 40) } else { (31, 119, 180) };
        RGBColor(fade(r), fade(g), fade(b))
    };
    c.draw_series((0..grid.ny).flat_map(|iy| {
        (0..grid.nx).map(move |ix| {
            let (cx, cy) = (x0 + ix as f64 * grid.h, y0 + iy as f64 * grid.h);
            Rectangle::new([(cx, cy), (cx + grid.h, cy + grid.h)], colour(grid.at(ix, iy)).filled())
        })
    }))
    .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}
