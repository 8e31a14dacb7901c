//! The integrator conformance suite for spheres with inertia, run for every
//! registered integrator that takes it (`Spec::inertial`), and the physics
//! of the inertial model: closed forms, RPY's pair speed, restitution,
//! dissipation, the overdamped limit and resume.

mod common;
use common::*;
use nadare::integrators::Spec;
use nadare::mobility::MobilityKind;
use nadare::physics::{Inertia, Physics};
use nadare::state::Plane;
use nadare::system::System;
use nadare::validation::convergence;

/// Runs `check` for every registered integrator of inertia, naming the one
/// that fails.
fn for_every(check: impl Fn(&'static Spec)) {
    for_every_that(Spec::inertial, check)
}

/// The paper's spheres' mass density, with a dashpot of restitution `e`
/// for two spheres of radius `a`.
fn inertia(p: &Physics, density: f64, e: f64, a: f64) -> Inertia {
    let m = 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) * density;
    Inertia {
        mass_density: density,
        drag: true,
        gamma_n: nadare::physics::gamma_n_for(e, p.stiffness, 0.5 * m),
        slope_dashpot: true,
        form: nadare::physics::DragForm::Resistance,
    }
}

/// `count` centres on a cubic lattice of `spacing`, `across[0]` by
/// `across[1]` to a layer.
fn lattice(count: usize, spacing: f64, across: [usize; 2]) -> Vec<[f64; 3]> {
    (0..count)
        .map(|k| {
            let (i, j, l) = (k % across[0], (k / across[0]) % across[1], k / (across[0] * across[1]));
            [spacing * i as f64, spacing * j as f64, spacing * l as f64]
        })
        .collect()
}

/// A system with inertia and its state (at rest) from full 3D positions.
fn massive(
    p: Physics,
    plane: Plane,
    wall: bool,
    kind: MobilityKind,
    pos: &[[f64; 3]],
    radius: &[f64],
    i: Inertia,
) -> (System, Vec<f64>) {
    let (sys, x) = system(p, plane, wall, kind, pos, radius);
    let n = x.len();
    (sys.with_inertia(Some(i)), [x, vec![0.0; n]].concat())
}

#[test]
fn observed_order_is_the_declared_order() {
    for_every(|spec| check_order(spec, &convergence::INERTIAL_PROBLEMS));
}

/// An adaptive integrator's error follows its tolerance with the declared
/// exponent (those of inertia alone on the ringing sphere); a fixed-step
/// one ignores it.
#[test]
fn error_follows_the_tolerance_only_if_adaptive() {
    for_every(check_tolerance);
}

/// One sphere falling from rest approaches its Stokes speed as
/// v = U0 (1 - exp(-t / tau)): every inertial integrator at a hundredth of
/// tau follows it within its order's error, and `exponential`, whose drag
/// is exact and whose forcing is constant here, to round-off (measured
/// 4.1e-13 radii).
#[test]
fn a_sphere_approaches_its_stokes_speed() {
    for_every(|spec| {
        let tau = convergence::settling_sphere().t_end;
        let dt = 0.01 * tau;
        let got = convergence::error_at_end(
            convergence::settling_sphere(),
            spec,
            nadare::integrators::Settings {
                dt,
                tolerance: f64::INFINITY,
            },
            dt,
        );
        // A method of order p errs by about (dt / tau)^p of the fall over
        // tau, U0 tau / a = St radii (550): measured velocity-verlet 0.73,
        // heun 3.4e-3, adaptive 8.5e-6 radii; the bound
        // is half that fall times (dt / tau)^p.
        let p = Physics::default();
        let fall = p.stokes_speed(Plane::ThreeD, 1e-3) * tau / 1e-3;
        let bound = if spec.name == "exponential" {
            1e-11
        } else {
            0.5 * fall * 0.01f64.powi(spec.order as i32)
        };
        assert!(got <= bound, "{got:e} radii from the closed form (bound {bound:e})");
    });
}

