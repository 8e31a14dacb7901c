//! The integrator conformance suite, run for every registered integrator:
//! every test iterates the registry, so an integrator reaches `run` only
//! through it. Adding one: a file in `src/integrators/` and its spec in
//! `REGISTRY`; the spec's `trials` say where it is tried (on the pressed
//! piles it must follow a tight reference or, declared unfit there
//! (`Spec::pressed_piles`), be refused by the scene reader and really
//! fail). `a_throwaway_integrator_goes_through_the_suite` shows it.

mod common;
use common::*;
use nadare::driver::Simulation;
use nadare::integrators::{Spec, Trial, TrialStep};
use nadare::mobility::MobilityKind;
use nadare::scenes::Scene;
use nadare::state::Plane;
use nadare::validation::convergence;
use std::path::Path;

/// Runs `check` for every registered integrator of the overdamped model,
/// naming the one that fails (the inertial ones have tests/inertia.rs).
fn for_every(check: impl Fn(&'static Spec)) {
    for_every_that(Spec::overdamped, check)
}

/// Observed order by step halving on both closed-form problems, with
/// every step capped at dt (an adaptive integrator given an infinite
/// tolerance takes exactly those).
#[test]
fn observed_order_is_the_declared_order() {
    for_every(check_order);
}

fn check_order(spec: &'static Spec) {
    common::check_order(spec, &convergence::PROBLEMS)
}

/// An adaptive integrator's error follows its tolerance with the declared
/// exponent; a fixed-step one ignores it (same error, to the bit, for
/// every tolerance).
#[test]
fn error_follows_the_tolerance_only_if_adaptive() {
    for_every(check_tolerance);
}

#[test]
fn elastic_energy_is_monotone() {
    for_every(check_energy);
}

fn check_energy(spec: &'static Spec) {
    let name = spec.name;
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
    let mut integ = build(spec, 0.1 * tau, 1e-6);
    let mut last = e0;
    integrate(&mut sys, &mut y, integ.as_mut(), 50.0 * tau, |sys, y| {
        let e = energy(sys, y);
        assert!(e <= last, "{name}: energy rose from {last:e} to {e:e}");
        last = e;
    });
    // 50 contact times relax the cluster's springs to E/E0 of 1e-14
    // (euler, heun, mts at a tenth of a contact time) up to 1.5e-10
    // (rosenbrock at 1e-6); a relaxation half as fast would leave
    // about 1e-7.
    assert!(last < 1e-8 * e0, "{name}: E/E0 = {:e}", last / e0);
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

#[test]
fn two_runs_are_identical() {
    for_every(|spec| {
        let name = spec.name;
        let scene = avalanche(name);
        let (a, sa) = run_to_end(&scene);
        let (b, sb) = run_to_end(&scene);
        assert!(sa.steps >= 3, "{name}: {sa:?}");
        assert_eq!(sa, sb);
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}: runs differ"
        );
    });
}

#[test]
fn one_and_two_threads_are_identical() {
    for_every(|spec| {
        let name = spec.name;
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
    });
}

/// The closed-form problems above have no pair hydrodynamics, so `mts`
/// freezes nothing there. Here its outer step is what matters: 30 spheres
/// sedimenting through each other's flow in 3D (RPY, loose enough never to
/// touch), against an `adaptive` run at 1e-10 radii. Halving the outer step
/// halves the error, and the error is as small as it was measured.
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
    // The error's size, not only its order (measured 0.107, 0.053, 0.027
    // radii; a far field refreshed only every other outer step doubles it).
    assert!(errors[2] < 0.035, "error {:.4} radii at T/32", errors[2]);
}

/// A pressed pile: spheres resting on the slope and on each other under
/// hydrodynamic interaction, where the weight of the pile against the
/// slope's reaction, coupled through the mobility, is the stiff mode. Each
/// is a loose pile (random placement without contact, seed 2) that settles
/// onto the slope and slides, run for PILE_FLOW_TIMES flow times a/U0.
struct Pile {
    name: &'static str,
    plane: Plane,
    mobility: MobilityKind,
    spheres: usize,
    /// Sphere radius (m): the paper's large spheres (5 mm) keep the
    /// stiffness ratio small enough for explicit methods to finish in
    /// seconds; the small ones (1 mm) are 25 times stiffer.
    radius: f64,
    /// The triangle's legs (side view) or the ball's radius (3d), in radii.
    size: f64,
}

