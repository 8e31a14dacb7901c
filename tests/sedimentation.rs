//! A dilute spherical cloud of spheres falls like a drop of equal
//! viscosity: U / U0 = 1 + (6/5) N a / R (Nitsche & Batchelor 1997).

use nadare::integrators::Problem;
use nadare::mobility::MobilityKind;
use nadare::validation::cloud;

#[test]
fn sedimenting_cloud_mean_speed_matches_the_dilute_drop_law() {
    let case = cloud::mean_speed_case(1000, 0.01, 5);
    eprintln!("{}", case.checks);
    case.assert();
}

#[test]
fn without_hydrodynamic_interaction_the_cloud_is_no_faster_than_one_sphere() {
    let (sys, y, _) = cloud::cloud(300, 0.01, 5);
    let mut drag = nadare::system::System::new(
        sys.physics,
        sys.plane,
        false,
        MobilityKind::StokesDrag,
        sys.radius.clone(),
    );
    let mut v = vec![0.0; y.len()];
    drag.velocity(&y, &mut v);
    let u0 = sys.physics.stokes_speed(sys.plane, 1e-3);
    let n = sys.len();
    for i in 0..n {
        let speed = (0..3).map(|d| v[d * n + i].powi(2)).sum::<f64>().sqrt();
        assert!(((speed - u0) / u0).abs() <= 1e-12);
    }
}