/// Two spheres side by side (4 radii apart, broadside to gravity) start
/// from rest and reach RPY's pair speed, 1 + 3/(4x) + 1/(2 x^3) of U0 at
/// x = r / a = 4, after 20 relaxation times at St = 1 (in the resistance
/// form the pair's common motion relaxes 1.2 times slower than one sphere).
#[test]
fn two_spheres_reach_the_rpy_pair_speed() {
    let p = Physics::default();
    let a: f64 = 1e-3;
    let density = p.density_for_stokes(Plane::ThreeD, a, 1.0);
    let pos = [[0.0; 3], [4.0 * a, 0.0, 0.0]];
    let tau = density * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / p.drag(a);
    let want = nadare::validation::analytic::rpy_pair_speed(4.0, false) * p.stokes_speed(Plane::ThreeD, a);
    assert!((want / p.stokes_speed(Plane::ThreeD, a) - (1.0 + 3.0 / 16.0 + 1.0 / 128.0)).abs() < 1e-12);
    for_every(|spec| {
        let (mut sys, mut y) = massive(
            p,
            Plane::ThreeD,
            false,
            MobilityKind::Rpy,
            &pos,
            &[a, a],
            inertia(&p, density, 0.5, a),
        );
        let mut integ = build(spec, 0.02 * tau, 1e-8);
        integrate(&mut sys, &mut y, integ.as_mut(), 20.0 * tau, |_, _| {});
        let v = &y[6..];
        for i in 0..2 {
            let speed = (0..3).map(|d| v[d * 2 + i].powi(2)).sum::<f64>().sqrt();
            // exp(-20 / 1.2) = 6e-8 of the way still to go (measured
            // 4.7e-8 to 5.5e-8), and the step's error.
            assert!(rel_err(speed, want) < 1e-7, "sphere {i}: {speed} against {want}");
        }
    });
}

/// Two spheres meet head-on without gravity or drag: the dashpot the
/// restitution gave returns them at e times their approach speed, within
/// 2 (gamma_n + omega) dt, omega = sqrt(k / m_eff) (a first-order scheme's
/// error in the dashpot and the spring; INERTIA.md), for e = 0.5 and 0.8,
/// at a thousandth of the contact period (measured: velocity-verlet 7e-4
/// off, heun 2e-4, the others below 1e-6).
#[test]
fn a_head_on_collision_has_the_restitution_given() {
    let p = Physics {
        g: 0.0,
        ..Physics::default()
    };
    let a: f64 = 1e-3;
    let density = p.particle_density;
    let m = density * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3);
    let period = 2.0 * std::f64::consts::PI * (0.5 * m / p.stiffness).sqrt();
    for_every(|spec| {
        for e in [0.5, 0.8] {
            let i = Inertia {
                drag: false,
                ..inertia(&p, density, e, a)
            };
            let pos = [[-a - 1e-6, 0.0, 0.0], [a + 1e-6, 0.0, 0.0]];
            let (mut sys, mut y) = massive(p, Plane::Top, false, MobilityKind::StokesDrag, &pos, &[a, a], i);
            let v_in = 0.05;
            y[4] = v_in;
            y[5] = -v_in;
            let dt = 1e-3 * period;
            let mut integ = build(spec, dt, 1e-9);
            integrate(&mut sys, &mut y, integ.as_mut(), 1.5 * period, |_, _| {});
            assert!(y[1] - y[0] > 2.0 * a, "still in contact");
            let got = (y[5] - y[4]) / (2.0 * v_in);
            let omega = (2.0 * p.stiffness / m).sqrt();
            assert!(
                (got - e).abs() <= 2.0 * (i.gamma_n + omega) * dt,
                "e = {got} against {e}"
            );
        }
    });
}

/// Kinetic plus elastic energy of an inertial state.
fn total_energy(sys: &mut System, y: &[f64]) -> f64 {
    let half = y.len() / 2;
    energy(sys, &y[..half]) + sys.kinetic_energy(y)
}

