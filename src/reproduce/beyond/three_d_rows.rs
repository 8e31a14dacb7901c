//! Section 3's measures: each run's means over its second half, and the
//! rows of their mean and spread over an ensemble's samples.

use crate::analysis::run::{Findings, SliceRow};
use crate::measures::heads::Head;
use crate::reproduce::context::Ensemble;
use crate::reproduce::results::Row;
use crate::reproduce::side::head_tail;
use crate::reproduce::stats::{mean_sd, mean_where, second_half_mean as late};

/// An ensemble of section 3: its preset, samples and spheres, and the
/// starter it flows from, its legs in radii.
pub struct Start {
    pub preset: &'static str,
    pub samples: usize,
    pub spheres: usize,
    /// `true` for the layer (`initial.kind = "layer"`), `false` for the
    /// ridge (`"wedge"`).
    pub layer: bool,
    /// The paper's sizes read as diameters (a = 0.5 mm), not radii.
    pub diameter: bool,
    /// Along the slope.
    pub length: f64,
    /// Its starting height (the ridge's at its upslope side).
    pub height: f64,
    /// Across the slope.
    pub width: f64,
    /// Whether its sample 1 also goes in as an animation.
    pub animate: bool,
}

impl Start {
    /// How the text names it: by N alone for a ridge read as radii, a
    /// layer also by its length.
    pub fn label(&self) -> String {
        let n = self.spheres;
        match (self.layer, self.diameter) {
            (true, _) => format!("layer {:.0} a long, N = {n}", self.length),
            (false, true) => format!("diameter, N = {n}"),
            (false, false) => format!("N = {n}"),
        }
    }

    /// Its rows' reading: the mobility and what `label` says.
    pub fn reading(&self) -> String {
        format!("rpy-wall, {}", self.label())
    }

    /// Its pictures' part of a file name.
    pub fn tag(&self) -> String {
        let n = self.spheres;
        match (self.layer, self.diameter) {
            (true, _) => format!("layer-{:.0}-{n}", self.length),
            (false, true) => format!("diameter-{n}"),
            (false, false) => format!("{n}"),
        }
    }

    /// What the text calls its starter.
    pub fn starter(&self) -> &'static str {
        if self.layer {
            "layer"
        } else {
            "ridge"
        }
    }
}

/// The quantities, in the rows' order.
pub const QUANTITIES: [&str; 25] = [
    "fingers across the slope",
    "fingers per 100 a across the slope",
    "fingers per 100 a across the slope, last frame",
    "finger spacing / a (mean gap between neighbouring fingers)",
    "finger width / a",
    "finger spacing / mean layer height",
    "finger spacing / the starter's height",
    "finger spacing / the starter's length along the slope",
    "front speed / U0",
    "front speed / U0, last frame",
    "layer crest height / a",
    "layer mean height / a",
    "side projection: frames with a head and tail (the side view's criterion)",
    "side projection: head height / a",
    "side projection: tail length / a",
    "side projection: tail share of the spheres",
    "side projection: frontal angle, fit (deg)",
    "side projection: frontal angle, chord (deg)",
    "slices: head height / a",
    "slices: frontal angle, fit (deg)",
    "slices: frontal angle, chord (deg)",
    "slices: frontal angle (fit) spread across the slope (deg)",
    "slices: head height at the fingers / between them",
    "head profile: peak height / a",
    "head profile: peak's distance behind the front / a",
];

/// The mean gap between neighbouring heads across the slope (NaN for
/// fewer than two).
pub fn spacing(heads: &[Head]) -> f64 {
    let (lo, hi) = heads.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| {
        (lo.min(h.x), hi.max(h.x))
    });
    if heads.len() < 2 {
        return f64::NAN;
    }
    (hi - lo) / (heads.len() - 1) as f64
}

/// The mean head height of the slices within a head's span across the
/// slope over that of the slices outside every head.
fn at_fingers(rows: &[SliceRow], heads: &[Head]) -> f64 {
    let inside = |r: &SliceRow| heads.iter().any(|h| (r.x - h.x).abs() <= 0.5 * h.width);
    let of = |keep: bool| mean_where(rows, |r| inside(r) == keep, |r| r.head_height);
    of(true) / of(false)
}

