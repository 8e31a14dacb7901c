//! The right-hand side dr/dt = M(r) F(r): forces, then mobility.

mod contacts;
mod inertia;
mod near;

use crate::forces::stiffness::Stiffness;
use crate::forces::{ContactStats, ForceField};
use crate::integrators::{Contacts, Problem, StepError};
use crate::mobility::{FarField, Mobility, MobilityKind};
use crate::neighbours::{CellList, Neighbours, Pair};
use crate::physics::Physics;
use crate::state::Plane;

/// A scene's physics with its buffers; evaluates velocities of packed
/// coordinates.
#[derive(Debug, Clone)]
pub struct System {
    pub physics: Physics,
    pub plane: Plane,
    pub wall: bool,
    pub radius: Vec<f64>,
    neighbours: Neighbours,
    forces: ForceField,
    /// Right-hand side evaluations so far ([`Problem::evaluations`]).
    evaluations: u64,
    mobility: Mobility,
    force_buf: Vec<f64>,
    overlap_limit: f64,
    /// Inverse self mobilities 6 pi mu a_i, and the contact stiffness of
    /// the state a linearly implicit step started from.
    drag: Vec<f64>,
    stiffness: Stiffness,
    /// The pair sum's share of the velocity (with inertia, of the forcing)
    /// where the last multiple-time-stepping split was made (see
    /// [`Problem::freeze`], [`crate::integrators::Inertial::freeze_far`]).
    far: Vec<f64>,
    /// Contact-implicit steps: the prepared configuration, its touching
    /// pairs, and a cell list of its own for the wider candidate search.
    step_y: Vec<f64>,
    step_pairs: Vec<Pair>,
    step_cells: CellList,
    step_found: Vec<Pair>,
    /// The prepared configuration's near field (its pairs closer than the
    /// programme's reach, with their tensors; see [`Contacts::near_field`]).
    step_near: [near::NearField; 2],
    /// Hard spheres: no springs.
    rigid: bool,
    /// The contact forces the last contact-implicit step found (empty
    /// under any other integrator), which the output then reports.
    contact_force: Vec<f64>,
    /// Particle inertia, if the scene has it (see [`System::with_inertia`]).
    masses: Option<inertia::Masses>,
}

/// Default for [`System::with_overlap_limit`].
pub const DEFAULT_OVERLAP_LIMIT: f64 = 0.25;

impl System {
    pub fn new(physics: Physics, plane: Plane, wall: bool, mobility: MobilityKind, radius: Vec<f64>) -> Self {
        let wall = wall && plane.slot(2).is_some();
        assert!(wall || !mobility.needs_wall(), "rpy-wall needs a scene with the slope");
        let drag = radius.iter().map(|&a| physics.drag(a)).collect();
        System {
            neighbours: Neighbours::new(plane.dims(), &radius),
            evaluations: 0,
            forces: ForceField::new(&physics, plane, wall, &radius),
            mobility: Mobility::new(mobility, physics.viscosity),
            force_buf: vec![0.0; plane.dims() * radius.len()],
            physics,
            plane,
            wall,
            radius,
            overlap_limit: DEFAULT_OVERLAP_LIMIT,
            drag,
            stiffness: Stiffness::default(),
            far: Vec::new(),
            step_y: Vec::new(),
            step_pairs: Vec::new(),
            step_cells: CellList::default(),
            step_found: Vec::new(),
            step_near: Default::default(),
            rigid: false,
            contact_force: Vec::new(),
            masses: None,
        }
    }

    /// Hard spheres instead of springs (`contact.rigid`): only a
    /// contact-implicit integrator can drive such a system.
    pub fn with_rigid(mut self, rigid: bool) -> Self {
        self.rigid = rigid;
        self
    }

    /// States with an overlap beyond `limit` radii are refused by the
    /// integrators (a fixed-step run stops, an adaptive one shrinks).
    pub fn with_overlap_limit(mut self, limit: f64) -> Self {
        self.overlap_limit = limit;
        self
    }

    /// The pair sum evaluated by `far_field` (see
    /// [`Mobility::with_far_field`], whose refusals it returns).
    pub fn with_far_field(mut self, far_field: FarField) -> crate::error::Result<Self> {
        self.mobility = self.mobility.with_far_field(far_field)?;
        Ok(self)
    }

