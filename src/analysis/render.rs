//! `nadare render`: pictures of the run itself. Chosen frames as PNG
//! snapshots and the whole run as an animated GIF, spheres to scale at true
//! aspect, coloured by their speed, optionally in the frame moving with the
//! front. The view follows the plane: the slope seen from above (x across,
//! y along) for `top` and `3d`, from the side (y along, z up) for `side`.

use super::frames::{read_frames, Frame};
use crate::error::{Error, Result};
use crate::plots::render::{self, Disk, Panel, Scale};
use crate::rundir::{read_record, TRAJECTORY};
use crate::state::Plane;
use std::path::{Path, PathBuf};

/// What to draw.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Frame indices to write as PNG (0 is the first; negative counts from
    /// the end); none: the first, middle and last.
    pub frames: Vec<i64>,
    /// Draw in the frame moving with the front (its most downslope sphere
    /// at y = 0) rather than in the slope's frame.
    pub moving: bool,
    /// Also write the whole run as `animation.gif`.
    pub animate: bool,
}

/// What was written.
#[derive(Debug, Clone)]
pub struct Rendered {
    pub pictures: Vec<PathBuf>,
    /// Frames that were left out of a cut-short trajectory, if any.
    pub skipped: Option<String>,
}

/// Pixels across the pictures.
const WIDTH: u32 = 1000;
/// Pixels across the animation (smaller: one image per frame).
const GIF_WIDTH: u32 = 720;
/// Delay between the animation's frames (ms).
const GIF_DELAY: u32 = 150;

/// Renders the run in `dir` into `dir/render/`.
pub fn render(dir: &Path, opts: &Options) -> Result<Rendered> {
    let record = read_record(dir)?;
    let plane = record.scene.scene.plane;
    let (frames, skipped) = read_frames(&dir.join(TRAJECTORY))?;
    if frames.is_empty() || frames.iter().any(|f| f.radius.is_empty()) {
        return Err(Error::Data {
            path: dir.join(TRAJECTORY),
            message: "no frames, or a frame without spheres".into(),
        });
    }
    let n = frames.len() as i64;
    let chosen: Vec<usize> = if opts.frames.is_empty() {
        vec![0, (n as usize - 1) / 2, n as usize - 1]
    } else {
        opts.frames
            .iter()
            .map(|&k| {
                let i = if k < 0 { n + k } else { k };
                if (0..n).contains(&i) {
                    Ok(i as usize)
                } else {
                    Err(Error::Option {
                        option: "--frames",
                        message: format!("frame {k} is outside 0..{} of {}", n - 1, dir.display()),
                    })
                }
            })
            .collect::<Result<_>>()?
    };
    let a = frames[0].radius.iter().sum::<f64>() / frames[0].radius.len() as f64;
    let u0 = record.scene.physics().stokes_speed(plane, a);
    // Screen axes: (across, up) as coordinate indices; `up` grows upslope
    // in the top view and away from the slope in the side view.
    let (ax, ay, labels) = match plane {
        Plane::Side => (
            1,
            2,
            ("y (m), along the slope (downslope is left)", "z (m), above the slope"),
        ),
        _ => (
            0,
            1,
            ("x (m), across the slope", "y (m), along the slope (downslope is down)"),
        ),
    };
    let shift = |f: &Frame| {
        if opts.moving {
            f.position.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min)
        } else {
            0.0
        }
    };
    // One extent and one colour scale for every frame, so they compare;
    // the scale ends at the 99th percentile of the speeds (a few spheres
    // pushed apart at the start would otherwise wash out the rest).
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut speeds = vec![];
    for f in &frames {
        let s = shift(f);
        for (p, v) in f.position.iter().zip(&f.velocity) {
            let q = [p[0], p[1] - s, p[2]];
            (x0, x1, y0, y1) = (x0.min(q[ax]), x1.max(q[ax]), y0.min(q[ay]), y1.max(q[ay]));
            speeds.push((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() / u0);
        }
    }
    speeds.sort_by(f64::total_cmp);
    let top = speeds[(0.99 * (speeds.len() - 1) as f64) as usize];
    let margin = 3.0 * a;
    let scale = Scale {
        label: "speed |v| / U0 (the top 1 % over all frames drawn at the end of the bar)".into(),
        lo: 0.0,
        hi: if top > 0.0 { top } else { 1.0 },
        diverging: false,
    };
    let panel = |f: &Frame| {
        let s = shift(f);
        Panel {
            title: format!(
                "t = {:.1} a/U0 ({:.3e} s){}",
                f.time * u0 / a,
                f.time,
                if opts.moving {
                    ", in the frame moving with the front"
                } else {
                    ""
                }
            ),
            x: (x0 - margin, x1 + margin),
            y: (y0 - margin, y1 + margin),
            disks: f
                .position
                .iter()
                .zip(&f.velocity)
                .zip(&f.radius)
                .map(|((p, v), &r)| {
                    let q = [p[0], p[1] - s, p[2]];
                    Disk {
                        x: q[ax],
                        y: q[ay],
                        r,
                        value: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() / u0,
                    }
                })
                .collect(),
            lines: vec![],
        }
    };
    let out = dir.join("render");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let title = format!(
        "{}, {} spheres, true aspect",
        record.nadare.source.display(),
        frames[0].radius.len()
    );
    let mut pictures = vec![];
    for &k in &chosen {
        let path = out.join(format!("frame-{k:04}.png"));
        render::spheres(&path, &title, WIDTH, &[panel(&frames[k])], &scale, labels)?;
        pictures.push(path);
    }
    if opts.animate {
        let path = out.join("animation.gif");
        let all: Vec<Vec<Panel>> = frames.iter().map(|f| vec![panel(f)]).collect();
        render::animation(&path, &title, GIF_WIDTH, &all, &scale, labels, GIF_DELAY)?;
        pictures.push(path);
    }
    Ok(Rendered { pictures, skipped })
}
