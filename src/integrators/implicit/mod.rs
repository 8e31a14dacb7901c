//! First order. The local error is estimated as h/2 |u - u_prev|, u = dy/h
//! the step's velocity and u_prev the last step's (small while the avalanche
//! flows, large at an impact, where the velocity jumps), plus the gaps'
//! departure from their linearisation; a PI controller holds it to the
//! tolerance in sphere radii, so the error follows its square root. A step
//! whose result overlaps a pair outside its candidate set is retried with a
//! wider set; one whose programme does not converge, or whose result is
//! unphysical, is shrunk.
//!
//! `implicit-x2` is the same step extrapolated (Richardson; the order-2
//! member of the linearly implicit Euler extrapolation of Deuflhard's
//! LIMEX, Hairer & Wanner IV.9): one step of h and two of h/2, extrapolated
//! as y = 2 y_h/2 - y_h: second order where the contact set holds over the step. The
//! difference of the two is the error of the first-order result, a true
//! estimate where `implicit`'s is a heuristic; controlling it per step and
//! propagating the extrapolated result, the error follows the tolerance.
//! Every stage is a backward Euler step, so contacts stay implicit and
//! one-sided (a trapezoidal or TR-BDF2 stage would push spheres apart with
//! an explicit spring force), and a decaying contact mode is damped every
//! step (|R(z)| < 0.04 for z < -4.8: no multistep memory, so the elastic
//! energy falls monotonically, which BDF2 does not give).

mod near;
mod split;
mod step;
#[cfg(test)]
mod tests;

use super::control::{Controller, Verdict};
use super::{
    Contacts, Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trial, TrialStep,
    Trials,
};
use step::{Frozen, Tried};

pub const SPEC: Spec = Spec {
    name: "implicit",
    summary: "contact-implicit Euler: contacts from a convex QP under the frozen mobility, error control, first order",
    order: 1,
    tolerance_exponent: Some(0.5),
    pressed_piles: true,
    hard_spheres: true,
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
        bench_circle: &[
            Trial::at(TrialStep::Seconds(1e-6), 3e-1),
            Trial::at(TrialStep::Seconds(1e-6), 1e-1),
            Trial::at(TrialStep::Seconds(1e-6), 3e-2),
            Trial::at(TrialStep::Seconds(1e-6), 1e-2),
        ],
        bench_side: &[
            Trial::at(TrialStep::ContactTimes(1.0), 3e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 2e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 3e-2),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
        ],
    },
    build: |s: &Settings| Box::new(Implicit::new(s, Method::Euler)),
};

pub const X2_SPEC: Spec = Spec {
    name: "implicit-x2",
    summary: "contact-implicit Euler extrapolated (a step against two half steps): second order, error control",
    order: 2,
    tolerance_exponent: Some(1.0),
    pressed_piles: true,
    hard_spheres: true,
    dynamics: Dynamics::Overdamped,
    trials: Trials {
        pressed_piles: Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
        bench_circle: &[
            Trial::at(TrialStep::Seconds(1e-6), 1e1),
            Trial::at(TrialStep::Seconds(1e-6), 3e0),
            Trial::at(TrialStep::Seconds(1e-6), 1e0),
            Trial::at(TrialStep::Seconds(1e-6), 3e-1),
            Trial::at(TrialStep::Seconds(1e-6), 1e-1),
            Trial::at(TrialStep::Seconds(1e-6), 1e-2),
        ],
        bench_side: &[
            Trial::at(TrialStep::ContactTimes(1.0), 1.0),
            Trial::at(TrialStep::ContactTimes(1.0), 3e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-1),
            Trial::at(TrialStep::ContactTimes(1.0), 3e-2),
            Trial::at(TrialStep::ContactTimes(1.0), 1e-2),
        ],
    },
    build: |s: &Settings| Box::new(Implicit::new(s, Method::Extrapolated)),
};

