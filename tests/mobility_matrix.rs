//! The mobility matrix is symmetric positive definite for random
//! polydisperse overlapping configurations (rpy, stokes-drag), the packed
//! product equals the dense matrix, and rp-paper is not positive definite.

use nadare::mobility::{dense, Mobility, MobilityKind};
use nadare::validation::analytic::{crowded, definiteness};
use nalgebra::DVector;
use quickcheck::QuickCheck;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MU: f64 = 1.82e-5;

fn spd(kind: MobilityKind, seed: u64, dims: usize) -> Result<(), String> {
    let (min_eig, asym) = definiteness(kind, seed, dims);
    if asym > 1e-14 {
        return Err(format!("asymmetry {asym:e}"));
    }
    if min_eig <= 1e-10 {
        return Err(format!("smallest eigenvalue / largest entry {min_eig:e}"));
    }
    let (coords, radius) = crowded(seed, dims);
    if dense::matrix(kind, MU, dims, &radius, &coords).cholesky().is_none() {
        return Err("Cholesky failed".into());
    }
    Ok(())
}

#[test]
fn rpy_and_stokes_drag_are_spd_for_random_overlapping_polydisperse_configurations() {
    fn prop(seed: u64) -> bool {
        let mut ok = true;
        for kind in [MobilityKind::Rpy, MobilityKind::StokesDrag] {
            for dims in [2, 3] {
                if let Err(e) = spd(kind, seed, dims) {
                    eprintln!("seed {seed}, {kind:?}, {dims}D: {e}");
                    ok = false;
                }
            }
        }
        ok
    }
    QuickCheck::new().tests(300).quickcheck(prop as fn(u64) -> bool);
}

#[test]
fn the_random_configurations_do_overlap() {
    let mut overlapping = 0;
    for seed in 0..100 {
        let (c, r) = crowded(seed, 3);
        let n = r.len();
        let any = (0..n).any(|i| {
            (0..i).any(|j| (0..3).map(|d| (c[d * n + i] - c[d * n + j]).powi(2)).sum::<f64>() < (r[i] + r[j]).powi(2))
        });
        overlapping += any as usize;
    }
    assert!(overlapping >= 90, "only {overlapping} of 100 configurations overlap");
}

#[test]
fn rp_paper_is_not_positive_definite_for_two_equal_spheres_at_r_equal_a() {
    nadare::validation::analytic::rp_paper_indefinite().assert();
    let a = 1e-3;
    let rpy = dense::matrix(MobilityKind::Rpy, MU, 3, &[a, a], &[0.0, a, 0.0, 0.0, 0.0, 0.0]);
    assert!(rpy.symmetric_eigen().eigenvalues.min() > 0.1 / (6.0 * std::f64::consts::PI * MU * a));
}

#[test]
fn rpy_positive_definite_case_passes() {
    nadare::validation::analytic::rpy_positive_definite(100).assert();
}

/// The parallel packed pair sum is the dense matrix product.
#[test]
fn packed_product_equals_the_dense_matrix_product() {
    for seed in 0..20 {
        for dims in [2, 3] {
            for kind in MobilityKind::ALL.into_iter().filter(|k| !k.needs_wall()) {
                let (coords, radius) = crowded(seed, dims);
                let n = radius.len();
                let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000);
                let f: Vec<f64> = (0..dims * n).map(|_| rng.random_range(-1e-6..1e-6)).collect();
                let mut v = vec![0.0; dims * n];
                Mobility::new(kind, MU).apply(dims, &radius, &coords, &f, &mut v);
                let m = dense::matrix(kind, MU, dims, &radius, &coords);
                let fd = DVector::from_fn(dims * n, |k, _| f[(k % dims) * n + k / dims]);
                let vd = m * fd;
                let scale = vd.amax();
                for k in 0..dims * n {
                    let got = v[(k % dims) * n + k / dims];
                    assert!(
                        (got - vd[k]).abs() <= 1e-12 * scale,
                        "{kind:?} {dims}D seed {seed}: {got} vs {}",
                        vd[k]
                    );
                }
            }
        }
    }
}

/// The fast kernel (lanes, masks, contact-list correction) against the
/// plain sum, on crowded avalanches with many contacts, to 1e-12.
#[test]
fn fast_kernel_equals_the_plain_sum() {
    use nadare::scenes::starters;
    for dims in [2usize, 3] {
        for kind in [MobilityKind::Rpy, MobilityKind::RpPaper] {
            // Place without contact, then squeeze by 5 %: many overlaps.
            let (pos, radius) = if dims == 2 {
                starters::disk(1003, 1e-3, 0.05, None, 0.05, 9).unwrap()
            } else {
                starters::ball(1003, 1e-3, 0.05, 0.02, [0.0; 3], 9).unwrap()
            };
            let plane = if dims == 2 {
                nadare::state::Plane::Top
            } else {
                nadare::state::Plane::ThreeD
            };
            let squeezed: Vec<[f64; 3]> = pos.iter().map(|p| p.map(|c| 0.95 * c)).collect();
            let state = nadare::state::State::from_positions(plane, &squeezed, radius.clone());
            let n = radius.len();
            let mut rng = ChaCha8Rng::seed_from_u64(4);
            let f: Vec<f64> = (0..dims * n).map(|_| rng.random_range(-1e-6..1e-6)).collect();
            let (mut fast, mut plain) = (vec![0.0; dims * n], vec![0.0; dims * n]);
            let mut m = Mobility::new(kind, MU);
            m.apply(dims, &radius, &state.coords, &f, &mut fast);
            m.apply_plain(dims, &radius, &state.coords, &f, &mut plain);
            let scale = plain.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let worst = fast.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
            assert!(worst <= 1e-12, "{kind:?} {dims}D: {worst:e}");
            let mut near = vec![];
            nadare::neighbours::CellList::default().contacts(dims, &state.coords, &radius, 0.0, &mut near);
            assert!(near.len() > 100, "{dims}D: only {} overlapping pairs", near.len());
        }
    }
}
