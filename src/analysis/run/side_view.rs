//! The side view's part of `analyze`: the pile, head, tail and frontal
//! angle of every frame, and the pictures of the pile.

use super::{rates, write, Frame, SideFrame};
use crate::analysis::pictures;
use crate::error::Result;
use crate::measures::side::{self, Part, SideProfile};
use crate::plots::{self, Axis, Series};
use std::fmt::Write as _;
use std::path::Path;

/// The side view: the pile of every frame (side.csv), the head, tail and
/// frontal angle against time (side.png, frontal_angle.png), and pictures
/// of the pile (side-pile.png: whole piles; side-head.png: the heads).
pub(super) fn side_view(frames: &[Frame], out: &Path, a: f64, u0: f64) -> Result<Vec<SideFrame>> {
    let all = side_frames(frames);
    let n = frames[0].position.len() as f64;
    write(&out.join("side.csv"), &side_table(&all, n))?;
    side_charts(out, &all, a)?;
    pictures::side_piles(out, frames, &all, u0)?;
    Ok(all)
}

/// The pile of every frame that has one, with the speeds of its front
/// (over frames), head and tail.
fn side_frames(frames: &[Frame]) -> Vec<SideFrame> {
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
    piles
        .into_iter()
        .zip(speeds)
        .map(|((k, pile), front_speed)| side_frame(&frames[k], pile, front_speed))
        .collect()
}

/// Frame `f`'s pile with the mean along-slope speeds of its head and tail
/// and the share of the fastest spheres in the head.
fn side_frame(f: &Frame, pile: SideProfile, front_speed: f64) -> SideFrame {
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
    SideFrame {
        time: f.time,
        front_speed,
        head_speed: mean_speed(Part::Head),
        tail_speed: mean_speed(Part::Tail),
        fastest_in_head: in_head as f64 / fastest.len() as f64,
        pile,
    }
}

/// side.csv: one row per pile; `n` spheres in all.
fn side_table(all: &[SideFrame], n: f64) -> String {
    let mut table = String::from(
        "time,pile_front_y,pile_rear_y,front_speed,head_y,head_height,head_prominence,head_length,head_count,\
         tail_length,tail_count,tail_fraction,tail_thickness,stragglers,angle_fit_deg,angle_chord_deg,\
         head_speed,tail_speed,fastest_in_head\n",
    );
    for s in all {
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
    table
}

/// The head's height and length and the tail's length (side.png), and the
/// frontal angle (frontal_angle.png), against time.
fn side_charts(out: &Path, all: &[SideFrame], a: f64) -> Result<()> {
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
            integer: false,
        },
        Axis {
            label: "length / a",
            log: false,
            integer: false,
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
            integer: false,
        },
        Axis {
            label: "angle (degrees)",
            log: false,
            integer: false,
        },
        &[
            series("line fit, 15-60 % of the head height", &|s| s.pile.angle_fit_deg),
            series("chord, front to head top", &|s| s.pile.angle_chord_deg),
        ],
    )
}