/// The candidate set's reach beyond the predicted approach, in smallest
/// radii.
const SKIN: f64 = 0.1;
/// The programme is solved to this share of the step's error (the last
/// step's estimate, or the tolerance if smaller; tighter for the
/// extrapolated variant, see `QP_FINE`), in gap: it is solved more
/// accurately than the step, whatever the tolerance. First order: 0.3,
/// where 0.1 took 1.5 times as long on side-small (seed 1, 36 flow times)
/// with no smaller error on two held-out piles (docs/performance.md,
/// "The programme's share of the error"); extrapolated: 0.1, which its
/// observed order needs.
const QP_SHARE: [f64; 2] = [0.3, 0.1];
/// The estimate, in radii, below which the extrapolated variant's
/// programmes are solved to its square (over this).
const QP_FINE: f64 = 1e-2;
/// The finest share a programme is solved to, in radii: about a thousand
/// times the rounding of a gap.
const QP_FLOOR: f64 = 1e-13;
/// The error the first step's programme is solved against, in radii
/// (first order; extrapolated): the first step has no estimate of its own,
/// and an error made there does not shrink with the steps.
const FIRST_ERROR: [f64; 2] = [1e-2, 1e-4];
/// A missed contact deeper than this share of the tolerance widens the set.
const MISS_SHARE: f64 = 0.1;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Method {
    Euler,
    Extrapolated,
}

pub struct Implicit {
    method: Method,
    tolerance: f64,
    control: Controller,
    /// The last accepted step's velocity dy/h.
    u_prev: Option<Vec<f64>>,
    /// Its contact forces, by contact key, for the next warm start.
    warm: Vec<((u32, u32), f64)>,
    /// Its error estimate, in radii.
    last_error: f64,
    stats: Stats,
}

/// A step taken, before it is judged.
struct Taken {
    dy: Vec<f64>,
    /// The error vector of the step (a displacement).
    error: Vec<f64>,
    /// The gaps' largest departure from their linearisation, in radii.
    linearisation: f64,
    /// The deepest overlap outside the candidate sets, in radii.
    missed: f64,
    converged: bool,
    /// The contacts and forces at the step's end, for the record and the
    /// next warm start.
    end: Frozen,
    lambda: Vec<f64>,
}

impl Implicit {
    fn new(s: &Settings, method: Method) -> Self {
        let estimate_order = 2;
        Implicit {
            method,
            tolerance: s.tolerance,
            control: Controller::new(s.dt, estimate_order),
            u_prev: None,
            warm: vec![],
            last_error: FIRST_ERROR[method as usize],
            stats: Stats::default(),
        }
    }

    /// One backward Euler step of `h` from `y` over the candidate set
    /// widened by `skin` (a length).
    fn euler(&self, c: &mut dyn Contacts, y: &[f64], h: f64, skin: f64, tol: f64) -> Taken {
        let u = self.u_prev.as_ref().expect("set before the first step");
        let a = c.length_scale();
        let frozen = Frozen::at(c, y, u, h, skin);
        let tried = frozen.step(c, h, step::warm_start(&frozen.contacts, &self.warm), tol);
        let end: Vec<f64> = y.iter().zip(&tried.dy).map(|(a, b)| a + b).collect();
        let (linearisation, missed) = frozen.check(c, &end, &tried, a);
        let error = tried.dy.iter().zip(u).map(|(dy, u)| 0.5 * (dy - h * u)).collect();
        let Tried {
            dy, lambda, converged, ..
        } = tried;
        Taken {
            dy,
            error,
            linearisation,
            missed,
            converged,
            end: frozen,
            lambda,
        }
    }

    /// A step of `h` and two of `h/2` from `y`, extrapolated.
    fn extrapolated(&self, c: &mut dyn Contacts, y: &[f64], h: f64, skin: f64, tol: f64) -> Taken {
        let u = self.u_prev.as_ref().expect("set before the first step");
        let a = c.length_scale();
        let start = Frozen::at(c, y, u, h, skin);
        let warm = step::warm_start(&start.contacts, &self.warm);
        let coarse = start.step(c, h, warm.clone(), tol);
        let first = start.step(c, 0.5 * h, warm, tol);
        let at = |dy: &[f64]| -> Vec<f64> { y.iter().zip(dy).map(|(a, b)| a + b).collect() };
        let (y_coarse, y_half) = (at(&coarse.dy), at(&first.dy));
        // Three checks, one per backward Euler solve: each holds its own
        // linearisation and candidate set, and the extrapolation takes all
        // three solves, so a contact missed by any one spoils the step.
        let (l_coarse, m_coarse) = start.check(c, &y_coarse, &coarse, a);
        let (l_first, m_first) = start.check(c, &y_half, &first, a);
        let u_half: Vec<f64> = first.dy.iter().map(|d| d / (0.5 * h)).collect();
        let middle = Frozen::at(c, &y_half, &u_half, 0.5 * h, skin);
        let warm = step::warm_start(&middle.contacts, &step::keyed(&start.contacts, &first.lambda));
        let second = middle.step(c, 0.5 * h, warm, tol);
        let fine: Vec<f64> = first.dy.iter().zip(&second.dy).map(|(a, b)| a + b).collect();
        let (l_second, m_second) = middle.check(c, &at(&fine), &second, a);
        let error: Vec<f64> = fine.iter().zip(&coarse.dy).map(|(f, c)| f - c).collect();
        let dy = fine.iter().zip(&error).map(|(f, e)| f + e).collect();
        Taken {
            dy,
            error,
            linearisation: l_coarse.max(l_first).max(l_second),
            missed: m_coarse.max(m_first).max(m_second),
            converged: coarse.converged && first.converged && second.converged,
            end: middle,
            lambda: second.lambda,
        }
    }
}

