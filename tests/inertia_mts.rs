//! `mts-inertial`'s own checks beyond the inertial suite (which runs it on
//! lone spheres, pairs and piles): what its frozen pair terms cost in
//! accuracy where they change over an outer step.

mod common;
use common::*;
use nadare::integrators::{self, Problem, Spec};
use nadare::mobility::MobilityKind;
use nadare::physics::{DragForm, Inertia, Physics};
use nadare::state::Plane;

fn spec(name: &str) -> &'static Spec {
    integrators::REGISTRY.iter().find(|s| s.name == name).expect(name)
}

/// Two unequal spheres (radii a and 0.6 a, 3 a apart across gravity) fall
/// from rest at St = 1 for the larger, in either drag form: the larger
/// falls faster, so their pair terms change along the way: the separation
/// grows by about 2 radii over the 12 flow times. Against `exponential` at 1e-10
/// radii, `mts-inertial` (inner steps at 1e-10) errs first order in its
/// outer step: the error halves with it (observed order within 0.25 of 1),
/// and is 0.028 radii (resistance) and 0.0082 (relaxation) at a tenth of
/// a flow time (measured; bound 0.05).
#[test]
fn the_frozen_pair_terms_err_first_order_in_the_outer_step() {
    let p = Physics::default();
    let a: f64 = 1e-3;
    let radius = [a, 0.6 * a];
    let pos = [[0.0; 3], [3.0 * a, 0.0, 0.0]];
    let density = p.density_for_stokes(Plane::ThreeD, a, 1.0);
    let flow = a / p.stokes_speed(Plane::ThreeD, a);
    let t_end = 12.0 * flow;
    for form in [DragForm::Resistance, DragForm::Relaxation] {
        let i = Inertia {
            mass_density: density,
            drag: true,
            gamma_n: 0.0,
            slope_dashpot: false,
            form,
        };
        let run = |name: &str, dt: f64, tolerance: f64| {
            let (sys, x) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &radius);
            let mut sys = sys.with_inertia(Some(i));
            let mut y = [x.clone(), vec![0.0; x.len()]].concat();
            let mut integ = build(spec(name), dt, tolerance);
            integrate(&mut sys, &mut y, integ.as_mut(), t_end, |_, _| {});
            (sys, y)
        };
        let (sys, want) = run("exponential", 1e-3 * flow, 1e-10);
        let gap = (0..3).map(|d| (want[2 * d + 1] - want[2 * d]).powi(2)).sum::<f64>();
        let drift = gap.sqrt() / a - 3.0;
        assert!(drift.abs() > 1.0, "{form:?}: the pair moved {drift} radii apart");
        let errors: Vec<f64> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&s| {
                let (_, got) = run("mts-inertial", s * flow, 1e-10);
                let diff: Vec<f64> = got.iter().zip(&want).map(|(g, w)| g - w).collect();
                sys.error_norm(&diff)
            })
            .collect();
        let order = (errors[1] / errors[2]).log2();
        println!("{form:?}: drift {drift:.2} radii, errors {errors:?}, order {order:.3}");
        assert!(
            (order - 1.0).abs() <= 0.25,
            "{form:?}: order {order:.2}, errors {errors:?}"
        );
        assert!(errors[0] < 0.05, "{form:?}: {errors:?} radii at a tenth of a flow time");
    }
}
