//! `nadare analyze DIR`: measurements of a finished (or running) run from
//! its output folder, as CSV tables and PNG figures in `DIR/analysis/`.
//!
//! Every frame: front (mean y of the 1 % most downslope centres) and its
//! speed, centroid, spread; in the top view the heads ([`crate::measures::heads`]),
//! in the side view the pile, head, tail and frontal angle
//! ([`crate::measures::side`]). The top view's last frame: velocity maps in the frame
//! moving with the front (the paper's Fig. 3), the vorticity and its vortex
//! pair, and a picture with the heads marked. The side view: pictures of
//! the pile at true aspect in the frame moving with the front, spheres
//! coloured by their along-slope velocity relative to the front (the
//! paper's Fig. 7b), with the outline, head, tail and fitted front drawn.

use super::frames::{read_frames, Frame};
use super::pictures;
use crate::error::{Error, Result};
use crate::measures::grid::Grid;
use crate::measures::heads::{self, Head};
use crate::measures::side::{self, Part, SideProfile};
use crate::measures::{centroid_and_front, front_mean};
use crate::plots::{self, Axis, Series};
use crate::rundir::{read_record, TRAJECTORY};
use crate::state::Plane;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Smallest cell side of the velocity maps, in mean radii...
const MAP_CELL: f64 = 6.0;
/// ...grown so that cells hold about this many spheres on average.
const MAP_SPHERES: f64 = 4.0;
/// Fraction of spheres that makes the front.
const FRONT_FRACTION: f64 = 0.01;

/// The side view's pile in one frame, with its speeds (m/s, downslope
/// positive).
#[derive(Debug, Clone)]
pub struct SideFrame {
    pub time: f64,
    pub pile: SideProfile,
    /// Of the pile's front (central differences over frames; NaN with one
    /// frame).
    pub front_speed: f64,
    /// Mean along-slope speed of the head's and of the tail's spheres (NaN
    /// where the part is empty).
    pub head_speed: f64,
    pub tail_speed: f64,
    /// Share of the 5 % fastest spheres that are in the head.
    pub fastest_in_head: f64,
}