/// Without gravity, an overlapping cluster of 8 spheres with mass (Stokes
/// drag, dashpots of e = 0.5, St = 550 for the 1 mm spheres) flies apart:
/// the model's energy, kinetic plus elastic, can only fall (dE/dt =
/// v . F_dashpot - 6 pi mu a |v|^2 <= 0). At a thousandth of the contact
/// period no integrator's energy rises in any step beyond round-off (0 in
/// every step, measured), and two contact periods take 57 % of it.
#[test]
fn energy_never_rises_without_gravity() {
    let p = Physics {
        g: 0.0,
        ..Physics::default()
    };
    let a: f64 = 1e-3;
    let pos = lattice(8, 1.9 * a, [2, 2]);
    let radius: Vec<f64> = (0..8).map(|k| a * (0.95 + 0.015 * k as f64)).collect();
    let i = inertia(&p, p.particle_density, 0.5, a);
    let period = 2.0 * std::f64::consts::PI * (i.mass(a) / p.stiffness).sqrt();
    for_every(|spec| {
        let (mut sys, mut y) = massive(p, Plane::ThreeD, false, MobilityKind::StokesDrag, &pos, &radius, i);
        let e0 = total_energy(&mut sys, &y);
        let mut last = e0;
        let mut worst_rise: f64 = 0.0;
        let mut integ = build(spec, 1e-3 * period, 1e-7);
        integrate(&mut sys, &mut y, integ.as_mut(), 2.0 * period, |sys, y| {
            let e = total_energy(sys, y);
            worst_rise = worst_rise.max((e - last) / e0);
            last = e;
        });
        let bound = 1e-14;
        assert!(
            worst_rise <= bound,
            "energy rose by {worst_rise:e} of E0 in one step (bound {bound:e})"
        );
        // Measured 0.432-0.433: the drag alone (4 /s) would leave 0.99.
        assert!(last < 0.5 * e0, "E/E0 = {:e} at the end", last / e0);
    });
}

/// 24 spheres pressed onto the slope in the side view (rpy-wall, springs
/// soft enough, alpha = 0.01, to run the overdamped reference quickly).
fn side_pile() -> (Vec<[f64; 3]>, Vec<f64>) {
    let a = 1e-3;
    let mut pos = vec![];
    for row in 0..3 {
        for j in 0..(10 - 2 * row) {
            pos.push([
                0.0,
                (2 * j + 2 * row) as f64 * 1.001 * a,
                a * (0.99 + 1.74 * row as f64),
            ]);
        }
    }
    let radius = (0..pos.len()).map(|k| a * (0.97 + 0.003 * k as f64)).collect();
    (pos, radius)
}

fn soft() -> Physics {
    let p = Physics::default();
    Physics {
        stiffness: p.buoyant_weight(1e-3) / (0.01 * 1e-3),
        ..p
    }
}

/// St -> 0 is the overdamped model: from rest, a pile with inertia lags the
/// overdamped one by the distance its velocity takes to relax, U tau =
/// (U / U0) St radii, so over one flow time the difference falls with St in
/// proportion: measured 4.7, 4.4 and 4.4 St radii at St = 1e-2, 1e-3, 1e-4
/// in the relaxation form (the pile slides at a few U0); the bound is
/// 10 St. The resistance form at St = 1e-2 too (its pair drag is explicit
/// in `exponential`, so a smaller St takes many more steps): 8.9 St, the
/// pile's common motion relaxing slower than one sphere; its bound 20 St.
#[test]
fn the_overdamped_limit_is_the_overdamped_model() {
    let p = soft();
    let (pos, radius) = side_pile();
    let a = 1e-3;
    let flow = a / p.stokes_speed(Plane::Side, a);
    let (mut sys, mut want) = system(p, Plane::Side, true, MobilityKind::RpyWall, &pos, &radius);
    let mut reference = integrator("adaptive", 1e-3 * flow, 1e-9);
    integrate(&mut sys, &mut want, reference.as_mut(), flow, |_, _| {});
    use nadare::physics::DragForm::{Relaxation, Resistance};
    let mut diffs = vec![];
    for (form, st) in [
        (Relaxation, 1e-2),
        (Relaxation, 1e-3),
        (Relaxation, 1e-4),
        (Resistance, 1e-2),
    ] {
        let i = Inertia {
            mass_density: p.density_for_stokes(Plane::Side, a, st),
            form,
            ..inertia(&p, 1.0, 0.5, a)
        };
        let (mut sys, mut y) = massive(p, Plane::Side, true, MobilityKind::RpyWall, &pos, &radius, i);
        let mut integ = integrator("exponential", 1e-3 * flow, 1e-9);
        integrate(&mut sys, &mut y, integ.as_mut(), flow, |_, _| {});
        let d: Vec<f64> = y[..want.len()].iter().zip(&want).map(|(g, w)| g - w).collect();
        let diff = sys_norm(&sys, &d);
        let bound = if form == Resistance { 20.0 * st } else { 10.0 * st };
        assert!(
            diff < bound,
            "{form:?}, St = {st}: {diff:e} radii from the overdamped run"
        );
        diffs.push(diff);
    }
    for w in diffs[..3].windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (5.0..20.0).contains(&ratio),
            "a tenth of St took {ratio} less: {diffs:?}"
        );
    }
}