impl Integrator for Implicit {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        if p.contacts().is_none() {
            return Err(StepError::Unsupported(
                "the implicit integrator needs spheres with contacts and a mobility",
            ));
        }
        if self.u_prev.is_none() {
            let c = p.contacts().expect("checked above");
            self.u_prev = Some(step::explicit_velocity(c, y));
        }
        let mut skin = SKIN;
        let mut candidate = y.to_vec();
        loop {
            let (h, truncated) = self.control.trial(h_max);
            let c = p.contacts().expect("checked above");
            let a = c.length_scale();
            let e = self.tolerance.min(self.last_error).max(1e-12);
            // The extrapolated result's error is of higher order than its
            // estimate e (radii): below QP_FINE its programmes are solved
            // to e^2 / QP_FINE, so that their residuals stay below it as
            // the tolerance tightens.
            let share = match self.method {
                Method::Euler => e,
                // Not below what the gaps' rounding resolves: a programme
                // asked for less never converges.
                Method::Extrapolated => (e * (e / QP_FINE).min(1.0)).max(QP_FLOOR),
            };
            let tol = QP_SHARE[self.method as usize] * share * a;
            let taken = match self.method {
                Method::Euler => self.euler(c, y, h, skin * a, tol),
                Method::Extrapolated => self.extrapolated(c, y, h, skin * a, tol),
            };
            for ((x, y0), dy) in candidate.iter_mut().zip(y.iter()).zip(&taken.dy) {
                *x = y0 + dy;
            }
            if taken.converged && taken.missed > MISS_SHARE * self.tolerance && skin < 1e3 {
                // A contact the set did not hold closed: widen it, same step.
                skin *= 4.0;
                self.stats.rejected += 1;
                continue;
            }
            let estimate = p.error_norm(&taken.error).max(taken.linearisation);
            let err = estimate / self.tolerance;
            let physical = taken.converged && p.fault(&candidate) <= p.fault_limit();
            match self.control.judge(h, truncated, err, physical)? {
                Verdict::Accept => {
                    let c = p.contacts().expect("checked above");
                    let (n, dims) = c.shape();
                    let mut force = vec![0.0; n * dims];
                    step::spread(&taken.end.contacts, &taken.lambda, n, dims, &mut force);
                    c.record(&force);
                    y.copy_from_slice(&candidate);
                    self.u_prev = Some(taken.dy.iter().map(|d| d / h).collect());
                    self.warm = step::keyed(&taken.end.contacts, &taken.lambda);
                    self.stats.steps += 1;
                    self.last_error = estimate;
                    return Ok(h);
                }
                Verdict::Retry => self.stats.rejected += 1,
            }
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    /// The controller, the last velocity and the contact forces.
    fn snapshot(&self) -> Snapshot {
        let saved = Saved {
            control: self.control.state(),
            last_error: self.last_error,
            u_prev: self.u_prev.clone(),
            warm: self.warm.clone(),
        };
        Snapshot::with(self.stats, &saved)
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        let saved: Saved = s.state(if self.method == Method::Euler {
            "implicit"
        } else {
            "implicit-x2"
        })?;
        self.control.restore(saved.control);
        self.last_error = saved.last_error;
        self.u_prev = saved.u_prev;
        self.warm = saved.warm;
        self.stats = s.stats;
        Ok(())
    }
}

/// What a checkpoint keeps: the controller, the last step's error, its
/// velocity and its contact forces (the next step's warm start).
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    control: super::control::ControlState,
    last_error: f64,
    u_prev: Option<Vec<f64>>,
    warm: Vec<((u32, u32), f64)>,
}
