//! Helpers shared by the acceptance tests.
#![allow(dead_code)]

pub mod piles;
pub mod source;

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

/// Runs `check` for every registered integrator that `takes`, naming the
/// one that fails.
pub fn for_every_that(takes: fn(&Spec) -> bool, check: impl Fn(&'static Spec)) {
    for spec in integrators::REGISTRY.iter().filter(|s| takes(s)) {
        let done = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(spec)));
        if let Err(e) = done {
            let what = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{}: {what}", spec.name);
        }
    }
}

/// Observed order by step halving on each closed-form problem, with every
/// step capped at dt (an adaptive integrator given an infinite tolerance
/// takes exactly those), against the declared order.
pub fn check_order(spec: &'static Spec, problems: &[fn() -> nadare::validation::convergence::Exact]) {
    for problem in problems {
        let study = nadare::validation::convergence::order_study(spec, *problem, &[64.0, 128.0, 256.0]);
        assert!(
            study.error.iter().all(|e| *e > 0.0 && e.is_finite()),
            "{}: {:?}",
            spec.name,
            study.error
        );
        nadare::validation::convergence::order_case(&study, spec.order).assert();
    }
}

/// An adaptive integrator's error follows its tolerance with the declared
/// exponent; a fixed-step one ignores it (same error, to the bit).
pub fn check_tolerance(spec: &'static Spec) {
    let name = spec.name;
    let tolerances = [1e-4, 1e-5, 1e-6, 1e-7];
    let errors = nadare::validation::convergence::tolerance_study(spec, &tolerances);
    let Some(p) = spec.tolerance_exponent else {
        assert!(errors[0] > 0.0 && errors[0].is_finite(), "{name}: {errors:?}");
        assert!(
            errors.iter().all(|e| e.to_bits() == errors[0].to_bits()),
            "{name} depends on the tolerance: {errors:?}"
        );
        return;
    };
    for (e, tol) in errors.iter().zip(tolerances) {
        assert!(*e <= 10.0 * tol.powf(p), "{name}: error {e:e} at tolerance {tol:e}");
    }
    let slope = nadare::validation::convergence::tolerance_slope(&tolerances, &errors);
    assert!(
        (slope - p).abs() <= 0.4 * p,
        "{name}: error ~ tol^{slope:.2}, declared tol^{p} (errors {errors:?})"
    );
}
