//! `nadare analyze DIR`: measurements of a finished (or running) run from
//! its output folder, as CSV tables and PNG figures in `DIR/analysis/`.
//!
//! Every frame: front (mean y of the 1 % most downslope centres) and its
//! speed, centroid, spread; in the top view the heads ([`super::heads`]),
//! in the side view the head-tail structure ([`side_profile`]). The last
//! frame: velocity maps in the frame moving with the front (the paper's
//! Fig. 3 for the top view, Fig. 7b for the side view), and in the top view
//! the vorticity and its vortex pair.

use super::grid::Grid;
use super::heads::{self, Head};
use super::{centroid_and_front, front_mean};
use crate::driver::{RunRecord, RECORD, TRAJECTORY};
use crate::error::{Error, Result};
use crate::io::lammps;
use crate::state::Plane;
use crate::validation::plots::{self, Axis, Series};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Cell side of the velocity maps, in mean radii.
const MAP_CELL: f64 = 6.0;
/// Fraction of spheres that makes the front.
const FRONT_FRACTION: f64 = 0.01;

/// One frame read back from the trajectory.
struct Frame {
    time: f64,
    radius: Vec<f64>,
    position: Vec<[f64; 3]>,
    velocity: Vec<[f64; 3]>,
}

/// The side view's head-tail structure of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideProfile {
    /// Largest height of the pile's top surface above the slope (m), and
    /// where along the slope it stands.
    pub head_height: f64,
    pub head_y: f64,
    /// From the head's rear (where the surface falls below half the head
    /// height upslope of it) to the rearmost sphere (m).
    pub tail_length: f64,
    /// Angle of the front face against the slope (degrees): the rise from
    /// the leading edge to the point ahead of the head top where the
    /// surface first reaches 90 % of the head height.
    pub frontal_angle_deg: f64,
}

/// The top surface z + a on bins of `h` along the slope, and its measures.
pub fn side_profile(position: &[[f64; 3]], radius: &[f64], h: f64) -> Option<SideProfile> {
    let y_min = position
        .iter()
        .zip(radius)
        .map(|(p, a)| p[1] - a)
        .fold(f64::INFINITY, f64::min);
    let y_max = position.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    if !(y_min.is_finite() && y_max.is_finite()) {
        return None;
    }
    let bins = ((y_max - y_min) / h).floor() as usize + 1;
    let mut top = vec![0.0f64; bins];
    for (p, a) in position.iter().zip(radius) {
        let k = (((p[1] - y_min) / h).floor() as usize).min(bins - 1);
        top[k] = top[k].max(p[2] + a);
    }
    let (head, &head_height) = top.iter().enumerate().max_by(|p, q| p.1.total_cmp(q.1))?;
    let rear = (head..bins).find(|&k| top[k] < 0.5 * head_height).unwrap_or(bins);
    let rise = (0..=head).find(|&k| top[k] >= 0.9 * head_height).unwrap_or(head);
    let run = (rise as f64 + 0.5) * h;
    Some(SideProfile {
        head_height,
        head_y: y_min + (head as f64 + 0.5) * h,
        tail_length: (bins - rear) as f64 * h,
        frontal_angle_deg: (0.9 * head_height).atan2(run).to_degrees(),
    })
}