const PILES: [Pile; 5] = [
    Pile {
        name: "side, rpy",
        plane: Plane::Side,
        mobility: MobilityKind::Rpy,
        spheres: 80,
        radius: 5e-3,
        size: 40.0,
    },
    Pile {
        name: "side, rpy-wall",
        plane: Plane::Side,
        mobility: MobilityKind::RpyWall,
        spheres: 80,
        radius: 5e-3,
        size: 40.0,
    },
    Pile {
        name: "3d, rpy",
        plane: Plane::ThreeD,
        mobility: MobilityKind::Rpy,
        spheres: 80,
        radius: 5e-3,
        size: 7.0,
    },
    Pile {
        name: "3d, rpy-wall",
        plane: Plane::ThreeD,
        mobility: MobilityKind::RpyWall,
        spheres: 80,
        radius: 5e-3,
        size: 7.0,
    },
    // Larger and stiffer: where rosenbrock's explicit hydrodynamic share
    // of the contact forces shows (0.30 radii off the front in 2 flow
    // times, while it is within 0.04 on the piles above).
    Pile {
        name: "side, rpy, 200 small spheres",
        plane: Plane::Side,
        mobility: MobilityKind::Rpy,
        spheres: 200,
        radius: 1e-3,
        size: 57.0,
    },
];
const PILE_FLOW_TIMES: f64 = 2.0;

impl Pile {
    fn start(&self) -> (Vec<[f64; 3]>, Vec<f64>) {
        use nadare::scenes::starters;
        let (n, a, s) = (self.spheres, self.radius, self.size);
        match self.plane {
            Plane::Side => starters::triangle(n, a, 0.05, None, [s * a, s * a, 0.0], 2).unwrap(),
            _ => starters::ball(n, a, 0.05, s * a, [0.0, 0.0, s * a], 2).unwrap(),
        }
    }

    fn flow_time(&self, p: &nadare::physics::Physics) -> f64 {
        self.radius / p.stokes_speed(self.plane, self.radius)
    }

    /// Centroid and front (mean y of the 4 most downslope spheres) of
    /// packed coordinates, in radii.
    fn marks(&self, y: &[f64], n: usize) -> [f64; 4] {
        let pos: Vec<[f64; 3]> = (0..n).map(|i| nadare::state::expand(self.plane, y, n, i)).collect();
        let (c, _) = nadare::measures::centroid_and_front(&pos);
        let front = nadare::measures::front_mean(&pos, 4.0 / n as f64);
        let a = self.radius;
        [c[0] / a, c[1] / a, c[2] / a, front / a]
    }

    /// The run of an integrator on the pile, marked every tenth of the span.
    fn run(&self, name: &str, dt: f64, tolerance: f64) -> Vec<[f64; 4]> {
        let p = nadare::physics::Physics::default();
        let (pos, radius) = self.start();
        let (mut sys, mut y) = system(p, self.plane, true, self.mobility, &pos, &radius);
        let span = PILE_FLOW_TIMES * self.flow_time(&p);
        let mut integ = integrator(name, dt, tolerance);
        let mut marks = vec![self.marks(&y, radius.len())];
        for _ in 0..10 {
            // A healthy run takes at most ~1300 steps per tenth (euler at 2
            // contact times on the small spheres).
            integrate_at_most(&mut sys, &mut y, integ.as_mut(), span / 10.0, 20_000, |_, _| {});
            marks.push(self.marks(&y, radius.len()));
        }
        marks
    }
}

/// Largest deviation of a run's marks from the reference's, in radii: the
/// centroid's distance and the front's.
fn pile_error(got: &[[f64; 4]], reference: &[[f64; 4]]) -> f64 {
    got.iter()
        .zip(reference)
        .map(|(g, r)| {
            let c = ((g[0] - r[0]).powi(2) + (g[1] - r[1]).powi(2) + (g[2] - r[2]).powi(2)).sqrt();
            c.max((g[3] - r[3]).abs())
        })
        .fold(0.0, f64::max)
}

