//! Forward Euler: y += h f(y). First order, one evaluation per step.

use super::{check_fixed_step, Dynamics, Integrator, Problem, Spec, Stats, StepResult, Trial, TrialStep, Trials};

pub const SPEC: Spec = Spec {
    name: "euler",
    summary: "forward Euler, fixed step dt, first order",
    order: 1,
    tolerance_exponent: None,
    pressed_piles: true,
    hard_spheres: false,
    // With inertia forward Euler grows an oscillation's energy every step
    // (tests/inertia.rs measures what that costs on a pressed pile).
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::fixed(TrialStep::ContactTimes(2.0)),
        bench_circle: &[
            Trial::fixed(TrialStep::Seconds(3e-7)),
            Trial::fixed(TrialStep::Seconds(2.5e-7)),
            Trial::fixed(TrialStep::Seconds(2e-7)),
            Trial::fixed(TrialStep::Seconds(1e-7)),
            Trial::fixed(TrialStep::Seconds(5e-8)),
        ],
        bench_side: &[
            Trial::fixed(TrialStep::ContactTimes(3.0)),
            Trial::fixed(TrialStep::ContactTimes(2.0)),
            Trial::fixed(TrialStep::ContactTimes(1.0)),
        ],
    },
    build: |s| {
        Box::new(Euler {
            dt: s.dt,
            v: Vec::new(),
            next: Vec::new(),
            stats: Stats::default(),
        })
    },
};

pub struct Euler {
    dt: f64,
    v: Vec<f64>,
    next: Vec<f64>,
    stats: Stats,
}

impl Integrator for Euler {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let h = self.dt.min(h_max);
        self.v.resize(y.len(), 0.0);
        self.next.resize(y.len(), 0.0);
        p.velocity(y, &mut self.v);
        for ((n, yi), vi) in self.next.iter_mut().zip(y.iter()).zip(&self.v) {
            *n = yi + h * vi;
        }
        check_fixed_step(p, &self.next, h)?;
        y.copy_from_slice(&self.next);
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
