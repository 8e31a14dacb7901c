//! Time integrators for the overdamped equations dy/dt = f(y), and for
//! spheres with inertia (the state positions then velocities, see
//! [`Inertial`]).
//!
//! Adding one: write a file beside this one with a type implementing
//! [`Integrator`] and a `pub const SPEC: Spec` (its `trials` say where the
//! shared checks try it), then add the spec to [`REGISTRY`]. The command
//! line, the conformance suite and the benchmarks read only the registry,
//! so nothing reaches `run` without passing the suite.

pub mod adaptive;
pub mod chebyshev;
pub mod control;
pub mod euler;
pub mod exponential;
pub mod heun;
pub mod imex;
pub mod implicit;
pub mod mts;
pub mod mts_inertial;
pub mod qp;
pub mod rosenbrock;
pub mod verlet;

use crate::error::{Error, Result};

/// An autonomous ODE system, as integrators see it. It counts its own
/// evaluations (see [`Problem::evaluations`]).
pub trait Problem {
    /// Evaluations of the right-hand side so far: calls of `velocity`
    /// (and `freeze`) and contact-mobility products.
    fn evaluations(&self) -> u64;
    /// v = f(y). Returns the fault measure of `y` (see [`Problem::fault`]),
    /// found on the way at no extra cost.
    fn velocity(&mut self, y: &[f64], v: &mut [f64]) -> f64;
    /// Size of an error vector (a displacement), in the problem's natural
    /// unit: for spheres, the largest per-sphere error over its radius.
    fn error_norm(&self, e: &[f64]) -> f64;
    /// How unphysical a state is: for spheres, the largest overlap over the
    /// radius; infinite for a non-finite state.
    fn fault(&mut self, y: &[f64]) -> f64;
    /// States whose fault measure exceeds this are refused.
    fn fault_limit(&self) -> f64;
    /// A fixed step expected to be stable, offered when a step was not.
    fn safe_step(&self) -> f64;
    /// The stiff part s(y) of the velocity, the part an implicit-explicit
    /// method treats implicitly (zero by default: nothing is stiff).
    fn stiff_velocity(&mut self, _y: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
    }
    /// Builds an approximation J of the Jacobian of the problem's stiff
    /// part at `y`, for [`Problem::solve_stiff`]. By default there is none.
    fn prepare_stiff(&mut self, _y: &[f64]) {}
    /// Solves (I - c J) x = b with the J of the last `prepare_stiff`
    /// (J = 0 by default: x = b), to a relative residual `rtol`.
    fn solve_stiff(&mut self, _c: f64, b: &[f64], x: &mut [f64], _rtol: f64) -> std::result::Result<(), StepError> {
        x.copy_from_slice(b);
        Ok(())
    }
    /// Multiple time stepping: writes the full velocity at `y` into `v`
    /// (returning the fault measure, as [`Problem::velocity`]) and splits
    /// it there into a cheap near part and the rest, which
    /// [`Problem::near_velocity`] then holds frozen at its value at `y`.
    /// By default nothing is frozen: the near part is the whole velocity.
    fn freeze(&mut self, y: &[f64], v: &mut [f64]) -> f64 {
        self.velocity(y, v)
    }
    /// The frozen part of the last [`Problem::freeze`] plus the near part
    /// at `y`; returns the fault measure of `y`.
    fn near_velocity(&mut self, y: &[f64], v: &mut [f64]) -> f64 {
        self.velocity(y, v)
    }
    /// An upper bound on the spectral radius of the near part's Jacobian
    /// at `y`, for stabilised explicit steps; `None` if unknown (then the
    /// steps are plain Euler).
    fn near_stiffness(&mut self, _y: &[f64]) -> Option<f64> {
        None
    }
    /// The problem as spheres touching through linear springs under a
    /// mobility, for contact-implicit steps; `None` if it is not one.
    fn contacts(&mut self) -> Option<&mut dyn Contacts> {
        None
    }
    /// The problem as spheres with inertia, for the inertial integrators;
    /// `None` if it is overdamped.
    fn inertial(&mut self) -> Option<&mut dyn Inertial> {
        None
    }
}