/// Largest per-sphere displacement over its radius.
fn sys_norm(sys: &System, d: &[f64]) -> f64 {
    let n = sys.len();
    let dims = d.len() / n;
    (0..n)
        .map(|i| (0..dims).map(|k| d[k * n + i].powi(2)).sum::<f64>().sqrt() / sys.radius[i])
        .fold(0.0, f64::max)
}

/// The pile of `side_pile` pressed onto the slope with rpy-wall at St = 1
/// (the paper's spring): each inertial integrator, at a two-hundredth of
/// the contact period or a tolerance of 1e-4 radii, follows `exponential`
/// at 1e-7 over half a flow time (measured: velocity-verlet 0.019, heun
/// 8.9e-3, adaptive 4.4e-4, exponential 4.7e-5 radii). (Forward Euler, which grows an oscillation's
/// energy every step, missed by 2.6 radii at a fiftieth and 0.64 at a
/// two-hundredth: it is overdamped only.)
#[test]
fn pressed_piles_follow_the_reference() {
    let p = Physics::default();
    let (pos, radius) = side_pile();
    let a = 1e-3;
    let flow = a / p.stokes_speed(Plane::Side, a);
    let i = Inertia {
        mass_density: p.density_for_stokes(Plane::Side, a, 1.0),
        ..inertia(&p, 1.0, 0.5, a)
    };
    let run = |name: &str, dt: f64, tol: f64| {
        let (mut sys, mut y) = massive(p, Plane::Side, true, MobilityKind::RpyWall, &pos, &radius, i);
        let mut integ = integrator(name, dt, tol);
        integrate(&mut sys, &mut y, integ.as_mut(), 0.5 * flow, |_, _| {});
        (sys, y)
    };
    let step = i.safe_step(&p, a);
    let (_, want) = run("exponential", step, 1e-7);
    for_every(|spec| {
        let tol = if spec.adaptive() { 1e-4 } else { f64::INFINITY };
        let (sys, y) = run(spec.name, 0.25 * step, tol);
        let half = y.len() / 2;
        let d: Vec<f64> = y[..half].iter().zip(&want[..half]).map(|(g, w)| g - w).collect();
        let e = sys_norm(&sys, &d);
        assert!(e < 5e-2, "{e:e} radii from the reference");
    });
}

/// A checkpoint taken between steps and restored into a fresh integrator
/// and system continues to the same bits, for every inertial integrator.
#[test]
fn snapshot_and_restore_continue_bit_for_bit() {
    let p = Physics::default();
    let a = 1e-3;
    let pos = lattice(12, 2.0 * a, [3, 2]);
    let radius: Vec<f64> = (0..12).map(|k| a * (0.95 + 0.01 * k as f64)).collect();
    let i = inertia(&p, p.particle_density, 0.5, a);
    let dt = i.safe_step(&p, a);
    for_every(|spec| {
        let steps = |sys: &mut System, y: &mut Vec<f64>, integ: &mut dyn nadare::integrators::Integrator| {
            for _ in 0..20 {
                integ.advance(sys, y, f64::INFINITY).expect("step");
            }
        };
        let (mut sys, mut y) = massive(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius, i);
        let mut first = build(spec, dt, 1e-4);
        steps(&mut sys, &mut y, first.as_mut());
        let (snap, mid) = (first.snapshot(), y.clone());
        steps(&mut sys, &mut y, first.as_mut());
        let (mut fresh, _) = massive(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius, i);
        let mut again = build(spec, dt, 1e-4);
        again.restore(&snap).expect("restore");
        let mut z = mid;
        steps(&mut fresh, &mut z, again.as_mut());
        assert!(y == z, "the restored run differs");
        assert_eq!(first.stats().steps, 40);
    });
}

