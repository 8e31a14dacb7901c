//! Scene files (TOML): parsing, defaults (the paper's values), validation,
//! and the initial state they describe.
//!
//! Every key has a default, so a scene can be a few lines; unknown keys are
//! errors. Errors name the file and the key (or the row of a particle file).

pub mod starters;

use crate::error::{Error, Result};
use crate::integrators::{self, Settings, Spec};
use crate::io::particles;
use crate::mobility::MobilityKind;
use crate::physics::Physics;
use crate::state::{Plane, State};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The embedded default: a few hundred spheres sliding in the top view.
pub const DEMO: &str = include_str!("demo.toml");
/// What errors and headers call the embedded default.
pub const DEMO_NAME: &str = "<embedded demo scene>";

/// How a preset reads the paper's size "(1 +- 0.05) s x 1e-3 m".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// As the diameter (radius 0.5 s mm): the only reading in which the
    /// paper's band (2000 spheres, 10 particles thick, without contact) is
    /// possible (area fraction 0.45).
    Diameter,
    /// As the radius, as the paper writes it: its band would need area
    /// fraction 0.9, so the band is twice as thick.
    Radius,
}

impl Reading {
    pub fn name(self) -> &'static str {
        match self {
            Reading::Diameter => "diameter",
            Reading::Radius => "radius",
        }
    }
}

/// A built-in scene: `nadare run --preset NAME`.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    pub name: &'static str,
    /// For the paper's runs, how the paper's size is read.
    pub reading: Option<Reading>,
    pub summary: &'static str,
    pub text: &'static str,
}

macro_rules! paper {
    ($name:literal, $reading:ident, $summary:literal) => {
        Preset {
            name: $name,
            reading: Some(Reading::$reading),
            summary: $summary,
            text: include_str!(concat!($name, ".toml")),
        }
    };
}

/// Built-in scenes, by name. The paper's runs come under both readings of
/// its sizes: `circle-small` reads them as diameters, `circle-small-radius`
/// as radii (see [`Reading`]).
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "demo",
        reading: None,
        summary: "300 spheres sliding in the top view (the default of `nadare run`)",
        text: DEMO,
    },
    Preset {
        name: "bench-circle-small",
        reading: None,
        summary: "the benchmark: the paper's small circular starter, 2000 spheres of 1 mm, 1 ms",
        text: include_str!("bench-circle-small.toml"),
    },
    Preset {
        name: "bench-side",
        reading: None,
        summary: "the side-view benchmark: a pressed pile, 500 spheres of 1 mm in a triangle of 90 radii, 6 flow times",
        text: include_str!("bench-side.toml"),
    },
    paper!("circle-small", Diameter, "paper, circular starter, small spheres"),
    paper!("circle-medium", Diameter, "paper, circular starter, medium spheres"),
    paper!("circle-large", Diameter, "paper, circular starter, large spheres"),
    paper!("line-small", Diameter, "paper, linear starter, small spheres"),
    paper!("line-medium", Diameter, "paper, linear starter, medium spheres"),
    paper!("line-large", Diameter, "paper, linear starter, large spheres"),
    paper!("side-small", Diameter, "paper, side view, small spheres"),
    paper!("side-medium", Diameter, "paper, side view, medium spheres"),
    paper!("side-large", Diameter, "paper, side view, large spheres"),
    paper!("circle-small-radius", Radius, "paper, circular starter, small spheres"),
    paper!(
        "circle-medium-radius",
        Radius,
        "paper, circular starter, medium spheres"
    ),
    paper!("circle-large-radius", Radius, "paper, circular starter, large spheres"),
    paper!("line-small-radius", Radius, "paper, linear starter, small spheres"),
    paper!("line-medium-radius", Radius, "paper, linear starter, medium spheres"),
    paper!("line-large-radius", Radius, "paper, linear starter, large spheres"),
    paper!("side-small-radius", Radius, "paper, side view, small spheres"),
    paper!("side-medium-radius", Radius, "paper, side view, medium spheres"),
    paper!("side-large-radius", Radius, "paper, side view, large spheres"),
];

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
    pub mobility: String,
}

