//! The integrator conformance suite: one template, run for every
//! integrator. An integrator may drive `run` only if it is in the registry,
//! and the registry test below fails for any registered integrator that has
//! no `#[case]` line here. Adding one: a file in `src/integrators/`, its spec
//! in `REGISTRY`, and one `#[case]` line.

mod common;
use common::*;
use nadare::driver::Simulation;
use nadare::integrators::{self, REGISTRY};
use nadare::mobility::MobilityKind;
use nadare::scenes::Scene;
use nadare::state::Plane;
use nadare::validation::convergence;
use rstest::rstest;
use rstest_reuse::{self, *};
use std::path::Path;

#[template]
#[rstest]
#[case::euler("euler")]
#[case::heun("heun")]
#[case::adaptive("adaptive")]
#[case::rosenbrock("rosenbrock")]
#[case::imex("imex")]
#[case::mts("mts")]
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

/// Observed order by step halving on both closed-form problems, with
/// every step capped at dt (an adaptive integrator given an infinite
/// tolerance takes exactly those).
#[apply(every_integrator)]
fn observed_order_is_the_declared_order(#[case] name: &str) {
    let spec = integrators::find(name).unwrap();
    for problem in convergence::PROBLEMS {
        let study = convergence::order_study(spec, problem, &[64.0, 128.0, 256.0]);
        assert!(
            study.error.iter().all(|e| *e > 0.0 && e.is_finite()),
            "{name}: {:?}",
            study.error
        );
        convergence::order_case(&study, spec.order).assert();
    }
}

/// An adaptive integrator's error follows its tolerance with the declared
/// exponent; a fixed-step one ignores it (same error, to the bit, for
/// every tolerance).
#[apply(every_integrator)]
fn error_follows_the_tolerance_only_if_adaptive(#[case] name: &str) {
    let spec = integrators::find(name).unwrap();
    let tolerances = [1e-4, 1e-5, 1e-6, 1e-7];
    let errors = convergence::tolerance_study(spec, &tolerances);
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
    let slope = convergence::tolerance_slope(&tolerances, &errors);
    assert!(
        (slope - p).abs() <= 0.4 * p,
        "{name}: error ~ tol^{slope:.2}, declared tol^{p} (errors {errors:?})"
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

/// The closed-form problems above have no pair hydrodynamics, so `mts`
/// freezes nothing there. Here its outer step is what matters: 30 spheres
/// sedimenting through each other's flow in 3D (RPY, loose enough never to
/// touch), against an `adaptive` run at 1e-10 radii. Halving the outer step
/// halves the error.
#[test]
fn mts_outer_step_converges_at_first_order_with_hydrodynamics() {
    use nadare::scenes::starters;
    let a = 1e-3;
    let (pos, radius) = starters::ball(30, a, 0.05, 20.0 * a, [0.0; 3], 4).unwrap();
    let p = nadare::physics::Physics::default();
    let t_end = 10.0 * a / p.stokes_speed(Plane::ThreeD, a);
    let run = |name: &str, dt: f64, tol: f64| {
        let (mut sys, mut y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
        let mut integ = integrator(name, dt, tol);
        integrate(&mut sys, &mut y, integ.as_mut(), t_end, |_, _| {});
        assert!(energy(&mut sys, &y) == 0.0, "spheres touched");
        (sys, y)
    };
    let (sys, want) = run("adaptive", t_end / 1000.0, 1e-10);
    let error = |dt: f64| {
        let (_, got) = run("mts", dt, 1e-9);
        let diff: Vec<f64> = got.iter().zip(&want).map(|(g, w)| g - w).collect();
        nadare::integrators::Problem::error_norm(&sys, &diff)
    };
    let errors: Vec<f64> = [8.0, 16.0, 32.0].iter().map(|k| error(t_end / k)).collect();
    let order = (errors[1] / errors[2]).log2();
    assert!(errors[0] > 1e-3, "the frozen far field should matter: {errors:?}");
    assert!((order - 1.0).abs() < 0.1, "order {order:.3}, errors {errors:?}");
}
