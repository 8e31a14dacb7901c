//! A dilute spherical cloud of spheres falls like a drop of equal
//! viscosity: U / U0 = 1 + (6/5) N a / R (Nitsche & Batchelor 1997).

mod common;
use common::*;
use nadare::integrators::Problem;
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::scenes::starters;
use nadare::state::Plane;

#[test]
fn sedimenting_cloud_mean_speed_matches_the_dilute_drop_law() {
    let p = Physics::default();
    let (n, a, phi) = (1000usize, 1e-3, 0.01);
    let cloud_radius = a * (n as f64 / phi).cbrt();
    let (pos, radius) = starters::ball(n, a, 0.0, cloud_radius, [0.0, 0.0, 1.0], 5).unwrap();
    let (mut sys, y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
    let mut v = vec![0.0; y.len()];
    sys.velocity(&y, &mut v);
    let th = p.slope_deg.to_radians();
    let g = [0.0, -th.sin(), -th.cos()];
    let mean: f64 = (0..n)
        .map(|i| (0..3).map(|d| v[d * n + i] * g[d]).sum::<f64>())
        .sum::<f64>()
        / n as f64;
    let u0 = p.stokes_speed(Plane::ThreeD, a);
    let want = 1.0 + 1.2 * n as f64 * a / cloud_radius;
    let got = mean / u0;
    eprintln!("U/U0 = {got:.4}, dilute theory {want:.4}");
    assert!(rel_err(got, want) <= 0.03, "U/U0 = {got}, dilute theory {want}");
    // Without hydrodynamic interaction the cloud is no faster than one sphere.
    let (mut drag, y) = system(p, Plane::ThreeD, false, MobilityKind::StokesDrag, &pos, &radius);
    drag.velocity(&y, &mut v);
    let lone: f64 = (0..n)
        .map(|i| (0..3).map(|d| v[d * n + i] * g[d]).sum::<f64>())
        .sum::<f64>()
        / n as f64;
    assert!(rel_err(lone / u0, 1.0) <= 1e-12);
}
