//! `nadare render`: pictures of the run itself. Chosen frames as PNG
//! snapshots and the whole run as an animated GIF, spheres to scale at true
//! aspect, coloured by their speed, optionally in the frame moving with the
//! front. The view follows the plane: the slope seen from above (x across,
//! y along) for `top`, from the side (y along, z up) for `side`, and both
//! for `3d` (the side view's pictures named `side-...`), the spheres
//! nearest the eye drawn last.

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
    /// Also write the whole run as `animation.gif` (`moving-animation.gif`
    /// in the moving frame, as the snapshots are `moving-frame-NNNN.png`).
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
    let chosen = chosen_frames(&opts.frames, frames.len(), dir)?;
    let a = frames[0].radius.iter().sum::<f64>() / frames[0].radius.len() as f64;
    let u0 = record.scene.physics().stokes_speed(plane, a);
    let out = dir.join("render");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    // A preset's or the demo's source is written `<preset NAME>`: the name
    // reads better without the brackets.
    let source = record.nadare.source.display().to_string();
    let title = format!(
        "{}, {} spheres, true aspect",
        source.trim_start_matches('<').trim_end_matches('>'),
        frames[0].radius.len()
    );
    let views: Vec<(Plane, &str)> = match plane {
        Plane::ThreeD => vec![(Plane::Top, ""), (Plane::Side, "side-")],
        p => vec![(p, "")],
    };
    let mut pictures = vec![];
    for (seen, side) in views {
        let view = View::new(&frames, Axes::of(seen, plane == Plane::ThreeD, opts.moving), a, u0);
        // The moving frame's pictures get names of their own, so that they
        // do not overwrite the fixed frame's.
        let prefix = format!("{side}{}", if opts.moving { "moving-" } else { "" });
        for &k in &chosen {
            let path = out.join(format!("{prefix}frame-{k:04}.png"));
            render::spheres(
                &path,
                &title,
                WIDTH,
                &[view.panel(&frames[k])],
                &view.scale,
                view.axes.labels,
            )?;
            pictures.push(path);
        }
        if opts.animate {
            let path = out.join(format!("{prefix}animation.gif"));
            let all: Vec<Vec<Panel>> = frames.iter().map(|f| vec![view.panel(f)]).collect();
            render::animation(&path, &title, GIF_WIDTH, &all, &view.scale, view.axes.labels, GIF_DELAY)?;
            pictures.push(path);
        }
    }
    Ok(Rendered { pictures, skipped })
}

/// The indices of the `asked` frames of `n` (negative counting from the
/// end; none: the first, middle and last), or which is out of range.
fn chosen_frames(asked: &[i64], n: usize, dir: &Path) -> Result<Vec<usize>> {
    if asked.is_empty() {
        return Ok(vec![0, (n - 1) / 2, n - 1]);
    }
    let n = n as i64;
    asked
        .iter()
        .map(|&k| {
            let i = if k < 0 { n + k } else { k };
            if (0..n).contains(&i) {
                Ok(i as usize)
            } else {
                Err(Error::Argument {
                    option: "--frames",
                    message: format!("frame {k} is outside 0..{} of {}", n - 1, dir.display()),
                })
            }
        })
        .collect()
}

/// Which coordinates go across and up the screen, and from where.
struct Axes {
    /// Coordinate indices; `up` grows upslope in the top view and away
    /// from the slope in the side view.
    across: usize,
    up: usize,
    labels: (&'static str, &'static str),
    /// The coordinate toward the eye, for a 3D state (its spheres drawn in
    /// its order, the nearest last).
    depth: Option<usize>,
    /// In the frame moving with the front.
    moving: bool,
}

impl Axes {
    /// The view from above (`Top`) or from the side (`Side`), of a 3D
    /// state if `solid`.
    fn of(seen: Plane, solid: bool, moving: bool) -> Axes {
        let (across, up, depth, labels) = match seen {
            Plane::Side => (
                1,
                2,
                0,
                ("y (m), along the slope (downslope is left)", "z (m), above the slope"),
            ),
            _ => (
                0,
                1,
                2,
                ("x (m), across the slope", "y (m), along the slope (downslope is down)"),
            ),
        };
        Axes {
            across,
            up,
            labels,
            depth: solid.then_some(depth),
            moving,
        }
    }

    /// How far frame `f` is shifted along the slope: to its most downslope
    /// sphere in the moving frame.
    fn shift(&self, f: &Frame) -> f64 {
        if self.moving {
            f.position.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min)
        } else {
            0.0
        }
    }

    /// Where a centre `p` goes on the screen, its frame shifted by `shift`.
    fn screen(&self, p: &[f64; 3], shift: f64) -> (f64, f64) {
        let q = [p[0], p[1] - shift, p[2]];
        (q[self.across], q[self.up])
    }
}

/// How every frame is drawn: one extent and one colour scale for all, so
/// they compare.
struct View {
    axes: Axes,
    a: f64,
    u0: f64,
    x: (f64, f64),
    y: (f64, f64),
    scale: Scale,
}

impl View {
    /// The extent of all `frames` with a margin, and a scale that ends at
    /// the 99th percentile of the speeds (a few spheres pushed apart at
    /// the start would otherwise wash out the rest).
    fn new(frames: &[Frame], axes: Axes, a: f64, u0: f64) -> View {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut speeds = vec![];
        for f in frames {
            let s = axes.shift(f);
            for (p, v) in f.position.iter().zip(&f.velocity) {
                let (x, y) = axes.screen(p, s);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                speeds.push(speed(v, u0));
            }
        }
        speeds.sort_by(f64::total_cmp);
        let top = speeds[(0.99 * (speeds.len() - 1) as f64) as usize];
        let margin = 3.0 * a;
        View {
            axes,
            a,
            u0,
            x: (x0 - margin, x1 + margin),
            y: (y0 - margin, y1 + margin),
            scale: Scale {
                label: "speed |v| / U0 (the top 1 % over all frames drawn at the end of the bar)".into(),
                lo: 0.0,
                hi: if top > 0.0 { top } else { 1.0 },
                diverging: false,
            },
        }
    }

    fn panel(&self, f: &Frame) -> Panel {
        let s = self.axes.shift(f);
        let mut order: Vec<usize> = (0..f.position.len()).collect();
        if let Some(d) = self.axes.depth {
            order.sort_by(|&i, &j| f.position[i][d].total_cmp(&f.position[j][d]));
        }
        Panel {
            title: format!(
                "t = {} a/U0 ({:.3e} s){}",
                flow_time(f.time * self.u0 / self.a),
                f.time,
                if self.axes.moving {
                    ", in the frame moving with the front"
                } else {
                    ""
                }
            ),
            x: self.x,
            y: self.y,
            disks: order
                .iter()
                .map(|&i| {
                    let (x, y) = self.axes.screen(&f.position[i], s);
                    Disk {
                        x,
                        y,
                        r: f.radius[i],
                        value: speed(&f.velocity[i], self.u0),
                    }
                })
                .collect(),
            lines: vec![],
        }
    }
}

/// A velocity's magnitude, in U0.
fn speed(v: &[f64; 3], u0: f64) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() / u0
}

/// A flow time for a title: one decimal, or three significant digits below
/// 1 (a large 3D run's frames are hundredths of a flow time apart).
fn flow_time(t: f64) -> String {
    if t == 0.0 || t >= 1.0 {
        format!("{t:.1}")
    } else {
        format!("{t:.2e}")
    }
}
