//! Spheres with inertia ([`crate::physics::Inertia`]): the state is the
//! packed positions followed by the packed velocities, and the system is
//! the [`Inertial`] problem the inertial integrators step.

use super::System;
use crate::forces::dashpot::Dashpot;
use crate::forces::ContactStats;
use crate::integrators::Inertial;
use crate::mobility::MobilityKind;
use crate::physics::{DragForm, Inertia};

/// The resistance solve's relative residual: its error enters the forces.
/// (A 40-sphere disk in contact takes about 24 iterations at 1e-8, 30 at
/// 1e-10.)
const RESISTANCE_RTOL: f64 = 1e-8;

/// A system's inertia: the spheres' masses and drag rates.
#[derive(Debug, Clone)]
pub(super) struct Masses {
    pub(super) spec: Inertia,
    mass: Vec<f64>,
    /// lambda = 6 pi mu a / m per packed velocity coordinate (0 without drag).
    rates: Vec<f64>,
    /// Per sphere, the time that turns a velocity error into a
    /// displacement error (s): the drag relaxes a velocity error in m /
    /// (6 pi mu a), so that or, if longer, the flow time of the smallest
    /// sphere (without gravity its contact period).
    error_time: Vec<f64>,
}

impl System {
    /// Gives the spheres inertia; `None` keeps the overdamped model.
    pub fn with_inertia(mut self, inertia: Option<Inertia>) -> Self {
        self.masses = inertia.map(|spec| {
            let mass: Vec<f64> = self.radius.iter().map(|&a| spec.mass(a)).collect();
            let n = self.radius.len();
            let rates = (0..self.plane.dims() * n)
                .map(|k| if spec.drag { self.drag[k % n] / mass[k % n] } else { 0.0 })
                .collect();
            let a_min = self.radius.iter().cloned().fold(f64::INFINITY, f64::min);
            let flow = a_min / self.physics.stokes_speed(self.plane, a_min);
            let period = 2.0 * std::f64::consts::PI * (spec.mass(a_min) / self.physics.stiffness).sqrt();
            let scale = if flow.is_finite() && flow > 0.0 { flow } else { period };
            let error_time = (0..n)
                .map(|i| {
                    if spec.drag {
                        scale.min(mass[i] / self.drag[i])
                    } else {
                        scale
                    }
                })
                .collect();
            Masses {
                spec,
                mass,
                rates,
                error_time,
            }
        });
        self
    }

    /// Whether the spheres have inertia (then states hold velocities too).
    pub fn is_inertial(&self) -> bool {
        self.masses.is_some()
    }

    /// The length of a state: the packed positions, and as many velocities
    /// with inertia.
    pub fn state_len(&self) -> usize {
        let positions = self.plane.dims() * self.radius.len();
        if self.is_inertial() {
            2 * positions
        } else {
            positions
        }
    }

    /// Kinetic energy sum m v^2 / 2 of state `y` (zero without inertia).
    pub fn kinetic_energy(&self, y: &[f64]) -> f64 {
        let Some(m) = &self.masses else { return 0.0 };
        let n = self.radius.len();
        let v = &y[y.len() / 2..];
        v.iter().enumerate().map(|(k, v)| 0.5 * m.mass[k % n] * v * v).sum()
    }

    /// The forces F(x, v) at state `y` into `f` (springs, dashpots and
    /// gravity), with the contact measures; the buffer `force_buf` is not
    /// touched.
    pub(super) fn inertial_forces(&mut self, y: &[f64], f: &mut [f64]) -> ContactStats {
        let (x, v) = y.split_at(y.len() / 2);
        let masses = self.masses.as_ref().expect("an inertial system");
        let pairs = self.neighbours.touching(&self.radius, x);
        let stats = self.forces.evaluate(&self.radius, x, pairs, f);
        let dashpot = Dashpot {
            dims: self.plane.dims(),
            mass: &masses.mass,
            gamma_n: masses.spec.gamma_n,
            slope: self.forces.wall_slot().filter(|_| masses.spec.slope_dashpot),
        };
        dashpot.add(&self.radius, x, v, pairs, f);
        stats
    }

    /// [`System::evaluate`] with inertia: `f` the forces at state `y`, `u`
    /// the overdamped velocity M F they would give (zero without a fluid).
    pub(super) fn inertial_evaluate(&mut self, y: &[f64], f: &mut [f64], u: &mut [f64]) -> ContactStats {
        let stats = self.inertial_forces(y, f);
        if self.masses.as_ref().is_some_and(|m| m.spec.drag) {
            let x = &y[..y.len() / 2];
            let pairs = self.neighbours.touching(&self.radius, x);
            self.mobility
                .apply_with_pairs(self.plane.dims(), &self.radius, x, f, pairs, u);
        } else {
            u.iter_mut().for_each(|u| *u = 0.0);
        }
        stats
    }

