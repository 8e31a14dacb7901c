//! Pictures of spheres: each sphere drawn to scale as a disk at true aspect
//! (one metre is as long across as up), coloured by a value with a colour
//! bar, with lines and marks drawn over them. Several windows (panels) stack
//! in one figure, all at the same scale so they compare by eye.

use super::{plot_error, register_font, FONT};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// One sphere: centre in the panel's coordinates, radius, and the value
/// its colour shows.
#[derive(Debug, Clone, Copy)]
pub struct Disk {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    pub value: f64,
}

/// A polyline drawn over the spheres, named in the legend.
#[derive(Debug, Clone)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub width: u32,
}

/// One window: its extent (x0, x1) x (y0, y1) in the spheres' coordinates.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub disks: Vec<Disk>,
    pub lines: Vec<Line>,
}

/// How values map to colours.
#[derive(Debug, Clone)]
pub struct Scale {
    pub label: String,
    pub lo: f64,
    pub hi: f64,
    /// Blue-grey-red about the middle of [lo, hi] (signed values), else a
    /// sequential dark-to-light palette.
    pub diverging: bool,
}

pub const BLACK_LINE: RGBColor = RGBColor(0, 0, 0);
pub const GREEN_LINE: RGBColor = RGBColor(0, 150, 60);
pub const ORANGE_LINE: RGBColor = RGBColor(240, 130, 0);
pub const PURPLE_LINE: RGBColor = RGBColor(130, 40, 160);

fn lerp(stops: &[(f64, [f64; 3])], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let k = stops.windows(2).position(|w| t <= w[1].0).unwrap_or(stops.len() - 2);
    let ((t0, c0), (t1, c1)) = (stops[k], stops[k + 1]);
    let u = (t - t0) / (t1 - t0);
    let c: [u8; 3] = std::array::from_fn(|d| (c0[d] + u * (c1[d] - c0[d])).round() as u8);
    RGBColor(c[0], c[1], c[2])
}

impl Scale {
    pub fn colour(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            return RGBColor(160, 160, 160);
        }
        let t = (v - self.lo) / (self.hi - self.lo);
        if self.diverging {
            // Moreland's cool-warm, its midpoint a light grey so that values
            // near zero stay visible on white.
            lerp(
                &[
                    (0.0, [59.0, 76.0, 192.0]),
                    (0.5, [221.0, 221.0, 221.0]),
                    (1.0, [180.0, 4.0, 38.0]),
                ],
                t,
            )
        } else {
            // Viridis, in five stops.
            lerp(
                &[
                    (0.0, [68.0, 1.0, 84.0]),
                    (0.25, [59.0, 82.0, 139.0]),
                    (0.5, [33.0, 145.0, 140.0]),
                    (0.75, [94.0, 201.0, 98.0]),
                    (1.0, [253.0, 231.0, 37.0]),
                ],
                t,
            )
        }
    }
}

const LEFT: u32 = 80;
const RIGHT: u32 = 20;
const CAPTION: u32 = 30;
const X_LABELS: u32 = 45;
const BAR: u32 = 90;

/// The pixel layout of stacked panels: each panel's height, the legend's
/// entries and the figure's total height.
struct Layout {
    px: f64,
    heights: Vec<u32>,
    legend: Vec<(String, RGBColor)>,
    total: u32,
}

fn layout(width: u32, panels: &[Panel]) -> Layout {
    let plot_w = (width - LEFT - RIGHT) as f64;
    let metres = panels.iter().map(|p| p.x.1 - p.x.0).fold(0.0, f64::max);
    let px = plot_w / metres;
    let heights: Vec<u32> = panels
        .iter()
        .map(|p| ((p.y.1 - p.y.0) * px).round().max(20.0) as u32 + CAPTION + X_LABELS)
        .collect();
    let mut legend: Vec<(String, RGBColor)> = vec![];
    for l in panels.iter().flat_map(|p| &p.lines) {
        if !legend.iter().any(|(s, _)| *s == l.label) {
            legend.push((l.label.clone(), l.colour));
        }
    }
    let total = 40 + heights.iter().sum::<u32>() + BAR + 30 * legend.len().div_ceil(3) as u32;
    Layout {
        px,
        heights,
        legend,
        total,
    }
}

/// Draws `panels` stacked, `width` pixels wide, all at the scale that makes
/// the widest one fit, with a legend of the lines and a colour bar below.
/// `labels` name the axes.
pub fn spheres(
    path: &Path,
    title: &str,
    width: u32,
    panels: &[Panel],
    scale: &Scale,
    labels: (&str, &str),
) -> Result<()> {
    register_font();
    let l = layout(width, panels);
    let root = BitMapBackend::new(path, (width, l.total)).into_drawing_area();
    draw(&root, path, title, width, panels, scale, labels, &l)?;
    root.present().map_err(|e| plot_error(path, e))
}

