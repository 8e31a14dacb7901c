//! Helpers shared by the acceptance tests.
#![allow(dead_code)]

pub mod piles;

use nadare::integrators::{self, Integrator, Settings, Spec};
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::state::Plane;
use nadare::system::System;

/// A system and its packed coordinates from full 3D positions. The tests
/// start from deliberately deep overlaps, so the fault limit is one radius.
pub fn system(
    physics: Physics,
    plane: Plane,
    wall: bool,
    kind: MobilityKind,
    positions: &[[f64; 3]],
    radius: &[f64],
) -> (System, Vec<f64>) {
    let (sys, coords) = System::at(physics, plane, wall, kind, positions, radius);
    (sys.with_overlap_limit(1.0), coords)
}

/// Physics with gravity switched off (pure contact relaxation).
pub fn no_gravity() -> Physics {
    Physics {
        g: 0.0,
        ..Physics::default()
    }
}

pub fn integrator(name: &str, dt: f64, tolerance: f64) -> Box<dyn Integrator> {
    (integrators::find(name).expect("registered").build)(&Settings { dt, tolerance })
}

/// Advances to `t_end` exactly, calling `each` after every accepted step.
pub fn integrate(
    sys: &mut System,
    y: &mut [f64],
    integ: &mut dyn Integrator,
    t_end: f64,
    each: impl FnMut(&mut System, &[f64]),
) {
    integrate_at_most(sys, y, integ, t_end, 5_000_000, each)
}

/// As [`integrate`], panicking after `max_steps` steps: a broken model can
/// shrink an adaptive step without end, and a test must fail, not hang.
pub fn integrate_at_most(
    sys: &mut System,
    y: &mut [f64],
    integ: &mut dyn Integrator,
    t_end: f64,
    max_steps: usize,
    mut each: impl FnMut(&mut System, &[f64]),
) {
    let mut t = 0.0;
    let mut steps = 0;
    while t_end - t > 1e-12 * t_end {
        let h = integ.advance(sys, y, t_end - t).expect("step");
        // A step must move time on and not past the end: a broken one
        // fails here at once instead of running to the step cap.
        assert!(
            h > 0.0 && h <= (t_end - t) * (1.0 + 1e-12),
            "a step of {h:e} with {:e} to go",
            t_end - t
        );
        t += h;
        steps += 1;
        assert!(steps <= max_steps, "{steps} steps and only at t = {t:e} of {t_end:e}");
        each(sys, y);
    }
}

/// Elastic energy of a packed configuration.
pub fn energy(sys: &mut System, y: &[f64]) -> f64 {
    let mut f = vec![0.0; y.len()];
    sys.forces(y, &mut f).elastic_energy
}

pub fn rel_err(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

/// An integrator from its spec (registered or not).
pub fn build(spec: &Spec, dt: f64, tolerance: f64) -> Box<dyn Integrator> {
    (spec.build)(&Settings { dt, tolerance })
}
