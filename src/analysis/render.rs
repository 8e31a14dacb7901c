//! `nadare render`: pictures of the run itself. Chosen frames as PNG
//! snapshots and the whole run as an animated GIF, spheres to scale at true
//! aspect, coloured by their speed (or by their along-slope velocity
//! relative to the front's), optionally in the frame moving with the front. The view
//! follows the plane: the slope seen from above (x across, y along) for
//! `top`, from the side (y along, z up) for `side`, and for `3d` those two
//! and an oblique view from downslope, [`ELEVATION`] degrees above the
//! slope (pictures named `side-...` and `oblique-...`), the spheres nearest
//! the eye drawn last.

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
    /// Colour by the along-slope velocity relative to the front's (the mean
    /// of the 1 % most downslope spheres), in U0, rather than by the speed.
    pub relative: bool,
}

/// The oblique view's elevation above the slope, in degrees.
pub const ELEVATION: f64 = 30.0;

/// What was written.
#[derive(Debug, Clone)]
pub struct Rendered {
    pub pictures: Vec<PathBuf>,
    /// Frames that were left out of a cut-short trajectory, if any.
    pub skipped: Option<String>,
}

/// Pixels across the pictures (twice as many for a 3D state, whose layer
/// is wide across the slope).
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
    let solid = plane == Plane::ThreeD;
    let mut views: Vec<(Axes, &str)> = match plane {
        Plane::ThreeD => vec![
            (Axes::of(Plane::Top, solid, opts.moving), ""),
            (Axes::of(Plane::Side, solid, opts.moving), "side-"),
        ],
        p => vec![(Axes::of(p, solid, opts.moving), "")],
    };
    if solid {
        views.push((Axes::oblique(opts.moving), "oblique-"));
    }
    let mut pictures = vec![];
    for (axes, side) in views {
        let view = View::new(&frames, axes, a, u0, opts.relative);
        // The moving frame's pictures get names of their own, so that they
        // do not overwrite the fixed frame's.
        let prefix = format!("{side}{}", if opts.moving { "moving-" } else { "" });
        for &k in &chosen {
            let path = out.join(format!("{prefix}frame-{k:04}.png"));
            render::spheres(
                &path,
                &format!("{title}{}", view.axes.seen),
                if solid { 2 * WIDTH } else { WIDTH },
                &[view.panel(&frames[k])],
                &view.scale,
                view.axes.labels,
            )?;
            pictures.push(path);
        }
        if opts.animate {
            let path = out.join(format!("{prefix}animation.gif"));
            let all: Vec<Vec<Panel>> = frames.iter().map(|f| vec![view.panel(f)]).collect();
            render::animation(
                &path,
                &format!("{title}{}", view.axes.seen),
                GIF_WIDTH,
                &all,
                &view.scale,
                view.axes.labels,
                GIF_DELAY,
            )?;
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

/// Which directions go across and up the screen, and from where.
struct Axes {
    /// Unit vectors; `up` grows upslope in the top view and away from the
    /// slope in the side view.
    across: [f64; 3],
    up: [f64; 3],
    labels: (&'static str, &'static str),
    /// The direction toward the eye, for a 3D state (its spheres drawn in
    /// its order, the nearest last).
    depth: Option<[f64; 3]>,
    /// In the frame moving with the front.
    moving: bool,
    /// What the pictures' title adds: where the eye is, if not plain.
    seen: String,
}

/// The unit vector along coordinate `d`.
fn unit(d: usize) -> [f64; 3] {
    let mut e = [0.0; 3];
    e[d] = 1.0;
    e
}

fn dot(p: &[f64; 3], q: &[f64; 3]) -> f64 {
    p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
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
            across: unit(across),
            up: unit(up),
            labels,
            depth: solid.then_some(unit(depth)),
            moving,
            seen: String::new(),
        }
    }

    /// A 3D state seen from downslope, [`ELEVATION`] degrees above the
    /// slope: across the slope stays across the screen (x to the right),
    /// and up the screen is the slope's normal tilted away from the eye.
    fn oblique(moving: bool) -> Axes {
        let (s, c) = ELEVATION.to_radians().sin_cos();
        Axes {
            across: [1.0, 0.0, 0.0],
            up: [0.0, s, c],
            labels: ("x (m), across the slope", "up (m)"),
            depth: Some([0.0, -c, s]),
            moving,
            seen: format!(", seen from downslope {ELEVATION} degrees above the slope"),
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
        (dot(&q, &self.across), dot(&q, &self.up))
    }
}

/// How every frame is drawn: one extent and one colour scale for all, so
/// they compare.
struct View {
    axes: Axes,
    a: f64,
    u0: f64,
    relative: bool,
    x: (f64, f64),
    y: (f64, f64),
    scale: Scale,
}

impl View {
    /// The extent of all `frames` with a margin, and a scale that ends at
    /// the 99th percentile of the speeds (a few spheres pushed apart at
    /// the start would otherwise wash out the rest).
    fn new(frames: &[Frame], axes: Axes, a: f64, u0: f64, relative: bool) -> View {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut speeds = vec![];
        for (k, f) in frames.iter().enumerate() {
            let s = axes.shift(f);
            let front = front_velocity(f);
            for (p, v) in f.position.iter().zip(&f.velocity) {
                let (x, y) = axes.screen(p, s);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                // Relative speeds are largest as the starter spreads: their
                // scale is the flow's, over the second half of the frames.
                if !relative || 2 * k + 1 >= frames.len() {
                    speeds.push(colour(v, front, u0, relative).abs());
                }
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
            relative,
            scale: match (relative, if top > 0.0 { top } else { 1.0 }) {
                (false, top) => Scale {
                    label: "speed |v| / U0 (the top 1 % over all frames drawn at the end of the bar)".into(),
                    lo: 0.0,
                    hi: top,
                    diverging: false,
                },
                (true, top) => Scale {
                    label: "(v_y - v_front) / U0: blue ahead of the front's speed, red falling behind \
                            (the second half's top 1 % at the ends)"
                        .into(),
                    lo: -top,
                    hi: top,
                    diverging: true,
                },
            },
        }
    }

    fn panel(&self, f: &Frame) -> Panel {
        let s = self.axes.shift(f);
        let mut order: Vec<usize> = (0..f.position.len()).collect();
        if let Some(d) = &self.axes.depth {
            order.sort_by(|&i, &j| dot(&f.position[i], d).total_cmp(&dot(&f.position[j], d)));
        }
        let front = front_velocity(f);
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
                        value: colour(&f.velocity[i], front, self.u0, self.relative),
                    }
                })
                .collect(),
            lines: vec![],
        }
    }
}

