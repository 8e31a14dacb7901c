//! The fast far field of `rpy-wall` against its direct sum: spheres
//! touching the wall and far above it, piles pressed onto it with contacts
//! (contact forces dominating, the hard case), sparse clouds, in the side
//! view and in 3D, at accuracies from 1e-3 to 1e-8.

mod common;

use common::piles::{self, Config, A};
use nadare::mobility::fmm::{self, Params};
use nadare::mobility::{FarField, Mobility, MobilityKind};
use nadare::neighbours::CellList;

/// The direct pair sum's rows (free space and images), for spheres at or
/// above one radius (no damping).
fn direct_rows(c: &Config) -> Vec<[f64; 3]> {
    let n = c.radius.len();
    let mut v = vec![0.0; c.coords.len()];
    Mobility::new(MobilityKind::RpyWall, 1.0).apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    (0..n)
        .map(|i| {
            std::array::from_fn(|d| {
                if d < c.dims {
                    v[d * n + i] - c.forces[d * n + i] / (6.0 * std::f64::consts::PI * c.radius[i])
                } else {
                    0.0
                }
            })
        })
        .collect()
}

fn relative(got: &[[f64; 3]], want: &[[f64; 3]]) -> f64 {
    let num: f64 = got
        .iter()
        .zip(want)
        .flat_map(|(g, w)| (0..3).map(move |d| (g[d] - w[d]).powi(2)))
        .sum();
    let den: f64 = want.iter().flat_map(|w| w.iter().map(|x| x * x)).sum();
    (num / den).sqrt()
}

/// Velocities from `rpy-wall` with `far_field` (the damping of spheres
/// dipping into the wall included).
fn velocities(c: &Config, far_field: FarField) -> Vec<f64> {
    let mut v = vec![0.0; c.coords.len()];
    Mobility::new(MobilityKind::RpyWall, 1.0)
        .with_far_field(far_field)
        .unwrap()
        .apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    v
}

/// The relative 2-norm error of `got` in the pair sum's share of `want`
/// (velocities less the damped self term B^2 F / (6 pi a)).
fn pair_error(c: &Config, got: &[f64], want: &[f64]) -> f64 {
    let n = c.radius.len();
    let z = (c.dims - 1) * n;
    let num: f64 = got.iter().zip(want).map(|(g, w)| (g - w).powi(2)).sum();
    let den: f64 = want
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let i = k % n;
            let b = (c.coords[z + i] / c.radius[i]).clamp(0.0, 1.0);
            (w - b * b * c.forces[k] / (6.0 * std::f64::consts::PI * c.radius[i])).powi(2)
        })
        .sum();
    (num / den).sqrt()
}

fn fmm(accuracy: f64) -> FarField {
    FarField::Fmm { accuracy }
}

/// Held-out cases (seeds and sizes the tables were not chosen on), in the
/// side view and in 3D: clouds touching the wall, with and without a net
/// force, and 100 radii above it; a sparse cloud; a pile pressed into the
/// wall with its weight on it.
#[test]
fn wall_fmm_meets_the_requested_accuracy() {
    for dims in [2, 3] {
        let n = if dims == 2 { 6000 } else { 5000 };
        let cases = [
            piles::cloud(dims, n, 21, 0.1, 0.8),
            piles::cloud(dims, n, 22, 0.1, 0.5),
            piles::lifted(piles::cloud(dims, n, 23, 0.1, 0.8), 100.0 * A),
            piles::cloud(dims, n, 24, 0.01, 0.5),
            piles::pile(dims, n, 25, 0.05),
        ];
        for c in &cases {
            let want = velocities(c, FarField::Direct);
            for accuracy in [1e-3, 1e-4, 1e-6, 1e-8] {
                let e = pair_error(c, &velocities(c, fmm(accuracy)), &want);
                assert!(e <= accuracy, "{} at {accuracy:e}: {e:e}", c.name);
            }
        }
    }
}

/// Where every pair is near (30 spheres and their images in one leaf,
/// dipping into the wall), the fast sum is the direct one: the same
/// formulas, to rounding (two Newton steps on 1/r below 1e-5).
#[test]
fn close_pairs_are_the_direct_formulas() {
    for dims in [2, 3] {
        let c = piles::pile(dims, 30, 3, 0.05);
        let want = velocities(&c, FarField::Direct);
        let e = pair_error(&c, &velocities(&c, fmm(1e-6)), &want);
        assert!(e <= 1e-14, "{}: {e:e}", c.name);
    }
}

/// The same bits for one thread and two.
#[test]
fn wall_fmm_does_not_depend_on_the_thread_count() {
    let c = piles::pile(3, 6000, 2, 0.05);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| velocities(&c, fmm(1e-6)))
    };
    let (one, two) = (run(1), run(2));
    assert!(one.iter().zip(&two).all(|(a, b)| a.to_bits() == b.to_bits()));
}