fn read_frames(path: &Path) -> Result<Vec<Frame>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let dump = lammps::read_dump(&text, path)?;
    let column = |f: &lammps::DumpFrame, name: &str| {
        f.column(name).ok_or_else(|| Error::Parse {
            path: path.into(),
            message: format!("frame at step {} has no `{name}` column", f.step),
        })
    };
    dump.iter()
        .map(|f| {
            let c: Vec<usize> = ["radius", "x", "y", "z", "vx", "vy", "vz"]
                .iter()
                .map(|n| column(f, n))
                .collect::<Result<_>>()?;
            Ok(Frame {
                time: f.time.ok_or_else(|| Error::Parse {
                    path: path.into(),
                    message: format!("frame at step {} has no ITEM: TIME", f.step),
                })?,
                radius: f.rows.iter().map(|r| r[c[0]]).collect(),
                position: f.rows.iter().map(|r| [r[c[1]], r[c[2]], r[c[3]]]).collect(),
                velocity: f.rows.iter().map(|r| [r[c[4]], r[c[5]], r[c[6]]]).collect(),
            })
        })
        .collect()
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
    /// Time and head-tail structure of every frame (side view).
    pub side: Vec<(f64, SideProfile)>,
    /// Time, front position (y, m) and front speed (m/s) of every frame.
    pub front: Vec<(f64, f64, f64)>,
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Analyses the run in `dir` into `dir/analysis/`.
pub fn analyze(dir: &Path) -> Result<Findings> {
    let record_path = dir.join(RECORD);
    let text = std::fs::read_to_string(&record_path).map_err(|e| Error::io(&record_path, e))?;
    let record: RunRecord = toml::from_str(&text).map_err(|e| Error::Parse {
        path: record_path.clone(),
        message: e.to_string(),
    })?;
    let plane = record.scene.scene.plane;
    let frames = read_frames(&dir.join(TRAJECTORY))?;
    let Some(last) = frames.last() else {
        return Err(Error::Runtime(format!("{}: no frames", dir.join(TRAJECTORY).display())));
    };
    let out = dir.join("analysis");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let a = last.radius.iter().sum::<f64>() / last.radius.len() as f64;

    let fronts: Vec<f64> = frames.iter().map(|f| front_mean(&f.position, FRONT_FRACTION)).collect();
    let speed = |k: usize| -> f64 {
        let (i, j) = (k.saturating_sub(1), (k + 1).min(frames.len() - 1));
        if i == j {
            return f64::NAN;
        }
        (fronts[j] - fronts[i]) / (frames[j].time - frames[i].time)
    };
    let mut table = String::from("time,front_y,front_speed,centroid_x,centroid_y,centroid_z,spread_x,spread_y");
    table.push_str(match plane {
        Plane::Top => ",heads\n",
        _ => ",head_height,head_y,tail_length,frontal_angle_deg\n",
    });
    let mut head_table = String::from("time,head,x,width,thickness,tip_y,count\n");
    let (mut count_series, mut angle_series, mut front_series, mut centroid_series) = (vec![], vec![], vec![], vec![]);
    let (mut all_heads, mut all_side, mut all_front) = (vec![], vec![], vec![]);
    for (k, f) in frames.iter().enumerate() {
        let (c, _) = centroid_and_front(&f.position);
        let n = f.position.len() as f64;
        let spread = |d: usize| (f.position.iter().map(|p| (p[d] - c[d]).powi(2)).sum::<f64>() / n).sqrt();
        write!(
            table,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            f.time,
            fronts[k],
            speed(k),
            c[0],
            c[1],
            c[2],
            spread(0),
            spread(1)
        )
        .unwrap();
        front_series.push((f.time, fronts[k]));
        all_front.push((f.time, fronts[k], speed(k)));
        centroid_series.push((f.time, c[1]));
        match plane {
            Plane::Top => {
                let hs: Vec<Head> = heads::heads(&f.position, &f.radius);
                writeln!(table, ",{}", hs.len()).unwrap();
                for (i, h) in hs.iter().enumerate() {
                    writeln!(
                        head_table,
                        "{:e},{i},{:e},{:e},{:e},{:e},{}",
                        f.time, h.x, h.width, h.thickness, h.tip_y, h.count
                    )
                    .unwrap();
                }
                count_series.push((f.time, hs.len() as f64));
                all_heads.push((f.time, hs));
            }
            _ => {
                let s = side_profile(&f.position, &f.radius, 2.0 * a);
                match s {
                    Some(s) => {
                        writeln!(
                            table,
                            ",{:e},{:e},{:e},{:.3}",
                            s.head_height, s.head_y, s.tail_length, s.frontal_angle_deg
                        )
                        .unwrap();
                        angle_series.push((f.time, s.frontal_angle_deg));
                        all_side.push((f.time, s));
                    }
                    None => writeln!(table, ",,,,").unwrap(),
                }
            }
        }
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
            },
            Series {
                label: "centroid".into(),
                points: centroid_series,
                markers: false,
            },
        ],
    )?;

    // Velocities of the last frame in the frame moving with the front.
    let v_front = speed(frames.len() - 1);
    let v_front = if v_front.is_finite() { v_front } else { 0.0 };
    let y_front = fronts[frames.len() - 1];
    let h = MAP_CELL * a;
    match plane {
        Plane::Top => {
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
                    points: count_series,
                    markers: true,
                }],
            )?;
            let pts: Vec<(f64, f64)> = last.position.iter().map(|p| (p[0], p[1] - y_front)).collect();
            let vx: Vec<f64> = last.velocity.iter().map(|v| v[0]).collect();
            let vy: Vec<f64> = last.velocity.iter().map(|v| v[1] - v_front).collect();
            let (gx, gy) = (Grid::mean_of(&pts, &vx, h), Grid::mean_of(&pts, &vy, h));
            let w = Grid::curl(&gx, &gy);
            let labels = ("x (m)", "y - y_front (m)");
            plots::heatmap(&out.join("map_vx.png"), "v_x (m/s), last frame", &gx, labels)?;
            plots::heatmap(&out.join("map_vy.png"), "v_y - v_front (m/s), last frame", &gy, labels)?;
            plots::heatmap(&out.join("vorticity.png"), "vorticity (1/s), last frame", &w, labels)?;
            let mut fields = String::from("x,y_rel,vx,vy_rel,vorticity\n");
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
            write(&out.join("vortices.csv"), &vortex_pair(&w))?;
        }
        _ => {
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
                &[Series {
                    label: "frontal angle".into(),
                    points: angle_series,
                    markers: true,
                }],
            )?;
            let pts: Vec<(f64, f64)> = last.position.iter().map(|p| (p[1] - y_front, p[2])).collect();
            let vy: Vec<f64> = last.velocity.iter().map(|v| v[1] - v_front).collect();
            let g = Grid::mean_of(&pts, &vy, h);
            plots::heatmap(
                &out.join("map_vy.png"),
                "along-slope v_y - v_front (m/s), last frame",
                &g,
                ("y - y_front (m)", "z (m)"),
            )?;
        }
    }
    Ok(Findings {
        frames: frames.len(),
        spheres: last.position.len(),
        out,
        radius: a,
        heads: all_heads,
        side: all_side,
        front: all_front,
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle pile with a 60 degree front: height, angle and tail.
    #[test]
    fn side_profile_of_a_wedge() {
        let a = 1e-3;
        let mut pos = vec![];
        // Front face rising at 60 degrees to a plateau 40 a high, 200 a long.
        for iy in 0..300 {
            let y = iy as f64 * a;
            let top = if y < 40.0 * a / 60f64.to_radians().tan() {
                y * 60f64.to_radians().tan()
            } else if y < 100.0 * a {
                40.0 * a
            } else {
                4.0 * a
            };
            let mut z = a;
            while z + a <= top + 1e-12 {
                pos.push([0.0, y, z]);
                z += 2.0 * a;
            }
            if top < 2.0 * a {
                pos.push([0.0, y, a]);
            }
        }
        let radius = vec![a; pos.len()];
        let s = side_profile(&pos, &radius, 2.0 * a).unwrap();
        assert!((s.head_height / (40.0 * a) - 1.0).abs() < 0.05, "{s:?}");
        assert!((s.frontal_angle_deg - 60.0).abs() < 6.0, "{s:?}");
        assert!((s.tail_length / (200.0 * a) - 1.0).abs() < 0.05, "{s:?}");
    }
}
