//! The contact-implicit integrators with an approximate mobility: their
//! programme's operator J M J^T is then symmetric only to the fast far
//! field's accuracy. Pressed piles large enough for far boxes (and, above
//! the wall, for images in them), run under `fmm` at 1e-3 and 1e-6, follow
//! the same integrator under the direct sum, with the same work.

mod common;

use common::{integrate_at_most, integrator, system};
use nadare::integrators::Problem;
use nadare::mobility::{FarField, MobilityKind};
use nadare::state::Plane;

struct Pile {
    name: &'static str,
    plane: Plane,
    mobility: MobilityKind,
    spheres: usize,
}

const A: f64 = 1e-3;
const FLOW_TIMES: f64 = 2.0;

const PILES: [Pile; 3] = [
    Pile {
        name: "side, rpy-wall",
        plane: Plane::Side,
        mobility: MobilityKind::RpyWall,
        spheres: 400,
    },
    Pile {
        name: "3d, rpy-wall",
        plane: Plane::ThreeD,
        mobility: MobilityKind::RpyWall,
        spheres: 800,
    },
    Pile {
        name: "3d, rpy",
        plane: Plane::ThreeD,
        mobility: MobilityKind::Rpy,
        spheres: 800,
    },
];

/// Centroid and front (mean downslope position of the 1 % most downslope)
/// every tenth of the run, in radii, and the integrator's steps and
/// products.
fn run(pile: &Pile, name: &str, tolerance: f64, far_field: FarField) -> (Vec<[f64; 4]>, u64, u64) {
    use nadare::scenes::starters;
    let p = nadare::physics::Physics::default();
    let (pos, radius) = match pile.plane {
        Plane::Side => starters::triangle(pile.spheres, A, 0.05, None, [80.0 * A, 80.0 * A, 0.0], 2).unwrap(),
        _ => starters::ball(pile.spheres, A, 0.05, 15.0 * A, [0.0, 0.0, 15.0 * A], 2).unwrap(),
    };
    let (sys, mut y) = system(p, pile.plane, true, pile.mobility, &pos, &radius);
    let mut sys = sys.with_far_field(far_field).unwrap();
    let n = radius.len();
    let marks = |y: &[f64]| {
        let at: Vec<[f64; 3]> = (0..n).map(|i| nadare::state::expand(pile.plane, y, n, i)).collect();
        let (c, _) = nadare::measures::centroid_and_front(&at);
        [
            c[0] / A,
            c[1] / A,
            c[2] / A,
            nadare::measures::front_mean(&at, 0.01) / A,
        ]
    };
    let span = FLOW_TIMES * A / p.stokes_speed(pile.plane, A);
    let mut integ = integrator(name, p.contact_time(A), tolerance);
    let mut out = vec![marks(&y)];
    for _ in 0..10 {
        integrate_at_most(&mut sys, &mut y, integ.as_mut(), span / 10.0, 20_000, |_, _| {});
        out.push(marks(&y));
    }
    (out, integ.stats().steps, sys.evaluations())
}

fn deviation(got: &[[f64; 4]], want: &[[f64; 4]]) -> f64 {
    got.iter()
        .zip(want)
        .map(|(g, w)| (0..4).map(|k| (g[k] - w[k]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max)
}

/// Within 0.05 radii of the direct run at 1e-3 and 1e-3 radii at 1e-6
/// (measured, worst: 0.019 and 1.5e-6, on the side view's pile), in as
/// many steps and products within a fifth: the programme converges with
/// the approximate operator as with the exact one. Free space at 1e-3
/// only (a sedimenting ball, where differences grow fastest).
#[test]
fn contact_implicit_integrators_converge_under_fmm() {
    for (name, tolerance) in [("implicit", 0.1), ("implicit-x2", 0.1)] {
        for pile in &PILES {
            let (want, steps, products) = run(pile, name, tolerance, FarField::Direct);
            let accuracies: &[f64] = if pile.mobility == MobilityKind::Rpy {
                &[1e-3]
            } else {
                &[1e-3, 1e-6]
            };
            for &accuracy in accuracies {
                let (got, fmm_steps, fmm_products) = run(pile, name, tolerance, FarField::Fmm { accuracy });
                let d = deviation(&got, &want);
                let what = format!(
                    "{name} {} fmm {accuracy:e}: {d:.2e} radii off direct; steps {fmm_steps} (direct {steps}), products {fmm_products} (direct {products})",
                    pile.name
                );
                println!("{what}");
                let bound = if accuracy >= 1e-3 { 0.05 } else { 1e-3 };
                let near = |a: u64, b: u64| (a as f64 - b as f64).abs() <= 0.2 * b as f64;
                assert!(
                    d <= bound && near(fmm_steps, steps) && near(fmm_products, products),
                    "{what}"
                );
            }
        }
    }
}
