//! Energy-free overdamped relaxation: without gravity, an overlapping
//! polydisperse cluster only dissipates (dE/dt = -F.MF <= 0 for a positive
//! definite M). Every registered integrator, with every positive definite
//! mobility, in 2D and 3D, must keep the elastic energy from ever
//! increasing and bring it down by at least 12 orders of magnitude.

use nadare::integrators::REGISTRY;
use nadare::mobility::MobilityKind;
use nadare::state::Plane;
use nadare::validation::analytic::{relaxation, relaxation_cases};

#[test]
fn elastic_energy_never_increases_and_falls_twelve_orders() {
    for plane in [Plane::Top, Plane::ThreeD] {
        for kind in [MobilityKind::Rpy, MobilityKind::StokesDrag] {
            for spec in REGISTRY.iter().filter(|s| s.overdamped()) {
                let r = relaxation(spec, kind, plane);
                assert!(r.time.len() > 10);
                for case in relaxation_cases(spec, kind, plane, &r) {
                    case.assert();
                }
            }
        }
    }
}
