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
    let all = heads_of_every_frame(frames, out)?;
    let last = frames.last().expect("at least one frame");
    let maps = Maps::of(last, a, u0, v_front, y_front);
    maps.draw(out, a)?;
    write(&out.join("fields.csv"), &maps.fields())?;
    write(&out.join("vortices.csv"), &vortex_pair(&maps.per_second))?;
    let (_, last_heads) = all.last().expect("at least one frame");
    pictures::top_heads(&out.join("heads-last.png"), last, last_heads, u0)?;
    Ok(all)
}

/// The heads of every frame, as a table (heads.csv) and their count
/// against time (heads.png).
fn heads_of_every_frame(frames: &[Frame], out: &Path) -> Result<Vec<(f64, Vec<Head>)>> {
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
            integer: false,
        },
        Axis {
            label: "head count",
            log: false,
            integer: true,
        },
        &[Series {
            label: "heads".into(),
            points: all.iter().map(|(t, h)| (*t, h.len() as f64)).collect(),
            markers: true,
            errors: vec![],
        }],
    )?;
    Ok(all)
}

/// A frame's velocity maps over its front region, in the frame moving
/// with the front.
struct Maps {
    /// v_x / U0 and (v_y - v_front) / U0 on cells.
    vx: Grid,
    vy: Grid,
    /// Their curl, in U0 / a for the map and in 1/s for the vortex pair.
    vorticity: Grid,
    per_second: Grid,
    /// How far upslope of the front the maps reach, and their cell side (m).
    reach: f64,
    cell: f64,
}

impl Maps {
    fn of(f: &Frame, a: f64, u0: f64, v_front: f64, y_front: f64) -> Maps {
        let (near, reach) = front_region(f, y_front);
        let pts: Vec<(f64, f64)> = near
            .iter()
            .map(|&i| (f.position[i][0], f.position[i][1] - y_front))
            .collect();
        let h = cell_side(f, &near, &pts, a);
        let vx: Vec<f64> = near.iter().map(|&i| f.velocity[i][0] / u0).collect();
        let vy: Vec<f64> = near.iter().map(|&i| (f.velocity[i][1] - v_front) / u0).collect();
        let (gx, gy) = (Grid::mean_of(&pts, &vx, h), Grid::mean_of(&pts, &vy, h));
        // The curl of velocities in U0 over lengths in m, in U0 / m; times a,
        // in U0 / a for the map, times U0 in 1/s for the vortex pair's table.
        let curl = Grid::curl(&gx, &gy);
        let mut w = curl.clone();
        w.values.iter_mut().for_each(|v| *v *= a);
        let mut per_second = curl;
        per_second.values.iter_mut().for_each(|v| *v *= u0);
        Maps {
            vx: gx,
            vy: gy,
            vorticity: w,
            per_second,
            reach,
            cell: h,
        }
    }

    /// The maps of v_x, v_y - v_front and the vorticity (map_vx.png,
    /// map_vy.png, vorticity.png).
    fn draw(&self, out: &Path, a: f64) -> Result<()> {
        let labels = ("x (m), across the slope", "y - y_front (m), upslope");
        let window = format!(
            "last frame, the front and {:.0} a behind, cells of {:.1} a",
            self.reach / a,
            self.cell / a
        );
        plots::heatmap(
            &out.join("map_vx.png"),
            &format!("v_x, {window}"),
            &self.vx,
            labels,
            "v_x / U0 (red: +x)",
        )?;
        plots::heatmap(
            &out.join("map_vy.png"),
            &format!("v_y - v_front, {window}"),
            &self.vy,
            labels,
            "(v_y - v_front) / U0 (red: upslope of the front's motion, blue: downslope)",
        )?;
        plots::heatmap(
            &out.join("vorticity.png"),
            &format!("vorticity, {window}"),
            &self.vorticity,
            labels,
            "vorticity a / U0 (red: anticlockwise); white also where a neighbour cell is empty",
        )
    }

    /// The maps' cells that hold spheres, one row each (fields.csv).
    fn fields(&self) -> String {
        let (gx, gy, w) = (&self.vx, &self.vy, &self.vorticity);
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
        fields
    }
}

/// The spheres of the front region and how far upslope it reaches: from
/// the front upslope three times the avalanche's width across (the head
/// and what feeds it).
fn front_region(f: &Frame, y_front: f64) -> (Vec<usize>, f64) {
    let (x_lo, x_hi) = f
        .position
        .iter()
        .fold((f64::MAX, f64::MIN), |m, p| (m.0.min(p[0]), m.1.max(p[0])));
    let reach = 3.0 * (x_hi - x_lo);
    let near = (0..f.position.len())
        .filter(|&i| f.position[i][1] - y_front <= reach)
        .collect();
    (near, reach)
}

/// The maps' cell side: cells holding about [`MAP_SPHERES`] spheres where
/// the region (spheres `near`, centres `pts`) is dense on average, so that
/// its interior has no empty stripes; at least [`MAP_CELL`] radii.
fn cell_side(f: &Frame, near: &[usize], pts: &[(f64, f64)], a: f64) -> f64 {
    let area: f64 = near.iter().map(|&i| std::f64::consts::PI * f.radius[i].powi(2)).sum();
    let occupied = Grid::mean_of(pts, &vec![0.0; pts.len()], MAP_CELL * a);
    let cells = occupied.values.iter().filter(|v| v.is_finite()).count().max(1) as f64;
    let phi = area / (cells * (MAP_CELL * a).powi(2));
    (MAP_CELL * a).max(a * (MAP_SPHERES * std::f64::consts::PI / phi).sqrt())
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
