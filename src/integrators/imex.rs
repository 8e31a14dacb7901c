//! IMEX Euler: hydrodynamic interactions explicit, the contact springs
//! (through each sphere's own drag) implicit. With v(y) = M F(y) and its
//! stiff part s(y) = D F(y), D = diag(1 / (6 pi mu a_i)):
//!
//! ```text
//! y_{n+1} = y_n + h [v(y_n) - s(y_n) + s(y_{n+1})]
//! ```
//!
//! The implicit equation is solved by Newton's method with the contact set
//! of each iterate (the springs are piecewise linear, so it converges in a
//! few iterations, new contacts included). One far-field evaluation per
//! step. First order, fixed step dt.
//!
//! Stability: a contact mode is damped at any step when hydrodynamic
//! interaction gives it less than twice the spheres' own mobility, as it
//! does for the relative motion of touching spheres (the top-view
//! avalanche). Motion of many spheres together against the slope has a
//! collective mobility several times the self one, and then large steps are
//! unstable: a 16-sphere layer pressed onto a level slope settles at
//! dt = 0.01 tau_c but lifts off the slope at dt = 10 tau_c
//! (tau_c = 6 pi mu a / k). Use `imex` with a wall only at steps of about a
//! contact time, or another integrator.

use super::{
    check_fixed_step, Dynamics, Integrator, Problem, Settings, Spec, Stats, StepError, StepResult, Trial, TrialStep,
    Trials,
};

pub const SPEC: Spec = Spec {
    name: "imex",
    summary: "IMEX Euler, contact springs implicit (Newton + CG), hydrodynamics explicit, fixed step dt, first order",
    order: 1,
    tolerance_exponent: None,
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::fixed(TrialStep::ContactTimes(10.0)),
        bench_circle: &[
            Trial::fixed(TrialStep::Seconds(1e-4)),
            Trial::fixed(TrialStep::Seconds(5e-5)),
            Trial::fixed(TrialStep::Seconds(2e-5)),
            Trial::fixed(TrialStep::Seconds(1e-5)),
            Trial::fixed(TrialStep::Seconds(5e-6)),
        ],
        bench_side: &[Trial::fixed(TrialStep::ContactTimes(10.0))],
    },
    build: |s: &Settings| Box::new(Imex::new(s)),
};

/// Newton stops when the residual is below this many radii: far below the
/// method's own error, which is O(dt).
const NEWTON_TOLERANCE: f64 = 1e-8;
const NEWTON_MAX: usize = 100;
/// Each Newton iteration's linear solve only needs to shrink the residual
/// (inexact Newton): loosely while the contact set still changes (residual
/// above a hundredth of a radius), tighter near convergence.
fn solve_rtol(residual_radii: f64) -> f64 {
    if residual_radii > 1e-2 {
        1e-2
    } else {
        1e-4
    }
}

pub struct Imex {
    dt: f64,
    /// v(y_n) - s(y_n): the explicit part.
    explicit: Vec<f64>,
    s: Vec<f64>,
    next: Vec<f64>,
    residual: Vec<f64>,
    delta: Vec<f64>,
    stats: Stats,
}

impl Imex {
    pub fn new(s: &Settings) -> Self {
        Imex {
            dt: s.dt,
            explicit: Vec::new(),
            s: Vec::new(),
            next: Vec::new(),
            residual: Vec::new(),
            delta: Vec::new(),
            stats: Stats::default(),
        }
    }
}

impl Imex {
    /// Fills `residual` = y_n + h (explicit + s(next)) - next; its 2-norm.
    fn residual_at(&mut self, p: &mut dyn Problem, y: &[f64], h: f64) -> f64 {
        p.stiff_velocity(&self.next, &mut self.s);
        let mut sum = 0.0;
        for (k, r) in self.residual.iter_mut().enumerate() {
            *r = y[k] + h * (self.explicit[k] + self.s[k]) - self.next[k];
            sum += *r * *r;
        }
        sum.sqrt()
    }
}

impl Integrator for Imex {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let h = self.dt.min(h_max);
        let n = y.len();
        for b in [
            &mut self.explicit,
            &mut self.s,
            &mut self.next,
            &mut self.residual,
            &mut self.delta,
        ] {
            b.resize(n, 0.0);
        }
        p.velocity(y, &mut self.explicit);
        p.stiff_velocity(y, &mut self.s);
        for (e, s) in self.explicit.iter_mut().zip(&self.s) {
            *e -= s;
        }
        // Newton starts from y_n, so that its first iterate is the
        // linearly implicit Euler step: the explicit Euler predictor would
        // overshoot every existing contact by h k / (6 pi mu a).
        self.next.copy_from_slice(y);
        let mut converged = false;
        let mut norm = self.residual_at(p, y, h);
        for _ in 0..NEWTON_MAX {
            let radii = p.error_norm(&self.residual);
            if radii <= NEWTON_TOLERANCE {
                converged = true;
                break;
            }
            // (I - h J) delta = residual, J = ds/dy at the iterate.
            p.prepare_stiff(&self.next);
            p.solve_stiff(h, &self.residual, &mut self.delta, solve_rtol(radii))?;
            // Backtrack while the residual does not fall: the contact set
            // can change between iterates, and a full step may overshoot.
            let mut alpha = 1.0;
            loop {
                for (x, d) in self.next.iter_mut().zip(&self.delta) {
                    *x += alpha * d;
                }
                let trial = self.residual_at(p, y, h);
                if trial < norm || alpha < 1e-3 {
                    norm = trial;
                    break;
                }
                for (x, d) in self.next.iter_mut().zip(&self.delta) {
                    *x -= alpha * d;
                }
                alpha *= 0.5;
            }
        }
        if !converged {
            return Err(StepError::NotConverged {
                what: "the implicit contact step's Newton iteration",
                iterations: NEWTON_MAX,
                hint: "; try a smaller dt",
            });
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
