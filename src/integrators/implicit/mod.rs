//! Contact-implicit Euler: a step set by the flow, not by the contact
//! springs, for spheres pressed together and onto the slope.
//!
//! Over a step of h from y the mobility is frozen at M = M(y) and the
//! contacts are linearised on a candidate set (pairs and slope contacts
//! whose gap could close within the step): gap g_a + J_a dy, J the contact
//! Jacobian. Backward Euler, dy = h M (F_ext + J^T l), with linear springs
//! l = k max(0, -(g + J dy)) is then the convex quadratic programme
//!
//! ```text
//! min 1/2 l^T (h J M J^T + I/k) l + (g + h J M F_ext)^T l,  l >= 0,
//! ```
//!
//! solved matrix-free ([`super::qp`]: one mobility product per iteration).
//! Every contact mode, the collective one of a pile's weight against the
//! slope through the full mobility included, is implicit, so the step is
//! stable at any length.
//!
//! First order. The local error is estimated as h/2 |u - u_prev|, u = dy/h
//! the step's velocity and u_prev the last step's (small while the avalanche
//! flows, large at an impact, where the velocity jumps), plus the gaps'
//! departure from their linearisation; a PI controller holds it to the
//! tolerance in sphere radii, so the error follows its square root. A step
//! whose result overlaps a pair outside its candidate set is retried with a
//! wider set; one whose programme does not converge, or whose result is
//! unphysical, is shrunk.

mod near;

use super::control::{Controller, Verdict};
use super::qp;
use super::{
    Contact, Contacts, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trial, TrialStep,
    Trials,
};
use near::Near;

pub const SPEC: Spec = Spec {
    name: "implicit",
    summary: "contact-implicit Euler: contacts from a convex QP under the frozen mobility, error control, first order",
    order: 1,
    tolerance_exponent: Some(0.5),
    pressed_piles: true,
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
    build: |s: &Settings| Box::new(Implicit::new(s)),
};

/// The candidate set's reach beyond the predicted approach, in smallest
/// radii.
const SKIN: f64 = 0.1;
/// The programme is solved to this share of the step's error (the last
/// step's estimate, or the tolerance if smaller), in gap: it is solved
/// more accurately than the step, whatever the tolerance.
const QP_SHARE: f64 = 1e-1;
/// The error the first step's programme is solved against, in radii.
const FIRST_ERROR: f64 = 1e-2;
/// Products one programme may take before the step is shrunk.
const QP_MAX_ITER: usize = 2000;
/// A missed contact deeper than this share of the tolerance widens the set.
const MISS_SHARE: f64 = 0.1;

pub struct Implicit {
    tolerance: f64,
    control: Controller,
    /// The last accepted step's velocity dy/h.
    u_prev: Option<Vec<f64>>,
    /// Its contact forces, by contact key, for the next warm start.
    warm: Vec<((u32, u32), f64)>,
    /// Its error estimate, in radii.
    last_error: f64,
    stats: Stats,
    // Buffers.
    contacts: Vec<Contact>,
    diag: Vec<f64>,
    gaps: Vec<f64>,
}

/// One tried step.
struct Tried {
    dy: Vec<f64>,
    lambda: Vec<f64>,
    /// The gaps the linearisation predicted.
    predicted: Vec<f64>,
    converged: bool,
}

impl Implicit {
    pub fn new(s: &Settings) -> Self {
        Implicit {
            tolerance: s.tolerance,
            control: Controller::new(s.dt, 2),
            u_prev: None,
            warm: vec![],
            last_error: FIRST_ERROR,
            stats: Stats::default(),
            contacts: vec![],
            diag: vec![],
            gaps: vec![],
        }
    }

    /// f = J^T l: each contact's force on its spheres.
    fn spread(contacts: &[Contact], l: &[f64], n: usize, dims: usize, f: &mut [f64]) {
        f.iter_mut().for_each(|x| *x = 0.0);
        for (c, &l) in contacts.iter().zip(l) {
            let i = c.i as usize;
            for d in 0..dims {
                f[d * n + i] += l * c.normal[d];
                if let Some(j) = c.j {
                    f[d * n + j as usize] -= l * c.normal[d];
                }
            }
        }
    }

    /// out = J v: each contact's closing rate.
    fn gather(contacts: &[Contact], v: &[f64], n: usize, dims: usize, out: &mut [f64]) {
        for (c, o) in contacts.iter().zip(out.iter_mut()) {
            let i = c.i as usize;
            *o = (0..dims)
                .map(|d| {
                    let vj = c.j.map_or(0.0, |j| v[d * n + j as usize]);
                    (v[d * n + i] - vj) * c.normal[d]
                })
                .sum();
        }
    }

    /// The velocity at y with the springs as they are: the first step's
    /// reference, and its candidate search's.
    fn explicit_velocity(&mut self, c: &mut dyn Contacts, y: &[f64]) -> Vec<f64> {
        let (n, dims) = c.shape();
        c.prepare(y);
        c.candidates(&vec![0.0; n * dims], 0.0, 0.0, &mut self.contacts);
        // Springs as they are (hard spheres: none yet).
        let k = if c.compliance() > 0.0 {
            1.0 / c.compliance()
        } else {
            0.0
        };
        let l: Vec<f64> = self.contacts.iter().map(|ct| k * (-ct.gap).max(0.0)).collect();
        let mut f = vec![0.0; n * dims];
        Self::spread(&self.contacts, &l, n, dims, &mut f);
        let mut ext = vec![0.0; n * dims];
        c.external_force(&mut ext);
        f.iter_mut().zip(&ext).for_each(|(a, b)| *a += b);
        let mut v = vec![0.0; n * dims];
        c.mobility(&f, &mut v);
        v
    }