/// What `analyze` found, frame by frame.
pub struct Findings {
    pub frames: usize,
    /// Number of spheres.
    pub spheres: usize,
    pub out: PathBuf,
    /// Mean radius of the spheres.
    pub radius: f64,
    /// Time and heads of every frame (top view).
    pub heads: Vec<(f64, Vec<Head>)>,
    /// The pile of every frame that has one (side view).
    pub side: Vec<SideFrame>,
    /// The Stokes speed U0 of one sphere of the mean radius (m/s).
    pub stokes_speed: f64,
    /// Time, front position (y, m) and front speed (m/s) of every frame.
    pub front: Vec<(f64, f64, f64)>,
    /// What was left out of the trajectory (a cut-short last frame), if
    /// anything.
    pub skipped: Option<String>,
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Analyses the run in `dir` into `dir/analysis/`.
pub fn analyze(dir: &Path) -> Result<Findings> {
    let record = read_record(dir)?;
    let plane = record.scene.scene.plane;
    let (frames, skipped) = read_frames(&dir.join(TRAJECTORY))?;
    let Some(last) = frames.last() else {
        return Err(Error::Data {
            path: dir.join(TRAJECTORY),
            message: "no frames".into(),
        });
    };
    let out = dir.join("analysis");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let a = last.radius.iter().sum::<f64>() / last.radius.len() as f64;
    let stokes_speed = record.scene.physics().stokes_speed(plane, a);

    let fronts: Vec<(f64, f64)> = frames
        .iter()
        .map(|f| (f.time, front_mean(&f.position, FRONT_FRACTION)))
        .collect();
    let speeds = rates(&fronts);
    let mut table = String::from("time,front_y,front_speed,centroid_x,centroid_y,centroid_z,spread_x,spread_y\n");
    let (mut front_series, mut centroid_series) = (vec![], vec![]);
    for (k, f) in frames.iter().enumerate() {
        let (c, _) = centroid_and_front(&f.position);
        let n = f.position.len() as f64;
        let spread = |d: usize| (f.position.iter().map(|p| (p[d] - c[d]).powi(2)).sum::<f64>() / n).sqrt();
        writeln!(
            table,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            f.time,
            fronts[k].1,
            speeds[k],
            c[0],
            c[1],
            c[2],
            spread(0),
            spread(1)
        )
        .unwrap();
        front_series.push(fronts[k]);
        centroid_series.push((f.time, c[1]));
    }
    write(&out.join("front.csv"), &table)?;
    plots::chart(
        &out.join("front.png"),
        "Front and centroid along the slope",
        Axis {
            label: "time (s)",
            log: false,
        },
        Axis {
            label: "y (m)",
            log: false,
        },
        &[
            Series {
                label: "front (1 % most downslope)".into(),
                points: front_series,
                markers: false,
                errors: vec![],
            },
            Series {
                label: "centroid".into(),
                points: centroid_series,
                markers: false,
                errors: vec![],
            },
        ],
    )?;
    let mut findings = Findings {
        frames: frames.len(),
        spheres: last.position.len(),
        out: out.clone(),
        radius: a,
        heads: vec![],
        side: vec![],
        stokes_speed,
        front: fronts.iter().zip(&speeds).map(|(&(t, y), &v)| (t, y, v)).collect(),
        skipped,
    };
    match plane {
        Plane::Top => {
            let v_front = speeds.last().copied().filter(|v| v.is_finite()).unwrap_or(0.0);
            findings.heads = top_view(&frames, &out, a, stokes_speed, v_front, fronts[frames.len() - 1].1)?;
        }
        _ => findings.side = side_view(&frames, &out, a, stokes_speed)?,
    }
    Ok(findings)
}

/// Rates of change of a time series by central differences (one-sided at
/// the ends, NaN for a single point).
fn rates(series: &[(f64, f64)]) -> Vec<f64> {
    (0..series.len())
        .map(|k| {
            let (i, j) = (k.saturating_sub(1), (k + 1).min(series.len() - 1));
            if i == j {
                return f64::NAN;
            }
            (series[j].1 - series[i].1) / (series[j].0 - series[i].0)
        })
        .collect()
}

/// The top view: heads of every frame (heads.csv, heads.png), the last
/// frame's velocity maps and vortex pair, and its picture with the heads.
fn top_view(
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

/// The side view: the pile of every frame (side.csv), the head, tail and
/// frontal angle against time (side.png, frontal_angle.png), and pictures
/// of the pile (side-pile.png: whole piles; side-head.png: the heads).
fn side_view(frames: &[Frame], out: &Path, a: f64, u0: f64) -> Result<Vec<SideFrame>> {
    let piles: Vec<(usize, SideProfile)> = frames
        .iter()
        .enumerate()
        .filter_map(|(k, f)| side::profile(&f.position, &f.radius).map(|p| (k, p)))
        .collect();
    let speeds = rates(
        &piles
            .iter()
            .map(|(k, p)| (frames[*k].time, -p.front_y))
            .collect::<Vec<_>>(),
    );
    let mut all = vec![];
    for ((k, pile), front_speed) in piles.into_iter().zip(speeds) {
        let f = &frames[k];
        let mean_speed = |part: Part| {
            let v: Vec<f64> = (0..f.position.len())
                .filter(|&i| pile.parts[i] == part)
                .map(|i| -f.velocity[i][1])
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        let mut order: Vec<usize> = (0..f.position.len()).collect();
        order.sort_by(|&i, &j| f.velocity[i][1].total_cmp(&f.velocity[j][1]));
        let fastest = &order[..(f.position.len() / 20).max(1)];
        let in_head = fastest.iter().filter(|&&i| pile.parts[i] == Part::Head).count();
        all.push(SideFrame {
            time: f.time,
            front_speed,
            head_speed: mean_speed(Part::Head),
            tail_speed: mean_speed(Part::Tail),
            fastest_in_head: in_head as f64 / fastest.len() as f64,
            pile,
        });
    }
    let n = frames[0].position.len() as f64;
    let mut table = String::from(
        "time,pile_front_y,pile_rear_y,front_speed,head_y,head_height,head_prominence,head_length,head_count,\
         tail_length,tail_count,tail_fraction,tail_thickness,stragglers,angle_fit_deg,angle_chord_deg,\
         head_speed,tail_speed,fastest_in_head\n",
    );
    for s in &all {
        let p = &s.pile;
        writeln!(
            table,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{},{:.4},{:e},{},{:.3},{:.3},{:e},{:e},{:.3}",
            s.time,
            p.front_y,
            p.rear_y,
            s.front_speed,
            p.head_y,
            p.head_height,
            p.head_prominence,
            p.head_length,
            p.head_count,
            p.tail_length,
            p.tail_count,
            p.tail_count as f64 / n,
            p.tail_thickness,
            p.stragglers,
            p.angle_fit_deg,
            p.angle_chord_deg,
            s.head_speed,
            s.tail_speed,
            s.fastest_in_head
        )
        .unwrap();
    }
    write(&out.join("side.csv"), &table)?;
    let series = |label: &str, f: &dyn Fn(&SideFrame) -> f64| Series {
        label: label.into(),
        points: all.iter().map(|s| (s.time, f(s))).collect(),
        markers: true,
        errors: vec![],
    };
    plots::chart(
        &out.join("side.png"),
        "Head and tail (in mean radii)",
        Axis {
            label: "time (s)",
            log: false,
        },
        Axis {
            label: "length / a",
            log: false,
        },
        &[
            series("head height", &|s| s.pile.head_height / a),
            series("head length", &|s| s.pile.head_length / a),
            series("tail length", &|s| s.pile.tail_length / a),
        ],
    )?;
    plots::chart(
        &out.join("frontal_angle.png"),
        "Frontal angle against the slope",
        Axis {
            label: "time (s)",
            log: false,
        },
        Axis {
            label: "angle (degrees)",
            log: false,
        },
        &[
            series("line fit, 15-60 % of the head height", &|s| s.pile.angle_fit_deg),
            series("chord, front to head top", &|s| s.pile.angle_chord_deg),
        ],
    )?;
    pictures::side_piles(out, frames, &all, u0)?;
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