/// A sphere's colour value, in U0: its speed, or its along-slope velocity
/// relative to the front's, `front` (negative: ahead of it, as in the side
/// view's pictures).
fn colour(v: &[f64; 3], front: f64, u0: f64, relative: bool) -> f64 {
    if relative {
        (v[1] - front) / u0
    } else {
        dot(v, v).sqrt() / u0
    }
}

/// The front's along-slope velocity: the mean of the 1 % most downslope
/// spheres' (at least one).
fn front_velocity(f: &Frame) -> f64 {
    let mut order: Vec<usize> = (0..f.position.len()).collect();
    let k = (f.position.len() / 100).max(1);
    order.select_nth_unstable_by(k - 1, |&i, &j| f.position[i][1].total_cmp(&f.position[j][1]));
    order[..k].iter().map(|&i| f.velocity[i][1]).sum::<f64>() / k as f64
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

#[cfg(test)]
mod tests {
    use super::*;

    /// From downslope at 30 degrees: height rises up the screen by cos 30,
    /// distance upslope by sin 30, across stays across; a sphere downslope
    /// is nearer the eye than one upslope, and one on top nearer than one
    /// below it.
    #[test]
    fn the_oblique_view_tilts_the_slope_away_from_the_eye() {
        let v = Axes::oblique(false);
        let (s, c) = ELEVATION.to_radians().sin_cos();
        let at = |p: [f64; 3], want: (f64, f64)| {
            let (x, y) = v.screen(&p, 0.0);
            assert!(
                (x - want.0).abs() < 1e-15 && (y - want.1).abs() < 1e-15,
                "{p:?}: {x}, {y}"
            );
        };
        at([0.0, 0.0, 1.0], (0.0, c));
        at([0.0, 1.0, 0.0], (0.0, s));
        at([2.0, 0.0, 0.0], (2.0, 0.0));
        let d = v.depth.unwrap();
        assert!(dot(&[0.0, -1.0, 0.0], &d) > dot(&[0.0, 1.0, 0.0], &d));
        assert!(dot(&[0.0, 0.0, 1.0], &d) > dot(&[0.0, 0.0, 0.0], &d));
    }

    /// 200 spheres, the two most downslope (1 %) moving at -2 and -4: the
    /// front moves at -3; a sphere at -1 falls behind it (+2), one at -5 is
    /// ahead (-2); without `relative`, the speed.
    #[test]
    fn relative_colours_are_taken_against_the_front() {
        let n = 200;
        let mut f = Frame {
            time: 0.0,
            id: (1..=n as u64).collect(),
            radius: vec![1.0; n],
            position: (0..n).map(|i| [0.0, i as f64, 0.0]).collect(),
            velocity: vec![[0.0, -1.0, 0.0]; n],
            force: vec![[0.0; 3]; n],
        };
        f.velocity[0] = [0.0, -2.0, 0.0];
        f.velocity[1] = [0.0, -4.0, 0.0];
        let front = front_velocity(&f);
        assert_eq!(front, -3.0);
        // A run of one frame has a second half: that frame.
        let view = View::new(
            std::slice::from_ref(&f),
            Axes::of(Plane::Top, false, false),
            1.0,
            1.0,
            true,
        );
        assert!(view.scale.hi > 0.0);
        assert_eq!(colour(&[0.0, -1.0, 0.0], front, 1.0, true), 2.0);
        assert_eq!(colour(&[0.0, -5.0, 0.0], front, 0.5, true), -4.0);
        assert_eq!(colour(&[3.0, -4.0, 0.0], front, 1.0, false), 5.0);
    }
}