/// Spheres with inertia: the state y is the packed positions x followed by
/// the packed velocities v (each `y.len() / 2` long), and
///
/// ```text
/// dx/dt = v,   dv/dt = b(x, v) - lambda v
/// ```
///
/// with lambda_i = 6 pi mu a_i / m_i, the self drag's rate (zero without a
/// fluid), and b the rest of the acceleration: (F - R v) / m + lambda v
/// in the resistance form, lambda M F in the relaxation form, F / m
/// without a fluid (the physics names the two forms `DragForm`). [`Problem::velocity`]
/// is this right-hand side, so any integrator of dy/dt = f(y) applies; an
/// inertial one can also treat the linear drag exactly.
pub trait Inertial {
    /// b(x, v) at `y` into `b` (half of `y`'s length); returns the fault
    /// measure of `y`, as [`Problem::velocity`] does.
    fn forcing(&mut self, y: &[f64], b: &mut [f64]) -> f64;
    /// The drag rates lambda, one per packed velocity coordinate.
    fn rates(&self) -> &[f64];
    /// Splits b at `y` for multiple time stepping into a cheap near part,
    /// the forces over the mass, and the far rest (the fluid's pair terms),
    /// which [`Inertial::near_forcing`] then holds frozen; returns the
    /// fault measure of `y`.
    fn freeze_far(&mut self, y: &[f64]) -> f64;
    /// The far part of the last [`Inertial::freeze_far`] plus the near part
    /// at `y`, into `b`; returns the fault measure of `y`.
    fn near_forcing(&mut self, y: &[f64], b: &mut [f64]) -> f64;
}

/// One contact a contact-implicit step constrains: spheres `i` and `j`, or
/// sphere `i` and the slope (`j = None`); the unit normal from `j` to `i`
/// (the slope's +z) in packed coordinates (first `dims` entries), and the
/// gap |r_ij| - a_i - a_j (or z_i - a_i), negative when they overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    pub i: u32,
    pub j: Option<u32>,
    pub normal: [f64; 3],
    pub gap: f64,
}

impl Contact {
    /// A key that orders contacts and matches them between steps.
    pub fn key(&self) -> (u32, u32) {
        (self.i, self.j.unwrap_or(u32::MAX))
    }
}

/// Spheres with linear contact springs of one stiffness k, moved by a
/// mobility M(y): v = M(y) (F_ext + F_contact(y)).
pub trait Contacts {
    /// Spheres, and packed coordinates per sphere.
    fn shape(&self) -> (usize, usize);
    /// The springs' compliance 1 / k (m/N); 0 for hard spheres.
    fn compliance(&self) -> f64;
    /// The contact forces J^T l of an accepted step, packed (the output
    /// reports them as the state's contact forces).
    fn record(&mut self, contact_force: &[f64]);
    /// Fixes the configuration `y` for [`Contacts::mobility`] and
    /// [`Contacts::diagonal`] (their near pairs are found here).
    fn prepare(&mut self, y: &[f64]);
    /// The forces that are not contacts (buoyant gravity), packed.
    fn external_force(&self, f: &mut [f64]);
    /// v = M(y) f at the prepared configuration.
    fn mobility(&mut self, f: &[f64], v: &mut [f64]);
    /// The same for an f that is zero but on the spheres `sources`, in
    /// O(N |sources|) where the system can (the mobility's
    /// `apply_sparse`); by default the full product.
    fn mobility_sparse(&mut self, sources: &[usize], f: &[f64], v: &mut [f64]) {
        let _ = sources;
        self.mobility(f, v);
    }
    /// Keeps the near field of the prepared configuration, on two grids
    /// of square (cubic) blocks of side `block` (a length), the second
    /// shifted by half a block: each sphere's own mobility and the pair
    /// terms of the pairs inside one block, for [`Contacts::mobility_near`].
    /// False where the mobility has no pair terms or its blocks need not
    /// be positive definite (the programme then takes full products only).
    fn near_field(&mut self, block: f64) -> bool {
        let _ = block;
        false
    }
    /// v = M_near f on grid 0 or 1 of [`Contacts::near_field`]: O(N) where
    /// the full product is O(N^2) (or a fast far field's). Each block is a
    /// principal submatrix of M, so M_near is positive semi-definite where
    /// M is (a pair sum cut at a distance need not be); in a free-space
    /// plane a coarse level over the blocks (positive definite too) adds
    /// the far field's collective part.
    fn mobility_near(&mut self, grid: usize, f: &[f64], v: &mut [f64]) {
        let _ = grid;
        self.mobility(f, v);
    }
    /// The contacts of the prepared configuration whose gap is below
    /// `skin` plus `h` times the relative speed of their spheres under
    /// velocity `u` (so that a step of `h` at `u` cannot close a gap it
    /// did not see), in one fixed order.
    fn candidates(&mut self, u: &[f64], h: f64, skin: f64, out: &mut Vec<Contact>);
    /// n^T (M_ii + M_jj - M_ij - M_ji) n for each contact at the prepared
    /// configuration (the diagonal of J M J^T), with the spheres' free-space
    /// self mobility.
    fn diagonal(&mut self, contacts: &[Contact], out: &mut Vec<f64>);
    /// Each sphere's own (free-space) mobility 1 / (6 pi mu a_i).
    fn self_mobility(&self, out: &mut Vec<f64>);
    /// The gaps of `contacts` at `y`.
    fn gaps(&self, y: &[f64], contacts: &[Contact], out: &mut Vec<f64>);
    /// The deepest overlap at `y`, in radii of the smaller sphere, of the
    /// pairs that are not among `contacts`.
    fn missed(&mut self, y: &[f64], contacts: &[Contact]) -> f64;
    /// The smallest radius.
    fn length_scale(&self) -> f64;
}

