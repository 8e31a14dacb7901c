//! Ensemble statistics for the report: means with their spread over
//! samples, and straight-line fits with an uncertainty that respects that
//! points from one run are not independent (a bootstrap over runs).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mean and sample standard deviation (0 for a single value, NaN for none).
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, if values.is_empty() { f64::NAN } else { 0.0 });
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Mean of the finite values of `f` over the frames of `series` that
/// `keep` takes (NaN if none).
pub fn mean_where<T>(series: &[T], keep: impl Fn(&T) -> bool, f: impl Fn(&T) -> f64) -> f64 {
    let v: Vec<f64> = series
        .iter()
        .filter(|x| keep(x))
        .map(f)
        .filter(|v| v.is_finite())
        .collect();
    mean_sd(&v).0
}

/// The frames of a run's second half: those at `time` of at least half
/// the last one's (the paper measures heads once they have formed; for a
/// 32 flow-time run, 16 to 32).
pub fn second_half<'a, T>(series: &'a [T], time: impl Fn(&T) -> f64 + 'a) -> impl Iterator<Item = &'a T> {
    let end = series.last().map_or(0.0, &time);
    series.iter().filter(move |x| time(x) >= 0.5 * end * (1.0 - 1e-12))
}

/// Mean of the finite values of `f` over a run's second half.
pub fn second_half_mean<T>(series: &[T], time: impl Fn(&T) -> f64, f: impl Fn(&T) -> f64) -> f64 {
    let v: Vec<f64> = second_half(series, time).map(f).filter(|v| v.is_finite()).collect();
    mean_sd(&v).0
}

/// A least-squares line y = slope x + intercept, each with its standard
/// error, and the correlation coefficient of the points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub slope: f64,
    pub slope_se: f64,
    pub intercept: f64,
    pub intercept_se: f64,
    pub r: f64,
    pub points: usize,
}

/// Slope and intercept of the least-squares line through `points`.
fn line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// The fit of independent points, with the textbook standard errors.
pub fn fit(points: &[(f64, f64)]) -> Fit {
    let n = points.len() as f64;
    let (slope, intercept) = line(points);
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    let rss: f64 = points.iter().map(|p| (p.1 - slope * p.0 - intercept).powi(2)).sum();
    let s2 = rss / (n - 2.0);
    Fit {
        slope,
        slope_se: (s2 / sxx).sqrt(),
        intercept,
        intercept_se: (s2 * (1.0 / n + mx * mx / sxx)).sqrt(),
        r: slope * (sxx / syy).sqrt(),
        points: points.len(),
    }
}

/// Resamples for [`fit_by_run`].
const RESAMPLES: usize = 400;

/// The fit of points grouped by run (many frames of one run are not
/// independent): the line through all points, its standard errors from
/// the spread of the fits over runs resampled with replacement (a fixed
/// seed, so the report is reproducible). With fewer than 3 runs the
/// textbook errors of [`fit`] are returned instead.
pub fn fit_by_run(runs: &[Vec<(f64, f64)>]) -> Fit {
    let all: Vec<(f64, f64)> = runs.iter().flatten().cloned().collect();
    let mut f = fit(&all);
    if runs.len() < 3 {
        return f;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (mut slopes, mut intercepts) = (vec![], vec![]);
    for _ in 0..RESAMPLES {
        let pick: Vec<(f64, f64)> = (0..runs.len())
            .flat_map(|_| runs[rng.random_range(0..runs.len())].iter().cloned())
            .collect();
        let (s, i) = line(&pick);
        if s.is_finite() && i.is_finite() {
            slopes.push(s);
            intercepts.push(i);
        }
    }
    f.slope_se = mean_sd(&slopes).1;
    f.intercept_se = mean_sd(&intercepts).1;
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_spread() {
        assert_eq!(mean_sd(&[1.0, 2.0, 3.0]), (2.0, 1.0));
        assert_eq!(mean_sd(&[4.0]), (4.0, 0.0));
    }

    /// Points on y = 2 x + 1 with alternating errors +-0.1: the fit finds
    /// the line, and its standard errors are those of the closed forms.
    #[test]
    fn a_line_and_its_errors() {
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|k| (k as f64, 2.0 * k as f64 + 1.0 + if k % 2 == 0 { 0.1 } else { -0.1 }))
            .collect();
        let f = fit(&pts);
        assert!((f.slope - 2.0).abs() < 0.02 && (f.intercept - 1.0).abs() < 0.1, "{f:?}");
        // rss = 10 x 0.01 less what the fit absorbs; s^2 ~ 0.1 / 8, Sxx = 82.5.
        assert!((f.slope_se / (0.1f64 / 8.0 / 82.5).sqrt() - 1.0).abs() < 0.1, "{f:?}");
        assert!(f.r > 0.999);
    }

    /// Ten runs whose points lie on lines of slopes 1 +- 0.5 (one slope
    /// each, many points each): the bootstrap over runs sees the spread of
    /// the slopes, which the textbook error (many points on clean lines)
    /// hides.
    #[test]
    fn the_bootstrap_sees_the_spread_between_runs() {
        let runs: Vec<Vec<(f64, f64)>> = (0..10)
            .map(|r| {
                let s = 1.0 + if r % 2 == 0 { 0.5 } else { -0.5 };
                (0..50).map(|k| (k as f64, s * k as f64)).collect()
            })
            .collect();
        let naive = fit(&runs.concat());
        let honest = fit_by_run(&runs);
        assert!((honest.slope - 1.0).abs() < 1e-12);
        // The sd of a mean of 10 slopes +-0.5: 0.5 / sqrt(10) = 0.16.
        assert!((honest.slope_se - 0.16).abs() < 0.05, "{honest:?}");
        assert!(naive.slope_se < 0.5 * honest.slope_se, "{naive:?}");
    }

    /// Frames at t = 0..=10: the second half is t >= 5 (t = 5 itself
    /// kept), a non-finite value is dropped, and a window keeps its own.
    #[test]
    fn second_half_and_windows() {
        let frames: Vec<(f64, f64)> = (0..=10)
            .map(|t| (t as f64, if t == 8 { f64::NAN } else { t as f64 }))
            .collect();
        let times: Vec<f64> = second_half(&frames, |f| f.0).map(|f| f.0).collect();
        assert_eq!(times, [5.0, 6.0, 7.0, 8.0, 9.0, 10.0]);
        // (5 + 6 + 7 + 9 + 10) / 5, the NaN at t = 8 left out.
        assert_eq!(second_half_mean(&frames, |f| f.0, |f| f.1), 7.4);
        assert_eq!(mean_where(&frames, |f| (2.0..=3.0).contains(&f.0), |f| f.1), 2.5);
        assert!(mean_where(&frames, |f| f.0 > 10.0, |f| f.1).is_nan());
    }
}
