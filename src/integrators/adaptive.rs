//! Adaptive Bogacki-Shampine 3(2) with step rejection and a PI step-size
//! controller. The local error estimate is the largest per-sphere
//! displacement error in units of the sphere's radius, compared against
//! `tolerance`. The third-order solution is propagated (local extrapolation)
//! and its last stage is reused as the next step's first (FSAL).

use super::control::{Controller, Verdict};
use super::{
    combine, Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepResult, Trial, TrialStep, Trials,
};

pub const SPEC: Spec = Spec {
    name: "adaptive",
    summary: "Bogacki-Shampine 3(2), error per step in sphere radii, PI step control",
    order: 3,
    tolerance_exponent: Some(1.0),
    pressed_piles: true,
    hard_spheres: false,
    dynamics: Dynamics::Both,
    trials: Trials {
        pressed_piles: Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
        bench_circle: &[
            Trial::at(TrialStep::Seconds(1e-8), 1e-1),
            Trial::at(TrialStep::Seconds(1e-8), 1e-2),
            Trial::at(TrialStep::Seconds(1e-8), 1e-3),
        ],
        bench_side: &[
            Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-3),
        ],
    },
    build: |s: &Settings| Box::new(Adaptive::new(s)),
};

pub struct Adaptive {
    tolerance: f64,
    control: Controller,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    err: Vec<f64>,
    /// State whose velocity is in k[0], when that is still valid (FSAL).
    fsal_state: Option<Vec<f64>>,
    stats: Stats,
}

impl Adaptive {
    pub fn new(s: &Settings) -> Self {
        Adaptive {
            tolerance: s.tolerance,
            control: Controller::new(s.dt, 3),
            k: Default::default(),
            stage: Vec::new(),
            err: Vec::new(),
            fsal_state: None,
            stats: Stats::default(),
        }
    }
}

/// What a checkpoint keeps: the controller, and the last step's end state
/// with its velocity (first same as last).
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    control: super::control::ControlState,
    fsal: Option<(Vec<f64>, Vec<f64>)>,
}

impl Integrator for Adaptive {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let n = y.len();
        for b in self.k.iter_mut().chain([&mut self.stage, &mut self.err]) {
            b.resize(n, 0.0);
        }
        if self.fsal_state.as_deref() != Some(&*y) {
            p.velocity(y, &mut self.k[0]);
        }
        loop {
            let (h, truncated) = self.control.trial(h_max);
            let [k1, k2, k3, k4] = &mut self.k;
            combine(&mut self.stage, Some(y), h, &[(0.5, k1)]);
            p.velocity(&self.stage, k2);
            combine(&mut self.stage, Some(y), h, &[(0.75, k2)]);
            p.velocity(&self.stage, k3);
            combine(
                &mut self.stage,
                Some(y),
                h,
                &[(2.0 / 9.0, k1), (1.0 / 3.0, k2), (4.0 / 9.0, k3)],
            );
            let fault = p.velocity(&self.stage, k4);
            // Difference of the 3rd- and 2nd-order solutions.
            combine(
                &mut self.err,
                None,
                h,
                &[
                    (2.0 / 9.0 - 7.0 / 24.0, k1),
                    (1.0 / 3.0 - 0.25, k2),
                    (4.0 / 9.0 - 1.0 / 3.0, k3),
                    (-0.125, k4),
                ],
            );
            let err = p.error_norm(&self.err) / self.tolerance;
            // An unphysical result (too deep an overlap, or not finite) is
            // rejected like an inaccurate one, but shrinks the step hard.
            let physical = fault <= p.fault_limit();
            if let Verdict::Accept = self.control.judge(h, truncated, err, physical)? {
                y.copy_from_slice(&self.stage);
                self.k.swap(0, 3);
                match &mut self.fsal_state {
                    Some(s) => s.copy_from_slice(y),
                    None => self.fsal_state = Some(y.to_vec()),
                }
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
        let saved = Saved {
            control: self.control.state(),
            fsal: self.fsal_state.clone().map(|y| (y, self.k[0].clone())),
        };
        Snapshot::with(self.stats, &saved)
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        let saved: Saved = s.state("adaptive")?;
        self.control.restore(saved.control);
        self.stats = s.stats;
        self.fsal_state = saved.fsal.map(|(y, k1)| {
            self.k[0] = k1;
            y
        });
        Ok(())
    }
}
