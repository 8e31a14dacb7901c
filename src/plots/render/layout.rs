//! Where everything goes in a picture of spheres: text and margins in
//! proportion to the figure's width, the grid of panels, their titles
//! wrapped to their cells, the legend's rows and the colour bar.

use super::super::FONT;
use super::Panel;
use plotters::prelude::*;

/// Text and margins (px) in proportion to the figure's width: text 28 px
/// high at 1800 px across, about 7 pt when the figure is printed 6.5 in
/// wide; never below 11 px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sizes {
    /// Tick labels, panel titles, the legend and the colour bar.
    pub(super) text: u32,
    /// Axis names.
    pub(super) name: u32,
    /// The figure's title.
    pub(super) title: u32,
    /// Left of a panel: its y tick labels and axis name, off the edge by a
    /// quarter of the text; right of it: room for half the last x tick
    /// label.
    pub(super) left: u32,
    pub(super) right: u32,
    /// Under a panel: its x tick labels and axis name.
    pub(super) below: u32,
    /// One line of text.
    pub(super) line: u32,
}

impl Sizes {
    pub(super) fn of(width: u32) -> Sizes {
        let t = (width as f64 / 64.0).max(11.0);
        let px = |k: f64| (k * t).round() as u32;
        Sizes {
            text: px(1.0),
            name: px(1.1),
            title: px(1.3),
            left: px(6.5),
            right: px(1.8),
            below: px(3.3),
            line: px(1.35),
        }
    }

    /// The title's band at the top.
    pub(super) fn head(&self) -> u32 {
        2 * self.title
    }
}

/// A figure at most this many times as tall as it is wide: a portrait
/// page's shape.
pub(super) const TALLEST: f64 = 4.0 / 3.0;

/// Where everything of a figure of stacked panels goes (px).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    pub(super) sizes: Sizes,
    /// Pixels per metre, the same in every panel and both directions.
    pub(super) px: f64,
    /// Panels per row, and the width of a row's cell.
    pub(super) cols: usize,
    pub(super) cell: u32,
    /// Each panel's title, wrapped to its cell.
    pub(super) captions: Vec<Vec<String>>,
    /// Each row's height, its titles included.
    pub(super) rows: Vec<u32>,
    /// The legend's entries (label, colour) and their rows.
    pub(super) legend: Vec<(String, RGBColor)>,
    pub(super) legend_rows: Vec<Vec<usize>>,
    /// The colour bar's label, wrapped.
    pub(super) bar_label: Vec<String>,
    pub(super) width: u32,
    pub(super) total: u32,
}

impl Layout {
    pub(super) fn legend_height(&self) -> u32 {
        legend_height(&self.sizes, self.legend_rows.len())
    }
}

/// The colour bar's band: the bar, its ticks' labels, its label's `lines`.
pub(super) fn bar_height(s: &Sizes, lines: usize) -> u32 {
    3 * s.text + s.line * lines as u32 + s.text / 2
}

pub(super) fn legend_height(s: &Sizes, rows: usize) -> u32 {
    s.line * rows as u32 + s.text / 2
}

/// How wide `text` is in the shipped font at `size` px (estimated at 0.6
/// of the size a character if the font cannot say).
pub(super) fn text_width(text: &str, size: u32) -> u32 {
    (FONT, size)
        .into_font()
        .box_size(text)
        .map(|(w, _)| w)
        .unwrap_or((0.6 * size as f64 * text.chars().count() as f64) as u32)
}

