//! The top view's part of `analyze`: the heads of every frame, and in the
//! last frame the velocity maps in the frame moving with the front, the
//! vorticity and its vortex pair, and the picture with the heads marked.

use super::{write, Frame};
use crate::analysis::pictures;
use crate::error::Result;
use crate::measures::grid::Grid;
use crate::measures::heads::{self, Head};
use crate::plots::{self, Axis, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Smallest cell side of the velocity maps, in mean radii...
const MAP_CELL: f64 = 6.0;
/// ...grown so that cells hold about this many spheres on average.
const MAP_SPHERES: f64 = 4.0;

/// The top view: heads of every frame (heads.csv, heads.png), the last
/// frame's velocity maps and vortex pair, and its picture with the heads.
pub(super) fn top_view(
    frames: &[Frame],
    out: &Path,
    a: f64,
    u0: f64,
    v_front: f64,
    y_front: f64,
) -> Result<Vec<(f64, Vec<Head>)>> {
    let mut head_table = String::from("time,head,x,width,thickness,tip_y,count\n");
    let mut all = vec![];
    for f in frames {
        let hs = heads::heads(&f.position, &f.radius);
        for (i, h) in hs.iter().enumerate() {
            writeln!(
                head_table,
                "{:e},{i},{:e},{:e},{:e},{:e},{}",
                f.time, h.x, h.width, h.thickness, h.tip_y, h.count
            )
            .unwrap();
        }
        all.push((f.time, hs));
    }
    write(&out.join("heads.csv"), &head_table)?;
    plots::chart(
        &out.join("heads.png"),
        "Heads at the front",
        Axis {
            label: "time (s)",
            log: false,
        },
        Axis {
            label: "head count",
            log: false,
        },
        &[Series {
            label: "heads".into(),
            points: all.iter().map(|(t, h)| (*t, h.len() as f64)).collect(),
            markers: true,
            errors: vec![],
        }],
    )?;
    let last = frames.last().expect("at least one frame");
    // The maps cover the front region: from the front upslope three times
    // the avalanche's width across (the head and what feeds it).
    let (x_lo, x_hi) = last
        .position
        .iter()
        .fold((f64::MAX, f64::MIN), |m, p| (m.0.min(p[0]), m.1.max(p[0])));
    let reach = 3.0 * (x_hi - x_lo);
    let near: Vec<usize> = (0..last.position.len())
        .filter(|&i| last.position[i][1] - y_front <= reach)
        .collect();
    let pts: Vec<(f64, f64)> = near
        .iter()
        .map(|&i| (last.position[i][0], last.position[i][1] - y_front))
        .collect();
    // Cells holding about MAP_SPHERES spheres where the region is dense on
    // average, so that its interior has no empty stripes.
    let area: f64 = near
        .iter()
        .map(|&i| std::f64::consts::PI * last.radius[i].powi(2))
        .sum();
    let occupied = Grid::mean_of(&pts, &vec![0.0; pts.len()], MAP_CELL * a);
    let cells = occupied.values.iter().filter(|v| v.is_finite()).count().max(1) as f64;
    let phi = area / (cells * (MAP_CELL * a).powi(2));
    let h = (MAP_CELL * a).max(a * (MAP_SPHERES * std::f64::consts::PI / phi).sqrt());
    let vx: Vec<f64> = near.iter().map(|&i| last.velocity[i][0] / u0).collect();
    let vy: Vec<f64> = near.iter().map(|&i| (last.velocity[i][1] - v_front) / u0).collect();
    let (gx, gy) = (Grid::mean_of(&pts, &vx, h), Grid::mean_of(&pts, &vy, h));
    // The curl of velocities in U0 over lengths in m, in U0 / m; times a,
    // in U0 / a for the map, times U0 in 1/s for the vortex pair's table.
    let curl = Grid::curl(&gx, &gy);
    let mut w = curl.clone();
    w.values.iter_mut().for_each(|v| *v *= a);
    let mut per_second = curl;
    per_second.values.iter_mut().for_each(|v| *v *= u0);
    let labels = ("x (m), across the slope", "y - y_front (m), upslope");
    let window = format!(
        "last frame, the front and {:.0} a behind, cells of {:.1} a",
        reach / a,
        h / a
    );
    plots::heatmap(
        &out.join("map_vx.png"),
        &format!("v_x, {window}"),
        &gx,
        labels,
        "v_x / U0 (red: +x)",
    )?;
    plots::heatmap(
        &out.join("map_vy.png"),
        &format!("v_y - v_front, {window}"),
        &gy,
        labels,
        "(v_y - v_front) / U0 (red: upslope of the front's motion, blue: downslope)",
    )?;
    plots::heatmap(
        &out.join("vorticity.png"),
        &format!("vorticity, {window}"),
        &w,
        labels,
        "vorticity a / U0 (red: anticlockwise); white also where a neighbour cell is empty",
    )?;
    let mut fields = String::from("x,y_rel,vx_over_u0,vy_rel_over_u0,vorticity_a_over_u0\n");
    for iy in 0..gx.ny {
        for ix in 0..gx.nx {
            if gx.at(ix, iy).is_finite() {
                let (x, y) = gx.centre(ix, iy);
                writeln!(
                    fields,
                    "{x:e},{y:e},{:e},{:e},{:e}",
                    gx.at(ix, iy),
                    gy.at(ix, iy),
                    w.at(ix, iy)
                )
                .unwrap();
            }
        }
    }
    write(&out.join("fields.csv"), &fields)?;
    write(&out.join("vortices.csv"), &vortex_pair(&per_second))?;
    let (_, last_heads) = all.last().expect("at least one frame");
    pictures::top_heads(&out.join("heads-last.png"), last, last_heads, u0)?;
    Ok(all)
}

/// The strongest cell of each sign of the vorticity and the circulation of
/// each sign (sum of w h^2 over the cells of that sign).
fn vortex_pair(w: &Grid) -> String {
    let mut s = String::from("sign,x,y_rel,peak_vorticity,circulation\n");
    for sign in [1.0, -1.0] {
        let mut best: Option<(usize, usize, f64)> = None;
        let mut circulation = 0.0;
        for iy in 0..w.ny {
            for ix in 0..w.nx {
                let v = w.at(ix, iy) * sign;
                if v.is_finite() && v > 0.0 {
                    circulation += v * w.h * w.h;
                    if best.is_none_or(|b| v > b.2) {
                        best = Some((ix, iy, v));
                    }
                }
            }
        }
        if let Some((ix, iy, v)) = best {
            let (x, y) = w.centre(ix, iy);
            writeln!(
                s,
                "{},{x:e},{y:e},{:e},{:e}",
                if sign > 0.0 { "+" } else { "-" },
                sign * v,
                sign * circulation
            )
            .unwrap();
        }
    }
    s
}