    /// One backward Euler step of `h` from `y` over the candidate set
    /// widened by `skin` smallest radii.
    fn try_step(&mut self, c: &mut dyn Contacts, y: &[f64], h: f64, skin: f64) -> Tried {
        let (n, dims) = c.shape();
        let a = c.length_scale();
        c.prepare(y);
        let u = self.u_prev.clone().unwrap_or_else(|| vec![0.0; n * dims]);
        c.candidates(&u, h, skin * a, &mut self.contacts);
        c.diagonal(&self.contacts, &mut self.diag);
        let m = self.contacts.len();
        let compliance = c.compliance();
        // q = g + h J M F_ext, and the motion without contacts.
        let mut ext = vec![0.0; n * dims];
        c.external_force(&mut ext);
        let mut v_ext = vec![0.0; n * dims];
        c.mobility(&ext, &mut v_ext);
        let mut q = vec![0.0; m];
        Self::gather(&self.contacts, &v_ext, n, dims, &mut q);
        for (q, ct) in q.iter_mut().zip(&self.contacts) {
            *q = ct.gap + h * *q;
        }
        let d: Vec<f64> = self.diag.iter().map(|x| h * x.max(0.0) + compliance).collect();
        // Warm start from the last step's forces of the same contacts.
        let mut lambda: Vec<f64> = self
            .contacts
            .iter()
            .map(|ct| {
                self.warm
                    .binary_search_by_key(&ct.key(), |w| w.0)
                    .map_or(0.0, |k| self.warm[k].1)
            })
            .collect();
        let near = Near::new(c, &self.contacts, dims, h, compliance);
        let contacts = &self.contacts;
        let mut f = vec![0.0; n * dims];
        let mut v = vec![0.0; n * dims];
        let mut apply = |x: &[f64], out: &mut [f64]| {
            Self::spread(contacts, x, n, dims, &mut f);
            c.mobility(&f, &mut v);
            Self::gather(contacts, &v, n, dims, out);
            for (o, x) in out.iter_mut().zip(x) {
                *o = h * *o + compliance * x;
            }
        };
        let tol = QP_SHARE * self.tolerance.min(self.last_error).max(1e-12) * a;
        let outcome = if m == 0 {
            qp::Outcome {
                iterations: 0,
                residual: 0.0,
                converged: true,
            }
        } else {
            let mut precondition = |free: &[bool], r: &[f64], z: &mut [f64]| near.sweep(free, r, z);
            qp::solve(
                &mut apply,
                Some(&mut precondition),
                &q,
                &d,
                &mut lambda,
                tol,
                QP_MAX_ITER,
            )
        };
        // dy = h M (F_ext + J^T l).
        Self::spread(&self.contacts, &lambda, n, dims, &mut f);
        f.iter_mut().zip(&ext).for_each(|(a, b)| *a += b);
        c.mobility(&f, &mut v);
        let dy: Vec<f64> = v.iter().map(|x| h * x).collect();
        let mut predicted = vec![0.0; m];
        Self::gather(&self.contacts, &dy, n, dims, &mut predicted);
        for (p, ct) in predicted.iter_mut().zip(&self.contacts) {
            *p += ct.gap;
        }
        Tried {
            dy,
            lambda,
            predicted,
            converged: outcome.converged,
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
            self.u_prev = Some(self.explicit_velocity(c, y));
        }
        let mut skin = SKIN;
        let mut candidate = y.to_vec();
        loop {
            let (h, truncated) = self.control.trial(h_max);
            let c = p.contacts().expect("checked above");
            let tried = self.try_step(c, y, h, skin);
            for ((x, y0), dy) in candidate.iter_mut().zip(y.iter()).zip(&tried.dy) {
                *x = y0 + dy;
            }
            let a = c.length_scale();
            let missed = c.missed(&candidate, &self.contacts);
            c.gaps(&candidate, &self.contacts, &mut self.gaps);
            let linearisation = self
                .gaps
                .iter()
                .zip(&tried.predicted)
                .map(|(g, p)| (g - p).abs())
                .fold(0.0, f64::max)
                / a;
            if tried.converged && missed > MISS_SHARE * self.tolerance && skin < 1e3 {
                // A contact the set did not hold closed: widen it, same step.
                skin *= 4.0;
                self.stats.rejected += 1;
                continue;
            }
            let u_prev = self.u_prev.as_ref().expect("set above");
            let err_vec: Vec<f64> = tried.dy.iter().zip(u_prev).map(|(dy, u)| 0.5 * (dy - h * u)).collect();
            let estimate = p.error_norm(&err_vec).max(linearisation);
            let err = estimate / self.tolerance;
            let physical = tried.converged && p.fault(&candidate) <= p.fault_limit();
            match self.control.judge(h, truncated, err, physical)? {
                Verdict::Accept => {
                    let c = p.contacts().expect("checked above");
                    let (n, dims) = c.shape();
                    let mut force = vec![0.0; n * dims];
                    Self::spread(&self.contacts, &tried.lambda, n, dims, &mut force);
                    c.record(&force);
                    y.copy_from_slice(&candidate);
                    self.u_prev = Some(tried.dy.iter().map(|d| d / h).collect());
                    self.warm.clear();
                    self.warm
                        .extend(self.contacts.iter().zip(&tried.lambda).map(|(c, &l)| (c.key(), l)));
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
        let saved: Saved = s.state("implicit")?;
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
