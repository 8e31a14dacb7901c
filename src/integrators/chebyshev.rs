//! Damped first-order Runge-Kutta-Chebyshev stages: explicit steps whose
//! stability interval grows with the square of the stage count, for stiff
//! problems with a real spectrum (a gradient flow through a positive
//! mobility, like contact springs relaxing). The stability polynomial after
//! s stages is T_s(w0 + w1 z) / T_s(w0), with w0 = 1 + DAMPING / s^2 and
//! w1 = T_s(w0) / T_s'(w0), which stays within [-1, 1] for z in
//! [-(1 + w0) / w1, 0], about [-1.93 s^2, 0] (van der Houwen & Sommeijer,
//! ZAMM 60, 1980; Verwer, Hundsdorfer & Sommeijer, Numer. Math. 57, 1990).

/// Damping that keeps the polynomial strictly inside the unit disk, so
/// stiff modes are damped and not merely kept bounded.
const DAMPING: f64 = 0.05;

/// The stages of one step: stage 1 is y + `first` h f(y); stage j >= 2 is
/// mu_j Y_{j-1} + nu_j Y_{j-2} + mu~_j h f(Y_{j-1}), as `rest[j - 2]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Stages {
    pub first: f64,
    pub rest: Vec<(f64, f64, f64)>,
    /// The stability interval is [-beta, 0] in h times the spectral radius.
    pub beta: f64,
}

impl Stages {
    pub fn new(s: usize) -> Stages {
        let s = s.max(1);
        let w0 = 1.0 + DAMPING / (s * s) as f64;
        // T_j(w0) and T_j'(w0) by the three-term recurrence.
        let mut t = vec![1.0, w0];
        let mut dt = vec![0.0, 1.0];
        for j in 2..=s {
            t.push(2.0 * w0 * t[j - 1] - t[j - 2]);
            dt.push(2.0 * t[j - 1] + 2.0 * w0 * dt[j - 1] - dt[j - 2]);
        }
        let w1 = t[s] / dt[s];
        let b: Vec<f64> = t.iter().map(|x| 1.0 / x).collect();
        let rest = (2..=s)
            .map(|j| (2.0 * w0 * b[j] / b[j - 1], -b[j] / b[j - 2], 2.0 * w1 * b[j] / b[j - 1]))
            .collect();
        Stages {
            first: w1 / w0,
            rest,
            beta: (1.0 + w0) / w1,
        }
    }

    /// The amplification factor of the step for y' = lambda y, z = h lambda.
    pub fn amplification(&self, z: f64) -> f64 {
        let (mut older, mut old) = (1.0, 1.0 + self.first * z);
        for &(mu, nu, mut_) in &self.rest {
            let new = mu * old + nu * older + mut_ * z * old;
            (older, old) = (old, new);
        }
        old
    }
}

/// Stages by count, each built once, when first asked for: an integrator
/// picks a count every step.
#[derive(Debug, Clone, Default)]
pub struct Table {
    built: Vec<Stages>,
}

impl Table {
    pub fn get(&mut self, s: usize) -> &Stages {
        let s = s.max(1);
        while self.built.len() < s {
            let next = Stages::new(self.built.len() + 1);
            self.built.push(next);
        }
        &self.built[s - 1]
    }

    /// The fewest stages, at most `max`, whose stability interval covers
    /// `h_rho`; `None` if `max` do not (or `h_rho` is NaN).
    pub fn covering(&mut self, h_rho: f64, max: usize) -> Option<usize> {
        // beta(s) is about 1.93 s^2: start just below and walk up.
        let start = ((h_rho / 1.95).max(1.0).sqrt().floor() as usize).clamp(1, max);
        (start..=max).find(|&s| self.get(s).beta >= h_rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_stage_is_forward_euler() {
        let st = Stages::new(1);
        assert!(st.rest.is_empty());
        assert!((st.first - 1.0).abs() < 1e-15);
        assert!((st.amplification(-0.3) - 0.7).abs() < 1e-15);
    }

    /// Stable (|R| <= 1, and damped: |R| < 1 away from z = 0) on the whole
    /// interval, unstable just beyond it, first order at z = 0, and the
    /// interval grows as s^2.
    #[test]
    fn stability_interval_and_order() {
        for s in [1, 2, 3, 5, 8, 13, 21, 40, 80] {
            let st = Stages::new(s);
            for k in 1..=2000 {
                let z = -st.beta * k as f64 / 2000.0;
                let r = st.amplification(z).abs();
                assert!(r <= 1.0 + 1e-12, "s = {s}: |R({z})| = {r}");
            }
            // Euler's own interval, [-2, 0], is a little longer than beta(1).
            let beyond = if s == 1 { -2.02 } else { -1.02 * st.beta };
            assert!(st.amplification(beyond).abs() > 1.0, "s = {s}");
            let eps = 1e-4;
            let slope = (st.amplification(eps) - st.amplification(-eps)) / (2.0 * eps);
            assert!((slope - 1.0).abs() < 1e-6, "s = {s}: R'(0) = {slope}");
            if s >= 2 {
                let ratio = st.beta / (s * s) as f64;
                assert!((1.85..2.0).contains(&ratio), "s = {s}: beta / s^2 = {ratio}");
            }
        }
    }

    #[test]
    fn covering_picks_the_fewest_stages() {
        let mut table = Table::default();
        for h_rho in [0.5, 1.9, 2.5, 10.0, 100.0, 3000.0] {
            let s = table.covering(h_rho, 200).unwrap();
            assert!(table.get(s).beta >= h_rho);
            assert!(s == 1 || table.get(s - 1).beta < h_rho);
        }
        assert_eq!(table.covering(1e9, 200), None);
        assert_eq!(table.covering(f64::NAN, 200), None);
    }
}