    /// A system for spheres at full 3D `positions`, with their packed
    /// coordinates (the plane's fixed coordinate is dropped).
    pub fn at(
        physics: Physics,
        plane: Plane,
        wall: bool,
        mobility: MobilityKind,
        positions: &[[f64; 3]],
        radius: &[f64],
    ) -> (Self, Vec<f64>) {
        let state = crate::state::State::from_positions(plane, positions, radius.to_vec());
        (
            System::new(physics, plane, wall, mobility, radius.to_vec()),
            state.coords,
        )
    }

    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// Continues the count of evaluations from a checkpoint's.
    pub fn set_evaluations(&mut self, evaluations: u64) {
        self.evaluations = evaluations;
    }

    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Forces at `coords` into `f`, with the contact measures.
    pub fn forces(&mut self, coords: &[f64], f: &mut [f64]) -> ContactStats {
        let pairs = self.neighbours.touching(&self.radius, coords);
        self.forces.evaluate(&self.radius, coords, pairs, f)
    }

    /// `fmm` only: the pair sum's error in velocities `v` at `coords` with
    /// forces `f` (from [`System::evaluate`]), measured on rows summed
    /// directly, and the accuracy asked for.
    pub fn far_field_error(&self, coords: &[f64], f: &[f64], v: &[f64]) -> Option<(f64, f64)> {
        self.mobility.far_field_error(
            self.plane.dims(),
            &self.radius,
            coords,
            f,
            v,
            crate::mobility::CHECK_ROWS,
        )
    }

    /// See [`crate::mobility::Mobility::tighten`].
    pub fn tighten_far_field(&mut self) -> bool {
        self.mobility.tighten(self.plane.dims())
    }

    pub fn far_field_rungs(&self) -> usize {
        self.mobility.tightened()
    }

    pub fn set_far_field_rungs(&mut self, rungs: usize) {
        self.mobility.set_tightened(rungs)
    }

    /// Forces and velocities at `coords` (for output): does not count as
    /// an integrator's evaluation. Under a contact-implicit integrator the
    /// contact forces are the last step's (none before the first), the
    /// forces that moved the spheres: springs at the state's overlaps
    /// would add the programme's residual gap times the stiffness, some
    /// hundred U0 on a pressed pile at the paper's alpha. With inertia
    /// `coords` is a whole state and `v` the overdamped velocity M F of
    /// its forces.
    pub fn evaluate(&mut self, coords: &[f64], f: &mut [f64], v: &mut [f64]) -> ContactStats {
        if self.is_inertial() {
            return self.inertial_evaluate(coords, f, v);
        }
        let pairs = self.neighbours.touching(&self.radius, coords);
        let stats = self.forces.evaluate(&self.radius, coords, pairs, f);
        if self.rigid || !self.contact_force.is_empty() {
            f.copy_from_slice(self.forces.gravity());
            for (f, c) in f.iter_mut().zip(&self.contact_force) {
                *f += c;
            }
        }
        self.mobility
            .apply_with_pairs(self.plane.dims(), &self.radius, coords, f, pairs, v);
        stats
    }
}

impl Problem for System {
    fn evaluations(&self) -> u64 {
        self.evaluations
    }

    fn velocity(&mut self, coords: &[f64], v: &mut [f64]) -> f64 {
        if self.is_inertial() {
            return self.inertial_velocity(coords, v);
        }
        self.evaluations += 1;
        let pairs = self.neighbours.touching(&self.radius, coords);
        let stats = self.forces.evaluate(&self.radius, coords, pairs, &mut self.force_buf);
        self.mobility
            .apply_with_pairs(self.plane.dims(), &self.radius, coords, &self.force_buf, pairs, v);
        if all_finite(coords) {
            stats.max_overlap_ratio
        } else {
            f64::INFINITY
        }
    }

    /// Near: each sphere's own drag, F_i / (6 pi mu a_i), which holds the
    /// stiff contact springs; far: every hydrodynamic pair term, frozen.
    /// Pair terms in the near part would be cheaper to keep exact, but they
    /// make the split unstable: the near mobility of a touching pair's
    /// relative motion falls below the far field's push on it, and frozen
    /// pushes then drive spheres into each other (measured on
    /// bench-circle-small: inner steps stalled at overlaps of 0.25 radii
    /// within 0.1 ms for every outer step tried, 1e-5 to 5e-5 s).
    fn freeze(&mut self, coords: &[f64], v: &mut [f64]) -> f64 {
        assert!(!self.is_inertial(), "multiple time stepping is overdamped only");
        let fault = self.velocity(coords, v);
        let n = self.radius.len();
        self.far.resize(v.len(), 0.0);
        for (k, (f, vk)) in self.far.iter_mut().zip(v.iter()).enumerate() {
            *f = vk - self.force_buf[k] / self.drag[k % n];
        }
        fault
    }