/// A top-view avalanche of 200 spheres with inertia and RPY, as a scene.
fn avalanche(name: &str) -> nadare::scenes::Scene {
    let text = format!(
        "[initial]\nkind = \"circle\"\ncount = 200\ndisk_radius = 0.022\n[integrator]\nkind = \"{name}\"\n[run]\nt_end = 2e-4\n[dynamics]\ninertia = true\n"
    );
    nadare::scenes::Scene::from_toml(&text, std::path::Path::new("inertia"), std::path::Path::new(".")).unwrap()
}

#[test]
fn one_and_two_threads_are_identical() {
    for_every(|spec| {
        let scene = avalanche(spec.name);
        let on = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    let mut sim = nadare::driver::Simulation::new(&scene);
                    sim.advance_to(scene.t_end).unwrap();
                    let stats = sim.stats();
                    (sim.coords, stats)
                })
        };
        let (a, sa) = on(1);
        let (b, sb) = on(2);
        assert!(sa.steps >= 3, "{sa:?}");
        assert_eq!(sa, sb);
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "1 and 2 threads differ"
        );
    });
}

/// The resistance form m dv/dt = F - R(x) v, R = M(x)^-1, for spheres
/// without contacts, by classical Runge-Kutta at `steps` per `span`, with
/// R from the dense mobility (nalgebra): positions at the end.
fn resistance_form(p: &Physics, pos: &[[f64; 3]], radius: &[f64], density: f64, span: f64, steps: usize) -> Vec<f64> {
    use nadare::mobility::Mobility;
    let n = radius.len();
    let (sys, x0) = system(*p, Plane::ThreeD, false, MobilityKind::Rpy, pos, radius);
    let mut f = vec![0.0; 3 * n];
    let mut sys = sys;
    sys.forces(&x0, &mut f);
    let gravity = f;
    let mass: Vec<f64> = radius
        .iter()
        .map(|a| density * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3))
        .collect();
    let rhs = |y: &[f64]| -> Vec<f64> {
        let (x, v) = y.split_at(3 * n);
        let mut m = nalgebra::DMatrix::<f64>::zeros(3 * n, 3 * n);
        let mut unit = vec![0.0; 3 * n];
        let mut col = vec![0.0; 3 * n];
        for k in 0..3 * n {
            unit[k] = 1.0;
            Mobility::new(MobilityKind::Rpy, p.viscosity).apply(3, radius, x, &unit, &mut col);
            unit[k] = 0.0;
            m.set_column(k, &nalgebra::DVector::from_column_slice(&col));
        }
        let rv = m
            .lu()
            .solve(&nalgebra::DVector::from_column_slice(v))
            .expect("M is positive definite");
        let mut out = v.to_vec();
        out.extend((0..3 * n).map(|k| (gravity[k] - rv[k]) / mass[k % n]));
        out
    };
    let h = span / steps as f64;
    let mut y = [x0, vec![0.0; 3 * n]].concat();
    for _ in 0..steps {
        let k1 = rhs(&y);
        let at = |k: &[f64], c: f64| y.iter().zip(k).map(|(y, k)| y + c * h * k).collect::<Vec<f64>>();
        let k2 = rhs(&at(&k1, 0.5));
        let k3 = rhs(&at(&k2, 0.5));
        let k4 = rhs(&at(&k3, 1.0));
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y.truncate(3 * n);
    y
}

