//! Two spheres against the closed-form RPY tensor (Zuk et al. 2014) in all
//! three branches, and RPY against exact two-sphere hydrodynamics.

mod common;
use common::*;
use nadare::integrators::Problem;
use nadare::mobility::MobilityKind;
use nadare::physics::Physics;
use nadare::state::Plane;
use nadare::validation::analytic::rpy_pair_speed;
use std::f64::consts::PI;

/// Velocities of both spheres for arbitrary forces, through the packed
/// mobility product, against the closed form, in all three branches.
#[test]
fn pair_velocities_match_the_closed_form_in_all_three_branches() {
    let (case, branches) = nadare::validation::analytic::two_sphere_closed_form();
    case.assert();
    assert!(branches.iter().all(|&b| b > 5), "every branch exercised: {branches:?}");
}

/// The tensor is continuous where the branches meet.
#[test]
fn rpy_is_continuous_across_branches() {
    for (a1, a2) in [(1.0, 1.0), (1.0, 0.4)] {
        for r in [a1 + a2, f64::abs(a1 - a2)] {
            if r == 0.0 {
                continue;
            }
            let (lo, hi) = (r * (1.0 - 1e-9), r * (1.0 + 1e-9));
            let (al, bl) = nadare::mobility::kernels::rpy(a1, a2, lo * lo);
            let (ah, bh) = nadare::mobility::kernels::rpy(a1, a2, hi * hi);
            let scale = 1.0 / (6.0 * PI * a1.min(a2));
            assert!((al - ah).abs() / scale < 1e-7, "iso at r = {r}: {al} vs {ah}");
            assert!((bl * lo * lo - bh * hi * hi).abs() / scale < 1e-7, "rr at r = {r}");
        }
    }
}

/// `rp-paper` is the paper's eq. (4), written out here from its own
/// constants: u_i(j) = 1/(8 pi mu r) [I + rr/r^2] F_j + a^2/(12 pi mu r^3)
/// [I - 3 rr/r^2] F_j, so M_ij = A I + B rr with mu A = 1/(8 pi r) +
/// a^2/(12 pi r^3) and mu B r^2 = 1/(8 pi r) - a^2/(4 pi r^3); at every
/// distance, touching or not. `rpy` equals it for separated equal spheres
/// (and differs once they overlap).
#[test]
fn rp_paper_is_the_papers_equation_and_rpy_agrees_apart() {
    let a = 1.3e-3;
    for x in [0.6, 1.0, 1.0001, 1.5, 5.0, 40.0] {
        let r = x * 2.0 * a;
        let want_a = 1.0 / (8.0 * PI * r) + a * a / (12.0 * PI * r.powi(3));
        let want_br2 = 1.0 / (8.0 * PI * r) - a * a / (4.0 * PI * r.powi(3));
        let (ka, kb) = nadare::mobility::kernels::rp_paper(a, a, r * r);
        assert!((ka / want_a - 1.0).abs() < 1e-14, "A at r = {x} contact distances");
        assert!(
            (kb * r * r / want_br2 - 1.0).abs() < 1e-12,
            "B at r = {x} contact distances"
        );
        let (ra, rb) = nadare::mobility::kernels::rpy(a, a, r * r);
        if x >= 1.0 {
            // (At contact the branches meet.)
            assert!(
                (ra / want_a - 1.0).abs() < 1e-12 && (rb * r * r / want_br2 - 1.0).abs() < 1e-10,
                "rpy at {x}"
            );
        } else {
            assert!(
                (ra - ka).abs() > 1e-3 * ka.abs(),
                "rpy should take its overlap branch at {x}"
            );
        }
    }
}

