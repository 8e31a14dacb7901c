//! Problems with closed-form solutions, and convergence studies of the
//! integrators on them.

use super::{Bound, Case};
use crate::integrators::{Problem, Settings, Spec};
use crate::mobility::MobilityKind;
use crate::physics::Physics;
use crate::state::Plane;
use crate::system::System;
use std::f64::consts::PI;

/// A system, its start, its end time, and the exact state at any time.
pub struct Exact {
    pub name: &'static str,
    pub system: System,
    pub y0: Vec<f64>,
    pub t_end: f64,
    pub exact: Box<dyn Fn(f64) -> Vec<f64>>,
}

/// Two overlapping spheres (no gravity, Stokes drag) separate with the
/// overlap decaying as exp(-k (1/g1 + 1/g2) t).
pub fn separating_pair() -> Exact {
    let p = Physics {
        g: 0.0,
        ..Physics::default()
    };
    let (a1, a2) = (1.0e-3, 0.8e-3);
    let d0 = 0.2e-3;
    // Stokes drag 6 pi mu a from the raw constants, not nadare's helpers.
    let (g1, g2) = (6.0 * PI * p.viscosity * a1, 6.0 * PI * p.viscosity * a2);
    let lambda = p.stiffness * (1.0 / g1 + 1.0 / g2);
    let x2 = a1 + a2 - d0;
    let (system, y0) = System::at(
        p,
        Plane::Top,
        false,
        MobilityKind::StokesDrag,
        &[[0.0; 3], [x2, 0.0, 0.0]],
        &[a1, a2],
    );
    let k = p.stiffness;
    Exact {
        name: "separating pair",
        system: system.with_overlap_limit(1.0),
        y0,
        t_end: 2.0 / lambda,
        exact: Box::new(move |t| {
            let moved = d0 / lambda * (1.0 - (-lambda * t).exp());
            vec![-k / g1 * moved, x2 + k / g2 * moved, 0.0, 0.0]
        }),
    }
}

/// One sphere on the slope (3D, wall): it slides at the Stokes speed while
/// its height relaxes exponentially to z_eq = a - F_g cos(theta) / k.
pub fn sphere_on_the_slope() -> Exact {
    let p = Physics::default();
    let a: f64 = 1e-3;
    // Buoyant weight and drag from the raw constants, not nadare's helpers.
    let w = 4.0 / 3.0 * PI * a.powi(3) * p.g * (p.particle_density - p.fluid_density);
    let (g, th) = (6.0 * PI * p.viscosity * a, p.slope_deg.to_radians());
    let z_eq = a - w * th.cos() / p.stiffness;
    let z0 = 0.9 * a;
    let (system, y0) = System::at(p, Plane::ThreeD, true, MobilityKind::Rpy, &[[0.0, 0.0, z0]], &[a]);
    let rate = p.stiffness / g;
    Exact {
        name: "sphere on the slope",
        system,
        y0,
        t_end: 2.0 / rate,
        exact: Box::new(move |t| vec![0.0, -w * th.sin() / g * t, z_eq + (z0 - z_eq) * (-rate * t).exp()]),
    }
}

pub const PROBLEMS: [fn() -> Exact; 2] = [separating_pair, sphere_on_the_slope];

/// Largest error at t_end over spheres, in radii, with every step at most
/// `dt` (an adaptive integrator given an infinite tolerance takes exactly
/// those steps).
pub fn error_at_end(mut prob: Exact, spec: &Spec, settings: Settings, dt: f64) -> f64 {
    let mut integ = (spec.build)(&settings);
    let mut y = prob.y0.clone();
    let mut t = 0.0;
    while prob.t_end - t > 1e-12 * prob.t_end {
        match integ.advance(&mut prob.system, &mut y, dt.min(prob.t_end - t)) {
            Ok(h) => t += h,
            Err(_) => return f64::INFINITY,
        }
    }
    let want = (prob.exact)(prob.t_end);
    let diff: Vec<f64> = y.iter().zip(&want).map(|(a, b)| a - b).collect();
    prob.system.error_norm(&diff)
}

/// Errors at t_end for steps t_end / 2^k, and the order fitted between the
/// two finest.
#[derive(Debug, Clone)]
pub struct Study {
    pub integrator: &'static str,
    pub problem: &'static str,
    pub dt: Vec<f64>,
    pub error: Vec<f64>,
    pub order: f64,
}

pub fn order_study(spec: &'static Spec, problem: fn() -> Exact, steps: &[f64]) -> Study {
    let (t_end, name) = {
        let p = problem();
        (p.t_end, p.name)
    };
    let dt: Vec<f64> = steps.iter().map(|s| t_end / s).collect();
    let error: Vec<f64> = dt
        .iter()
        .map(|&h| {
            error_at_end(
                problem(),
                spec,
                Settings {
                    dt: h,
                    tolerance: f64::INFINITY,
                },
                h,
            )
        })
        .collect();
    let n = error.len();
    let order = (error[n - 2] / error[n - 1]).ln() / (dt[n - 2] / dt[n - 1]).ln();
    Study {
        integrator: spec.name,
        problem: name,
        dt,
        error,
        order,
    }
}

/// The observed order against the declared one.
pub fn order_case(study: &Study, declared: u32) -> Case {
    Case {
        id: format!("order/{}/{}", study.integrator, study.problem.replace(' ', "-")),
        checks: format!(
            "observed convergence order of `{}` by step halving on the {}",
            study.integrator, study.problem
        ),
        truth: "closed-form solution".into(),
        measured: study.order,
        unit: "order",
        bound: Bound::Within {
            target: declared as f64,
            tolerance: 0.1,
        },
    }
}

/// Error at t_end of an adaptive integrator for each tolerance, free steps:
/// `dt` is t_end, the first trial step (rejected down at once) or, for
/// `mts`, a single outer step.
pub fn tolerance_study(spec: &'static Spec, tolerances: &[f64]) -> Vec<f64> {
    tolerances
        .iter()
        .map(|&tol| {
            let p = separating_pair();
            let first = p.t_end;
            error_at_end(
                p,
                spec,
                Settings {
                    dt: first,
                    tolerance: tol,
                },
                f64::INFINITY,
            )
        })
        .collect()
}

/// Slope of log(error) against log(tolerance), between the extremes.
pub fn tolerance_slope(tolerances: &[f64], errors: &[f64]) -> f64 {
    let n = errors.len() - 1;
    (errors[0] / errors[n]).log10() / (tolerances[0] / tolerances[n]).log10()
}
