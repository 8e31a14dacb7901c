//! Multiple time stepping: the costly, smooth far field is evaluated once
//! per outer step of `dt` and held frozen, while cheap inner steps follow
//! the stiff near part (contact springs through each sphere's own drag,
//! see [`Problem::freeze`]).
//!
//! Inner steps are damped Runge-Kutta-Chebyshev steps ([`super::chebyshev::Stages`]) with as
//! many stages as the near part's stiffness bound asks for, so the step is
//! set by accuracy and not by the contact time. Their local error is
//! estimated from the velocity at the step's end, h/2 |v(y_end) - v(y)|,
//! which is the next step's first stage anyway, and held to the tolerance
//! (sphere radii) by a PI controller. First order in both steps, so the
//! error follows the square root of the tolerance. Like
//! `imex`, the frozen hydrodynamic share of the contact forces is explicit
//! over an outer step, which is stable for the top view's contact modes but
//! not for many spheres pressed together onto the slope.

use super::chebyshev::Table;
use super::control::{Controller, Verdict};
use super::{
    Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trial, TrialStep, Trials,
};

pub const SPEC: Spec = Spec {
    name: "mts",
    summary: "multiple time stepping: far field frozen for dt, adaptive Runge-Kutta-Chebyshev inner steps, first order",
    order: 1,
    tolerance_exponent: Some(0.5),
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::at(TrialStep::FlowTimes(0.01), 1e-2),
        bench_circle: &[
            Trial::at(TrialStep::Seconds(1e-4), 3e-1),
            Trial::at(TrialStep::Seconds(1e-4), 1e-1),
            Trial::at(TrialStep::Seconds(5e-5), 1e-1),
            Trial::at(TrialStep::Seconds(2e-5), 3e-2),
            Trial::at(TrialStep::Seconds(1e-5), 1e-2),
            // Down to the errors the second-order `implicit-x2` reaches.
            Trial::at(TrialStep::Seconds(3e-6), 1e-2),
            Trial::at(TrialStep::Seconds(1e-6), 1e-2),
        ],
        bench_side: &[Trial::at(TrialStep::FlowTimes(0.01), 1e-2)],
    },
    build: |s: &Settings| Box::new(Mts::new(s)),
};

/// Inner steps shorter than this fraction of the outer step make no
/// progress worth the name.
const STALLED: f64 = 1e-9;

/// Most stages in one inner step; a step that would need more is shortened.
const MAX_STAGES: usize = 200;

pub struct Mts {
    dt: f64,
    tolerance: f64,
    inner: Controller,
    stages: Table,
    /// Full velocity at `fsal_state`, which is also where the problem's
    /// split was last made.
    v_full: Vec<f64>,
    fsal_state: Option<Vec<f64>>,
    /// Inner state and its near velocity.
    z: Vec<f64>,
    vz: Vec<f64>,
    /// Stage buffers.
    older: Vec<f64>,
    old: Vec<f64>,
    new: Vec<f64>,
    f: Vec<f64>,
    err: Vec<f64>,
    stats: Stats,
}

impl Mts {
    pub fn new(s: &Settings) -> Self {
        Mts {
            dt: s.dt,
            tolerance: s.tolerance,
            inner: Controller::new(s.dt, 2),
            stages: Table::default(),
            v_full: Vec::new(),
            fsal_state: None,
            z: Vec::new(),
            vz: Vec::new(),
            older: Vec::new(),
            old: Vec::new(),
            new: Vec::new(),
            f: Vec::new(),
            err: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// One Chebyshev step of `s` stages and length `h` from `z` (velocity
    /// `vz`) into `old`, with the near velocity there in `f`; returns the
    /// fault measure.
    fn chebyshev_step(&mut self, p: &mut dyn Problem, s: usize, h: f64) -> f64 {
        let st = self.stages.get(s);
        for ((o, z), v) in self.old.iter_mut().zip(&self.z).zip(&self.vz) {
            *o = z + st.first * h * v;
        }
        self.older.copy_from_slice(&self.z);
        for &(mu, nu, mut_) in &st.rest {
            p.near_velocity(&self.old, &mut self.f);
            for (((n, o), oo), f) in self.new.iter_mut().zip(&self.old).zip(&self.older).zip(&self.f) {
                *n = mu * o + nu * oo + mut_ * h * f;
            }
            std::mem::swap(&mut self.older, &mut self.old);
            std::mem::swap(&mut self.old, &mut self.new);
        }
        self.stats.substeps += s as u64;
        p.near_velocity(&self.old, &mut self.f)
    }

    /// Inner steps from `z` (velocity `vz`) over `span`.
    fn inner_steps(&mut self, p: &mut dyn Problem, span: f64) -> Result<(), StepError> {
        let mut t = 0.0;
        while span - t > 1e-12 * span {
            let (mut h, mut truncated) = self.inner.trial(span - t);
            if h < STALLED * span {
                return Err(StepError::Stalled { h, span });
            }
            let stages = match p.near_stiffness(&self.z) {
                None => 1,
                Some(rho) => self.stages.covering(h * rho, MAX_STAGES).unwrap_or_else(|| {
                    // Not the controller's choice: it should not learn from
                    // it. A NaN bound lands here too, and fails the step.
                    (h, truncated) = (self.stages.get(MAX_STAGES).beta / rho, true);
                    MAX_STAGES
                }),
            };
            let fault = self.chebyshev_step(p, stages, h);
            for ((e, a), b) in self.err.iter_mut().zip(&self.f).zip(&self.vz) {
                *e = 0.5 * h * (a - b);
            }
            let err = p.error_norm(&self.err) / self.tolerance;
            let physical = fault <= p.fault_limit();
            match self.inner.judge(h, truncated, err, physical)? {
                Verdict::Accept => {
                    std::mem::swap(&mut self.z, &mut self.old);
                    std::mem::swap(&mut self.vz, &mut self.f);
                    t = if h >= span - t { span } else { t + h };
                }
                Verdict::Retry => self.stats.rejected += 1,
            }
        }
        Ok(())
    }
}

impl Integrator for Mts {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let n = y.len();
        for b in [
            &mut self.v_full,
            &mut self.z,
            &mut self.vz,
            &mut self.older,
            &mut self.old,
            &mut self.new,
            &mut self.f,
            &mut self.err,
        ] {
            b.resize(n, 0.0);
        }
        if self.fsal_state.as_deref() != Some(&*y) {
            p.freeze(y, &mut self.v_full);
        }
        let h = self.dt.min(h_max);
        self.z.copy_from_slice(y);
        self.vz.copy_from_slice(&self.v_full);
        self.inner_steps(p, h)?;
        // The next outer step's start: the full velocity here, and a new
        // split.
        p.freeze(&self.z, &mut self.v_full);
        y.copy_from_slice(&self.z);
        match &mut self.fsal_state {
            Some(s) => s.copy_from_slice(y),
            None => self.fsal_state = Some(y.to_vec()),
        }
        self.stats.steps += 1;
        Ok(h)
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    /// The inner controller; the split is remade from the state on resume.
    fn snapshot(&self) -> Snapshot {
        Snapshot::with(self.stats, &self.inner.state())
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        self.inner.restore(s.state("mts")?);
        self.stats = s.stats;
        self.fsal_state = None;
        Ok(())
    }
}
