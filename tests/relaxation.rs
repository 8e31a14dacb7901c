//! Energy-free overdamped relaxation: without gravity, an overlapping
//! polydisperse cluster only dissipates (dE/dt = -F.MF <= 0 for a positive
//! definite M). Every integrator, with every positive definite mobility,
//! must keep the elastic energy from ever increasing and bring it down by at
//! least 12 orders of magnitude.

mod common;
use common::*;
use nadare::integrators::REGISTRY;
use nadare::mobility::MobilityKind;
use nadare::state::Plane;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A jittered cubic (square in 2D) lattice at spacing 1.8 a: every
/// neighbour pair overlaps by about a tenth of a radius.
fn cluster(plane: Plane) -> (Vec<[f64; 3]>, Vec<f64>) {
    let a = 1e-3;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut pos = vec![];
    let (nx, nz) = if plane == Plane::ThreeD { (3, 3) } else { (5, 1) };
    for i in 0..nx {
        for j in 0..nx {
            for k in 0..nz {
                let mut p = [0.0; 3];
                for (d, c) in plane.free_axes().iter().zip([i, j, k]) {
                    p[*d] = 1.8 * a * c as f64 + rng.random_range(-0.05..0.05) * a;
                }
                if plane.slot(2).is_some() {
                    p[2] += 0.1; // far above the slope; no wall here anyway
                }
                pos.push(p);
            }
        }
    }
    let radius = (0..pos.len()).map(|_| a * rng.random_range(0.9..1.1)).collect();
    (pos, radius)
}

const FLOOR: f64 = 1e-20;

#[test]
fn elastic_energy_never_increases_and_falls_twelve_orders() {
    let physics = no_gravity();
    for plane in [Plane::Top, Plane::ThreeD] {
        let (pos, radius) = cluster(plane);
        let tau = physics.contact_time(1e-3);
        for kind in [MobilityKind::Rpy, MobilityKind::StokesDrag] {
            for spec in REGISTRY {
                let (mut sys, mut y) = system(physics, plane, false, kind, &pos, &radius);
                let e0 = energy(&mut sys, &y);
                assert!(e0 > 0.0);
                let mut integ = integrator(spec.name, 0.1 * tau, 1e-9);
                let mut last = e0;
                let mut worst_rise: f64 = 0.0;
                integrate(&mut sys, &mut y, integ.as_mut(), 400.0 * tau, |sys, y| {
                    let e = energy(sys, y);
                    // Below 1e-20 E0 overlaps are ~1e-10 a, a few thousand
                    // ulps of the positions: rounding, not dynamics.
                    if last > FLOOR * e0 {
                        worst_rise = worst_rise.max((e - last) / e0);
                    }
                    last = e;
                });
                let label = format!("{} {plane:?} {kind:?}", spec.name);
                assert!(worst_rise <= 0.0, "{label}: energy rose by {worst_rise:e} of E0");
                assert!(
                    last <= 1e-12 * e0,
                    "{label}: E/E0 = {:e} after {} steps",
                    last / e0,
                    integ.stats().steps
                );
            }
        }
    }
}
