//! One isolated sphere settles at the Stokes speed 2 (rho_p - rho_f) g a^2 / (9 mu),
//! along the slope in `top` and along the full gravity vector in `3d`.

mod common;
use common::*;
use nadare::integrators::Problem;
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::state::Plane;

fn stokes(p: &Physics, a: f64) -> f64 {
    2.0 * (p.particle_density - p.fluid_density) * p.g * a * a / (9.0 * p.viscosity)
}

#[test]
fn one_sphere_settles_at_the_stokes_speed_in_every_plane_and_mobility() {
    let p = Physics::default();
    let th = p.slope_deg.to_radians();
    let a = 1.3e-3;
    let u = stokes(&p, a);
    // Expected full 3D velocity per plane; the wall is far below.
    let cases = [
        (Plane::Top, [0.0, 0.0, 0.0], [0.0, -u * th.sin(), 0.0]),
        (Plane::Side, [0.0, 0.2, 0.5], [0.0, -u * th.sin(), -u * th.cos()]),
        (Plane::ThreeD, [0.1, 0.2, 0.5], [0.0, -u * th.sin(), -u * th.cos()]),
    ];
    for kind in MobilityKind::ALL {
        for (plane, pos, want) in cases {
            let (mut sys, y) = system(p, plane, plane != Plane::Top, kind, &[pos], &[a]);
            let mut v = vec![0.0; y.len()];
            sys.velocity(&y, &mut v);
            let got = nadare::state::expand(plane, &v, 1, 0);
            for d in 0..3 {
                let err = (got[d] - want[d]).abs() / u;
                assert!(
                    err <= 1e-12,
                    "{plane:?} {kind:?} axis {d}: {} vs {} (rel {err:e})",
                    got[d],
                    want[d]
                );
            }
        }
    }
    // The 3D speed is the full Stokes speed.
    let (mut sys, y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &[[0.0; 3]], &[a]);
    let mut v = vec![0.0; 3];
    sys.velocity(&y, &mut v);
    let speed = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(rel_err(speed, u) <= 1e-12, "speed {speed} vs {u}");
    assert!(rel_err(p.stokes_speed(Plane::ThreeD, a), u) <= 1e-12);
}