/// What a checkpoint keeps of an integrator, so that a resumed run
/// continues bit for bit as if never stopped: its counts, and its own
/// state between steps, a serde type of each integrator's (stored as CBOR,
/// which keeps every f64 exact).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot {
    pub stats: Stats,
    /// The encoded state; empty for an integrator without one.
    pub state: Vec<u8>,
}

impl Snapshot {
    /// The counts and `state`.
    pub fn with<S: serde::Serialize>(stats: Stats, state: &S) -> Snapshot {
        let mut bytes = Vec::new();
        ciborium::into_writer(state, &mut bytes).expect("an integrator's state encodes");
        Snapshot { stats, state: bytes }
    }

    /// The state `with` stored; `who` names the integrator when it does
    /// not decode as its state.
    pub fn state<S: serde::de::DeserializeOwned>(&self, who: &str) -> std::result::Result<S, String> {
        ciborium::from_reader(&self.state[..])
            .map_err(|e| format!("the checkpoint does not hold a {who} integrator's state: {e}"))
    }
}

/// A run's counts; pinned by the golden tests. An integrator keeps its
/// steps, rejections and substeps; `evaluations` is the problem's count
/// ([`Problem::evaluations`]), which `driver::Simulation::stats` fills in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    pub evaluations: u64,
    /// Cheap near-field evaluations of a multiple-time-stepping
    /// integrator's inner steps; zero for the others.
    pub substeps: u64,
}

/// Settings from the scene's `[integrator]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Fixed step (s); the first trial step of an adaptive integrator.
    pub dt: f64,
    /// Local error tolerance in units of the sphere radius (adaptive only).
    pub tolerance: f64,
}

pub use crate::error::StepError;

/// What a step returns: its length, or why it could not be taken.
pub type StepResult = std::result::Result<f64, StepError>;

/// A time stepper. `advance` takes one accepted step of at most `h_max`
/// and returns its length; `y` is left unchanged on error.
pub trait Integrator: Send {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult;
    fn stats(&self) -> Stats;
    fn stats_mut(&mut self) -> &mut Stats;
    /// What a checkpoint keeps; by default the counts only (integrators
    /// with state between steps override this and `restore`).
    fn snapshot(&self) -> Snapshot {
        Snapshot {
            stats: self.stats(),
            ..Snapshot::default()
        }
    }
    /// Restores a snapshot taken from an integrator of the same kind; the
    /// error says what did not fit.
    fn restore(&mut self, s: &Snapshot) -> std::result::Result<(), String> {
        if !s.state.is_empty() {
            return Err("the checkpoint holds an integrator state this integrator does not keep".into());
        }
        *self.stats_mut() = s.stats;
        Ok(())
    }
}

/// What the registry knows of an integrator.
pub struct Spec {
    pub name: &'static str,
    pub summary: &'static str,
    /// Convergence order that the conformance suite verifies.
    pub order: u32,
    /// `None` for a fixed-step integrator (it ignores the tolerance); for an
    /// adaptive one, how its error follows the tolerance, error ~
    /// tolerance^p, which the conformance suite verifies: 1 for
    /// error-per-step control that propagates a higher-order solution, 1/2
    /// for a first-order method controlling its error per step (steps ~
    /// tolerance^1/2, each adding its error).
    pub tolerance_exponent: Option<f64>,
    /// Whether it follows spheres pressed onto the slope under hydrodynamic
    /// interaction (the pressed-pile cases of the conformance suite hold it
    /// to a reference there). Scenes with the slope and pair hydrodynamics
    /// refuse an integrator that does not, naming one that does.
    pub pressed_piles: bool,
    /// Whether it takes hard spheres (`contact.rigid`: contact forces
    /// from complementarity, no spring), which needs contacts solved
    /// implicitly; scenes with them refuse the others.
    pub hard_spheres: bool,
    /// Which equations it integrates; the conformance suite tries it on
    /// each, and scenes refuse it for the others.
    pub dynamics: Dynamics,
    /// Where the conformance suite and the benchmarks try it.
    pub trials: Trials,
    pub build: fn(&Settings) -> Box<dyn Integrator>,
}