/// `kind = "file"` reads `path`; the random starters place `count` spheres
/// of radii uniform in (1 +- polydispersity) radius, without contact, from
/// `seed`: `circle` in a disk of radius `disk_radius` (top view), `line` in
/// a band of `band_length` across the slope and `band_thickness` along it
/// (top view), `triangle` in a right triangle resting on the slope with
/// legs `triangle_base` (on the slope) and `triangle_height` (its vertical
/// upslope side) (side view).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    pub count: usize,
    pub radius: f64,
    pub polydispersity: f64,
    pub seed: u64,
    pub disk_radius: f64,
    pub band_length: f64,
    pub band_thickness: f64,
    pub triangle_base: f64,
    pub triangle_height: f64,
}

/// The most steps a fixed-step run may need (1e12: weeks of run time even
/// for a few spheres).
const MAX_FIXED_STEPS: f64 = 1e12;

/// The largest area fraction a random starter is asked to fill.
const CROWDED: f64 = 0.6;

/// The random starters: name, plane, and what they fill.
const STARTERS: &[(&str, Plane, &str)] = &[
    ("circle", Plane::Top, "a top-view disk"),
    ("line", Plane::Top, "a top-view band across the slope"),
    ("triangle", Plane::Side, "a side-view pile on the slope"),
];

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
            mobility: MobilityKind::Rpy.name().into(),
        }
    }
}
impl Default for InitialConfig {
    /// The paper's small circular starter.
    fn default() -> Self {
        InitialConfig {
            kind: "circle".into(),
            path: None,
            count: 2000,
            radius: 1e-3,
            polydispersity: 0.05,
            seed: 1,
            disk_radius: 0.065,
            band_length: 0.35,
            // The paper's "10 particles thick" band cannot hold 2000
            // spheres without contact (area fraction 0.9): twice that.
            band_thickness: 0.04,
            triangle_base: 0.18,
            triangle_height: 0.18,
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
    /// [`Scene::from_config`]'s work).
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

/// A validated scene, ready to run.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Where it came from (for messages and output headers).
    pub source: PathBuf,
    /// The folder a particle file's path is relative to.
    pub base: PathBuf,
    pub config: SceneConfig,
    pub physics: Physics,
    pub plane: Plane,
    pub wall: bool,
    pub mobility: MobilityKind,
    pub initial: State,
    pub integrator: &'static Spec,
    pub settings: Settings,
    /// Hard spheres (`contact.rigid`).
    pub rigid: bool,
    pub t_end: f64,
    pub output_interval: f64,
    pub max_overlap: f64,
    /// Things that are allowed but probably not meant.
    pub warnings: Vec<String>,
}

impl Scene {
    /// Reads and validates a scene file; a particle file is found relative
    /// to the scene file's folder.
    pub fn from_file(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scene::from_toml(&text, path, base)
    }

    /// The embedded default scene.
    pub fn demo() -> Scene {
        Scene::from_toml(DEMO, Path::new(DEMO_NAME), Path::new(".")).expect("the embedded demo scene is valid")
    }

    /// A built-in scene; the error lists the valid names.
    pub fn preset(name: &str) -> Result<Scene> {
        let Some(p) = PRESETS.iter().find(|p| p.name == name) else {
            return Err(Error::Unknown {
                what: "preset",
                name: name.into(),
                valid: PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
            });
        };
        Scene::from_toml(p.text, Path::new(&format!("<preset {name}>")), Path::new("."))
    }

    /// Parses `text` as a scene; `source` names it in errors, `base` is the
    /// folder relative paths start from.
    pub fn from_toml(text: &str, source: &Path, base: &Path) -> Result<Scene> {
        let config: SceneConfig = toml::from_str(text).map_err(|e| Error::Parse {
            path: source.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Scene::from_config(config, source, base)
    }

    /// Validates a parsed configuration and builds the initial state.
    pub fn from_config(config: SceneConfig, source: &Path, base: &Path) -> Result<Scene> {
        let v = Validator { path: source };
        let c = &config;
        v.positive("fluid.viscosity", c.fluid.viscosity)?;
        v.non_negative("fluid.density", c.fluid.density)?;
        v.positive("particles.density", c.particles.density)?;
        v.positive("initial.radius", c.initial.radius)?;
        v.non_negative("gravity.g", c.gravity.g)?;
        v.finite("gravity.slope_deg", c.gravity.slope_deg)?;
        if !(0.0..90.0).contains(&c.gravity.slope_deg) {
            return Err(v.invalid(
                "gravity.slope_deg",
                format!("must lie in [0, 90) degrees, got {}", c.gravity.slope_deg),
            ));
        }
        match (c.contact.stiffness, c.contact.alpha) {
            (Some(_), Some(_)) => {
                return Err(v.invalid(
                    "contact.alpha",
                    "give contact.stiffness or contact.alpha, not both".into(),
                ))
            }
            (Some(k), None) => v.positive("contact.stiffness", k)?,
            (None, Some(alpha)) => v.positive("contact.alpha", alpha)?,
            (None, None) => {}
        }
        if c.contact.rigid {
            if c.contact.stiffness.is_some() || c.contact.alpha.is_some() {
                return Err(v.invalid(
                    "contact.rigid",
                    "hard spheres have no spring: give contact.rigid or contact.stiffness / contact.alpha, not both"
                        .into(),
                ));
            }
            if c.integrator.kind != "implicit" {
                return Err(v.invalid(
                    "contact.rigid",
                    format!(
                        "hard spheres need the contact-implicit integrator: integrator.kind = \"implicit\", not \"{}\"",
                        c.integrator.kind
                    ),
                ));
            }
        }
        let physics = c.physics();
        let a = c.initial.radius;
        let plane = c.scene.plane;
        // Reduced units: everything below reads SI.
        let scaled;
        let c = if c.units.reduced {
            let flow = a / physics.stokes_speed(plane, a);
            if !(flow.is_finite() && flow > 0.0) {
                return Err(v.invalid(
                    "units.reduced",
                    "needs gravity and a density difference: the flow time a/U0 is not finite".into(),
                ));
            }
            let mut r = config.clone();
            let i = &mut r.initial;
            for x in [
                &mut i.disk_radius,
                &mut i.band_length,
                &mut i.band_thickness,
                &mut i.triangle_base,
                &mut i.triangle_height,
            ] {
                *x *= a;
            }
            r.run.t_end *= flow;
            r.run.output_interval = r.run.output_interval.map(|t| t * flow);
            r.integrator.dt = r.integrator.dt.map(|t| t * flow);
            scaled = r;
            &scaled
        } else {
            c
        };
        let wall = c.scene.wall.unwrap_or(plane != Plane::Top);
        if wall && plane == Plane::Top {
            return Err(v.invalid(
                "scene.wall",
                "the top view holds z = 0 and has no slope contact; use plane = \"side\" or \"3d\"".into(),
            ));
        }
        let mobility = MobilityKind::from_name(&c.hydrodynamics.mobility)
            .map_err(|e| v.invalid("hydrodynamics.mobility", e.to_string()))?;
        if mobility.needs_wall() && !wall {
            return Err(v.invalid(
                "hydrodynamics.mobility",
                "\"rpy-wall\" is the slope's hydrodynamics and needs the slope: plane = \"side\" or \"3d\" with scene.wall = true".into(),
            ));
        }
        let integrator =
            integrators::find(&c.integrator.kind).map_err(|e| v.invalid("integrator.kind", e.to_string()))?;
        if wall && mobility != MobilityKind::StokesDrag && !integrator.pressed_piles {
            let fit: Vec<&str> = integrators::REGISTRY
                .iter()
                .filter(|s| s.pressed_piles)
                .map(|s| s.name)
                .collect();
            return Err(v.invalid(
                "integrator.kind",
                format!(
                    "`{}` is unfit for spheres pressed onto the slope with hydrodynamic interaction (mobility `{}`): its explicit hydrodynamic share of the contact forces gives wrong motion there without failing; use `implicit` (fast) or another of {}",
                    integrator.name,
                    mobility.name(),
                    fit.join(", ")
                ),
            ));
        }
        if let Some(dt) = c.integrator.dt {
            v.positive("integrator.dt", dt)?;
        }
        v.positive("integrator.tolerance", c.integrator.tolerance)?;
        v.positive("run.t_end", c.run.t_end)?;
        if let Some(dt) = c.run.output_interval {
            v.positive("run.output_interval", dt)?;
        }
        v.positive("run.max_overlap", c.run.max_overlap)?;
        let mut warnings = vec![];
        if c.particles.density < c.fluid.density {
            warnings.push(format!(
                "{}: particles.density = {} is below fluid.density = {}: the spheres will rise",
                source.display(),
                c.particles.density,
                c.fluid.density
            ));
        }

        let initial = initial_state(&v, &c.initial, plane, wall, base, c.units.reduced)?;
        let a_min = initial.radius.iter().cloned().fold(f64::INFINITY, f64::min);
        let settings = Settings {
            dt: c.integrator.dt.unwrap_or(0.1 * physics.contact_time(a_min)),
            tolerance: c.integrator.tolerance,
        };
        let output_interval = c.run.output_interval.unwrap_or(c.run.t_end / 100.0);
        if !integrator.adaptive() {
            // A fixed step is taken as given: say when it cannot finish, and
            // when frames cut it.
            let steps = c.run.t_end / settings.dt;
            if steps > MAX_FIXED_STEPS {
                return Err(v.invalid(
                    "integrator.dt",
                    format!(
                        "dt = {:e} s needs {steps:.1e} steps to reach t_end = {:e} s (more than {MAX_FIXED_STEPS:e})",
                        settings.dt, c.run.t_end
                    ),
                ));
            }
            if settings.dt > output_interval {
                warnings.push(format!(
                    "{}: integrator.dt = {:e} s is longer than run.output_interval = {output_interval:e} s: the steps are cut to the output interval",
                    source.display(),
                    settings.dt
                ));
            }
        }
        Ok(Scene {
            source: source.to_path_buf(),
            base: base.to_path_buf(),
            physics,
            plane,
            wall,
            mobility,
            initial,
            integrator,
            settings,
            rigid: c.contact.rigid,
            t_end: c.run.t_end,
            output_interval,
            max_overlap: c.run.max_overlap,
            warnings,
            config,
        })
    }

    /// The flow time a / U0 of `initial.radius` (s): the time unit of
    /// reduced scenes.
    pub fn flow_time(&self) -> f64 {
        let a = self.config.initial.radius;
        a / self.physics.stokes_speed(self.plane, a)
    }

    /// A random starter's shape and size (SI) and its area fraction (the
    /// spheres' cross-sections over its area); `None` for a particle file.
    pub fn starter(&self) -> Option<(String, f64)> {
        let i = &self.config.initial;
        let k = if self.config.units.reduced { i.radius } else { 1.0 };
        let pi = std::f64::consts::PI;
        let (what, area) = match i.kind.as_str() {
            "circle" => (
                format!("disk of radius {:.3} m", i.disk_radius * k),
                pi * (i.disk_radius * k).powi(2),
            ),
            "line" => (
                format!("band {:.3} m x {:.4} m", i.band_length * k, i.band_thickness * k),
                i.band_length * i.band_thickness * k * k,
            ),
            "triangle" => (
                format!("triangle {:.3} m x {:.3} m", i.triangle_base * k, i.triangle_height * k),
                0.5 * i.triangle_base * i.triangle_height * k * k,
            ),
            _ => return None,
        };
        let sections: f64 = self.initial.radius.iter().map(|r| pi * r * r).sum();
        Some((what, sections / area))
    }

    /// Largest overlap of the initial configuration, in radii.
    pub fn initial_overlap(&self) -> f64 {
        let (radius, coords) = (&self.initial.radius, &self.initial.coords);
        if !coords.iter().all(|c| c.is_finite()) {
            return f64::INFINITY;
        }
        let pairs = crate::neighbours::Neighbours::new(self.plane.dims(), radius)
            .touching(radius, coords)
            .to_vec();
        crate::forces::ForceField::new(&self.physics, self.plane, self.wall, radius).max_overlap(radius, coords, &pairs)
    }
}

fn initial_state(
    v: &Validator,
    c: &InitialConfig,
    plane: Plane,
    wall: bool,
    base: &Path,
    reduced: bool,
) -> Result<State> {
    match c.kind.as_str() {
        "file" => {
            let Some(rel) = &c.path else {
                return Err(v.invalid("initial.path", "required when initial.kind = \"file\"".into()));
            };
            let path = base.join(rel);
            let (mut positions, mut radius) = particles::read(&path)?;
            if reduced {
                positions.iter_mut().flatten().for_each(|x| *x *= c.radius);
                radius.iter_mut().for_each(|r| *r *= c.radius);
            }
            check_positions(&path, plane, wall, &positions)?;
            Ok(State::from_positions(plane, &positions, radius))
        }
        kind => {
            let Some(&(_, needs, what)) = STARTERS.iter().find(|s| s.0 == kind) else {
                return Err(v.invalid(
                    "initial.kind",
                    format!(
                        "unknown starter `{kind}`; valid: file, {}",
                        STARTERS.iter().map(|s| s.0).collect::<Vec<_>>().join(", ")
                    ),
                ));
            };
            if c.path.is_some() {
                return Err(v.invalid("initial.path", "only used when initial.kind = \"file\"".into()));
            }
            if plane != needs {
                return Err(v.invalid(
                    "initial.kind",
                    format!("the {kind} starter is {what}: needs scene.plane = \"{}\"", needs.name()),
                ));
            }
            if c.count == 0 {
                return Err(v.invalid("initial.count", "must be at least 1".into()));
            }
            v.non_negative("initial.polydispersity", c.polydispersity)?;
            if c.polydispersity >= 1.0 {
                return Err(v.invalid(
                    "initial.polydispersity",
                    format!("must be below 1, got {}", c.polydispersity),
                ));
            }
            let (n, a, poly, seed) = (c.count, c.radius, c.polydispersity, c.seed);
            // Random placement without contact jams near an area fraction of
            // 0.55 (random sequential addition of disks: 0.547); a count
            // that would cover far more is refused now, not after the
            // placement has tried for minutes.
            let crowded = |area: f64| -> Result<()> {
                // Mean section of radii uniform in a (1 +- poly).
                let fraction = n as f64 * std::f64::consts::PI * a * a * (1.0 + poly * poly / 3.0) / area;
                if fraction > CROWDED {
                    return Err(v.invalid(
                        "initial.count",
                        format!(
                            "{n} spheres of radius {a:e} m would cover {fraction:.2} of the {kind} starter's area; random placement without contact jams near 0.55: give fewer spheres or a larger starter"
                        ),
                    ));
                }
                Ok(())
            };
            let placed = match kind {
                "circle" => {
                    v.positive("initial.disk_radius", c.disk_radius)?;
                    crowded(std::f64::consts::PI * c.disk_radius * c.disk_radius)?;
                    starters::disk(n, a, poly, c.disk_radius, seed)
                }
                "line" => {
                    v.positive("initial.band_length", c.band_length)?;
                    v.positive("initial.band_thickness", c.band_thickness)?;
                    crowded(c.band_length * c.band_thickness)?;
                    starters::band(n, a, poly, c.band_length, c.band_thickness, seed)
                }
                "triangle" => {
                    v.positive("initial.triangle_base", c.triangle_base)?;
                    v.positive("initial.triangle_height", c.triangle_height)?;
                    crowded(0.5 * c.triangle_base * c.triangle_height)?;
                    starters::triangle(n, a, poly, c.triangle_base, c.triangle_height, seed)
                }
                other => {
                    return Err(v.invalid(
                        "initial.kind",
                        format!("starter `{other}` is listed but has no placement (a bug in nadare)"),
                    ))
                }
            };
            let (positions, radius) = placed.map_err(|m| v.invalid("initial.count", m))?;
            Ok(State::from_positions(plane, &positions, radius))
        }
    }
}

/// Positions must respect the plane's fixed coordinate and the slope.
fn check_positions(path: &Path, plane: Plane, wall: bool, positions: &[[f64; 3]]) -> Result<()> {
    let fixed = match plane {
        Plane::Top => Some((2, "z", "top")),
        Plane::Side => Some((0, "x", "side")),
        Plane::ThreeD => None,
    };
    for (i, p) in positions.iter().enumerate() {
        let row = i + 2; // the header is row 1
        if let Some((axis, name, plane)) = fixed {
            if p[axis] != 0.0 {
                return Err(Error::Row {
                    path: path.into(),
                    row,
                    message: format!("{name} = {} but plane `{plane}` holds {name} = 0", p[axis]),
                });
            }
        }
        if wall && p[2] < 0.0 {
            return Err(Error::Row {
                path: path.into(),
                row,
                message: format!("z = {} is below the slope z = 0", p[2]),
            });
        }
    }
    Ok(())
}

struct Validator<'a> {
    path: &'a Path,
}

impl Validator<'_> {
    fn invalid(&self, key: &str, message: String) -> Error {
        Error::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            message,
        }
    }
    fn finite(&self, key: &str, x: f64) -> Result<()> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be finite, got {x}")))
        }
    }
    fn positive(&self, key: &str, x: f64) -> Result<()> {
        self.finite(key, x)?;
        if x > 0.0 {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be positive, got {x}")))
        }
    }
    fn non_negative(&self, key: &str, x: f64) -> Result<()> {
        self.finite(key, x)?;
        if x >= 0.0 {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must not be negative, got {x}")))
        }
    }
}