/// How far an integrator may leave the reference on a pressed pile over
/// PILE_FLOW_TIMES, in radii (the piles travel 6 to 22 radii). Measured at
/// its `trials.pressed_piles` setting, worst over the piles: euler 0.068, heun 0.044,
/// adaptive 0.011, implicit 0.064; unfit: rosenbrock 0.137 (on the small
/// spheres), imex 0.149, mts 1.67.
const PILE_BOUND: f64 = 0.1;

/// Every integrator fit for pressed piles follows `adaptive` at 1e-6 radii
/// on every pile at its `trials.pressed_piles` setting; an unfit one is refused by the scene
/// reader with a message naming a fit one, and, run past the refusal, leaves
/// the reference on at least one pile (so that the refusal is earned).
#[test]
fn pressed_piles_follow_the_reference_or_are_refused() {
    let p = nadare::physics::Physics::default();
    let references: Vec<Vec<[f64; 4]>> = PILES
        .iter()
        .map(|pile| pile.run("adaptive", p.contact_time(pile.radius), 1e-6))
        .collect();
    for_every(|spec| {
        let Trial { step, tolerance } = spec.trials.pressed_piles;
        let tolerance = tolerance.unwrap_or(0.0);
        let errors: Vec<f64> = PILES
            .iter()
            .zip(&references)
            .map(|(pile, reference)| {
                let dt = match step {
                    TrialStep::ContactTimes(k) => k * p.contact_time(pile.radius),
                    TrialStep::FlowTimes(k) => k * pile.flow_time(&p),
                    TrialStep::Seconds(dt) => dt,
                };
                let run = std::panic::catch_unwind(|| pile.run(spec.name, dt, tolerance));
                run.map_or(f64::INFINITY, |got| pile_error(&got, reference))
            })
            .collect();
        if spec.pressed_piles {
            for (pile, e) in PILES.iter().zip(&errors) {
                assert!(*e <= PILE_BOUND, "{}: {e:.4} radii from the reference", pile.name);
            }
            return;
        }
        let worst = errors.iter().cloned().fold(0.0, f64::max);
        assert!(
            worst > PILE_BOUND,
            "declared unfit for pressed piles, yet within {worst:.4} radii of the reference on all: {errors:?}"
        );
        let text = format!("[scene]\nplane = \"side\"\n[initial]\nkind = \"triangle\"\ncount = 50\ntriangle_base = 0.05\ntriangle_height = 0.05\n[integrator]\nkind = \"{}\"\n", spec.name);
        let refused = Scene::from_toml(&text, Path::new("pile.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            refused.contains("integrator.kind") && refused.contains("unfit") && refused.contains("`implicit`"),
            "{refused}"
        );
        // Without hydrodynamic interaction there is nothing to refuse.
        let drag = text.replace(
            "[integrator]",
            "[hydrodynamics]\nmobility = \"stokes-drag\"\n[integrator]",
        );
        Scene::from_toml(&drag, Path::new("pile.toml"), Path::new(".")).unwrap();
    });
}

/// Why `mts` and `imex` fail on pressed piles with `rpy` but not with
/// `rpy-wall`: both treat a sphere's own drag implicitly (or in fast inner
/// steps) and the pair hydrodynamics explicitly (frozen), which is stable
/// only while the pair part of the contact forces' velocity is smaller than
/// their self part. On the piles settled onto the slope (one flow time of
/// `adaptive`), with `rpy` the pair share is 3 to 6 times the self share
/// (the slope's reactions, summed over the pile, push every sphere through
/// the fluid); with `rpy-wall` the slope's images screen forces normal to
/// it and the pair share falls below the self share.
#[test]
fn the_pair_share_of_contact_forces_explains_the_unfit() {
    use nadare::mobility::Mobility;
    let p = nadare::physics::Physics::default();
    for pile in [&PILES[0], &PILES[2]] {
        let plane = pile.plane;
        let (pos, radius) = pile.start();
        let mut shares = vec![];
        for kind in [MobilityKind::Rpy, MobilityKind::RpyWall] {
            let (mut sys, mut y) = system(p, plane, true, kind, &pos, &radius);
            let span = pile.flow_time(&p);
            let mut integ = integrator("adaptive", p.contact_time(pile.radius), 1e-4);
            integrate(&mut sys, &mut y, integ.as_mut(), span, |_, _| {});
            let dims = plane.dims();
            let mut total = vec![0.0; y.len()];
            sys.forces(&y, &mut total);
            // The contact forces: all forces less gravity (the forces of
            // the same spheres with the springs switched off).
            let springless = nadare::physics::Physics { stiffness: 0.0, ..p };
            let (mut bare, _) = system(springless, plane, true, MobilityKind::StokesDrag, &pos, &radius);
            let mut gravity = vec![0.0; y.len()];
            bare.forces(&y, &mut gravity);
            let contact: Vec<f64> = total.iter().zip(&gravity).map(|(t, g)| t - g).collect();
            let (mut full, mut own) = (vec![0.0; y.len()], vec![0.0; y.len()]);
            Mobility::new(kind, p.viscosity).apply(dims, &radius, &y, &contact, &mut full);
            Mobility::new(MobilityKind::StokesDrag, p.viscosity).apply(dims, &radius, &y, &contact, &mut own);
            let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let pair: Vec<f64> = full.iter().zip(&own).map(|(f, o)| f - o).collect();
            shares.push(norm(&pair) / norm(&own));
        }
        // Measured: side 3.16 and 0.69, 3d 5.93 and 0.80.
        assert!(
            shares[0] > 2.0 && shares[1] < 1.0,
            "{plane:?}: pair / self share {shares:?} (rpy, rpy-wall)"
        );
    }
}

/// A checkpoint taken between steps and restored into a fresh integrator
/// and a fresh system continues to the same bits as the run that never
/// stopped (what `nadare resume` relies on), for every integrator.
#[test]
fn snapshot_and_restore_continue_bit_for_bit() {
    for_every(check_snapshot);
}

fn check_snapshot(spec: &'static Spec) {
    let name = spec.name;
    let p = nadare::physics::Physics::default();
    let a = 1e-3;
    let pos: Vec<[f64; 3]> = (0..12)
        .map(|k| {
            [
                2.05 * a * (k % 3) as f64,
                2.05 * a * ((k / 3) % 2) as f64,
                2.05 * a * (k / 6) as f64,
            ]
        })
        .collect();
    let radius: Vec<f64> = (0..12).map(|k| a * (0.95 + 0.01 * k as f64)).collect();
    let dt = 0.5 * p.contact_time(a);
    let steps =
        |sys: &mut nadare::system::System, y: &mut Vec<f64>, integ: &mut dyn nadare::integrators::Integrator| {
            for _ in 0..20 {
                integ.advance(sys, y, f64::INFINITY).expect("step");
            }
        };
    let (mut sys, mut y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
    let mut first = build(spec, dt, 1e-3);
    steps(&mut sys, &mut y, first.as_mut());
    let (snap, mid) = (first.snapshot(), y.clone());
    steps(&mut sys, &mut y, first.as_mut());

    let (mut fresh, _) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
    let mut again = build(spec, dt, 1e-3);
    again.restore(&snap).expect("restore");
    let mut z = mid;
    steps(&mut fresh, &mut z, again.as_mut());
    assert!(
        y == z,
        "{name}: the restored run differs by {:e}",
        y.iter().zip(&z).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max)
    );
    assert_eq!(first.stats().steps, again.stats().steps, "{name}: step counts");
    // The counts themselves: 40 steps, each with at least one force
    // evaluation and (measured) at most a few dozen.
    let s = first.stats();
    assert_eq!(s.steps, 40, "{name}: {s:?}");
    let evaluations = nadare::integrators::Problem::evaluations(&sys);
    assert!(
        (s.steps..=1000 * s.steps).contains(&evaluations),
        "{name}: {evaluations} evaluations"
    );
}

/// mts's Runge-Kutta-Chebyshev stages (more than one per inner step, which
/// only steps of several contact times take) against a tight reference:
/// 20 overlapping spheres in the top view push apart over 50 contact times
/// with `stokes-drag`, so the inner steps are the whole problem (no frozen
/// far field), mts's outer step the whole span. (With `rpy` the frozen far
/// field costs 0.04 radii per contact time of outer step here, the
/// documented first-order error.)
#[test]
fn mts_chebyshev_stages_follow_the_reference() {
    let p = no_gravity();
    let a = 1e-3;
    let pos: Vec<[f64; 3]> = (0..20)
        .map(|k| [1.8 * a * (k % 5) as f64, 1.8 * a * (k / 5) as f64, 0.0])
        .collect();
    let radius: Vec<f64> = (0..20).map(|k| a * (0.95 + 0.005 * k as f64)).collect();
    let tau = p.contact_time(a);
    let span = 50.0 * tau;
    let run = |name: &str, dt: f64, tol: f64| {
        let (mut sys, mut y) = system(p, Plane::Top, false, MobilityKind::StokesDrag, &pos, &radius);
        let mut integ = integrator(name, dt, tol);
        integrate(&mut sys, &mut y, integ.as_mut(), span, |_, _| {});
        (y, integ.stats())
    };
    let (reference, _) = run("adaptive", 0.01 * tau, 1e-8);
    let (y, stats) = run("mts", span, 1e-3);
    let err = y.iter().zip(&reference).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max) / a;
    assert!(stats.substeps > 0, "{stats:?}");
    // Measured 3.1e-5 radii (2.4e-5 with outer steps of one contact time).
    assert!(err < 1e-3, "mts is {err:e} radii from the reference ({stats:?})");
}