/// A step in a scene's own scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrialStep {
    Seconds(f64),
    /// Contact times 6 pi mu a / k.
    ContactTimes(f64),
    /// Flow times a / U0.
    FlowTimes(f64),
}

/// A setting an integrator is tried at: its step (an adaptive one's first
/// trial step) and its tolerance in radii (`None` for a fixed step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trial {
    pub step: TrialStep,
    pub tolerance: Option<f64>,
}

impl Trial {
    pub const fn fixed(step: TrialStep) -> Trial {
        Trial { step, tolerance: None }
    }
    pub const fn at(step: TrialStep, tolerance: f64) -> Trial {
        Trial {
            step,
            tolerance: Some(tolerance),
        }
    }
}

/// The settings an integrator declares for the shared checks, so that a
/// registry line is all they need.
#[derive(Debug, Clone, Copy)]
pub struct Trials {
    /// The pressed piles of the conformance suite (tests/conformance.rs):
    /// the setting it is used at there.
    pub pressed_piles: Trial,
    /// The work-precision sweeps, coarse to fine: `bench-circle-small`
    /// (seconds) and `bench-side` (contact or flow times).
    pub bench_circle: &'static [Trial],
    pub bench_side: &'static [Trial],
}

/// Which equations an integrator takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dynamics {
    /// The overdamped model only.
    Overdamped,
    /// Spheres with inertia only (it needs [`Problem::inertial`]).
    Inertial,
    /// Any dy/dt = f(y): both.
    Both,
}

impl Trials {
    /// Not tried on the overdamped cases (an inertial-only integrator).
    pub const NONE: Trials = Trials {
        pressed_piles: Trial::fixed(TrialStep::Seconds(0.0)),
        bench_circle: &[],
        bench_side: &[],
    };
}

impl Spec {
    /// Whether it integrates the overdamped model.
    pub fn overdamped(&self) -> bool {
        self.dynamics != Dynamics::Inertial
    }

    /// Whether it integrates spheres with inertia.
    pub fn inertial(&self) -> bool {
        self.dynamics != Dynamics::Overdamped
    }

    /// Whether it chooses its own steps (then `tolerance` applies).
    pub fn adaptive(&self) -> bool {
        self.tolerance_exponent.is_some()
    }
}

impl std::fmt::Debug for Spec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

/// Every integrator `run` may use.
pub static REGISTRY: &[Spec] = &[
    euler::SPEC,
    heun::SPEC,
    adaptive::SPEC,
    rosenbrock::SPEC,
    imex::SPEC,
    mts::SPEC,
    implicit::SPEC,
    implicit::X2_SPEC,
    verlet::SPEC,
    exponential::SPEC,
    mts_inertial::SPEC,
];

/// Looks an integrator up by name; the error lists the valid names.
pub fn find(name: &str) -> Result<&'static Spec> {
    REGISTRY.iter().find(|s| s.name == name).ok_or_else(|| Error::Unknown {
        what: "integrator",
        name: name.to_string(),
        valid: REGISTRY.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
    })
}

/// out = y + h * sum_k c_k v_k (y = 0 when `None`).
fn combine(out: &mut [f64], y: Option<&[f64]>, h: f64, terms: &[(f64, &[f64])]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = 0.0;
        for (c, v) in terms {
            s += c * v[i];
        }
        *o = y.map_or(0.0, |y| y[i]) + h * s;
    }
}

/// Refuses a fixed step whose result `candidate` is unphysical.
fn check_fixed_step(p: &mut dyn Problem, candidate: &[f64], h: f64) -> std::result::Result<(), StepError> {
    let fault = p.fault(candidate);
    let limit = p.fault_limit();
    if fault <= limit {
        return Ok(());
    }
    Err(StepError::Unstable {
        h,
        fault,
        limit,
        safe: p.safe_step().min(0.25 * h),
    })
}