/// Run `r`'s measures in [`QUANTITIES`]' order, from starter `s` of
/// `nominal` radius (its legs' unit).
pub fn measures(r: &Findings, s: &Start, nominal: f64) -> Vec<f64> {
    let (a, u0) = (r.radius, r.stokes_speed);
    let width = s.width * nominal;
    let heads = |f: &dyn Fn(&[Head]) -> f64| late(&r.heads, |h| h.0, |h| f(&h.1));
    let side = |f: &dyn Fn(&crate::analysis::run::SideFrame) -> f64| late(&r.side, |s| s.time, f);
    let slices = |f: &dyn Fn(&SliceRow) -> f64| late(&r.slices, |s| s.0, |s| mean_where(&s.1, |_| true, f));
    let count = heads(&|h| h.len() as f64);
    let gap = heads(&spacing);
    let mean_height = late(&r.height, |h| h.0, |h| h.3);
    // Heads and slices of the same frame: both are measured on every frame.
    let fingers = late(
        &r.slices.iter().zip(&r.heads).collect::<Vec<_>>(),
        |(s, _)| s.0,
        |(s, h)| at_fingers(&s.1, &h.1),
    );
    let peak = r.head_profile.iter().copied().fold(
        (f64::NAN, f64::NAN),
        |p, q| if p.1.is_nan() || q.1 > p.1 { q } else { p },
    );
    let per_100 = width / (100.0 * a);
    vec![
        count,
        count / per_100,
        r.heads.last().map_or(f64::NAN, |h| h.1.len() as f64 / per_100),
        gap / a,
        heads(&|h| mean_sd(&h.iter().map(|x| x.width / a).collect::<Vec<_>>()).0),
        gap / mean_height,
        gap / (s.height * a),
        gap / (s.length * a),
        late(&r.front, |f| f.0, |f| -f.2 / u0),
        r.front.last().map_or(f64::NAN, |f| -f.2 / u0),
        late(&r.height, |h| h.0, |h| h.1 / a),
        mean_height / a,
        side(&|s| f64::from(head_tail(s))),
        side(&|s| s.pile.head_height / a),
        side(&|s| s.pile.tail_length / a),
        side(&|s| s.pile.tail_count as f64 / r.spheres as f64),
        side(&|s| s.pile.angle_fit_deg),
        side(&|s| s.pile.angle_chord_deg),
        slices(&|s| s.head_height / a),
        slices(&|s| s.angle_fit_deg),
        slices(&|s| s.angle_chord_deg),
        late(
            &r.slices,
            |s| s.0,
            |s| {
                mean_sd(
                    &s.1.iter()
                        .map(|x| x.angle_fit_deg)
                        .filter(|v| v.is_finite())
                        .collect::<Vec<_>>(),
                )
                .1
            },
        ),
        fingers,
        peak.1 / a,
        peak.0 / a,
    ]
}

/// The ensemble's rows: each quantity's mean and spread over its samples,
/// under the starter's reading; a quantity over one of its legs names the
/// leg's length.
pub fn rows(e: &Ensemble, s: &Start) -> Vec<Row> {
    let each: Vec<Vec<f64>> = e.runs.iter().map(|r| measures(r, s, e.radius())).collect();
    let reading = s.reading();
    QUANTITIES
        .iter()
        .enumerate()
        .map(|(q, name)| {
            let v: Vec<f64> = each.iter().map(|m| m[q]).collect();
            let leg = match *name {
                "finger spacing / the starter's height" => format!(" ({:.0} a)", s.height),
                "finger spacing / the starter's length along the slope" => format!(" ({:.0} a)", s.length),
                _ => String::new(),
            };
            Row::measured(
                "beyond-3d",
                format!("{name}{leg}"),
                ("small", &reading),
                mean_sd(&v),
                e.runs.len(),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn head(x: f64, width: f64) -> Head {
        Head {
            x,
            width,
            tip_y: 0.0,
            thickness: 1.0,
            count: 10,
            columns: vec![],
        }
    }

    #[test]
    fn spacing_is_the_mean_gap_between_neighbours() {
        let h = [head(3.0, 1.0), head(0.0, 1.0), head(1.0, 1.0)];
        assert_eq!(spacing(&h), 1.5);
        assert!(spacing(&h[..1]).is_nan());
    }

    /// Slices inside a head stand 3 high, those between heads 1: the ratio
    /// is 3; a slice on a head's edge counts as inside.
    #[test]
    fn the_slices_at_the_fingers_are_told_from_those_between() {
        let row = |x: f64, h: f64| SliceRow {
            x,
            front_y: 0.0,
            head_height: h,
            head_length: 1.0,
            angle_fit_deg: 30.0,
            angle_chord_deg: 20.0,
        };
        let rows = [
            row(0.0, 3.0),
            row(0.5, 3.0),
            row(2.0, 1.0),
            row(5.0, 3.0),
            row(7.0, 1.0),
        ];
        let heads = [head(0.0, 1.0), head(5.0, 2.0)];
        assert!((at_fingers(&rows, &heads) - 3.0).abs() < 1e-12);
    }
}
