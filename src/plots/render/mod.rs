//! Pictures of spheres: each sphere drawn to scale as a disk at true aspect
//! (one metre is as long across as up), coloured by a value with a colour
//! bar, with lines and marks drawn over them. Several windows (panels) sit
//! in a grid in one figure, all at the same scale so they compare by eye;
//! text and margins grow with the figure so that it reads at page width.

mod layout;

use super::ticks::{round_ticks, Ticked, Ticks};
use super::{plot_error, register_font, FONT};
use crate::error::Result;
pub(crate) use layout::wrap_px;
use layout::{layout, text_width, Layout};
use plotters::coord::Shift;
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
pub const GREY_LINE: RGBColor = RGBColor(80, 80, 80);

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

/// Draws `panels` in a grid, `width` pixels across at most, all at one
/// scale, with a legend of the lines and a colour bar below. `labels` name
/// the axes.
pub fn spheres(
    path: &Path,
    title: &str,
    width: u32,
    panels: &[Panel],
    scale: &Scale,
    labels: (&str, &str),
) -> Result<()> {
    register_font();
    let l = layout(width, panels, &scale.label);
    let root = BitMapBackend::new(path, (l.width, l.total)).into_drawing_area();
    draw(&root, path, title, panels, scale, labels, &l)?;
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
    let l = layout(width, first, &scale.label);
    let root = BitMapBackend::gif(path, (l.width, l.total), delay_ms)
        .map_err(|e| plot_error(path, e))?
        .into_drawing_area();
    for panels in frames {
        draw(&root, path, title, panels, scale, labels, &l)?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// Draws one figure of [`spheres`] onto `root`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    path: &Path,
    title: &str,
    panels: &[Panel],
    scale: &Scale,
    labels: (&str, &str),
    l: &Layout,
) -> Result<()> {
    let s = l.sizes;
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (head, mut rest) = root.split_vertically(s.head());
    head.titled(title, (FONT, s.title)).map_err(|e| plot_error(path, e))?;
    for ((row, captions), &height) in panels.chunks(l.cols).zip(l.captions.chunks(l.cols)).zip(&l.rows) {
        let (band, below) = rest.split_vertically(height);
        rest = below;
        let lines = captions.iter().map(Vec::len).max().unwrap_or(0) as u32;
        for (k, (p, caption)) in row.iter().zip(captions).enumerate() {
            let x = (k as u32 * l.cell) as i32;
            for (j, text) in caption.iter().enumerate() {
                band.draw(&Text::new(
                    text.clone(),
                    (x + 5, (j as u32 * s.line) as i32),
                    (FONT, s.text),
                ))
                .map_err(|e| plot_error(path, e))?;
            }
            // The panel's own size at the common scale, from the top left
            // of its cell under the row's titles.
            let w = ((p.x.1 - p.x.0) * l.px).round() as u32 + s.left + s.right;
            let h = ((p.y.1 - p.y.0) * l.px).round().max(20.0) as u32 + s.text / 2 + s.below;
            let top = (s.line * lines) as i32;
            let area = band.clone().shrink((x, top), (w.min(l.cell), h));
            panel(&area, path, p, scale, labels, l)?;
        }
    }
    let (leg, bar) = rest.split_vertically(l.legend_height());
    for (r, entries) in l.legend_rows.iter().enumerate() {
        let mut x = s.left as i32;
        let y = (r as u32 * s.line + s.line / 2) as i32;
        for &k in entries {
            let (label, colour) = &l.legend[k];
            let swatch = (2 * s.text) as i32;
            leg.draw(&Rectangle::new([(x, y - 3), (x + swatch, y + 3)], colour.filled()))
                .map_err(|e| plot_error(path, e))?;
            leg.draw(&Text::new(
                label.clone(),
                (x + swatch + (s.text / 2) as i32, y - (s.text / 2) as i32),
                (FONT, s.text),
            ))
            .map_err(|e| plot_error(path, e))?;
            x += (3 * s.text + text_width(label, s.text)) as i32;
        }
    }
    colour_bar(
        &bar,
        path,
        scale,
        &l.bar_label,
        (s.left as i32, (l.width - s.right) as i32),
        s.text,
    )
}

/// One panel of [`draw`] on its `area`: axes ticked at round values (three
/// at least up the side), the spheres, the lines.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    path: &Path,
    p: &Panel,
    scale: &Scale,
    labels: (&str, &str),
    l: &Layout,
) -> Result<()> {
    let s = l.sizes;
    let build = |x: Ticked, y: Ticked| {
        ChartBuilder::on(area)
            .margin_left(s.text / 4)
            .margin_right(s.right)
            .margin_top(s.text / 2)
            .x_label_area_size(s.below)
            .y_label_area_size(s.left - s.text / 4)
            .build_cartesian_2d(x, y)
            .map_err(|e| plot_error(path, e))
    };
    let none = Ticks {
        step: 1.0,
        values: vec![],
    };
    // The labels take what they take: the plotting area's pixels set the
    // ranges, so that a metre is as many pixels up as across (true
    // aspect), the range extended upwards to fill it.
    let probe = build(Ticked::new(p.x.0..p.x.1, &none), Ticked::new(p.y.0..p.y.1, &none))?;
    let (pw, ph) = probe.plotting_area().dim_in_pixel();
    let y1 = p.y.0 + ph as f64 * (p.x.1 - p.x.0) / pw.max(1) as f64;
    // About one tick label's width of room between ticks across, two
    // lines' height up.
    let xt = round_ticks(p.x.0, p.x.1, (pw / (12 * s.text)).clamp(3, 6) as usize, false);
    let yt = round_ticks(p.y.0, y1, (ph / (5 * s.text)).clamp(3, 6) as usize, false);
    let mut c = build(Ticked::new(p.x.0..p.x.1, &xt), Ticked::new(p.y.0..y1, &yt))?;
    let y_label = fit_label(labels.1, ph, s.name);
    c.configure_mesh()
        .disable_mesh()
        .x_desc(labels.0)
        .y_desc(y_label)
        .label_style((FONT, s.text))
        .axis_desc_style((FONT, s.name))
        .x_label_formatter(&|v| xt.label(*v))
        .y_label_formatter(&|v| yt.label(*v))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    // A disk under 2 pixels across rasterises as a '+': drawn instead as a
    // square of its own area (at least a pixel), which reads as a dot.
    let small = |d: &&Disk| d.r * l.px < 2.0;
    c.draw_series(p.disks.iter().filter(|d| !small(d)).map(|d| {
        let r = (d.r * l.px).round() as i32;
        Circle::new((d.x, d.y), r, scale.colour(d.value).filled())
    }))
    .map_err(|e| plot_error(path, e))?;
    c.draw_series(p.disks.iter().filter(small).map(|d| {
        let h = (0.5 * std::f64::consts::PI.sqrt() * d.r).max(0.5 / l.px);
        Rectangle::new([(d.x - h, d.y - h), (d.x + h, d.y + h)], scale.colour(d.value).filled())
    }))
    .map_err(|e| plot_error(path, e))?;
    let thick = (s.text as f64 / 14.0).max(1.0);
    for line in &p.lines {
        let w = (line.width as f64 * thick).round() as u32;
        c.draw_series(LineSeries::new(
            line.points.iter().cloned(),
            line.colour.stroke_width(w),
        ))
        .map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// Where a label `w` px wide centred on pixel `centre` starts, moved in
/// where it would run past either edge of an area `edge` px wide.
fn label_left(centre: i32, w: u32, edge: i32) -> i32 {
    let w = w as i32;
    (centre - w / 2).clamp(2, (edge - w - 2).max(2))
}

/// A horizontal colour bar of `scale` from pixel `x.0` to `x.1` of `area`,
/// ticked at round values, with its label (already wrapped) below; text
/// `size` px high. No tick label runs past the area's edges.
pub fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    path: &Path,
    scale: &Scale,
    label: &[String],
    x: (i32, i32),
    size: u32,
) -> Result<()> {
    let (x0, x1) = x;
    let (top, bar) = ((size / 3) as i32, (3 * size / 4) as i32);
    for px in x0..x1 {
        let t = (px - x0) as f64 / (x1 - x0) as f64;
        let v = scale.lo + t * (scale.hi - scale.lo);
        area.draw(&Rectangle::new(
            [(px, top), (px + 1, top + bar)],
            scale.colour(v).filled(),
        ))
        .map_err(|e| plot_error(path, e))?;
    }
    area.draw(&Rectangle::new([(x0, top), (x1, top + bar)], BLACK.stroke_width(1)))
        .map_err(|e| plot_error(path, e))?;
    let ticks = round_ticks(scale.lo, scale.hi, 4, false);
    let edge = area.dim_in_pixel().0 as i32;
    for &v in &ticks.values {
        let px = x0 + ((v - scale.lo) / (scale.hi - scale.lo) * (x1 - x0) as f64).round() as i32;
        let tick = top + bar;
        area.draw(&PathElement::new(
            vec![(px, tick), (px, tick + (size / 4) as i32)],
            BLACK,
        ))
        .map_err(|e| plot_error(path, e))?;
        let text = ticks.label(v);
        let left = label_left(px, text_width(&text, size), edge);
        area.draw(&Text::new(text, (left, tick + (size / 3) as i32), (FONT, size)))
            .map_err(|e| plot_error(path, e))?;
    }
    let first = top + bar + (size / 3 + size + size / 2) as i32;
    for (k, line) in label.iter().enumerate() {
        area.draw(&Text::new(
            line.clone(),
            (x0, first + (k as f64 * 1.35 * size as f64) as i32),
            (FONT, size),
        ))
        .map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// An axis label that fits `room` pixels at `size` px: the whole label,
/// or its part before the first comma (the unit), so that a short panel's
/// vertical label does not run into the title above it.
fn fit_label(label: &str, room: u32, size: u32) -> &str {
    // A glyph is about 0.55 of the font size wide.
    let fits = |t: &str| (t.chars().count() as f64 * 0.55 * size as f64) <= room as f64;
    if fits(label) {
        label
    } else {
        label.split(',').next().unwrap_or(label)
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_label_too_long_for_its_panel_keeps_its_unit() {
        let label = "y (m), along the slope (downslope is down)";
        assert_eq!(fit_label(label, 1000, 20), label);
        assert_eq!(fit_label(label, 200, 20), "y (m)");
    }
    use super::*;

    /// A colour bar's last label (circle-small's touched the image's edge)
    /// moves in to stay whole; one in the middle stays centred.
    #[test]
    fn bar_labels_stay_inside() {
        assert_eq!(label_left(1780, 60, 1800), 1738);
        assert_eq!(label_left(0, 60, 1800), 2);
        assert_eq!(label_left(900, 60, 1800), 870);
    }
}