/// The explicit midpoint rule, written here as a contributor would write a
/// new integrator: a type implementing `Integrator` and its `Spec`. It is
/// not registered (so `run` never sees it); the suite's checks that take a
/// spec run on it as they do on every registered one.
mod midpoint {
    use nadare::integrators::{Integrator, Problem, Spec, Stats, StepError, StepResult, Trial, TrialStep, Trials};

    pub static SPEC: Spec = Spec {
        name: "midpoint",
        summary: "explicit midpoint, fixed step dt, second order (a test's throwaway)",
        order: 2,
        tolerance_exponent: None,
        pressed_piles: true,
        hard_spheres: false,
        dynamics: nadare::integrators::Dynamics::Both,
        trials: Trials {
            pressed_piles: Trial::fixed(TrialStep::ContactTimes(2.0)),
            bench_circle: &[Trial::fixed(TrialStep::Seconds(2e-7))],
            bench_side: &[Trial::fixed(TrialStep::ContactTimes(2.0))],
        },
        build: |s| {
            Box::new(Midpoint {
                dt: s.dt,
                k: Vec::new(),
                mid: Vec::new(),
                stats: Stats::default(),
            })
        },
    };

    struct Midpoint {
        dt: f64,
        k: Vec<f64>,
        mid: Vec<f64>,
        stats: Stats,
    }