/// An animated GIF of `frames`, each a set of panels as [`spheres`] draws
/// them; every frame must have the first one's panel extents (the figure's
/// size is fixed). `delay_ms` between frames.
pub fn animation(
    path: &Path,
    title: &str,
    width: u32,
    frames: &[Vec<Panel>],
    scale: &Scale,
    labels: (&str, &str),
    delay_ms: u32,
) -> Result<()> {
    register_font();
    let Some(first) = frames.first() else {
        return Err(plot_error(path, "no frames to animate"));
    };
    let l = layout(width, first);
    let root = BitMapBackend::gif(path, (width, l.total), delay_ms)
        .map_err(|e| plot_error(path, e))?
        .into_drawing_area();
    for panels in frames {
        draw(&root, path, title, width, panels, scale, labels, &l)?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// Draws one figure of [`spheres`] onto `root`.
#[allow(clippy::too_many_arguments)]
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    path: &Path,
    title: &str,
    width: u32,
    panels: &[Panel],
    scale: &Scale,
    labels: (&str, &str),
    l: &Layout,
) -> Result<()> {
    let (px, heights, legend) = (l.px, &l.heights, &l.legend);
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (head, mut rest) = root.split_vertically(40);
    head.titled(title, (FONT, 22)).map_err(|e| plot_error(path, e))?;
    for (p, &hgt) in panels.iter().zip(heights) {
        let (area, below) = rest.split_vertically(hgt);
        rest = below;
        // The panel's own width at the common scale, left-aligned.
        let w = ((p.x.1 - p.x.0) * px).round() as u32 + LEFT + RIGHT;
        let (area, _) = area.split_horizontally(w.min(width));
        let build = |y1: f64| {
            ChartBuilder::on(&area)
                .caption(&p.title, (FONT, 16))
                .margin_right(RIGHT)
                .x_label_area_size(X_LABELS - 10)
                .y_label_area_size(LEFT)
                .build_cartesian_2d(p.x.0..p.x.1, p.y.0..y1)
                .map_err(|e| plot_error(path, e))
        };
        // The caption and labels take what they take: the plotting area's
        // pixels set the ranges, so that a metre is as many pixels up as
        // across (true aspect), the range extended upwards to fill it.
        let probe = build(p.y.1)?;
        let (pw, ph) = probe.plotting_area().dim_in_pixel();
        let across = pw as f64 / (p.x.1 - p.x.0);
        let mut c = build(p.y.0 + ph as f64 / across)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc(labels.0)
            .y_desc(labels.1)
            .label_style((FONT, 13))
            .x_labels(8)
            .y_labels(4)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        c.draw_series(p.disks.iter().map(|d| {
            let r = (d.r * px).round().max(1.0) as i32;
            Circle::new((d.x, d.y), r, scale.colour(d.value).filled())
        }))
        .map_err(|e| plot_error(path, e))?;
        for l in &p.lines {
            c.draw_series(LineSeries::new(
                l.points.iter().cloned(),
                l.colour.stroke_width(l.width),
            ))
            .map_err(|e| plot_error(path, e))?;
        }
    }
    // Legend of the lines, three to a row, then the colour bar.
    let (leg, bar) = rest.split_vertically(30 * legend.len().div_ceil(3) as u32);
    for (k, (label, colour)) in legend.iter().enumerate() {
        let (x, y) = (LEFT as i32 + (k % 3) as i32 * 300, 15 + (k / 3) as i32 * 30);
        leg.draw(&Rectangle::new([(x, y - 3), (x + 30, y + 3)], colour.filled()))
            .map_err(|e| plot_error(path, e))?;
        leg.draw(&Text::new(label.clone(), (x + 38, y - 8), (FONT, 15)))
            .map_err(|e| plot_error(path, e))?;
    }
    colour_bar(&bar, path, scale, LEFT as i32, (width - RIGHT) as i32)
}

/// A horizontal colour bar of `scale` from pixel x0 to x1 of `area`, with
/// five ticks and its label below.
pub fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    path: &Path,
    scale: &Scale,
    x0: i32,
    x1: i32,
) -> Result<()> {
    for x in x0..x1 {
        let t = (x - x0) as f64 / (x1 - x0) as f64;
        let v = scale.lo + t * (scale.hi - scale.lo);
        area.draw(&Rectangle::new([(x, 8), (x + 1, 28)], scale.colour(v).filled()))
            .map_err(|e| plot_error(path, e))?;
    }
    area.draw(&Rectangle::new([(x0, 8), (x1, 28)], BLACK.stroke_width(1)))
        .map_err(|e| plot_error(path, e))?;
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let x = x0 + ((x1 - x0) as f64 * t) as i32;
        let v = scale.lo + t * (scale.hi - scale.lo);
        area.draw(&PathElement::new(vec![(x, 28), (x, 33)], BLACK))
            .map_err(|e| plot_error(path, e))?;
        area.draw(&Text::new(format!("{v:.3}"), (x - 18, 35), (FONT, 13)))
            .map_err(|e| plot_error(path, e))?;
    }
    // The label under the bar, wrapped to its width (about 7.5 px a
    // character at this size).
    let per_line = ((x1 - x0) as f64 / 7.5).max(20.0) as usize;
    for (k, line) in super::wrap(&scale.label, per_line).into_iter().enumerate() {
        area.draw(&Text::new(line, (x0, 52 + 18 * k as i32), (FONT, 15)))
            .map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}
