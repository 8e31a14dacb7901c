//! The segregation index of each run against time, from its frames, and
//! its ensemble's late-time value and drift.

use super::points::{Point, View};
use crate::analysis::frames::{read_frames, Frame};
use crate::error::Result;
use crate::measures::segregation::{leading, Split};
use crate::measures::side::Part;
use crate::reproduce::context::Ensemble;
use crate::reproduce::stats::mean_sd;
use crate::rundir::TRAJECTORY;

/// The top view's front part: the leading tenth of the spheres.
pub const LEADING: f64 = 0.1;

/// One run's index and its parts' mean radii (front over rest) at each
/// frame, against time in flow times of the small spheres.
pub struct RunSeries {
    pub time: Vec<f64>,
    pub index: Vec<f64>,
    pub radii: Vec<f64>,
}

impl RunSeries {
    /// The mean of `v` over the frames in [from, to) of the run's length
    /// (to its end with `to` = 1).
    fn mean_over(&self, v: &[f64], from: f64, to: f64) -> f64 {
        let end = self.time.last().copied().unwrap_or(0.0);
        let eps = 1e-12 * end;
        let inside = |t: f64| t >= from * end - eps && (to >= 1.0 || t < to * end - eps);
        let picked: Vec<f64> = self
            .time
            .iter()
            .zip(v)
            .filter(|(t, x)| inside(**t) && x.is_finite())
            .map(|(_, x)| *x)
            .collect();
        mean_sd(&picked).0
    }
}

/// Each run's series of the ensemble `e` made at `p`: in the top view its
/// leading tenth against the rest, in the side view the head against the
/// tail (stragglers left out).
pub fn runs(p: &Point, e: &Ensemble) -> Result<Vec<RunSeries>> {
    let threshold = p.threshold(&e.scene);
    let flow = e.flow_time();
    e.dirs
        .iter()
        .zip(&e.runs)
        .map(|(dir, found)| {
            let (frames, _) = read_frames(&dir.join(TRAJECTORY))?;
            let mut s = RunSeries {
                time: vec![],
                index: vec![],
                radii: vec![],
            };
            let mut push = |f: &Frame, split: Split| {
                s.time.push(f.time / flow);
                s.index.push(split.index());
                s.radii.push(split.front_radius / split.rest_radius);
            };
            if p.view == View::Side {
                // Every frame, NaN where the analysis found no pile, so
                // that frame k is the same time in every run.
                for f in &frames {
                    let split = match found.side.iter().find(|s| s.time == f.time) {
                        Some(pile) => Split::of(&f.radius, threshold, |i| match pile.pile.parts[i] {
                            Part::Head => Some(true),
                            Part::Tail => Some(false),
                            Part::Straggler => None,
                        }),
                        None => Split {
                            front_large: f64::NAN,
                            rest_large: f64::NAN,
                            front_radius: f64::NAN,
                            rest_radius: f64::NAN,
                        },
                    };
                    push(f, split);
                }
            } else {
                for f in &frames {
                    let front = leading(&f.position, LEADING);
                    push(f, Split::of(&f.radius, threshold, |i| Some(front[i])));
                }
            }
            Ok(s)
        })
        .collect()
}

/// An ensemble's late-time numbers, each as (mean, spread over samples).
pub struct Late {
    /// The index over the last quarter of each run.
    pub index: (f64, f64),
    /// The front's mean radius over the rest's, the same way.
    pub radii: (f64, f64),
    /// The last quarter's index less the third quarter's.
    pub drift: (f64, f64),
    pub samples: usize,
}

impl Late {
    pub fn of(runs: &[RunSeries]) -> Late {
        let over = |f: &dyn Fn(&RunSeries) -> f64| mean_sd(&runs.iter().map(f).collect::<Vec<_>>());
        Late {
            index: over(&|r| r.mean_over(&r.index, 0.75, 1.0)),
            radii: over(&|r| r.mean_over(&r.radii, 0.75, 1.0)),
            drift: over(&|r| r.mean_over(&r.index, 0.75, 1.0) - r.mean_over(&r.index, 0.5, 0.75)),
            samples: runs.len(),
        }
    }

    /// The standard error of a mean with spread `sd`.
    pub fn se(&self, sd: f64) -> f64 {
        sd / (self.samples as f64).sqrt()
    }

    /// Sorted beyond two standard errors: +1 the large lead, -1 they
    /// trail, 0 neither.
    pub fn verdict(&self) -> i32 {
        let (m, sd) = self.index;
        let bar = 2.0 * self.se(sd);
        if m > bar {
            1
        } else if m < -bar {
            -1
        } else {
            0
        }
    }

    /// Whether the index still changed over the last half, beyond two
    /// standard errors.
    pub fn drifting(&self) -> bool {
        self.drift.0.abs() > 2.0 * self.se(self.drift.1)
    }
}

/// The ensemble's mean index against time over the frames every run has
/// (the same times in every run), with the spread over samples; a frame
/// is left out where under half the runs measured it.
pub fn mean_series(runs: &[RunSeries]) -> (Vec<(f64, f64)>, Vec<f64>) {
    let frames = runs.iter().map(|r| r.time.len()).min().unwrap_or(0);
    (0..frames)
        .filter_map(|k| {
            let v: Vec<f64> = runs.iter().map(|r| r.index[k]).filter(|x| x.is_finite()).collect();
            (2 * v.len() >= runs.len()).then(|| {
                let (m, sd) = mean_sd(&v);
                ((runs[0].time[k], m), sd)
            })
        })
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(index: Vec<f64>) -> RunSeries {
        RunSeries {
            time: (0..index.len()).map(|k| k as f64).collect(),
            radii: vec![1.0; index.len()],
            index,
        }
    }

    /// Quarters by time; sorted and drifting only beyond two standard errors.
    #[test]
    fn late_values_take_the_last_quarter_and_judge_by_two_standard_errors() {
        // Nine frames, t = 0..8: the last quarter is t = 6, 7, 8, the third t = 4, 5.
        let a = run(vec![0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.2, 0.2, 0.2]);
        let b = run(vec![0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.3, 0.3, 0.3]);
        let late = Late::of(&[a, b]);
        assert!((late.index.0 - 0.25).abs() < 1e-12 && (late.drift.0 - 0.15).abs() < 1e-12);
        // Spread 0.0707 over 2 samples: standard error 0.05, so 0.25 is beyond two.
        assert_eq!(late.verdict(), 1);
        assert!(late.drifting());
        let c = run(vec![0.0; 9]);
        let d = run(vec![0.1, 0.1, 0.1, 0.1, 0.1, 0.1, -0.1, -0.1, -0.1]);
        let late = Late::of(&[c, d]);
        assert_eq!(late.verdict(), 0, "-0.05 +- 0.05 is not sorted");
    }

    /// Frames a run did not measure (NaN) are left out of the mean, and a
    /// frame measured by under half the runs is no point.
    #[test]
    fn the_mean_series_skips_what_runs_did_not_measure() {
        let runs = [
            run(vec![f64::NAN, 0.2, f64::NAN]),
            run(vec![0.4, 0.4, f64::NAN]),
            run(vec![f64::NAN, 0.6, 1.0]),
        ];
        let (points, spread) = mean_series(&runs);
        assert_eq!(points.len(), 1, "{points:?}");
        assert!((points[0].0 - 1.0).abs() < 1e-15 && (points[0].1 - 0.4).abs() < 1e-12 && spread[0] > 0.0);
    }
}