/// The resistance form, m dv/dt = F - R v with R = M^-1 by conjugate
/// gradients, against the same equations with R from the dense mobility
/// (classical Runge-Kutta): ten spheres 3 radii apart falling from rest
/// for 5 flow times. And the cheaper relaxation form, m dv/dt = 6 pi mu a
/// (M F - v), against it: the cluster falls together at about 2.7 times a
/// lone sphere's speed, so the resistance form relaxes that motion about
/// 2.7 times slower than a sphere's own drag time, which the relaxation
/// form uses, and the relaxation form pushes it at first with 2.7 times
/// its weight. Its error is a lead of order St radii: it vanishes as
/// St -> 0 against the fall, and is of order one once St reaches 1:
/// 0.12 of the fall at St = 0.1, 0.90 at St = 1 (measured).
#[test]
fn the_resistance_form_and_the_relaxation_form() {
    let p = Physics::default();
    let a = 1e-3;
    let pos = lattice(10, 3.0 * a, [4, 2]);
    let radius: Vec<f64> = (0..10).map(|k| a * (0.9 + 0.02 * k as f64)).collect();
    let u0 = p.stokes_speed(Plane::ThreeD, a);
    let span = 5.0 * a / u0;
    let mut relaxation = vec![];
    for st in [0.1, 1.0] {
        let density = p.density_for_stokes(Plane::ThreeD, a, st);
        let tau = st * a / u0;
        let want = resistance_form(&p, &pos, &radius, density, span, 1000);
        let fallen = u0 * span;
        let mut off = vec![];
        for form in [
            nadare::physics::DragForm::Resistance,
            nadare::physics::DragForm::Relaxation,
        ] {
            let i = Inertia {
                mass_density: density,
                form,
                ..inertia(&p, density, 0.5, a)
            };
            let (mut sys, mut y) = massive(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius, i);
            let mut integ = integrator("exponential", 1e-3 * tau, 1e-10);
            integrate(&mut sys, &mut y, integ.as_mut(), span, |_, _| {});
            let worst = (0..10)
                .map(|s| {
                    (0..3)
                        .map(|d| (y[d * 10 + s] - want[d * 10 + s]).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max);
            off.push(worst / fallen);
        }
        assert!(
            off[0] < 1e-8,
            "St = {st}: the resistance form is {:e} of the fall from the dense one",
            off[0]
        );
        relaxation.push(off[1]);
    }
    // Measured: 3.3e-10 and 6.3e-11 of the fall for the resistance form;
    // 0.12 and 0.90 for the relaxation form.
    assert!(
        (0.05..0.3).contains(&relaxation[0]) && relaxation[1] > 0.5,
        "relaxation form: {relaxation:?}"
    );
}

/// Stops a run after `after` steps.
struct StopAfter {
    after: u64,
    steps: u64,
}

impl nadare::driver::Watch for StopAfter {
    fn frame(&mut self, _row: &nadare::measures::Summary) {}
    fn step(&mut self, _time: f64, _dt: f64) {
        self.steps += 1;
    }
    fn stop(&mut self) -> bool {
        self.steps >= self.after
    }
}

/// A run with inertia stopped mid-frame and resumed writes the same bytes
/// as one never stopped: the checkpoint keeps positions, velocities and
/// the integrator's state.
#[test]
fn a_stopped_inertial_run_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let text = "[initial]\nkind = \"circle\"\ncount = 40\ndisk_radius = 0.012\nseed = 3\n[run]\nt_end = 1e-3\noutput_interval = 1e-4\n[dynamics]\ninertia = true\nstokes = 1.0\n[integrator]\nkind = \"KIND\"\n";
    for kind in ["exponential", "velocity-verlet"] {
        let scene = nadare::scenes::Scene::from_toml(
            &text.replace("KIND", kind),
            std::path::Path::new("top.toml"),
            dir.path(),
        )
        .unwrap();
        let whole = dir.path().join(format!("whole-{kind}"));
        let report = nadare::driver::run(&scene, &whole, Default::default(), ()).unwrap();
        assert!(report.stats.steps > 20, "{kind}: {} steps", report.stats.steps);
        let stopped = dir.path().join(format!("stopped-{kind}"));
        let after = report.stats.steps / 2 + 3;
        nadare::driver::run(&scene, &stopped, Default::default(), StopAfter { after, steps: 0 }).unwrap_err();
        nadare::driver::resume(&stopped, ()).unwrap();
        for f in ["trajectory.lammpstrj", "summary.csv", "final.csv"] {
            assert!(
                std::fs::read(whole.join(f)).unwrap() == std::fs::read(stopped.join(f)).unwrap(),
                "{kind}: {f} differs after stopping at step {after} and resuming"
            );
        }
    }
}

/// With inertia `final.csv` keeps the velocities, so a run started from it
/// goes on as the run that never stopped; started from its positions alone,
/// at rest, it does not.
#[test]
fn a_run_from_final_csv_goes_on_with_its_velocities() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |initial: &str, t_end: f64| {
        let text = format!(
            "[initial]\n{initial}\n[run]\nt_end = {t_end:e}\noutput_interval = 5e-4\n[dynamics]\ninertia = true\nstokes = 1.0\n[integrator]\nkind = \"velocity-verlet\"\n"
        );
        nadare::scenes::Scene::from_toml(&text, std::path::Path::new("top.toml"), dir.path()).unwrap()
    };
    let disk = "kind = \"circle\"\ncount = 40\ndisk_radius = 0.012\nseed = 3";
    let run = |scene: &nadare::scenes::Scene, name: &str| {
        let out = dir.path().join(name);
        nadare::driver::run(scene, &out, Default::default(), ()).unwrap();
        let (pos, _) = nadare::io::particles::read(&out.join("final.csv")).unwrap();
        pos
    };
    let whole = run(&scene(disk, 1e-3), "whole");
    let first = run(&scene(disk, 5e-4), "first");
    let file = dir.path().join("first/final.csv");
    let header = std::fs::read_to_string(&file).unwrap();
    assert!(header.starts_with("id,x,y,z,radius,vx,vy,vz\n"), "{}", &header[..40]);
    let moved = |a: &[[f64; 3]], b: &[[f64; 3]]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (0..3).map(|d| (p[d] - q[d]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max)
    };
    let travel = moved(&whole, &first);
    let on = run(&scene("kind = \"file\"\npath = \"first/final.csv\"", 5e-4), "on");
    let gap = moved(&on, &whole);
    // Positions only: the same file without its velocity columns.
    let still: String = header
        .lines()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(","))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.path().join("still.csv"), still).unwrap();
    let rest = run(&scene("kind = \"file\"\npath = \"still.csv\"", 5e-4), "rest");
    let from_rest = moved(&rest, &whole);
    assert!(travel > 1e-4, "the spheres moved {travel:e} m");
    // Measured: 2e-8 of the travel from final.csv (the restart's step
    // times are not the whole run's to the bit), 0.66 of it from rest.
    assert!(gap < 1e-6 * travel, "from final.csv: {gap:e} m off, of {travel:e} m");
    assert!(
        from_rest > 0.1 * travel,
        "from rest: {from_rest:e} m off, of {travel:e} m"
    );
}