    fn near_velocity(&mut self, coords: &[f64], v: &mut [f64]) -> f64 {
        let pairs = self.neighbours.touching(&self.radius, coords);
        let stats = self.forces.evaluate(&self.radius, coords, pairs, &mut self.force_buf);
        let n = self.radius.len();
        for d in 0..self.plane.dims() {
            let range = d * n..(d + 1) * n;
            for (((vk, f), far), drag) in v[range.clone()]
                .iter_mut()
                .zip(&self.force_buf[range.clone()])
                .zip(&self.far[range])
                .zip(&self.drag)
            {
                *vk = far + f / drag;
            }
        }
        if all_finite(coords) {
            stats.max_overlap_ratio
        } else {
            f64::INFINITY
        }
    }

    fn near_stiffness(&mut self, coords: &[f64]) -> Option<f64> {
        if self.is_inertial() {
            return None;
        }
        let pairs = self.neighbours.touching(&self.radius, coords);
        Some(self.forces.stiffness_bound(&self.radius, &self.drag, pairs))
    }

    fn fault(&mut self, coords: &[f64]) -> f64 {
        if !all_finite(coords) {
            return f64::INFINITY;
        }
        let coords = &coords[..self.plane.dims() * self.radius.len()];
        let pairs = self.neighbours.touching(&self.radius, coords);
        self.forces.max_overlap(&self.radius, coords, pairs)
    }

    fn fault_limit(&self) -> f64 {
        self.overlap_limit
    }

    /// All forces through the spheres' own drag, D F(y): it holds the
    /// contact springs, the stiff part.
    fn stiff_velocity(&mut self, y: &[f64], out: &mut [f64]) {
        let pairs = self.neighbours.touching(&self.radius, y);
        self.forces.evaluate(&self.radius, y, pairs, out);
        let n = self.radius.len();
        for (k, v) in out.iter_mut().enumerate() {
            *v /= self.drag[k % n];
        }
    }

    /// The contact springs through the spheres' own drag: the stiff part.
    fn prepare_stiff(&mut self, y: &[f64]) {
        let pairs = self.neighbours.touching(&self.radius, y);
        self.forces
            .prepare_stiffness(&self.radius, &self.drag, y, pairs, &mut self.stiffness);
    }

    fn solve_stiff(&mut self, c: f64, b: &[f64], x: &mut [f64], rtol: f64) -> Result<(), StepError> {
        self.stiffness
            .solve(c, b, x, rtol)
            .map_err(|e| StepError::NotConverged {
                what: "the implicit contact solve",
                iterations: e.iterations,
                hint: "",
            })
    }

    /// A tenth of the shortest contact time 6 pi mu a / k; with inertia,
    /// [`crate::physics::Inertia::safe_step`] of the smallest sphere.
    fn safe_step(&self) -> f64 {
        let a_min = self.radius.iter().cloned().fold(f64::INFINITY, f64::min);
        match &self.masses {
            None => 0.1 * self.physics.contact_time(a_min),
            Some(m) => m.spec.safe_step(&self.physics, a_min),
        }
    }

    fn contacts(&mut self) -> Option<&mut dyn Contacts> {
        if self.is_inertial() {
            return None;
        }
        Some(self)
    }

    fn inertial(&mut self) -> Option<&mut dyn crate::integrators::Inertial> {
        if self.is_inertial() {
            return Some(self);
        }
        None
    }

    /// Largest displacement error of any sphere, in units of its radius
    /// (with inertia, its velocity error over the scene's speed scale too).
    fn error_norm(&self, e: &[f64]) -> f64 {
        if self.is_inertial() {
            return self.inertial_error_norm(e);
        }
        self.position_error_norm(e)
    }
}

impl System {
    /// Largest per-sphere length of the packed displacements `e`, each
    /// over its sphere's radius; NaN counts as infinite.
    fn position_error_norm(&self, e: &[f64]) -> f64 {
        let n = self.radius.len();
        let dims = self.plane.dims();
        let mut worst: f64 = 0.0;
        for (i, a) in self.radius.iter().enumerate() {
            let s: f64 = (0..dims).map(|d| e[d * n + i] * e[d * n + i]).sum();
            let r = s / (a * a);
            // NaN must count as the worst error, so that the step is rejected.
            if r.is_nan() {
                return f64::INFINITY;
            }
            worst = worst.max(r);
        }
        worst.sqrt()
    }
}

/// Whether every coordinate is finite: a fold without a branch, so it runs
/// in vector lanes (it runs at every inner step of a top-view run).
fn all_finite(coords: &[f64]) -> bool {
    coords.iter().fold(true, |ok, c| ok & c.is_finite())
}
