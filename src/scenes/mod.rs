//! Scene files (TOML): parsing, defaults (the paper's values), validation,
//! and the initial state they describe.
//!
//! Every key has a default, so a scene can be a few lines; unknown keys are
//! errors. Errors name the file and the key (or the row of a particle file).
//! The schema is `schema.rs` (and `initial/` for `[initial]`), the
//! built-in scenes `presets.rs`, the random placements `starters.rs`.

mod checks;
mod dynamics;
pub mod initial;
mod presets;
mod schema;
pub mod starters;

pub use initial::{InitialConfig, Random, Shape, Starter};
pub use presets::{Preset, Reading, DEMO, DEMO_NAME, PRESETS};
pub use schema::*;

use crate::error::{Error, Result};
use crate::integrators::{Settings, Spec};
use crate::io::particles;
use crate::mobility::{FarField, MobilityKind};
use crate::physics::Physics;
use crate::state::{Plane, State};
use checks::{check_fixed_step, check_physics, check_positions, check_run, in_si, methods, Validator};
use std::path::{Path, PathBuf};

/// The largest area fraction a random starter is asked to fill.
const CROWDED: f64 = 0.6;
/// The same for a volume fraction (3D starters).
const CROWDED_SOLID: f64 = 0.45;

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
    /// How the mobility's pair sum is evaluated.
    pub far_field: FarField,
    pub initial: State,
    pub integrator: &'static Spec,
    pub settings: Settings,
    /// Hard spheres (`contact.rigid`).
    pub rigid: bool,
    /// Particle inertia (`[dynamics] inertia = true`); `None`: overdamped.
    pub inertia: Option<crate::physics::Inertia>,
    /// With inertia, the spheres' initial velocities, packed like
    /// `initial.coords`; empty when overdamped.
    pub initial_velocity: Vec<f64>,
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
        Scene::from_config(parse(text, source)?, source, base)
    }

    /// Parses `text` as a scene whose spheres are `positions` and `radius`
    /// (SI, in the scene's frame) in place of its `[initial]` starter;
    /// `initial.radius` stays the reference radius (of `contact.alpha`
    /// and reduced units). Errors name a sphere by its index from 0.
    pub fn with_particles(text: &str, source: &Path, positions: Vec<[f64; 3]>, radius: Vec<f64>) -> Result<Scene> {
        Scene::build(parse(text, source)?, source, Path::new("."), Some((positions, radius)))
    }

    /// Validates a parsed configuration and builds the initial state.
    pub fn from_config(config: SceneConfig, source: &Path, base: &Path) -> Result<Scene> {
        Scene::build(config, source, base, None)
    }

    /// [`Scene::from_config`], with the spheres `given` or from `[initial]`.
    fn build(mut config: SceneConfig, source: &Path, base: &Path, given: Option<Given>) -> Result<Scene> {
        let v = Validator { path: source };
        check_physics(&v, &config)?;
        let physics = config.physics();
        // Every default filled in, the spring too, so the record says it.
        let spring = &mut config.contact;
        if spring.stiffness.is_none() && spring.alpha.is_none() && !spring.rigid {
            spring.stiffness = Some(physics.stiffness);
        }
        let plane = config.scene.plane;
        // Reduced units: everything below reads SI.
        let c = &in_si(&v, &config, &physics)?;
        let wall = c.scene.wall.unwrap_or(plane != Plane::Top);
        if wall && plane == Plane::Top {
            return Err(v.invalid(
                "scene.wall",
                "the top view holds z = 0 and has no slope contact; use plane = \"side\" or \"3d\"".into(),
            ));
        }
        let (mobility, integrator) = methods(&v, c, wall)?;
        let far_field = checks::far_field(&v, c)?;
        check_run(&v, c)?;
        let mut warnings = vec![];
        if c.particles.density < c.fluid.density {
            warnings.push(format!(
                "{}: particles.density = {} is below fluid.density = {}: the spheres will rise",
                source.display(),
                c.particles.density,
                c.fluid.density
            ));
        }
        let initial = match given {
            Some(g) => given_state(&v, g, plane, wall)?,
            None => initial_state(&v, &c.initial, plane, wall, base, c.units.reduced)?,
        };
        let a_min = initial.radius.iter().cloned().fold(f64::INFINITY, f64::min);
        let inertia = dynamics::inertia(&v, c, &physics, integrator)?;
        let initial_velocity = match inertia {
            None => vec![],
            Some(_) => {
                let a = c.initial.radius;
                dynamics::velocities(c, base, &initial, physics.stokes_speed(plane, a))?
            }
        };
        let default_step = match &inertia {
            None => 0.1 * physics.contact_time(a_min),
            Some(i) => i.safe_step(&physics, a_min),
        };
        let settings = Settings {
            dt: c.integrator.dt.unwrap_or(default_step),
            tolerance: c.integrator.tolerance,
        };
        let output_interval = c.run.output_interval.unwrap_or(c.run.t_end / 100.0);
        if !integrator.adaptive() {
            warnings.extend(check_fixed_step(&v, settings.dt, c.run.t_end, output_interval)?);
        }
        Ok(Scene {
            source: source.to_path_buf(),
            base: base.to_path_buf(),
            physics,
            plane,
            wall,
            mobility,
            far_field,
            initial,
            integrator,
            settings,
            rigid: c.contact.rigid,
            inertia,
            initial_velocity,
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

    /// The density of the moving mass (kg/m^3): the inertia's, else the
    /// particle's (what LAMMPS's data files give the spheres).
    pub fn mass_density(&self) -> f64 {
        self.inertia.map_or(self.physics.particle_density, |i| i.mass_density)
    }

    /// Each sphere's initial velocity, with inertia.
    pub fn initial_velocities(&self) -> Option<Vec<[f64; 3]>> {
        let n = self.initial.len();
        self.inertia.is_some().then(|| {
            (0..n)
                .map(|i| crate::state::expand(self.initial.plane, &self.initial_velocity, n, i))
                .collect()
        })
    }

    /// A random starter's shape and size (SI) and its area fraction (the
    /// spheres' cross-sections over its area; volume fraction for the 3D
    /// wedge); `None` for a particle file.
    pub fn starter(&self) -> Option<(String, f64)> {
        let i = &self.config.initial;
        let k = if self.config.units.reduced { i.radius } else { 1.0 };
        let shape = i.random()?.shape.scaled(k);
        Some((shape.describe(), shape.fraction(&self.initial.radius)))
    }

    /// Largest overlap of the initial configuration, in radii.
    pub fn initial_overlap(&self) -> f64 {
        let (radius, coords) = (&self.initial.radius, &self.initial.coords);
        if !coords.iter().all(|c| c.is_finite()) {
            return f64::INFINITY;
        }
        let mut neighbours = crate::neighbours::Neighbours::new(self.plane.dims(), radius);
        let pairs = neighbours.touching(radius, coords);
        crate::forces::ForceField::new(&self.physics, self.plane, self.wall, radius).max_overlap(radius, coords, pairs)
    }
}

/// Refuses a random starter asked to fill more than random placement
/// reaches (`sizes`: the mixture's mean section over a small sphere's), or
/// a 3D one off the slope.
fn crowding(v: &Validator, r: &Random, a: f64, sizes: f64, wall: bool) -> Result<()> {
    let kind = r.shape.name();
    let (n, poly) = (r.count, r.polydispersity);
    // Random placement without contact jams near an area fraction of 0.55
    // (random sequential addition of disks: 0.547; of balls, a volume
    // fraction of 0.38); a count that would fill far more is refused now,
    // not after the placement has tried for minutes. The mean section (or
    // volume) of radii uniform in a (1 +- poly):
    let (fraction, crowded, verb, what, jams) = if r.shape.solid() {
        let sizes = r.mixture.map_or(1.0, |m| {
            1.0 - m.large_fraction + m.large_fraction * m.size_ratio.powi(3)
        });
        let mean = n as f64 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) * (1.0 + poly * poly) * sizes;
        (mean / r.shape.area(), CROWDED_SOLID, "fill", "volume", 0.38)
    } else {
        let mean = n as f64 * std::f64::consts::PI * a * a * (1.0 + poly * poly / 3.0) * sizes;
        (mean / r.shape.area(), CROWDED, "cover", "area", 0.55)
    };
    if fraction > crowded {
        return Err(v.invalid(
            "initial.count",
            format!(
                "{n} spheres of radius {a:e} m would {verb} {fraction:.2} of the {kind} starter's {what}; random placement without contact jams near {jams}: give fewer spheres or a larger starter"
            ),
        ));
    }
    if r.shape.solid() && !wall {
        return Err(v.invalid(
            "scene.wall",
            format!("the {kind} starter rests on the slope: needs scene.wall = true"),
        ));
    }
    Ok(())
}

/// `text` as a scene's configuration; `source` names it in errors.
fn parse(text: &str, source: &Path) -> Result<SceneConfig> {
    toml::from_str(text).map_err(|e| Error::Parse {
        path: source.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// Positions and radii handed over in memory (SI).
type Given = (Vec<[f64; 3]>, Vec<f64>);

/// The state of spheres given in memory, checked as a particle file's rows
/// are; `positions` and `radii` name them, a sphere by its index.
fn given_state(v: &Validator, (positions, radius): Given, plane: Plane, wall: bool) -> Result<State> {
    if positions.len() != radius.len() {
        return Err(v.invalid(
            "radii",
            format!("{} radii for {} positions", radius.len(), positions.len()),
        ));
    }
    if radius.is_empty() {
        return Err(v.invalid("positions", "no spheres given".into()));
    }
    for (i, (p, a)) in positions.iter().zip(&radius).enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(v.invalid("positions", format!("sphere {i}: {p:?} is not finite")));
        }
        if !(a.is_finite() && *a > 0.0) {
            return Err(v.invalid("radii", format!("sphere {i}: must be positive and finite, got {a}")));
        }
    }
    check_positions(v.path, plane, wall, &positions).map_err(|e| match e {
        Error::Row { row, message, .. } => v.invalid("positions", format!("sphere {}: {message}", row - 2)),
        other => other,
    })?;
    Ok(State::from_positions(plane, &positions, radius))
}

/// The initial state `c` describes (sizes in SI; a particle file's
/// positions and radii in radii when `reduced`).
fn initial_state(
    v: &Validator,
    c: &InitialConfig,
    plane: Plane,
    wall: bool,
    base: &Path,
    reduced: bool,
) -> Result<State> {
    let r = match &c.starter {
        Starter::File { path } => {
            let path = base.join(path);
            // A file that cannot be read is named with the scene and key
            // that point to it; its content errors name its rows.
            let (mut positions, mut radius) = particles::read(&path).map_err(|e| match e {
                Error::Io { err, .. } => v.invalid("initial.path", format!("{}: {err}", path.display())),
                other => other,
            })?;
            if reduced {
                positions.iter_mut().flatten().for_each(|x| *x *= c.radius);
                radius.iter_mut().for_each(|r| *r *= c.radius);
            }
            check_positions(&path, plane, wall, &positions)?;
            return Ok(State::from_positions(plane, &positions, radius));
        }
        Starter::Random(r) => r,
    };
    let kind = r.shape.name();
    let (needs, what) = r.shape.plane();
    if plane != needs {
        return Err(v.invalid(
            "initial.kind",
            format!("the {kind} starter is {what}: needs scene.plane = \"{}\"", needs.name()),
        ));
    }
    if r.count == 0 {
        return Err(v.invalid("initial.count", "must be at least 1".into()));
    }
    v.non_negative("initial.polydispersity", r.polydispersity)?;
    if r.polydispersity >= 1.0 {
        return Err(v.invalid(
            "initial.polydispersity",
            format!("must be below 1, got {}", r.polydispersity),
        ));
    }
    for (key, size) in r.shape.sizes() {
        v.positive(&format!("initial.{key}"), size)?;
    }
    // The mean section over a (1 +- poly) times one or the other size.
    let mut sizes = 1.0;
    if let Some(m) = r.mixture {
        v.finite("initial.size_ratio", m.size_ratio)?;
        if m.size_ratio <= 1.0 {
            return Err(v.invalid(
                "initial.size_ratio",
                format!(
                    "the large spheres' radius over the small ones' must exceed 1, got {}",
                    m.size_ratio
                ),
            ));
        }
        if !(m.large_fraction > 0.0 && m.large_fraction < 1.0) {
            return Err(v.invalid(
                "initial.large_fraction",
                format!(
                    "the number fraction of large spheres must lie in (0, 1), got {}",
                    m.large_fraction
                ),
            ));
        }
        sizes = 1.0 - m.large_fraction + m.large_fraction * m.size_ratio * m.size_ratio;
    }
    let a = c.radius;
    crowding(v, r, a, sizes, wall)?;
    let (positions, radius) = r.shape.place(r, a).map_err(|m| v.invalid("initial.count", m))?;
    Ok(State::from_positions(plane, &positions, radius))
}
