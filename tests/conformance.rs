//! The integrator conformance suite: one template, run for every
//! integrator. An integrator may drive `run` only if it is in the registry,
//! and the registry test below fails for any registered integrator that has
//! no `#[case]` line here. Adding one: a file in `src/integrators/`, its spec
//! in `REGISTRY`, and one `#[case]` line.

mod common;
use common::*;
use nadare::driver::Simulation;
use nadare::integrators::{self, Integrator, Settings, REGISTRY};
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::scenes::Scene;
use nadare::state::Plane;
use nadare::system::System;
use rstest::rstest;
use rstest_reuse::{self, *};
use std::path::Path;

#[template]
#[rstest]
#[case::euler("euler")]
#[case::heun("heun")]
#[case::adaptive("adaptive")]
fn every_integrator(#[case] name: &str) {}

#[test]
fn every_registered_integrator_has_a_case_in_this_suite() {
    let me = include_str!("conformance.rs");
    for spec in REGISTRY {
        let line = format!("#[case::{0}(\"{0}\")]", spec.name);
        assert!(
            me.contains(&line),
            "`{}` is registered but has no `{line}` line in tests/conformance.rs",
            spec.name
        );
    }
}

/// A problem with a closed-form solution: a system, its start, its end
/// time, and the exact packed state at any time.
struct Exact {
    sys: System,
    y0: Vec<f64>,
    t_end: f64,
    exact: Box<dyn Fn(f64) -> Vec<f64>>,
}

/// Two overlapping spheres (no gravity, Stokes drag) separate with the
/// overlap decaying as exp(-k (1/g1 + 1/g2) t).
fn separating_pair() -> Exact {
    let p = no_gravity();
    let (a1, a2) = (1.0e-3, 0.8e-3);
    let d0 = 0.2e-3;
    let (g1, g2) = (p.drag(a1), p.drag(a2));
    let lambda = p.stiffness * (1.0 / g1 + 1.0 / g2);
    let x2 = a1 + a2 - d0;
    let (sys, y0) = system(
        p,
        Plane::Top,
        false,
        MobilityKind::StokesDrag,
        &[[0.0; 3], [x2, 0.0, 0.0]],
        &[a1, a2],
    );
    let k = p.stiffness;
    Exact {
        sys,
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
fn sphere_settling_on_the_slope() -> Exact {
    let p = Physics::default();
    let a = 1e-3;
    let (w, g, th) = (p.buoyant_weight(a), p.drag(a), p.slope_deg.to_radians());
    let z_eq = a - w * th.cos() / p.stiffness;
    let z0 = 0.9 * a;
    let (sys, y0) = system(p, Plane::ThreeD, true, MobilityKind::Rpy, &[[0.0, 0.0, z0]], &[a]);
    let rate = p.stiffness / g;
    Exact {
        sys,
        y0,
        t_end: 2.0 / rate,
        exact: Box::new(move |t| vec![0.0, -w * th.sin() / g * t, z_eq + (z0 - z_eq) * (-rate * t).exp()]),
    }
}

/// Largest error at t_end over spheres, in radii, stepping with at most `dt`.
fn error_at_end(mut prob: Exact, integ: &mut dyn Integrator, dt: f64) -> f64 {
    let mut y = prob.y0.clone();
    let mut t = 0.0;
    while prob.t_end - t > 1e-12 * prob.t_end {
        t += integ.advance(&mut prob.sys, &mut y, dt.min(prob.t_end - t)).unwrap();
    }
    let want = (prob.exact)(prob.t_end);
    let diff: Vec<f64> = y.iter().zip(&want).map(|(a, b)| a - b).collect();
    nadare::integrators::Problem::error_norm(&prob.sys, &diff)
}

/// Observed order by step halving, with every step capped at dt (an
/// adaptive integrator given an infinite tolerance takes exactly those).
#[apply(every_integrator)]
fn observed_order_is_the_declared_order(#[case] name: &str) {
    let spec = integrators::find(name).unwrap();
    for problem in [separating_pair as fn() -> Exact, sphere_settling_on_the_slope] {
        let t_end = problem().t_end;
        let errors: Vec<f64> = [16.0, 32.0, 64.0]
            .iter()
            .map(|steps| {
                let dt = t_end / steps;
                let mut integ = (spec.build)(&Settings {
                    dt,
                    tolerance: f64::INFINITY,
                });
                error_at_end(problem(), integ.as_mut(), dt)
            })
            .collect();
        let order = (errors[1] / errors[2]).log2();
        assert!(
            (order - spec.order as f64).abs() <= 0.1,
            "{name}: observed order {order:.3}, declared {} (errors {errors:?})",
            spec.order
        );
    }
}

/// An adaptive integrator's error follows its tolerance.
#[apply(every_integrator)]
fn adaptive_error_scales_with_tolerance(#[case] name: &str) {
    let spec = integrators::find(name).unwrap();
    if !spec.adaptive {
        return;
    }
    let tolerances = [1e-4, 1e-5, 1e-6, 1e-7];
    let mut errors = vec![];
    for tol in tolerances {
        let prob = separating_pair();
        let mut integ = (spec.build)(&Settings {
            dt: prob.t_end / 1000.0,
            tolerance: tol,
        });
        let e = error_at_end(prob, integ.as_mut(), f64::INFINITY);
        assert!(e <= 10.0 * tol, "{name}: error {e:e} at tolerance {tol:e}");
        errors.push(e);
    }
    let slope = (errors[0] / errors[3]).log10() / (tolerances[0] / tolerances[3]).log10();
    assert!(
        (0.6..=1.4).contains(&slope),
        "{name}: error ~ tol^{slope:.2} (errors {errors:?})"
    );
}

#[apply(every_integrator)]
fn elastic_energy_is_monotone(#[case] name: &str) {
    let p = no_gravity();
    let a = 1e-3;
    let pos: Vec<[f64; 3]> = (0..8)
        .map(|k| {
            [
                1.9 * a * (k % 2) as f64,
                1.9 * a * ((k / 2) % 2) as f64,
                1.9 * a * (k / 4) as f64,
            ]
        })
        .collect();
    let radius: Vec<f64> = (0..8).map(|k| a * (0.95 + 0.015 * k as f64)).collect();
    let (mut sys, mut y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
    let e0 = energy(&mut sys, &y);
    let tau = p.contact_time(a);
    let mut integ = integrator(name, 0.1 * tau, 1e-6);
    let mut last = e0;
    integrate(&mut sys, &mut y, integ.as_mut(), 50.0 * tau, |sys, y| {
        let e = energy(sys, y);
        assert!(e <= last, "{name}: energy rose from {last:e} to {e:e}");
        last = e;
    });
    assert!(last < 1e-3 * e0, "{name}: E/E0 = {:e}", last / e0);
}

/// A small avalanche with gravity, contacts and RPY: 200 spheres, so the
/// pair sum splits across threads.
fn avalanche(name: &str) -> Scene {
    let text = format!(
        "[initial]\nkind = \"circle\"\ncount = 200\ndisk_radius = 0.022\n[integrator]\nkind = \"{name}\"\n[run]\nt_end = 2e-6\n"
    );
    Scene::from_toml(&text, Path::new("conformance"), Path::new(".")).unwrap()
}

fn run_to_end(scene: &Scene) -> (Vec<f64>, nadare::integrators::Stats) {
    let mut sim = Simulation::new(scene);
    sim.advance_to(scene.t_end).unwrap();
    let stats = sim.stats();
    (sim.coords, stats)
}

#[apply(every_integrator)]
fn two_runs_are_identical(#[case] name: &str) {
    let scene = avalanche(name);
    let (a, sa) = run_to_end(&scene);
    let (b, sb) = run_to_end(&scene);
    assert!(sa.steps >= 3, "{name}: {sa:?}");
    assert_eq!(sa, sb);
    assert!(
        a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
        "{name}: runs differ"
    );
}

#[apply(every_integrator)]
fn one_and_two_threads_are_identical(#[case] name: &str) {
    let scene = avalanche(name);
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_to_end(&scene))
    };
    let (a, sa) = on(1);
    let (b, sb) = on(2);
    assert_eq!(sa, sb);
    assert!(
        a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
        "{name}: 1 and 2 threads differ"
    );
}