/// Two equal separated spheres sedimenting through the whole system
/// (gravity, no contact): U/U0 = 1 + 3a/(2r) - a^3/r^3 along the line of
/// centres, 1 + 3a/(4r) + a^3/(2r^3) broadside.
#[test]
fn sedimenting_pair_speeds_match_the_rpy_closed_forms() {
    let p = Physics::default();
    let a = 1e-3;
    let u0 = p.stokes_speed(Plane::ThreeD, a);
    let th = p.slope_deg.to_radians();
    let g = [0.0, -th.sin(), -th.cos()];
    let across = [1.0, 0.0, 0.0];
    for x in [2.2, 3.0, 5.0, 10.0] {
        let r = x * a;
        for (dir, want) in [
            (g, 1.0 + 1.5 / x - 1.0 / x.powi(3)),
            (across, 1.0 + 0.75 / x + 0.5 / x.powi(3)),
        ] {
            let pos = [[0.0, 0.0, 1.0], [r * dir[0], r * dir[1], 1.0 + r * dir[2]]];
            let (mut sys, y) = system(p, Plane::ThreeD, false, MobilityKind::Rpy, &pos, &[a, a]);
            let mut v = vec![0.0; 6];
            sys.velocity(&y, &mut v);
            let speed = (0..3).map(|d| v[d * 2] * g[d]).sum::<f64>() / u0;
            assert!(rel_err(speed, want) <= 1e-12, "r/a {x}: {speed} vs {want}");
        }
    }
}

/// The table in docs/hydrodynamics.md is what the kernel gives, and its
/// known deviation from exact hydrodynamics holds: +4.8 % along the line of
/// centres and about +3 % broadside at contact.
#[test]
fn docs_table_of_rpy_against_exact_hydrodynamics_is_current() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/hydrodynamics.md")).unwrap();
    let rows: Vec<Vec<f64>> = doc
        .lines()
        .skip_while(|l| !l.starts_with("| r/a"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.split('|')
                .filter_map(|c| c.trim().trim_end_matches('%').trim_start_matches('+').parse().ok())
                .collect()
        })
        .collect();
    assert!(rows.len() >= 7, "table rows: {}", rows.len());
    for row in &rows {
        let [x, exact_along, rpy_along, dev_along, exact_broad, rpy_broad, dev_broad] = row[..] else {
            panic!("row {row:?}")
        };
        assert!(
            (rpy_pair_speed(x, true) - rpy_along).abs() <= 5e-5,
            "along at {x}: {} vs {rpy_along}",
            rpy_pair_speed(x, true)
        );
        assert!((rpy_pair_speed(x, false) - rpy_broad).abs() <= 5e-5, "broadside at {x}");
        assert!((100.0 * (rpy_along / exact_along - 1.0) - dev_along).abs() <= 0.051);
        assert!((100.0 * (rpy_broad / exact_broad - 1.0) - dev_broad).abs() <= 0.051);
    }
    let contact = &rows[0];
    let along = rpy_pair_speed(contact[0], true) / contact[1] - 1.0;
    let broad = rpy_pair_speed(contact[0], false) / contact[4] - 1.0;
    assert!((along - 0.048).abs() < 0.001, "along at contact {along}");
    assert!((broad - 0.030).abs() < 0.002, "broadside at contact {broad}");
}

/// A sphere dropped from 20 radii onto one resting on the slope lands on it
/// and stays there: contacts that form long after the start are found (a
/// neighbour list built once, never rebuilt, lets it fall through).
#[test]
fn a_sphere_dropped_onto_another_lands_on_it() {
    let p = Physics::default();
    let a = 1e-3;
    let pos = [[0.0, 0.0, a], [0.0, 0.0, 21.0 * a]];
    let (mut sys, mut y) = system(p, Plane::Side, true, MobilityKind::StokesDrag, &pos, &[a, a]);
    let u0 = p.buoyant_weight(a) / p.drag(a);
    // Falling 19 radii at U0 cos(slope) takes 27 flow times; run 40.
    let mut integ = integrator("adaptive", 0.1 * p.contact_time(a), 1e-4);
    let mut closest = f64::INFINITY;
    integrate(&mut sys, &mut y, integ.as_mut(), 40.0 * a / u0, |_, y| {
        // Packed as (y0, y1, z0, z1).
        closest = closest.min(((y[1] - y[0]).powi(2) + (y[3] - y[2]).powi(2)).sqrt());
    });
    let gap = ((y[1] - y[0]).powi(2) + (y[3] - y[2]).powi(2)).sqrt() / a;
    assert!(closest > 1.99 * a, "came within {} radii", closest / a);
    assert!((gap - 2.0).abs() < 0.01, "ends {gap} radii apart, not resting on it");
}
