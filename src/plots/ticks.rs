//! Ticks at round values: steps of 1, 2 or 5 times a power of ten, each
//! labelled with the decimals its step needs and no more (so 22.8, not
//! 22.789), and a linear plotters axis ticked at them.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use std::ops::Range;

/// Round ticks over [lo, hi]: the largest step of 1, 2 or 5 times a power
/// of ten that puts at least `wanted` (at least 2) multiples of itself
/// inside, and those multiples. `whole`: steps of 1 at least (counts).
/// Empty for a range that is not finite or not increasing.
pub(crate) fn round_ticks(lo: f64, hi: f64, wanted: usize, whole: bool) -> Ticks {
    let none = Ticks {
        step: 1.0,
        values: vec![],
    };
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return none;
    }
    let wanted = wanted.max(2);
    // From a step of the whole span down: the first that gives enough.
    let top = 10f64.powf((hi - lo).log10().ceil());
    let mut k = 0;
    loop {
        let step = top * [1.0, 0.5, 0.2][k % 3] / 10f64.powi((k / 3) as i32);
        if whole && step < 1.0 {
            // Counts: every whole number, however few that makes.
            return Ticks::of(lo, hi, 1.0);
        }
        let t = Ticks::of(lo, hi, step);
        if t.values.len() >= wanted || k > 60 {
            return t;
        }
        k += 1;
    }
}

/// Tick values and the step between them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    pub step: f64,
    pub values: Vec<f64>,
}

impl Ticks {
    /// The multiples of `step` in [lo, hi], a little slack at either end
    /// so that a value at an end that rounding moved by an ulp stays in.
    fn of(lo: f64, hi: f64, step: f64) -> Ticks {
        let slack = 1e-9;
        let (first, last) = ((lo / step - slack).ceil() as i64, (hi / step + slack).floor() as i64);
        Ticks {
            step,
            values: (first..=last).map(|k| k as f64 * step).collect(),
        }
    }

    /// The ticks widened by one step at either end where the data, over
    /// [lo, hi], reach past them: the first tick at or below `lo`, the last
    /// at or above `hi`, so that the labels cover the data.
    pub fn covering(mut self, lo: f64, hi: f64) -> Ticks {
        let step = self.step;
        match (self.values.first().copied(), self.values.last().copied()) {
            (Some(first), Some(last)) => {
                if first > lo + 1e-9 * step {
                    self.values.insert(0, first - step);
                }
                if last < hi - 1e-9 * step {
                    self.values.push(last + step);
                }
            }
            _ => self.values = vec![],
        }
        self
    }

    /// The range the ticks span, or `None` without ticks.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((*self.values.first()?, *self.values.last()?))
    }

    /// A value's label, with as many decimals as the step needs.
    pub fn label(&self, v: f64) -> String {
        let decimals = (-self.step.log10().floor()).max(0.0) as usize;
        // Rounded to the step's decimals first, so that -0.0001 at a step
        // of 0.1 reads 0, not -0.0.
        let scale = 10f64.powi(decimals as i32);
        let r = (v * scale).round() / scale;
        format!("{:.*}", decimals, r + 0.0)
    }
}

/// A linear axis over a range with its ticks where [`Ticks`] puts them
/// (plotters' own choice gives one tick on a narrow range, and none at
/// the data's end).
pub(crate) struct Ticked {
    linear: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    pub fn new(range: Range<f64>, ticks: &Ticks) -> Ticked {
        Ticked {
            linear: range.into(),
            ticks: ticks.values.clone(),
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.linear.map(v, limit)
    }

    /// The ticks as the bold points, no light ones (no minor grid).
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            vec![]
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.linear.range()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_steps_with_enough_ticks() {
        // A colour bar of +-42.724: steps of 20, five ticks.
        let t = round_ticks(-42.724, 42.724, 5, false);
        assert_eq!(t.values, vec![-40.0, -20.0, 0.0, 20.0, 40.0]);
        assert_eq!(t.label(-40.0), "-40");
        // 22.789 .. 31.2: no tick at an unrounded end.
        let t = round_ticks(22.789, 31.2, 4, false);
        assert_eq!(t.step, 2.0);
        assert_eq!(t.values, vec![24.0, 26.0, 28.0, 30.0]);
        // A narrow range of positions (line-medium-radius had one tick,
        // -2.8): at least three.
        let t = round_ticks(-2.83, -2.77, 3, false);
        assert!(t.values.len() >= 3, "{t:?}");
        assert!((t.step - 0.02).abs() < 1e-12, "{t:?}");
        let labels: Vec<String> = t.values.iter().map(|&v| t.label(v)).collect();
        assert_eq!(labels, ["-2.82", "-2.80", "-2.78"]);
    }

    #[test]
    fn labels_have_the_steps_decimals() {
        let t = Ticks {
            step: 0.005,
            values: vec![],
        };
        assert_eq!(t.label(0.015000000000000001), "0.015");
        assert_eq!(t.label(-1e-18), "0.000");
        let t = Ticks {
            step: 0.5,
            values: vec![],
        };
        assert_eq!(t.label(3.5), "3.5");
        assert_eq!(t.label(-0.0), "0.0");
        assert_eq!(
            Ticks {
                step: 2500.0,
                values: vec![]
            }
            .label(5000.0),
            "5000"
        );
    }

    #[test]
    fn counts_tick_at_whole_numbers() {
        assert_eq!(round_ticks(0.0, 3.0, 5, true).values, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(round_ticks(0.0, 40.0, 5, true).step, 10.0);
        assert!(round_ticks(1.0, 1.0, 5, false).values.is_empty());
        assert!(round_ticks(f64::NAN, 1.0, 5, false).values.is_empty());
    }

    /// scaling-count.png's x axis ran to 3.60 with its last tick at 3.5:
    /// covering the data adds 4.0.
    #[test]
    fn covering_ticks_reach_past_the_data() {
        let t = round_ticks(2.3, 3.6, 3, false).covering(2.3, 3.6);
        assert_eq!(t.step, 0.5);
        let (first, last) = t.span().unwrap();
        assert!(first <= 2.3 && last >= 3.6, "{t:?}");
        assert_eq!(t.values, vec![2.0, 2.5, 3.0, 3.5, 4.0]);
        // Data on the ticks already: nothing added.
        let t = round_ticks(0.0, 20.0, 5, false).covering(0.0, 20.0);
        assert_eq!(t.values, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
    }
}
