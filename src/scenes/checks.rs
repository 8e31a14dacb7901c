//! The scene's checks: each names the file and the key it refuses.

use super::schema::FarFieldKind;
use super::SceneConfig;
use crate::error::{Error, Result};
use crate::integrators::{self, Spec};
use crate::mobility::{FarField, Mobility, MobilityKind};
use crate::physics::Physics;
use crate::state::Plane;
use std::path::Path;

/// The most steps a fixed-step run may need (1e12: weeks of run time even
/// for a few spheres).
const MAX_FIXED_STEPS: f64 = 1e12;

/// The physical keys: signs, ranges, and one spring (or hard spheres).
pub(super) fn check_physics(v: &Validator, c: &SceneConfig) -> Result<()> {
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
                "hard spheres have no spring: give contact.rigid or contact.stiffness / contact.alpha, not both".into(),
            ));
        }
        let takes: Vec<&str> = integrators::REGISTRY
            .iter()
            .filter(|s| s.hard_spheres)
            .map(|s| s.name)
            .collect();
        if !takes.contains(&c.integrator.kind.as_str()) {
            return Err(v.invalid(
                "contact.rigid",
                format!(
                    "hard spheres need a contact-implicit integrator: integrator.kind = \"{}\", not \"{}\"",
                    takes.join("\" or \""),
                    c.integrator.kind
                ),
            ));
        }
    }
    Ok(())
}

/// The configuration with reduced units turned into SI: the starter's
/// sizes times a, times times the flow time a / U0.
pub(super) fn in_si(v: &Validator, config: &SceneConfig, physics: &Physics) -> Result<SceneConfig> {
    let mut r = config.clone();
    if !config.units.reduced {
        return Ok(r);
    }
    let a = config.initial.radius;
    let flow = a / physics.stokes_speed(config.scene.plane, a);
    if !(flow.is_finite() && flow > 0.0) {
        return Err(v.invalid(
            "units.reduced",
            "needs gravity and a density difference: the flow time a/U0 is not finite".into(),
        ));
    }
    if let Some(random) = r.initial.random_mut() {
        random.shape = random.shape.scaled(a);
    }
    r.run.t_end *= flow;
    r.run.output_interval = r.run.output_interval.map(|t| t * flow);
    r.integrator.dt = r.integrator.dt.map(|t| t * flow);
    r.dynamics.gamma_n = r.dynamics.gamma_n.map(|g| g / flow);
    Ok(r)
}

/// How the pair sum is evaluated, and whether it fits the mobility.
pub(super) fn far_field(v: &Validator, c: &SceneConfig) -> Result<FarField> {
    let h = &c.hydrodynamics;
    let far_field = match (h.far_field, h.accuracy) {
        (FarFieldKind::Direct, Some(_)) => {
            return Err(v.invalid(
                "hydrodynamics.accuracy",
                "the accuracy is the fast multipole method's; set far_field = \"fmm\" or remove it".into(),
            ))
        }
        (FarFieldKind::Direct, None) => FarField::Direct,
        (FarFieldKind::Fmm, accuracy) => FarField::Fmm {
            accuracy: accuracy.unwrap_or(FarField::DEFAULT_ACCURACY),
        },
    };
    Mobility::new(h.mobility, 1.0)
        .with_far_field(far_field)
        .map_err(|e| match e {
            Error::Argument { option, message } => v.invalid(option, message),
            other => other,
        })?;
    Ok(far_field)
}

/// The mobility and the integrator, and whether they fit the scene.
pub(super) fn methods(v: &Validator, c: &SceneConfig, wall: bool) -> Result<(MobilityKind, &'static Spec)> {
    let mobility = c.hydrodynamics.mobility;
    if mobility.needs_wall() && !wall {
        return Err(v.invalid(
            "hydrodynamics.mobility",
            "\"rpy-wall\" is the slope's hydrodynamics and needs the slope: plane = \"side\" or \"3d\" with scene.wall = true".into(),
        ));
    }
    let integrator = integrators::find(&c.integrator.kind).map_err(|e| v.invalid("integrator.kind", e.to_string()))?;
    // The pressed piles are the overdamped model's trap; inertia has its own checks.
    if wall && mobility != MobilityKind::StokesDrag && !integrator.pressed_piles && !c.dynamics.inertia {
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
    Ok((mobility, integrator))
}

/// `[integrator]` and `[run]`: positive steps, tolerances and times.
pub(super) fn check_run(v: &Validator, c: &SceneConfig) -> Result<()> {
    if let Some(dt) = c.integrator.dt {
        v.positive("integrator.dt", dt)?;
    }
    v.positive("integrator.tolerance", c.integrator.tolerance)?;
    v.positive("run.t_end", c.run.t_end)?;
    if let Some(dt) = c.run.output_interval {
        v.positive("run.output_interval", dt)?;
    }
    v.positive("run.max_overlap", c.run.max_overlap)
}

/// A fixed step is taken as given: an error when it cannot finish, a
/// warning when frames cut it.
pub(super) fn check_fixed_step(v: &Validator, dt: f64, t_end: f64, output_interval: f64) -> Result<Option<String>> {
    let steps = t_end / dt;
    if steps > MAX_FIXED_STEPS {
        return Err(v.invalid(
            "integrator.dt",
            format!(
                "dt = {dt:e} s needs {steps:.1e} steps to reach t_end = {t_end:e} s (more than {MAX_FIXED_STEPS:e})"
            ),
        ));
    }
    Ok((dt > output_interval).then(|| {
        format!(
            "{}: integrator.dt = {dt:e} s is longer than run.output_interval = {output_interval:e} s: the steps are cut to the output interval",
            v.path.display()
        )
    }))
}

/// Positions must respect the plane's fixed coordinate and the slope.
pub(super) fn check_positions(path: &Path, plane: Plane, wall: bool, positions: &[[f64; 3]]) -> Result<()> {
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

pub(super) struct Validator<'a> {
    pub(super) path: &'a Path,
}

impl Validator<'_> {
    pub(super) fn invalid(&self, key: &str, message: String) -> Error {
        Error::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            message,
        }
    }
    pub(super) fn finite(&self, key: &str, x: f64) -> Result<()> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be finite, got {x}")))
        }
    }
    pub(super) fn positive(&self, key: &str, x: f64) -> Result<()> {
        self.finite(key, x)?;
        if x > 0.0 {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be positive, got {x}")))
        }
    }
    pub(super) fn non_negative(&self, key: &str, x: f64) -> Result<()> {
        self.finite(key, x)?;
        if x >= 0.0 {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must not be negative, got {x}")))
        }
    }
}
