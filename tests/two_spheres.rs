//! Two spheres against the closed-form RPY tensor (Zuk et al. 2014) in all
//! three branches, and RPY against exact two-sphere hydrodynamics.

mod common;
use common::*;
use nadare::integrators::Problem;
use nadare::mobility::{Mobility, MobilityKind};
use nadare::physics::Physics;
use nadare::state::Plane;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const MU: f64 = 1.82e-5;

/// Closed-form M_12 of Zuk, Wajnryb, Mizerski & Szymczak (2014), eqs. as
/// printed: scalar coefficients of I and of rhat rhat.
fn zuk(a1: f64, a2: f64, r: f64) -> (f64, f64) {
    if r > a1 + a2 {
        let s = a1 * a1 + a2 * a2;
        let pre = 1.0 / (8.0 * PI * MU * r);
        (pre * (1.0 + s / (3.0 * r * r)), pre * (1.0 - s / (r * r)))
    } else if r > (a1 - a2).abs() {
        let pre = 1.0 / (6.0 * PI * MU * a1 * a2);
        let d2 = (a1 - a2).powi(2);
        let iso = (16.0 * r.powi(3) * (a1 + a2) - (d2 + 3.0 * r * r).powi(2)) / (32.0 * r.powi(3));
        let rr = 3.0 * (d2 - r * r).powi(2) / (32.0 * r.powi(3));
        (pre * iso, pre * rr)
    } else {
        (1.0 / (6.0 * PI * MU * a1.max(a2)), 0.0)
    }
}

fn unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
    let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    v.map(|c| c / n)
}

/// Velocities of both spheres for arbitrary forces, through the packed
/// mobility product, against the closed form.
#[test]
fn pair_velocities_match_the_closed_form_in_all_three_branches() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let a = 1e-3;
    let mut branches = [0usize; 3];
    for (a1, a2) in [(a, a), (a, 0.6 * a), (0.75 * a, 1.25 * a)] {
        for k in 0..=60 {
            // r/a from 0.3 to 10, log-spaced.
            let r = a * 0.3 * (10.0f64 / 0.3).powf(k as f64 / 60.0);
            let n = unit(&mut rng);
            let f = [unit(&mut rng), unit(&mut rng)].map(|u| u.map(|c| c * 1e-6));
            let pos = [
                [0.01, -0.02, 0.03],
                [0.01 - r * n[0], -0.02 - r * n[1], 0.03 - r * n[2]],
            ];
            let coords: Vec<f64> = (0..3).flat_map(|d| [pos[0][d], pos[1][d]]).collect();
            let forces: Vec<f64> = (0..3).flat_map(|d| [f[0][d], f[1][d]]).collect();
            let mut v = vec![0.0; 6];
            Mobility::new(MobilityKind::Rpy, MU).apply(3, &[a1, a2], &coords, &forces, &mut v);

            let (c_iso, c_rr) = zuk(a1, a2, r);
            branches[if r > a1 + a2 {
                0
            } else if r > (a1 - a2).abs() {
                1
            } else {
                2
            }] += 1;
            for (i, (ai, fo)) in [(a1, 1), (a2, 0)].into_iter().enumerate() {
                let fn_dot: f64 = (0..3).map(|d| n[d] * f[fo][d]).sum();
                for d in 0..3 {
                    let want = f[i][d] / (6.0 * PI * MU * ai) + c_iso * f[fo][d] + c_rr * fn_dot * n[d];
                    let got = v[d * 2 + i];
                    let scale = 1e-6 / (6.0 * PI * MU * a1.min(a2));
                    assert!(
                        ((got - want) / scale).abs() <= 1e-12,
                        "a1 {a1} a2 {a2} r/a {} sphere {i} axis {d}: {got} vs {want}",
                        r / a
                    );
                }
            }
        }
    }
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

#[test]
fn rp_paper_equals_rpy_for_separated_spheres() {
    for (a1, a2) in [(1.0f64, 1.0f64), (1.0, 0.5)] {
        // Separations in units of the contact distance a1 + a2.
        for x in [1.0001, 1.5, 5.0] {
            let r2 = (x * (a1 + a2)).powi(2);
            assert_eq!(
                nadare::mobility::kernels::rpy(a1, a2, r2),
                nadare::mobility::kernels::rp_paper(a1, a2, r2)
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

/// Sedimenting pair speed U/U0 from the RPY kernel (equal spheres).
fn rpy_speed(x: f64, along: bool) -> f64 {
    let (iso, rr) = nadare::mobility::kernels::rpy(1.0, 1.0, x * x);
    1.0 + 6.0 * PI * (iso + if along { rr * x * x } else { 0.0 })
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
            (rpy_speed(x, true) - rpy_along).abs() <= 5e-5,
            "along at {x}: {} vs {rpy_along}",
            rpy_speed(x, true)
        );
        assert!((rpy_speed(x, false) - rpy_broad).abs() <= 5e-5, "broadside at {x}");
        assert!((100.0 * (rpy_along / exact_along - 1.0) - dev_along).abs() <= 0.051);
        assert!((100.0 * (rpy_broad / exact_broad - 1.0) - dev_broad).abs() <= 0.051);
    }
    let contact = &rows[0];
    let along = rpy_speed(contact[0], true) / contact[1] - 1.0;
    let broad = rpy_speed(contact[0], false) / contact[4] - 1.0;
    assert!((along - 0.048).abs() < 0.001, "along at contact {along}");
    assert!((broad - 0.030).abs() < 0.002, "broadside at contact {broad}");
}
