//! One run of a mixture at three times, every sphere to scale and coloured
//! by its size: where the large ones go.

use super::points::{Point, View};
use crate::analysis::frames::read_frames;
use crate::error::Result;
use crate::plots::render::{self, Disk, Panel, Scale};
use crate::reproduce::context::{Context, Ensemble};
use crate::rundir::TRAJECTORY;

/// Pixels across.
const WIDTH: u32 = 1800;

/// Sample 1 of `e` (made at `p`) at its first, middle and last frames, in
/// `ctx.out/name`: the top view seen from above, the side view from the
/// side, each panel's window the spheres' extent.
pub fn draw(ctx: &Context, p: &Point, e: &Ensemble, name: &str) -> Result<()> {
    let (frames, _) = read_frames(&e.dirs[0].join(TRAJECTORY))?;
    let a = e.radius();
    let flow = e.flow_time();
    let picks = [0, frames.len() / 2, frames.len().saturating_sub(1)];
    let panels: Vec<Panel> = picks
        .iter()
        .map(|&k| {
            let f = &frames[k];
            let disks: Vec<Disk> = f
                .position
                .iter()
                .zip(&f.radius)
                .map(|(x, &r)| {
                    let (u, v) = match p.view {
                        View::Side => (x[1], x[2]),
                        _ => (x[0], x[1]),
                    };
                    Disk {
                        x: u,
                        y: v,
                        r,
                        value: r / a,
                    }
                })
                .collect();
            let span = |c: fn(&Disk) -> f64| {
                let (lo, hi) = disks.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, d| {
                    (m.0.min(c(d) - d.r), m.1.max(c(d) + d.r))
                });
                (lo - 3.0 * a, hi + 3.0 * a)
            };
            Panel {
                title: format!("t = {:.0} a/U0", f.time / flow),
                x: span(|d| d.x),
                y: if p.view == View::Side {
                    (0.0, span(|d| d.y).1)
                } else {
                    span(|d| d.y)
                },
                disks,
                lines: vec![],
            }
        })
        .collect();
    let scale = Scale {
        label: "radius / small radius a".into(),
        lo: 0.9,
        hi: 1.05 * p.ratio,
        diverging: false,
    };
    let labels = match p.view {
        View::Side => ("y (m), down the slope to the left", "z (m), above the slope"),
        _ => ("x (m), across the slope", "y (m), downslope at the bottom"),
    };
    let title = format!(
        "{:.0} % {} times larger, sample 1, true aspect",
        100.0 * p.fraction,
        p.ratio
    );
    render::spheres(&ctx.out.join(name), &title, WIDTH, &panels, &scale, labels)
}
