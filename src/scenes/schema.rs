//! The scene file's schema: one struct per TOML table, every key with a
//! default (the paper's values), unknown keys refused by serde. `[initial]`
//! is typed by its starter (`initial/`).

use super::initial::InitialConfig;
use crate::mobility::MobilityKind;
use crate::physics::Physics;
use crate::state::Plane;
use serde::{Deserialize, Serialize};

/// A scene file as written, with every default filled in.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneConfig {
    pub fluid: FluidConfig,
    pub particles: ParticlesConfig,
    pub contact: ContactConfig,
    pub gravity: GravityConfig,
    pub units: UnitsConfig,
    pub scene: PlaneConfig,
    pub hydrodynamics: HydrodynamicsConfig,
    pub initial: InitialConfig,
    pub integrator: IntegratorConfig,
    pub run: RunConfig,
    /// Absent from a record when overdamped, as before it existed.
    #[serde(skip_serializing_if = "DynamicsConfig::is_overdamped")]
    pub dynamics: DynamicsConfig,
}

/// `[dynamics]`: particle inertia (off: the paper's overdamped model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsConfig {
    pub inertia: bool,
    /// Adds half the displaced fluid's mass to each sphere's.
    pub added_mass: bool,
    /// The fluid's drag; false leaves m dv/dt = F (needs the
    /// `stokes-drag` mobility, which then does nothing).
    pub drag: bool,
    /// Sets the moving mass so that a sphere of `initial.radius` has this
    /// Stokes number tau_p U0 / a, keeping alpha and the flow time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stokes: Option<f64>,
    /// The contacts' normal dashpot per unit effective mass, LAMMPS's
    /// gamma_n (1/s; per flow time in reduced units).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_n: Option<f64>,
    /// Or the dashpot as the restitution of two spheres of `initial.radius`
    /// meeting head-on without drag (default 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Whether the slope's contact has the dashpot too.
    pub slope_dashpot: bool,
    /// The fluid's force: "resistance" (-M^-1 v) or "relaxation".
    pub form: crate::physics::DragForm,
}

impl DynamicsConfig {
    pub fn is_overdamped(&self) -> bool {
        *self == DynamicsConfig::default()
    }
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        DynamicsConfig {
            inertia: false,
            added_mass: false,
            drag: true,
            stokes: None,
            gamma_n: None,
            restitution: None,
            slope_dashpot: true,
            form: crate::physics::DragForm::Resistance,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidConfig {
    pub density: f64,
    pub viscosity: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParticlesConfig {
    pub density: f64,
}

/// The contact spring: `stiffness` (N/m), or `alpha` = F_g / (k a), the
/// model's one dimensionless group, with a = `initial.radius`; one of them
/// (default: the paper's 10 N/m). Or `rigid = true`: hard spheres, the
/// spring's limit as alpha falls to zero (no overlap, contact forces from
/// complementarity; the `implicit` integrator only).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub rigid: bool,
}

/// `reduced = true`: the starter's sizes (and a particle file's positions
/// and radii) are in units of `initial.radius` (which stays in metres),
/// times (`run.t_end`, `run.output_interval`, `integrator.dt`) in flow
/// times a / U0, U0 the Stokes speed of one sphere of radius a under the
/// plane's gravity.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UnitsConfig {
    pub reduced: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GravityConfig {
    pub g: f64,
    pub slope_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlaneConfig {
    pub plane: Plane,
    /// Slope contact at z = 0; defaults to true in `side` and `3d`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HydrodynamicsConfig {
    pub mobility: MobilityKind,
    /// How the pair sum is evaluated: every pair, or the fast multipole
    /// method (`rpy`, `rpy-wall` and `rp-paper`).
    pub far_field: FarFieldKind,
    /// `fmm` only: the bound on the pair sum's relative 2-norm error
    /// (default 1e-3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy: Option<f64>,
}

impl HydrodynamicsConfig {
    /// Every pair summed: for a scene cut to a few hundred spheres, where
    /// the fast method costs as much as the sum it replaces.
    pub fn direct(&mut self) {
        self.far_field = FarFieldKind::Direct;
        self.accuracy = None;
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FarFieldKind {
    Direct,
    Fmm,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorConfig {
    pub kind: String,
    /// Fixed step (s); the adaptive integrator's first trial step. Default:
    /// a tenth of the contact time 6 pi mu a_min / k.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Adaptive local error tolerance, in sphere radii.
    pub tolerance: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    pub t_end: f64,
    /// Time between output frames (s); default t_end / 100.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_interval: Option<f64>,
    /// Largest overlap, in radii, a step may produce: beyond it a fixed-step
    /// run stops and the adaptive integrator shrinks its step.
    pub max_overlap: f64,
}

impl Default for FluidConfig {
    fn default() -> Self {
        let p = Physics::default();
        FluidConfig {
            density: p.fluid_density,
            viscosity: p.viscosity,
        }
    }
}
impl Default for ParticlesConfig {
    fn default() -> Self {
        ParticlesConfig {
            density: Physics::default().particle_density,
        }
    }
}
impl Default for GravityConfig {
    fn default() -> Self {
        let p = Physics::default();
        GravityConfig {
            g: p.g,
            slope_deg: p.slope_deg,
        }
    }
}
impl Default for PlaneConfig {
    fn default() -> Self {
        PlaneConfig {
            plane: Plane::Top,
            wall: None,
        }
    }
}
impl Default for HydrodynamicsConfig {
    fn default() -> Self {
        HydrodynamicsConfig {
            mobility: MobilityKind::Rpy,
            far_field: FarFieldKind::Direct,
            accuracy: None,
        }
    }
}
impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            kind: "adaptive".into(),
            dt: None,
            tolerance: 1e-3,
        }
    }
}
impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            t_end: 1e-3,
            output_interval: None,
            max_overlap: crate::system::DEFAULT_OVERLAP_LIMIT,
        }
    }
}

impl SceneConfig {
    /// The physical parameters the keys give, the spring from
    /// `contact.stiffness` or `contact.alpha` (values not checked: that is
    /// [`super::Scene::from_config`]'s work).
    pub fn physics(&self) -> Physics {
        let mut p = Physics {
            fluid_density: self.fluid.density,
            viscosity: self.fluid.viscosity,
            particle_density: self.particles.density,
            g: self.gravity.g,
            slope_deg: self.gravity.slope_deg,
            ..Physics::default()
        };
        let a = self.initial.radius;
        p.stiffness = match (self.contact.stiffness, self.contact.alpha) {
            (Some(k), _) => k,
            (None, Some(alpha)) => p.buoyant_weight(a) / (alpha * a),
            (None, None) => Physics::default().stiffness,
        };
        p
    }
}