    /// dy/dt = (v, b - lambda v) at `y` into `out`; the fault measure.
    pub(super) fn inertial_velocity(&mut self, y: &[f64], out: &mut [f64]) -> f64 {
        let half = y.len() / 2;
        let (dx, dv) = out.split_at_mut(half);
        dx.copy_from_slice(&y[half..]);
        let fault = self.forcing(y, dv);
        let rates = &self.masses.as_ref().expect("an inertial system").rates;
        for ((a, v), r) in dv.iter_mut().zip(&y[half..]).zip(rates) {
            *a -= r * v;
        }
        fault
    }

    /// Largest error of any sphere: its displacement error over its radius
    /// or its velocity error times its error time over its radius.
    pub(super) fn inertial_error_norm(&self, e: &[f64]) -> f64 {
        let t = &self.masses.as_ref().expect("an inertial system").error_time;
        let (half, n) = (e.len() / 2, self.radius.len());
        let scaled: Vec<f64> = e[half..].iter().enumerate().map(|(k, v)| v * t[k % n]).collect();
        self.position_error_norm(&e[..half])
            .max(self.position_error_norm(&scaled))
    }
}

impl Inertial for System {
    fn forcing(&mut self, y: &[f64], b: &mut [f64]) -> f64 {
        self.evaluations += 1;
        let mut f = std::mem::take(&mut self.force_buf);
        let stats = self.inertial_forces(y, &mut f);
        let x = &y[..y.len() / 2];
        let masses = self.masses.as_ref().expect("an inertial system");
        let n = self.radius.len();
        let resist = masses.spec.form == DragForm::Resistance && self.mobility.kind != MobilityKind::StokesDrag;
        if masses.spec.drag && resist {
            // b = (F - R v) / m + lambda v: the self drag's part of R v is
            // the integrators' lambda v.
            let pairs = self.neighbours.touching(&self.radius, x);
            let v = &y[y.len() / 2..];
            if self
                .mobility
                .resist(
                    self.plane.dims(),
                    &self.radius,
                    &self.drag,
                    x,
                    pairs,
                    v,
                    b,
                    RESISTANCE_RTOL,
                )
                .is_err()
            {
                self.force_buf = f;
                return f64::INFINITY;
            }
            for (k, b) in b.iter_mut().enumerate() {
                *b = (f[k] - *b) / masses.mass[k % n] + masses.rates[k] * v[k];
            }
        } else if masses.spec.drag {
            let pairs = self.neighbours.touching(&self.radius, x);
            self.mobility
                .apply_with_pairs(self.plane.dims(), &self.radius, x, &f, pairs, b);
            for (b, r) in b.iter_mut().zip(&masses.rates) {
                *b *= r;
            }
        } else {
            for (k, (b, f)) in b.iter_mut().zip(&f).enumerate() {
                *b = f / masses.mass[k % n];
            }
        }
        self.force_buf = f;
        if y.iter().all(|c| c.is_finite()) {
            stats.max_overlap_ratio
        } else {
            f64::INFINITY
        }
    }

    fn rates(&self) -> &[f64] {
        &self.masses.as_ref().expect("an inertial system").rates
    }

    /// Near: the forces through the mass (the self drag is the integrators'
    /// lambda v), which hold the stiff contacts; far: b less that, the
    /// fluid's pair terms (M F's in the relaxation form, R v's in the
    /// resistance form), zero without them.
    fn freeze_far(&mut self, y: &[f64]) -> f64 {
        let mut far = std::mem::take(&mut self.far);
        far.resize(y.len() / 2, 0.0);
        let fault = self.forcing(y, &mut far);
        let mass = &self.masses.as_ref().expect("an inertial system").mass;
        let n = self.radius.len();
        for (k, b) in far.iter_mut().enumerate() {
            *b -= self.force_buf[k] / mass[k % n];
        }
        self.far = far;
        fault
    }

    fn near_forcing(&mut self, y: &[f64], b: &mut [f64]) -> f64 {
        let mut f = std::mem::take(&mut self.force_buf);
        let stats = self.inertial_forces(y, &mut f);
        let mass = &self.masses.as_ref().expect("an inertial system").mass;
        let n = self.radius.len();
        for (k, (b, far)) in b.iter_mut().zip(&self.far).enumerate() {
            *b = far + f[k] / mass[k % n];
        }
        self.force_buf = f;
        if y.iter().all(|c| c.is_finite()) {
            stats.max_overlap_ratio
        } else {
            f64::INFINITY
        }
    }
}