    impl Integrator for Midpoint {
        fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
            let h = self.dt.min(h_max);
            self.k.resize(y.len(), 0.0);
            p.velocity(y, &mut self.k);
            self.mid = y.iter().zip(&self.k).map(|(y, k)| y + 0.5 * h * k).collect();
            p.velocity(&self.mid, &mut self.k);
            self.stats.evaluations += 2;
            let next: Vec<f64> = y.iter().zip(&self.k).map(|(y, k)| y + h * k).collect();
            let (fault, limit) = (p.fault(&next), p.fault_limit());
            if fault > limit {
                return Err(StepError::Unstable {
                    h,
                    fault,
                    limit,
                    safe: p.safe_step(),
                });
            }
            y.copy_from_slice(&next);
            self.stats.steps += 1;
            Ok(h)
        }
        fn stats(&self) -> Stats {
            self.stats
        }
        fn stats_mut(&mut self) -> &mut Stats {
            &mut self.stats
        }
    }
}

/// An integrator written in a test passes the suite's checks that take a
/// spec: order, tolerance, energy, snapshot and restore; and a broken one
/// (the midpoint's second stage replaced by the first, a first-order
/// method declared second order) fails the order check.
#[test]
fn a_throwaway_integrator_goes_through_the_suite() {
    for check in [check_order, check_tolerance, check_energy, check_snapshot] {
        check(&midpoint::SPEC);
    }
    static BROKEN: Spec = Spec {
        name: "broken-midpoint",
        build: nadare::integrators::euler::SPEC.build,
        ..midpoint::SPEC
    };
    let failed = std::panic::catch_unwind(|| check_order(&BROKEN));
    assert!(failed.is_err(), "a first-order method passed as second order");
}
