//! One isolated sphere settles at the Stokes speed 2 (rho_p - rho_f) g a^2 / (9 mu),
//! along the slope in `top` and along the full gravity vector in `3d`.

use approx::assert_relative_eq;
use nadare::integrators::Problem;
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::state::Plane;
use nadare::system::System;

#[test]
fn one_sphere_settles_at_the_stokes_speed_in_every_plane_and_mobility() {
    nadare::validation::analytic::stokes_law().assert();
}

#[test]
fn the_3d_speed_is_the_full_stokes_speed() {
    let p = Physics::default();
    let a = 1e-3;
    let u = 2.0 * (p.particle_density - p.fluid_density) * p.g * a * a / (9.0 * p.viscosity);
    let mut sys = System::new(p, Plane::ThreeD, false, MobilityKind::Rpy, vec![a]);
    let mut v = vec![0.0; 3];
    sys.velocity(&[0.0, 0.0, 0.0], &mut v);
    let speed = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert_relative_eq!(speed, u, max_relative = 1e-12);
    assert_relative_eq!(p.stokes_speed(Plane::ThreeD, a), u, max_relative = 1e-12);
    assert_relative_eq!(
        p.stokes_speed(Plane::Top, a),
        u * p.slope_deg.to_radians().sin(),
        max_relative = 1e-12
    );
}