/// The frame check's sampled error is the whole error when it samples
/// every row (no sphere damped), and a pair part off by 1 % is caught.
#[test]
fn the_wall_check_measures_the_error() {
    let c = piles::lifted(piles::pile(3, 4000, 5, 0.05), 0.3 * A);
    let n = c.radius.len();
    let m = Mobility::new(MobilityKind::RpyWall, 1.0)
        .with_far_field(fmm(1e-3))
        .unwrap();
    let want = velocities(&c, FarField::Direct);
    let v = velocities(&c, fmm(1e-3));
    let whole = pair_error(&c, &v, &want);
    let (sampled, _) = m
        .far_field_error(c.dims, &c.radius, &c.coords, &c.forces, &v, n)
        .unwrap();
    assert!((sampled / whole - 1.0).abs() < 1e-6, "{sampled:e} against {whole:e}");
    let off: Vec<f64> = v
        .iter()
        .enumerate()
        .map(|(k, vk)| vk + 0.01 * (vk - c.forces[k] / (6.0 * std::f64::consts::PI * c.radius[k % n])))
        .collect();
    let (e, asked) = m
        .far_field_error(c.dims, &c.radius, &c.coords, &c.forces, &off, 128)
        .unwrap();
    assert!(e > asked && (e - 0.01).abs() < 2e-3, "{e:e}");
}

/// The accuracy bounds what a run evaluates: a crowded 3D pile of 20000
/// spheres pressed into the slope, overlapping by up to half a radius, its
/// forces the scene's own (contact springs, 1e4 times its weight), through
/// the path of `nadare velocities` and a run's frames (whose check tightens
/// the far field where the table's row misses), against the direct sum,
/// in free space (`rpy`) and above the wall (`rpy-wall`), at 1e-3 and 1e-4.
#[test]
fn the_accuracy_bounds_a_contact_pile() {
    use nadare::driver::Simulation;
    use nadare::scenes::Scene;
    let c = piles::pile(3, 20000, 31, 0.0);
    let n = c.radius.len();
    let positions: Vec<[f64; 3]> = (0..n).map(|i| std::array::from_fn(|d| c.coords[d * n + i])).collect();
    let evaluate = |mobility: &str, far_field: &str| {
        let text = format!("[scene]\nplane = \"3d\"\n[hydrodynamics]\nmobility = \"{mobility}\"\n{far_field}\n");
        let scene = Scene::with_particles(
            &text,
            std::path::Path::new("pile.toml"),
            positions.clone(),
            c.radius.clone(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let mut sim = Simulation::new(&scene);
        let (obs, measured) = sim.observe_checked().unwrap_or_else(|e| panic!("{e}"));
        (obs, measured, sim.system.far_field_rungs(), scene.physics.viscosity)
    };
    for mobility in ["rpy", "rpy-wall"] {
        let (want, _, _, mu) = evaluate(mobility, "");
        for accuracy in [1e-3, 1e-4] {
            let (got, measured, rungs, _) =
                evaluate(mobility, &format!("far_field = \"fmm\"\naccuracy = {accuracy:e}"));
            let (mut num, mut den) = (0.0, 0.0);
            for (i, p) in positions.iter().enumerate() {
                let b = if mobility == "rpy-wall" {
                    (p[2] / c.radius[i]).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                for d in 0..3 {
                    let own = b * b * want.force[i][d] / (6.0 * std::f64::consts::PI * mu * c.radius[i]);
                    num += (got.velocity[i][d] - want.velocity[i][d]).powi(2);
                    den += (want.velocity[i][d] - own).powi(2);
                }
            }
            let e = (num / den).sqrt();
            let measured = measured.expect("fmm measures its error");
            println!("{mobility} {accuracy:e}: error {e:.3e}, sampled {measured:.3e}, {rungs} rungs tightened");
            assert!(
                e <= accuracy && measured <= accuracy,
                "{mobility} at {accuracy:e}: {e:e} (sampled {measured:e})"
            );
        }
    }
}

/// Prints error and time over orders and opening angles as CSV (how the
/// wall's table in `Params::for_accuracy` was chosen): `cargo test
/// --release --test far_field_wall calibrate -- --ignored --nocapture`.
#[test]
#[ignore]
fn calibrate() {
    println!("dims,config,theta,order,error,seconds");
    for dims in [3, 2] {
        let configs = [
            piles::lifted(piles::pile(dims, 20000, 7, 0.0), 0.3 * A),
            piles::lifted(piles::pile(dims, 20000, 7, 0.05), 0.3 * A),
            piles::cloud(dims, 20000, 7, 0.1, 0.5),
            piles::cloud(dims, 20000, 7, 0.1, 0.8),
        ];
        for c in &configs {
            let want = direct_rows(c);
            let mut near = Vec::new();
            CellList::default().contacts(c.dims, &c.coords, &c.radius, 0.0, &mut near);
            for theta in [0.25, 0.3, 0.4, 0.5, 0.6, 0.7] {
                for order in 4usize..=16 {
                    if theta > 0.45 && order > 13 || theta < 0.35 && order < 7 {
                        continue;
                    }
                    let params = Params {
                        order,
                        theta,
                        leaf: 64,
                        newton: fmm::Newton::Two,
                    };
                    let mut rows = vec![[0.0; 3]; c.radius.len()];
                    let input = fmm::Input {
                        kind: MobilityKind::RpyWall,
                        params,
                        dims,
                        radius: &c.radius,
                        coords: &c.coords,
                        forces: &c.forces,
                        near: &near,
                    };
                    let t = std::time::Instant::now();
                    fmm::WallFmm::default().pair_sum(&input, &mut rows);
                    let secs = t.elapsed().as_secs_f64();
                    println!(
                        "{dims},{},{theta},{order},{:.3e},{secs:.4}",
                        c.name,
                        relative(&rows, &want)
                    );
                }
            }
        }
    }
}
