//! An exponential Runge-Kutta method for spheres with inertia (ETD2RK,
//! Cox & Matthews 2002): the linear drag -lambda v is integrated exactly
//! and the forcing b(x, v) interpolated linearly over the step, so a step
//! may be far longer than the drag time m / (6 pi mu a) and the method
//! stays stable as St -> 0, where it becomes Heun's method on the
//! overdamped model. Second order, two evaluations per step; the
//! first-order predictor (exponential Euler) gives the error estimate for
//! a PI step controller, in radii as for the overdamped integrators (a
//! velocity error counts over the scene's flow time).

use super::control::{Controller, Verdict};
use super::{Dynamics, Inertial, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trials};

pub const SPEC: Spec = Spec {
    name: "exponential",
    summary: "exponential Runge-Kutta 2(1) (drag exact), error per step in sphere radii, inertia only",
    order: 2,
    tolerance_exponent: Some(1.0),
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Inertial,
    trials: Trials::NONE,
    build: |s: &Settings| Box::new(Exponential(Etd::new(s))),
};

pub struct Exponential(Etd);

/// ETD2RK steps with their controller, on the full forcing or, under
/// multiple time stepping (`mts-inertial`), on the frozen far part plus
/// the near part ([`super::Inertial::near_forcing`]).
pub(super) struct Etd {
    tolerance: f64,
    pub(super) control: Controller,
    b0: Vec<f64>,
    b1: Vec<f64>,
    stage: Vec<f64>,
    err: Vec<f64>,
    /// phi_1..3 of each coordinate at the step tried.
    phis: Vec<[f64; 3]>,
    pub(super) stats: Stats,
}

/// phi_1, phi_2, phi_3 at -z (z = lambda h >= 0): (1 - e^-z) / z,
/// (1 - phi_1) / z, (1/2 - phi_2) / z; by their series below z = 0.1,
/// where the closed forms cancel.
pub fn phis(z: f64) -> [f64; 3] {
    if z < 0.1 {
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            // sum_j (-z)^j / (j + k + 1)!
            let mut term = 1.0 / [1.0, 2.0, 6.0][k];
            for j in 0..12 {
                *o += term;
                term *= -z / (j + k + 2) as f64;
            }
        }
        return out;
    }
    let g1 = -(-z).exp_m1() / z;
    let g2 = (1.0 - g1) / z;
    [g1, g2, (0.5 - g2) / z]
}

impl Etd {
    pub(super) fn new(s: &Settings) -> Self {
        Etd {
            tolerance: s.tolerance,
            control: Controller::new(s.dt, 2),
            b0: Vec::new(),
            b1: Vec::new(),
            stage: Vec::new(),
            err: Vec::new(),
            phis: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// One accepted step from `y` of at most `h_max`, on the near forcing
    /// if `near`, else the full one.
    pub(super) fn step(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64, near: bool) -> StepResult {
        let forcing = |i: &mut dyn Inertial, y: &[f64], b: &mut [f64]| {
            if near {
                i.near_forcing(y, b);
            } else {
                i.forcing(y, b);
            }
        };
        let half = y.len() / 2;
        for b in [&mut self.b0, &mut self.b1] {
            b.resize(half, 0.0);
        }
        forcing(p.inertial().ok_or(StepError::NotInertial)?, y, &mut self.b0);
        loop {
            let (h, truncated) = self.control.trial(h_max);
            let inertial = p.inertial().ok_or(StepError::NotInertial)?;
            // The predictor: exponential Euler.
            self.stage.clear();
            self.stage.extend_from_slice(y);
            let (x, v) = self.stage.split_at_mut(half);
            self.phis.clear();
            self.phis.extend(inertial.rates().iter().map(|r| phis(r * h)));
            for k in 0..half {
                let [g1, g2, _] = self.phis[k];
                let v0 = v[k];
                x[k] += h * g1 * v0 + h * h * g2 * self.b0[k];
                v[k] = (-inertial.rates()[k] * h).exp() * v0 + h * g1 * self.b0[k];
            }
            forcing(inertial, &self.stage, &mut self.b1);
            // The corrector, b taken linear between its two values.
            self.err.clear();
            self.err.resize(2 * half, 0.0);
            let (ex, ev) = self.err.split_at_mut(half);
            for k in 0..half {
                let [_, g2, g3] = self.phis[k];
                let db = self.b1[k] - self.b0[k];
                ex[k] = h * h * g3 * db;
                ev[k] = h * g2 * db;
            }
            for (s, e) in self.stage.iter_mut().zip(&self.err) {
                *s += e;
            }
            let err = p.error_norm(&self.err) / self.tolerance;
            let physical = p.fault(&self.stage) <= p.fault_limit();
            if let Verdict::Accept = self.control.judge(h, truncated, err, physical)? {
                y.copy_from_slice(&self.stage);
                self.stats.steps += 1;
                return Ok(h);
            }
            self.stats.rejected += 1;
        }
    }
}

impl Integrator for Exponential {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        self.0.step(p, y, h_max, false)
    }

    fn stats(&self) -> Stats {
        self.0.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.0.stats
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot::with(self.0.stats, &self.0.control.state())
    }

    fn restore(&mut self, s: &Snapshot) -> std::result::Result<(), String> {
        self.0.control.restore(s.state("exponential")?);
        self.0.stats = s.stats;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::phis;

    /// The series and the closed forms agree where they meet, and both
    /// reach the limits 1, 1/2, 1/6 at z = 0 and 1/z, 1/z, 1/(2z) as z grows.
    #[test]
    fn phis_are_continuous_and_have_their_limits() {
        let below = phis(0.1 - 1e-12);
        let above = phis(0.1);
        for k in 0..3 {
            assert!((below[k] / above[k] - 1.0).abs() < 1e-11, "{k}: {below:?} {above:?}");
        }
        assert_eq!(phis(0.0), [1.0, 0.5, 1.0 / 6.0]);
        let z = 1e8;
        let far = phis(z);
        for (k, want) in [1.0 / z, 1.0 / z, 0.5 / z].iter().enumerate() {
            assert!((far[k] / want - 1.0).abs() < 1e-7, "{k}: {far:?}");
        }
    }
}
