//! The side view's sections of the report: the head-tail structure and the
//! frontal angle (the paper's Fig. 7 and its follow-up's ~60 degrees) under
//! both readings (`view.rs`), what the slope's own hydrodynamics changes,
//! the pile against alpha, and the integrator checked; here, the measures
//! they share.

mod alpha;
mod cross_check;
mod hydrodynamics;
mod view;

pub use alpha::alpha;
pub(crate) use alpha::planned as alpha_planned;
pub use cross_check::cross_check;
pub use hydrodynamics::hydrodynamics;
pub(crate) use hydrodynamics::planned as hydrodynamics_planned;
pub use view::side_view;

use super::context::Ensemble;
use super::results::Row;
use super::stats::mean_sd;
use crate::analysis::run::{Findings, SideFrame};
use crate::scenes::{SceneConfig, Shape};

/// The follow-up paper's frontal angle (degrees).
const PAPER_ANGLE: f64 = 60.0;
/// The hydrodynamics comparison: a triangle of this many spheres with legs
/// of this many radii (side-small-radius's area fraction).
const WALL_COUNT: usize = 500;
const WALL_TRIANGLE: f64 = 90.0;
const WALL_SHAPE: Shape = Shape::Triangle {
    triangle_base: WALL_TRIANGLE,
    triangle_height: WALL_TRIANGLE,
    front_angle_deg: None,
};

/// The hydrodynamics and alpha sections' pile: `base`'s scene cut to
/// [`WALL_COUNT`] spheres, every pair summed (at 500 spheres the fast
/// method costs what it saves).
fn small_pile(base: &SceneConfig) -> SceneConfig {
    let mut config = base.clone();
    config.initial.set_random(WALL_COUNT, WALL_SHAPE);
    config.hydrodynamics.direct();
    config
}

fn last(r: &Findings) -> Option<&SideFrame> {
    r.side.last()
}

/// A head-tail structure: in the last frame, the head's top lies in the
/// front half of the pile, and behind it a tail at least as long as the
/// head and at most half as thick as the head is high.
pub fn head_tail(s: &SideFrame) -> bool {
    let p = &s.pile;
    p.head_y - p.front_y < 0.5 * (p.rear_y - p.front_y)
        && p.tail_length >= p.head_length
        && p.tail_thickness <= 0.5 * p.head_height
}

/// The last frame's measures of an ensemble, as rows: mean and spread over
/// samples.
fn rows_of(e: &Ensemble, figure: &'static str, size: &str, reading: &str) -> Vec<Row> {
    let a = e.radius();
    let n = e.spheres() as f64;
    let each = |f: &dyn Fn(&SideFrame) -> f64| -> (f64, f64) {
        mean_sd(&e.runs.iter().filter_map(last).map(f).collect::<Vec<_>>())
    };
    let row = |quantity: &str, paper: Option<f64>, v: (f64, f64)| Row {
        figure,
        quantity: quantity.into(),
        size: size.into(),
        reading: reading.into(),
        paper,
        ours: v.0,
        spread: v.1,
        samples: e.runs.len(),
    };
    vec![
        row(
            "head-tail present (share of samples)",
            Some(1.0),
            each(&|s| f64::from(head_tail(s))),
        ),
        row("head height / a", None, each(&|s| s.pile.head_height / a)),
        row("head length / a", None, each(&|s| s.pile.head_length / a)),
        row("tail length / a", None, each(&|s| s.pile.tail_length / a)),
        row(
            "tail fraction of spheres",
            None,
            each(&|s| s.pile.tail_count as f64 / n),
        ),
        row("tail thickness / a", None, each(&|s| s.pile.tail_thickness / a)),
        row(
            "frontal angle, line fit (degrees)",
            Some(PAPER_ANGLE),
            each(&|s| s.pile.angle_fit_deg),
        ),
        row(
            "frontal angle, chord (degrees)",
            Some(PAPER_ANGLE),
            each(&|s| s.pile.angle_chord_deg),
        ),
        row(
            "share of the 5 % fastest spheres in the head",
            None,
            each(&|s| s.fastest_in_head),
        ),
    ]
}

impl Ensemble {
    fn spheres(&self) -> usize {
        self.runs.first().map_or(0, |r| r.spheres)
    }

    /// CPU seconds per flow time of its fastest timed run (wall time times
    /// threads): runs made beside other jobs record longer times than they
    /// need, the fastest the least.
    fn cost_per_flow_time(&self) -> f64 {
        let flow_times = self.scene.t_end / self.flow_time();
        self.cpu.iter().cloned().fold(f64::INFINITY, f64::min) / flow_times
    }
}

/// The last frame's measures a cross-check compares: front travel, head
/// height, head length, tail length (radii), tail fraction, frontal angle
/// by the fit (degrees).
fn measures(r: &Findings, a: f64) -> [f64; 6] {
    let (Some(s0), Some(s1)) = (r.side.first(), r.side.last()) else {
        return [f64::NAN; 6];
    };
    let p = &s1.pile;
    [
        (s0.pile.front_y - p.front_y) / a,
        p.head_height / a,
        p.head_length / a,
        p.tail_length / a,
        p.tail_count as f64 / r.spheres as f64,
        p.angle_fit_deg,
    ]
}

/// The mean of each of [`measures`] over `runs`.
fn mean_measures(runs: &[Findings], a: f64) -> [f64; 6] {
    let m: Vec<[f64; 6]> = runs.iter().map(|r| measures(r, a)).collect();
    std::array::from_fn(|k| mean_sd(&m.iter().map(|x| x[k]).collect::<Vec<_>>()).0)
}

const MEASURES: [&str; 6] = [
    "front travel / a",
    "head height / a",
    "head length / a",
    "tail length / a",
    "tail fraction",
    "frontal angle, fit (degrees)",
];