/// `text` in lines no wider than `room` px at `size`, broken at spaces (a
/// word wider than `room` alone on its line).
pub(crate) fn wrap_px(text: &str, size: u32, room: u32) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(last) if text_width(&format!("{last} {word}"), size) <= room => {
                last.push(' ');
                last.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// The legend's entries in rows across `width`: a swatch and its label.
pub(super) fn legend_rows(s: &Sizes, legend: &[(String, RGBColor)], width: u32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![];
    let mut used = width;
    for (k, (label, _)) in legend.iter().enumerate() {
        let w = 3 * s.text + text_width(label, s.text);
        if used + w > width.saturating_sub(s.left) {
            rows.push(vec![]);
            used = 0;
        }
        rows.last_mut().expect("a row begun").push(k);
        used += w;
    }
    rows
}

/// The layout of `panels` in a figure `width` px across: the number of
/// columns that draws the spheres largest while the figure stays within
/// [`TALLEST`] times its width (fewer columns where it is as good), each
/// panel's title wrapped to its cell; a figure narrower than `width` where
/// its height limits the scale.
pub(super) fn layout(width: u32, panels: &[Panel], bar_label: &str) -> Layout {
    let s = Sizes::of(width);
    let mut legend: Vec<(String, RGBColor)> = vec![];
    for l in panels.iter().flat_map(|p| &p.lines) {
        if !legend.iter().any(|(t, _)| *t == l.label) {
            legend.push((l.label.clone(), l.colour));
        }
    }
    let metres = panels.iter().map(|p| p.x.1 - p.x.0).fold(0.0, f64::max);
    let n = panels.len().max(1);
    let at = |cols: usize, cell: u32, px: f64| {
        let captions: Vec<Vec<String>> = panels
            .iter()
            .map(|p| wrap_px(&p.title, s.text, cell.saturating_sub(s.right)))
            .collect();
        let rows: Vec<u32> = panels
            .chunks(cols)
            .zip(captions.chunks(cols))
            .map(|(row, caps)| {
                let lines = caps.iter().map(Vec::len).max().unwrap_or(0) as u32;
                let up = row.iter().map(|p| p.y.1 - p.y.0).fold(0.0, f64::max);
                s.line * lines + s.text / 2 + (up * px).round().max(20.0) as u32 + s.below + s.text / 2
            })
            .collect();
        let width = (cell * cols as u32).min(width);
        let legend_rows = legend_rows(&s, &legend, width);
        let bar_label = wrap_px(bar_label, s.text, width.saturating_sub(s.left + s.right));
        let total = s.head()
            + rows.iter().sum::<u32>()
            + legend_height(&s, legend_rows.len())
            + bar_height(&s, bar_label.len());
        Layout {
            sizes: s,
            px,
            cols,
            cell,
            captions,
            rows,
            legend: legend.clone(),
            legend_rows,
            bar_label,
            width,
            total,
        }
    };
    // The scale at which a layout of `cols` columns fits: across, the
    // widest panel fills its cell; down, the figure's height (its text
    // taken at the full cell) stays within the tallest shape.
    let fit = |cols: usize| {
        let cell = width / cols as u32;
        let across = cell.saturating_sub(s.left + s.right) as f64 / metres;
        let probe = at(cols, cell, 0.0);
        let fixed = probe.total - probe.rows.len() as u32 * 20;
        let up: f64 = panels
            .chunks(cols)
            .map(|row| row.iter().map(|p| p.y.1 - p.y.0).fold(0.0, f64::max))
            .sum();
        let down = (TALLEST * width as f64 - fixed as f64).max(0.0) / up;
        (cols, across.min(down))
    };
    let mut best = fit(1);
    for cols in 2..=n {
        let c = fit(cols);
        if c.1 > 1.01 * best.1 {
            best = c;
        }
    }
    let (cols, px) = best;
    if !(px.is_finite() && px > 0.0) {
        // No extent to scale (an empty or degenerate window): one column.
        return at(1, width, 1.0);
    }
    // The cells only as wide as the panels need, but no narrower than half
    // the figure (the legend and the colour bar need the room).
    let cell = ((metres * px).ceil() as u32 + s.left + s.right)
        .max(width / (2 * cols as u32))
        .min(width / cols as u32);
    at(cols, cell, px)
}

#[cfg(test)]
mod tests {
    use super::super::super::register_font;
    use super::*;

    fn panel(title: &str, w: f64, h: f64) -> Panel {
        Panel {
            title: title.into(),
            x: (0.0, w),
            y: (0.0, h),
            disks: vec![],
            lines: vec![],
        }
    }

    #[test]
    fn text_grows_with_the_figure() {
        assert_eq!(Sizes::of(1800).text, 28);
        assert_eq!(Sizes::of(900).text, 14);
        assert_eq!(Sizes::of(300).text, 11);
        let (small, large) = (Sizes::of(900), Sizes::of(1800));
        assert!(large.left > small.left && large.below > small.below);
    }

    /// The stokes-drag head: five panels about as tall as wide went one
    /// under another into a figure 1800 x 6520 px; side by side they fit
    /// a page.
    #[test]
    fn tall_panels_go_side_by_side() {
        register_font();
        let panels: Vec<Panel> = (0..5).map(|k| panel(&format!("t = {k}"), 0.11, 0.08)).collect();
        let l = layout(1800, &panels, "speed");
        assert!(l.cols >= 2, "{} columns", l.cols);
        assert!(l.total as f64 <= 1.05 * TALLEST * 1800.0, "{} px tall", l.total);
        assert_eq!(l.rows.len(), 5usize.div_ceil(l.cols));
        // Flat panels (the side view's pile) stay one under another.
        let flat: Vec<Panel> = (0..5).map(|k| panel(&format!("t = {k}"), 0.125, 0.02)).collect();
        assert_eq!(layout(1800, &flat, "speed").cols, 1);
    }

    /// One window much taller than wide (a top view's long front region)
    /// makes a figure narrower than asked, not one three times as tall.
    #[test]
    fn a_tall_window_narrows_the_figure() {
        register_font();
        let l = layout(1800, &[panel("t", 0.37, 1.0)], "downslope speed -v_y / U0");
        assert!(l.width < 1800, "{} px wide", l.width);
        assert!(l.total as f64 <= 1.05 * TALLEST * 1800.0, "{} px tall", l.total);
        // The window's metre is as many pixels as the scale says, both ways.
        assert!((0.37 * l.px).round() as u32 + l.sizes.left + l.sizes.right <= l.cell);
    }

    /// Titles wrap to their cell; the colour bar's label to the figure.
    #[test]
    fn titles_wrap_to_their_cell() {
        register_font();
        let long = "t = 7.0 a/U0: head 37.9 a high, 187 a long; tail 174 a (19 % of spheres, 11.4 a thick); \
                    front 34 deg (fit), 22 deg (chord); 270 stragglers (367 outside the window)";
        let l = layout(1800, &[panel(long, 0.125, 0.03), panel(long, 0.125, 0.03)], long);
        let s = l.sizes;
        for line in l.captions.iter().flatten() {
            assert!(text_width(line, s.text) <= l.cell, "{line}");
        }
        assert!(l.captions[0].len() >= 2);
        for line in &l.bar_label {
            assert!(text_width(line, s.text) <= l.width - s.left - s.right, "{line}");
        }
    }
}
