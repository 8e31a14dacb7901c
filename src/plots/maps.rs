//! Pictures of points in space: scatter panels on a common square range,
//! and maps of a grid's values, both at true aspect.

use super::{plot_error, register_font, render, COLORS, FONT};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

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
    // At least `extent`, and wide enough that no point leaves a panel; one
    // extent for all, so that the panels compare.
    let reach = panels
        .iter()
        .flat_map(|(_, p)| p.iter().map(|(a, b)| a.abs().max(b.abs())))
        .filter(|r| r.is_finite())
        .fold(0.0, f64::max);
    let extent = extent.max(1.05 * reach);
    let rows = panels.len().div_ceil(cols);
    let root = BitMapBackend::new(path, (300 * cols as u32, 300 * rows as u32 + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (head, body) = root.split_vertically(40);
    head.titled(title, (FONT, 22)).map_err(|e| plot_error(path, e))?;
    for (area, (label, pts)) in body.split_evenly((rows, cols)).iter().zip(panels) {
        let mut c = ChartBuilder::on(area)
            .caption(label, (FONT, 15))
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(45)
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

/// A map of a grid's values at true aspect (a metre as long across as up,
/// the whole fitted into about 900 x 1100 pixels), in the diverging
/// cool-warm palette symmetric about zero over the range that holds 98 % of
/// the cells, with a colour bar labelled `unit`; white cells hold no
/// spheres.
pub fn heatmap(
    path: &Path,
    title: &str,
    grid: &crate::measures::grid::Grid,
    labels: (&str, &str),
    unit: &str,
) -> Result<()> {
    register_font();
    let mut magnitudes: Vec<f64> = grid.values.iter().filter(|v| v.is_finite()).map(|v| v.abs()).collect();
    magnitudes.sort_by(f64::total_cmp);
    let scale = magnitudes
        .get((magnitudes.len().saturating_sub(1) as f64 * 0.98) as usize)
        .copied()
        .filter(|&q| q > 0.0)
        .unwrap_or(1.0);
    // The colours span the 98th percentile of |value|, so that a few
    // extreme cells do not wash out the rest; the label says so.
    let beyond = magnitudes.iter().filter(|&&m| m > scale).count();
    let clipped = if beyond > 0 {
        format!("; {beyond} cells beyond +-{scale:.3} drawn in the end colours")
    } else {
        String::new()
    };
    let palette = render::Scale {
        label: format!("{unit}; white: no spheres in the cell{clipped}"),
        lo: -scale,
        hi: scale,
        diverging: true,
    };
    draw_map(path, title, grid, labels, &palette)
}

/// A map of a grid's positive values (a height) at true aspect, in a
/// sequential palette from zero to the largest value, colour bar labelled
/// `unit`; white cells hold no spheres.
pub fn positive_map(
    path: &Path,
    title: &str,
    grid: &crate::measures::grid::Grid,
    labels: (&str, &str),
    unit: &str,
) -> Result<()> {
    register_font();
    let hi = grid
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m: f64, v| m.max(*v));
    let palette = render::Scale {
        label: format!("{unit}; white: no spheres in the cell"),
        lo: 0.0,
        hi: if hi > 0.0 { hi } else { 1.0 },
        diverging: false,
    };
    draw_map(path, title, grid, labels, &palette)
}

fn draw_map(
    path: &Path,
    title: &str,
    grid: &crate::measures::grid::Grid,
    labels: (&str, &str),
    palette: &render::Scale,
) -> Result<()> {
    let (x0, y0) = (grid.x0, grid.y0);
    let (x1, y1) = (x0 + grid.nx as f64 * grid.h, y0 + grid.ny as f64 * grid.h);
    let px = (900.0 / (x1 - x0)).min(1100.0 / (y1 - y0));
    let (pw, ph) = (((x1 - x0) * px).round() as u32, ((y1 - y0) * px).round() as u32);
    let (left, right, top, bottom) = (80u32, 30u32, 50u32, 150u32);
    let w = (pw + left + right).max(600);
    let root = BitMapBackend::new(path, (w, ph + top + bottom)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (head, rest) = root.split_vertically(top);
    head.titled(title, (FONT, 16)).map_err(|e| plot_error(path, e))?;
    let (map, bar) = rest.split_vertically(ph + 45);
    let (map, _) = map.split_horizontally(pw + left + right);
    let mut c = ChartBuilder::on(&map)
        .margin_right(right)
        .x_label_area_size(45)
        .y_label_area_size(left)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| plot_error(path, e))?;
    c.configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style((FONT, 13))
        .x_labels(5)
        .disable_mesh()
        .draw()
        .map_err(|e| plot_error(path, e))?;
    c.draw_series((0..grid.ny).flat_map(|iy| {
        (0..grid.nx).map(move |ix| {
            let (cx, cy) = (x0 + ix as f64 * grid.h, y0 + iy as f64 * grid.h);
            let v = grid.at(ix, iy);
            let colour = if v.is_finite() { palette.colour(v) } else { WHITE };
            Rectangle::new([(cx, cy), (cx + grid.h, cy + grid.h)], colour.filled())
        })
    }))
    .map_err(|e| plot_error(path, e))?;
    // The bar's text at the size of the map's labels.
    let text = 14;
    let label = render::wrap_px(&palette.label, text, w - left - right);
    render::colour_bar(&bar, path, palette, &label, (left as i32, (w - right) as i32), text)?;
    root.present().map_err(|e| plot_error(path, e))
}
