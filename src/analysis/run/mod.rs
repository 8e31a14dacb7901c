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
//! A 3D avalanche on the slope gets both, from its projections onto the
//! slope and onto the side, the height of its layer (height.csv,
//! height.png) and its slices along the slope: the frontal angle across
//! it and the head's height profile (`three_d.rs`). Here the front, for
//! every run; each view's part in `top_view.rs` and `side_view.rs`.

mod side_view;
mod three_d;
mod top_view;

pub use three_d::SliceRow;

pub use super::frames::SideFrame;
use super::frames::{read_frames, Frame};
use crate::error::{Error, Result};
use crate::measures::heads::Head;
use crate::measures::{centroid_and_front, front_mean};
use crate::plots::{self, Axis, Series};
use crate::rundir::{read_record, TRAJECTORY};
use crate::state::Plane;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Fraction of spheres that makes the front.
const FRONT_FRACTION: f64 = 0.01;

/// What `analyze` found, frame by frame.
#[derive(Clone)]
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
    /// Time, the layer's crest height, where it stands (y) and the mean
    /// height, of every frame (3D on the slope; m).
    pub height: Vec<(f64, f64, f64, f64)>,
    /// Time and slices along the slope of every frame (3D on the slope).
    pub slices: Vec<(f64, Vec<SliceRow>)>,
    /// The head's height profile: distance behind the local front and mean
    /// height (m), over the slices of the second half of the frames (3D on
    /// the slope).
    pub head_profile: Vec<(f64, f64)>,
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
    front_over_time(&frames, &fronts, &speeds, &out)?;
    segregation_table(&frames, a, &out)?;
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
        height: vec![],
        slices: vec![],
        head_profile: vec![],
    };
    let wall = record.scene.scene.wall.unwrap_or(plane != Plane::Top);
    // A 3D avalanche on the slope is seen both ways, by its projections:
    // onto the slope (heads across it) and onto the side (head and tail
    // along it); and by the height of its layer.
    let (top, side) = match plane {
        Plane::Top => (true, false),
        Plane::Side => (false, true),
        Plane::ThreeD => (wall, true),
    };
    if top {
        let v_front = speeds.last().copied().filter(|v| v.is_finite()).unwrap_or(0.0);
        findings.heads = top_view::top_view(&frames, &out, a, stokes_speed, v_front, fronts[frames.len() - 1].1)?;
    }
    if side {
        findings.side = side_view::side_view(&frames, &out, a, stokes_speed)?;
    }
    if plane == Plane::ThreeD && wall {
        findings.height = three_d::height_over_time(&frames, a, &out)?;
        (findings.slices, findings.head_profile) = three_d::slices_over_time(&frames, a, &out)?;
    }
    Ok(findings)
}

/// Band width of the segregation table, in mean radii.
const SEGREGATION_BAND: f64 = 20.0;

/// The mean radius against the distance behind the front, in bands of
/// [`SEGREGATION_BAND`] a, for every frame (segregation.csv): how a mixture
/// sorts along the flow.
fn segregation_table(frames: &[Frame], a: f64, out: &Path) -> Result<()> {
    let mut table = String::from("time,from_front_over_a,spheres,mean_radius_over_a\n");
    for f in frames {
        let bands = crate::measures::segregation::bands(&f.position, &f.radius, SEGREGATION_BAND * a);
        for (k, b) in bands.iter().enumerate() {
            // The band's start from its index, in radii exactly.
            let from = k as f64 * SEGREGATION_BAND;
            writeln!(table, "{:e},{from:e},{},{:e}", f.time, b.count, b.mean_radius / a).unwrap();
        }
    }
    write(&out.join("segregation.csv"), &table)
}

/// The front, its speed, the centroid and the spread of every frame
/// (front.csv), and the front and centroid against time (front.png).
fn front_over_time(frames: &[Frame], fronts: &[(f64, f64)], speeds: &[f64], out: &Path) -> Result<()> {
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
            integer: false,
        },
        Axis {
            label: "y (m)",
            log: false,
            integer: false,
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
    )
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
