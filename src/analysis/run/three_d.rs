//! A 3D avalanche on the slope's own part of `analyze`: the height of its
//! layer, and its slices along the slope ([`crate::measures::slices`]),
//! each measured as a side-view pile: the front, head and frontal angle
//! across the slope, and the head's height profile behind its local front.

use super::{write, Frame};
use crate::error::Result;
use crate::measures::height::{crest, height_field};
use crate::measures::slices::{height_behind_front, slices, Slice, THICKNESS};
use crate::plots::{self, Axis, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Cell side of the height field, in mean radii.
const HEIGHT_CELL: f64 = 4.0;
/// The head's height profile: bins and reach behind the front, in mean
/// radii.
const PROFILE_STEP: f64 = 1.0;
const PROFILE_LENGTH: f64 = 80.0;

/// One slice of a frame, as `analyze` keeps it (m, degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceRow {
    /// The slice's centre across the slope.
    pub x: f64,
    pub front_y: f64,
    pub head_height: f64,
    pub head_length: f64,
    pub angle_fit_deg: f64,
    pub angle_chord_deg: f64,
}

impl SliceRow {
    fn of(s: &Slice) -> SliceRow {
        SliceRow {
            x: s.x,
            front_y: s.pile.front_y,
            head_height: s.pile.head_height,
            head_length: s.pile.head_length,
            angle_fit_deg: s.pile.angle_fit_deg,
            angle_chord_deg: s.pile.angle_chord_deg,
        }
    }
}

/// The layer's height of every frame (height.csv), and the last frame's
/// height field as a map (height.png).
pub(super) fn height_over_time(frames: &[Frame], a: f64, out: &Path) -> Result<Vec<(f64, f64, f64, f64)>> {
    let mut table = String::from("time,crest_height,crest_y,mean_height\n");
    let mut all = vec![];
    for f in frames {
        let g = height_field(&f.position, &f.radius, HEIGHT_CELL * a);
        if let Some((top, y, mean)) = crest(&g) {
            writeln!(table, "{:e},{top:e},{y:e},{mean:e}", f.time).unwrap();
            all.push((f.time, top, y, mean));
        }
    }
    write(&out.join("height.csv"), &table)?;
    let last = frames.last().expect("at least one frame");
    let mut g = height_field(&last.position, &last.radius, HEIGHT_CELL * a);
    g.values.iter_mut().for_each(|v| *v /= a);
    plots::positive_map(
        &out.join("height.png"),
        &format!(
            "height of the layer, last frame (t = {:.4} s), cells of {HEIGHT_CELL} a",
            last.time
        ),
        &g,
        ("x (m), across the slope", "y (m), along the slope (downslope: -y)"),
        "height above the slope / a (highest sphere top in the cell)",
    )?;
    Ok(all)
}

/// What the slices give: each frame's slices, and the head's height
/// profile (distance behind the local front, mean height; m) pooled over
/// the second half of the frames.
pub(super) type Sliced = (Vec<(f64, Vec<SliceRow>)>, Vec<(f64, f64)>);

/// The slices of every frame (slices.csv), the last frame's frontal angle
/// and front across the slope (frontal-across.png), and the head's height
/// profile over the second half of the frames (head-profile.csv and .png).
pub(super) fn slices_over_time(frames: &[Frame], a: f64, out: &Path) -> Result<Sliced> {
    let mut table = String::from("time,x,front_y,head_height,head_length,angle_fit_deg,angle_chord_deg\n");
    let (mut all, mut late) = (vec![], vec![]);
    for (k, f) in frames.iter().enumerate() {
        let s = slices(&f.position, &f.radius);
        let rows: Vec<SliceRow> = s.iter().map(SliceRow::of).collect();
        for r in &rows {
            writeln!(
                table,
                "{:e},{:e},{:e},{:e},{:e},{:.3},{:.3}",
                f.time, r.x, r.front_y, r.head_height, r.head_length, r.angle_fit_deg, r.angle_chord_deg
            )
            .unwrap();
        }
        all.push((f.time, rows));
        if 2 * k >= frames.len() {
            late.extend(s);
        }
    }
    write(&out.join("slices.csv"), &table)?;
    let pooled: Vec<&Slice> = late.iter().collect();
    let profile = height_behind_front(&pooled, PROFILE_STEP * a, PROFILE_LENGTH * a);
    let mut csv = String::from("behind_front,mean_height\n");
    for (d, h) in &profile {
        writeln!(csv, "{d:e},{h:e}").unwrap();
    }
    write(&out.join("head-profile.csv"), &csv)?;
    let over_a = |p: &[(f64, f64)]| p.iter().map(|&(x, y)| (x / a, y / a)).collect::<Vec<_>>();
    plots::chart(
        &out.join("head-profile.png"),
        &format!("The head's height behind its local front (slices of {THICKNESS} a, second half)"),
        axis("distance behind the slice's front / a"),
        axis("mean outline height / a"),
        &[Series::line("mean over slices and frames", over_a(&profile))],
    )?;
    if let Some((t, rows)) = all.last() {
        let of = |f: &dyn Fn(&SliceRow) -> f64| {
            rows.iter()
                .filter(|r| f(r).is_finite())
                .map(|r| (r.x / a, f(r)))
                .collect::<Vec<_>>()
        };
        let front = rows.iter().map(|r| r.front_y).fold(f64::INFINITY, f64::min);
        let across = format!("x / a, across the slope (slices of {THICKNESS} a)");
        plots::chart(
            &out.join("frontal-across.png"),
            &format!("Frontal angle across the slope, last frame (t = {t:.4} s)"),
            axis(&across),
            axis("degrees; set back / a"),
            &[
                Series::markers("frontal angle, fit (deg)", of(&|r| r.angle_fit_deg)),
                Series::markers("frontal angle, chord (deg)", of(&|r| r.angle_chord_deg)),
                Series::line("front set back from the foremost / a", of(&|r| (r.front_y - front) / a)),
            ],
        )?;
    }
    Ok((all, profile))
}

fn axis(label: &str) -> Axis<'_> {
    Axis {
        label,
        log: false,
        integer: false,
    }
}
