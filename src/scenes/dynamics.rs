//! `[dynamics]`: particle inertia, checked against the rest of the scene,
//! and the spheres' initial velocities.

use super::checks::Validator;
use super::initial::Starter;
use super::SceneConfig;
use crate::error::Result;
use crate::integrators::{Spec, REGISTRY};
use crate::io::particles;
use crate::mobility::MobilityKind;
use crate::physics::{gamma_n_for, Inertia, Physics};
use crate::state::State;
use std::path::Path;

/// The restitution of two spheres of `initial.radius` when neither
/// `dynamics.gamma_n` nor `dynamics.restitution` is given.
pub const DEFAULT_RESTITUTION: f64 = 0.5;

/// The scene's inertia (`None`: overdamped), from its configuration in SI,
/// and whether the integrator takes the dynamics chosen.
pub(super) fn inertia(v: &Validator, c: &SceneConfig, physics: &Physics, integrator: &Spec) -> Result<Option<Inertia>> {
    let d = &c.dynamics;
    check_integrator(v, c, integrator)?;
    if !d.inertia {
        return Ok(None);
    }
    if c.contact.rigid {
        return Err(v.invalid(
            "contact.rigid",
            "hard spheres are overdamped only: give the contacts a spring with dynamics.inertia".into(),
        ));
    }
    if !d.drag && c.hydrodynamics.mobility != MobilityKind::StokesDrag {
        return Err(v.invalid(
            "dynamics.drag",
            format!(
                "without drag the spheres feel no fluid: set hydrodynamics.mobility = \"stokes-drag\" (not \"{}\")",
                c.hydrodynamics.mobility.name()
            ),
        ));
    }
    let mass_density = mass_density(v, c, physics)?;
    let a = c.initial.radius;
    let m_pair = 0.5 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) * mass_density;
    Ok(Some(Inertia {
        mass_density,
        drag: d.drag,
        gamma_n: gamma_n(v, c, physics, m_pair)?,
        slope_dashpot: d.slope_dashpot,
        form: d.form,
    }))
}

/// Whether the integrator steps the dynamics chosen, and no `[dynamics]`
/// key is set without `dynamics.inertia`.
fn check_integrator(v: &Validator, c: &SceneConfig, integrator: &Spec) -> Result<()> {
    let d = &c.dynamics;
    let takes = |inertial: bool| -> String {
        let names: Vec<&str> = REGISTRY
            .iter()
            .filter(|s| if inertial { s.inertial() } else { s.overdamped() })
            .map(|s| s.name)
            .collect();
        names.join(", ")
    };
    if !d.inertia {
        if !d.is_overdamped() {
            return Err(v.invalid(
                "dynamics.inertia",
                "the [dynamics] keys describe particle inertia: set dynamics.inertia = true, or remove them".into(),
            ));
        }
        if !integrator.overdamped() {
            return Err(v.invalid(
                "integrator.kind",
                format!(
                    "`{}` steps spheres with inertia: set dynamics.inertia = true, or use one of {}",
                    integrator.name,
                    takes(false)
                ),
            ));
        }
    } else if !integrator.inertial() {
        return Err(v.invalid(
            "integrator.kind",
            format!(
                "`{}` steps the overdamped model only; with dynamics.inertia use one of {}",
                integrator.name,
                takes(true)
            ),
        ));
    }
    Ok(())
}

/// The moving mass per volume: set by `dynamics.stokes`, else the
/// particle's density, with half the fluid's under `dynamics.added_mass`.
fn mass_density(v: &Validator, c: &SceneConfig, physics: &Physics) -> Result<f64> {
    let d = &c.dynamics;
    match d.stokes {
        Some(_) if d.added_mass => Err(v.invalid(
            "dynamics.stokes",
            "the Stokes number sets the whole moving mass: give it or dynamics.added_mass, not both".into(),
        )),
        Some(_) if !d.drag => Err(v.invalid(
            "dynamics.stokes",
            "a Stokes number needs the drag: remove it or dynamics.drag = false".into(),
        )),
        Some(st) => {
            v.positive("dynamics.stokes", st)?;
            let rho = physics.density_for_stokes(c.scene.plane, c.initial.radius, st);
            v.positive("dynamics.stokes", rho).map_err(|_| {
                v.invalid(
                    "dynamics.stokes",
                    "needs gravity and a density difference: the flow time a/U0 is not finite".into(),
                )
            })?;
            Ok(rho)
        }
        None => Ok(physics.particle_density + if d.added_mass { 0.5 * physics.fluid_density } else { 0.0 }),
    }
}

/// The contact dashpot per unit effective mass (1/s): given, or the one
/// that gives two spheres of effective mass `m_pair` the restitution asked.
fn gamma_n(v: &Validator, c: &SceneConfig, physics: &Physics, m_pair: f64) -> Result<f64> {
    let d = &c.dynamics;
    match (d.gamma_n, d.restitution) {
        (Some(_), Some(_)) => Err(v.invalid(
            "dynamics.restitution",
            "give dynamics.gamma_n or dynamics.restitution, not both".into(),
        )),
        (Some(g), None) => {
            v.non_negative("dynamics.gamma_n", g)?;
            Ok(g)
        }
        (None, e) => {
            let e = e.unwrap_or(DEFAULT_RESTITUTION);
            if !(e > 0.0 && e <= 1.0) {
                return Err(v.invalid("dynamics.restitution", format!("must lie in (0, 1], got {e}")));
            }
            Ok(gamma_n_for(e, physics.stiffness, m_pair))
        }
    }
}

/// The initial velocities, packed: a particle file's `vx,vy,vz` columns
/// (in U0 when `reduced`, with `speed` the U0 of `initial.radius`), else rest.
pub(super) fn velocities(c: &SceneConfig, base: &Path, initial: &State, speed: f64) -> Result<Vec<f64>> {
    let mut packed = vec![0.0; initial.coords.len()];
    let Starter::File { path } = &c.initial.starter else {
        return Ok(packed);
    };
    let path = base.join(path);
    let Some(mut rows) = particles::velocities(&path, initial.plane)? else {
        return Ok(packed);
    };
    if c.units.reduced {
        rows.iter_mut().flatten().for_each(|x| *x *= speed);
    }
    packed.copy_from_slice(&State::from_positions(initial.plane, &rows, initial.radius.clone()).coords);
    Ok(packed)
}