/// A velocity error counts as a displacement over the shorter of the
/// sphere's drag time m / (6 pi mu a) and the flow time a / U0, in radii:
/// a heavy sphere's over the flow time, a light one's over its drag time
/// (in SI, where U0 is not 1).
#[test]
fn a_velocity_error_counts_over_the_drag_or_the_flow_time() {
    use nadare::integrators::Problem;
    let p = Physics::default();
    let a = 1e-3;
    let u0 = p.stokes_speed(Plane::Top, a);
    assert!((u0 - 1.0).abs() > 0.1, "U0 = {u0} m/s: the check needs it away from 1");
    let flow = a / u0;
    let drag = 6.0 * std::f64::consts::PI * p.viscosity * a;
    for density in [p.particle_density, 1e-3 * p.particle_density] {
        let i = inertia(&p, density, 0.5, a);
        let tau = i.mass(a) / drag;
        let (sys, y) = massive(p, Plane::Top, false, MobilityKind::StokesDrag, &[[0.0; 3]], &[a], i);
        let mut e = vec![0.0; y.len()];
        e[y.len() / 2] = 1e-3;
        let want = 1e-3 * tau.min(flow) / a;
        let got = sys.error_norm(&e);
        assert!(
            (got / want - 1.0).abs() < 1e-12,
            "density {density}: {got} against {want} (tau {tau} s, flow {flow} s)"
        );
    }
}

/// The kinetic energy is sum m v^2 / 2 over the velocities alone, the
/// positions' half of the state apart.
#[test]
fn the_kinetic_energy_is_of_the_velocities() {
    let p = Physics::default();
    let a = 1e-3;
    let i = inertia(&p, p.particle_density, 0.5, a);
    let pos = [[0.01, 0.02, 0.0], [0.03, -0.01, 0.0]];
    let (sys, mut y) = massive(p, Plane::Top, false, MobilityKind::StokesDrag, &pos, &[a, a], i);
    assert_eq!(sys.kinetic_energy(&y), 0.0);
    let half = y.len() / 2;
    y[half..].copy_from_slice(&[0.3, -0.1, 0.2, 0.4]);
    let want = 0.5 * i.mass(a) * (0.3f64.powi(2) + 0.1f64.powi(2) + 0.2f64.powi(2) + 0.4f64.powi(2));
    assert!(
        (sys.kinetic_energy(&y) / want - 1.0).abs() < 1e-14,
        "{} against {want}",
        sys.kinetic_energy(&y)
    );
}
