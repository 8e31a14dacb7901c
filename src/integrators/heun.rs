//! Heun's method (explicit trapezoid): second order, two evaluations per step.

use super::{
    check_fixed_step, combine, Dynamics, Integrator, Problem, Settings, Spec, Stats, StepResult, Trial, TrialStep,
    Trials,
};

pub const SPEC: Spec = Spec {
    name: "heun",
    summary: "Heun (explicit trapezoid), fixed step dt, second order",
    order: 2,
    tolerance_exponent: None,
    pressed_piles: true,
    hard_spheres: false,
    dynamics: Dynamics::Both,
    trials: Trials {
        pressed_piles: Trial::fixed(TrialStep::ContactTimes(2.0)),
        bench_circle: &[
            Trial::fixed(TrialStep::Seconds(4e-7)),
            Trial::fixed(TrialStep::Seconds(2e-7)),
            Trial::fixed(TrialStep::Seconds(1e-7)),
        ],
        bench_side: &[
            Trial::fixed(TrialStep::ContactTimes(3.0)),
            Trial::fixed(TrialStep::ContactTimes(2.0)),
        ],
    },
    build: |s: &Settings| {
        Box::new(Heun {
            dt: s.dt,
            k1: Vec::new(),
            k2: Vec::new(),
            stage: Vec::new(),
            stats: Stats::default(),
        })
    },
};

pub struct Heun {
    dt: f64,
    k1: Vec<f64>,
    k2: Vec<f64>,
    stage: Vec<f64>,
    stats: Stats,
}

impl Integrator for Heun {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let h = self.dt.min(h_max);
        let n = y.len();
        for b in [&mut self.k1, &mut self.k2, &mut self.stage] {
            b.resize(n, 0.0);
        }
        p.velocity(y, &mut self.k1);
        combine(&mut self.stage, Some(y), h, &[(1.0, &self.k1)]);
        p.velocity(&self.stage, &mut self.k2);
        combine(&mut self.stage, Some(y), h, &[(0.5, &self.k1), (0.5, &self.k2)]);
        check_fixed_step(p, &self.stage, h)?;
        y.copy_from_slice(&self.stage);
        self.stats.steps += 1;
        Ok(h)
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }
}
