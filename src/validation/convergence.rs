//! Problems with closed-form solutions, and convergence studies of the
//! integrators on them.

use super::{Bound, Case};
use crate::integrators::{Problem, Settings, Spec};
use crate::mobility::MobilityKind;
use crate::physics::{Inertia, Physics};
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

/// The paper's 1 mm sphere with its mass (rho_p = 20 kg/m^3, St = 550 in
/// the side view's units), and the slope's dashpot at `gamma_n` (1/s).
fn massive(gamma_n: f64) -> Inertia {
    Inertia {
        mass_density: Physics::default().particle_density,
        drag: true,
        gamma_n,
        slope_dashpot: true,
        form: crate::physics::DragForm::Resistance,
    }
}

/// One sphere with inertia falls from rest (3D, no slope, Stokes drag):
/// v = U0 (1 - exp(-t / tau)) along gravity, tau = m / (6 pi mu a).
pub fn settling_sphere() -> Exact {
    let p = Physics::default();
    let a: f64 = 1e-3;
    // From the raw constants, not nadare's helpers.
    let m = 4.0 / 3.0 * PI * a.powi(3) * p.particle_density;
    let w = 4.0 / 3.0 * PI * a.powi(3) * p.g * (p.particle_density - p.fluid_density);
    let g = 6.0 * PI * p.viscosity * a;
    let (tau, u0, th) = (m / g, w / g, p.slope_deg.to_radians());
    let (system, x0) = System::at(p, Plane::ThreeD, false, MobilityKind::StokesDrag, &[[0.0; 3]], &[a]);
    let dir = [0.0, -th.sin(), -th.cos()];
    Exact {
        name: "settling sphere",
        system: system.with_inertia(Some(massive(0.0))),
        y0: [x0, vec![0.0; 3]].concat(),
        t_end: tau,
        exact: Box::new(move |t| {
            let s = u0 * (t - tau * (1.0 - (-t / tau).exp()));
            let v = u0 * (1.0 - (-t / tau).exp());
            let mut y: Vec<f64> = dir.iter().map(|d| d * s).collect();
            y.extend(dir.iter().map(|d| d * v));
            y
        }),
    }
}

/// One sphere with inertia pressed into the slope (3D, wall, RPY, which
/// for one sphere is its Stokes drag): from rest at z0 its height rings
/// down about z_eq = a - W cos(theta) / k, w'' + c w' + (k / m) w = 0 with
/// c = 6 pi mu a / m + gamma_n, while it slides from rest toward its
/// Stokes speed. One contact period.
pub fn ringing_sphere() -> Exact {
    let p = Physics::default();
    let a: f64 = 1e-3;
    let gamma_n = 2000.0;
    let m = 4.0 / 3.0 * PI * a.powi(3) * p.particle_density;
    let w = 4.0 / 3.0 * PI * a.powi(3) * p.g * (p.particle_density - p.fluid_density);
    let g = 6.0 * PI * p.viscosity * a;
    let th = p.slope_deg.to_radians();
    let (tau, slide) = (m / g, w * th.sin() / g);
    let z_eq = a - w * th.cos() / p.stiffness;
    let w0 = 0.3 * (a - z_eq);
    let c = g / m + gamma_n;
    let omega = (p.stiffness / m - 0.25 * c * c).sqrt();
    let (system, x0) = System::at(
        p,
        Plane::ThreeD,
        true,
        MobilityKind::Rpy,
        &[[0.0, 0.0, z_eq + w0]],
        &[a],
    );
    Exact {
        name: "ringing sphere",
        system: system.with_inertia(Some(massive(gamma_n))),
        y0: [x0, vec![0.0; 3]].concat(),
        t_end: 2.0 * PI / omega,
        exact: Box::new(move |t| {
            let decay = (-0.5 * c * t).exp();
            let (s, co) = (omega * t).sin_cos();
            let z = z_eq + w0 * decay * (co + 0.5 * c / omega * s);
            let vz = -w0 * decay * (omega + 0.25 * c * c / omega) * s;
            let e = (-t / tau).exp();
            vec![0.0, -slide * (t - tau * (1.0 - e)), z, 0.0, -slide * (1.0 - e), vz]
        }),
    }
}

/// The order studies' problems with inertia. (On the settling sphere the
/// forcing is constant, so `exponential` is exact there: a check of its
/// own, not an order study.)
pub const INERTIAL_PROBLEMS: [fn() -> Exact; 1] = [ringing_sphere];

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
/// `mts`, a single outer step. On the separating pair, or for an
/// integrator of inertia only the ringing sphere.
pub fn tolerance_study(spec: &'static Spec, tolerances: &[f64]) -> Vec<f64> {
    let problem = if spec.overdamped() {
        separating_pair
    } else {
        ringing_sphere
    };
    tolerances
        .iter()
        .map(|&tol| {
            let p = problem();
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
