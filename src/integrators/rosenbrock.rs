//! Adaptive Rosenbrock-W method ROS2 (Verwer, Spee, Blom & Hundsdorfer,
//! SIAM J. Sci. Comput. 20, 1999) for the stiff contact springs:
//!
//! ```text
//! W = I - gamma h J,  gamma = 1 + 1/sqrt(2)
//! W k1 = f(y_n)
//! W k2 = f(y_n + h k1) - 2 k1
//! y_{n+1} = y_n + h (3/2 k1 + 1/2 k2)
//! ```
//!
//! It is second order for any matrix J, so J can be the cheap stiff part
//! only: the contact springs acting through the spheres' own drag (the
//! problem's `prepare_stiff`/`solve_stiff`), while hydrodynamic
//! interactions stay explicit. Two evaluations per step. The error estimate
//! is the difference from the first-order solution y_n + h k1, in sphere
//! radii, controlled like `adaptive`'s. Unfit for many spheres pressed onto
//! the slope with hydrodynamic interaction: there the explicit hydrodynamic
//! share of the contact forces outweighs their self share, and the error
//! estimate does not see the bias (bench-side, 500 spheres: its front 1.8
//! radii behind at tolerance 1e-2 and at 1e-1 alike; the conformance
//! suite's 200-sphere pile: 0.14).

use super::control::{Controller, Verdict};
use super::{
    combine, Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepResult, Trial, TrialStep, Trials,
};

pub const SPEC: Spec = Spec {
    name: "rosenbrock",
    summary: "Rosenbrock-W ROS2, contact springs linearly implicit, error in sphere radii, PI step control",
    order: 2,
    tolerance_exponent: Some(1.0),
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
        bench_circle: &[
            Trial::at(TrialStep::Seconds(1e-8), 1e-1),
            Trial::at(TrialStep::Seconds(1e-8), 1e-2),
        ],
        bench_side: &[
            Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
        ],
    },
    build: |s: &Settings| Box::new(Rosenbrock::new(s)),
};

const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
/// The stages' linear solves: accurate enough not to show in the order.
const SOLVE_RTOL: f64 = 1e-10;

pub struct Rosenbrock {
    tolerance: f64,
    control: Controller,
    f: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    stage: Vec<f64>,
    err: Vec<f64>,
    stats: Stats,
}

impl Rosenbrock {
    pub fn new(s: &Settings) -> Self {
        Rosenbrock {
            tolerance: s.tolerance,
            control: Controller::new(s.dt, 2),
            f: Vec::new(),
            k1: Vec::new(),
            k2: Vec::new(),
            stage: Vec::new(),
            err: Vec::new(),
            stats: Stats::default(),
        }
    }
}

impl Integrator for Rosenbrock {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let n = y.len();
        for b in [&mut self.f, &mut self.k1, &mut self.k2, &mut self.stage, &mut self.err] {
            b.resize(n, 0.0);
        }
        // f(y_n) and J(y_n) do not depend on the step: once per step.
        p.velocity(y, &mut self.f);
        p.prepare_stiff(y);
        loop {
            let (h, truncated) = self.control.trial(h_max);
            p.solve_stiff(GAMMA * h, &self.f, &mut self.k1, SOLVE_RTOL)?;
            combine(&mut self.stage, Some(y), h, &[(1.0, &self.k1)]);
            p.velocity(&self.stage, &mut self.k2);
            for (r, (k2, k1)) in self.stage.iter_mut().zip(self.k2.iter().zip(&self.k1)) {
                *r = k2 - 2.0 * k1;
            }
            p.solve_stiff(GAMMA * h, &self.stage, &mut self.k2, SOLVE_RTOL)?;
            combine(&mut self.stage, Some(y), h, &[(1.5, &self.k1), (0.5, &self.k2)]);
            // The error: y_{n+1} - (y_n + h k1) = h (k1 + k2) / 2.
            combine(&mut self.err, None, h, &[(0.5, &self.k1), (0.5, &self.k2)]);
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

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot::with(self.stats, &self.control.state())
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        self.control.restore(s.state("rosenbrock")?);
        self.stats = s.stats;
        Ok(())
    }
}
