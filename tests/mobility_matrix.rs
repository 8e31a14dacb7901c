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

/// `count` spheres of 1 mm (+- 5 %) placed without contact in a disk (2D)
/// or a ball (3D), then squeezed by 5 %: many overlaps. Returns the state
/// and the radii.
fn squeezed_pile(dims: usize, count: usize, seed: u64) -> (nadare::state::State, Vec<f64>) {
    use nadare::scenes::starters;
    let (pos, radius) = if dims == 2 {
        starters::disk(count, 1e-3, 0.05, None, 0.05, seed).unwrap()
    } else {
        starters::ball(count, 1e-3, 0.05, 0.02, [0.0; 3], seed).unwrap()
    };
    let plane = if dims == 2 {
        nadare::state::Plane::Top
    } else {
        nadare::state::Plane::ThreeD
    };
    let squeezed: Vec<[f64; 3]> = pos.iter().map(|p| p.map(|c| 0.95 * c)).collect();
    (
        nadare::state::State::from_positions(plane, &squeezed, radius.clone()),
        radius,
    )
}

/// The fast kernel (lanes, masks, contact-list correction) against the
/// plain sum, on crowded avalanches with many contacts, to 1e-12.
#[test]
fn fast_kernel_equals_the_plain_sum() {
    for dims in [2usize, 3] {
        for kind in [MobilityKind::Rpy, MobilityKind::RpPaper] {
            let (state, radius) = squeezed_pile(dims, 1003, 9);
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

/// The product of forces on a few spheres (the contact programme's
/// expansions) against the full plain sum of the same forces, on a
/// squeezed pile where the chosen spheres overlap their neighbours: the
/// same to 1e-13, with `fmm` too (its pair terms are exact), and with the
/// wall's images on the pile lifted until a few spheres dip into the wall.
#[test]
fn the_few_spheres_product_equals_the_full_one() {
    use nadare::mobility::FarField;
    for dims in [2usize, 3] {
        let (state, radius) = squeezed_pile(dims, 600, 3);
        let n = radius.len();
        let mut near = vec![];
        nadare::neighbours::CellList::default().contacts(dims, &state.coords, &radius, 0.0, &mut near);
        // Both spheres of three overlapping pairs, and one lone sphere.
        let mut sources: Vec<usize> = near[..3].iter().flat_map(|p| [p.i as usize, p.j as usize]).collect();
        sources.push(n / 2);
        sources.sort_unstable();
        sources.dedup();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut f = vec![0.0; dims * n];
        for &i in &sources {
            (0..dims).for_each(|d| f[d * n + i] = rng.random_range(-1e-6..1e-6));
        }
        let fmm = FarField::Fmm { accuracy: 1e-6 };
        for (kind, far) in [
            (MobilityKind::Rpy, FarField::Direct),
            (MobilityKind::Rpy, fmm),
            (MobilityKind::RpPaper, FarField::Direct),
            (MobilityKind::StokesDrag, FarField::Direct),
        ] {
            let mut m = Mobility::new(kind, MU).with_far_field(far).unwrap();
            let (mut few, mut plain) = (vec![1.0; dims * n], vec![0.0; dims * n]);
            m.apply_sparse(dims, &radius, &state.coords, &sources, &f, &mut few);
            m.apply_plain(dims, &radius, &state.coords, &f, &mut plain);
            let scale = plain.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let worst = few.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
            assert!(worst <= 1e-13, "{kind:?} {far:?} {dims}D: {worst:e}");
        }
        // On the wall: the pile's lowest sources 0.5 radii into it (damped,
        // B = 0.5), the others above.
        let z = (dims - 1) * n;
        let low = sources
            .iter()
            .map(|&i| state.coords[z + i])
            .fold(f64::INFINITY, f64::min);
        let lifted: Vec<f64> = (0..dims * n)
            .map(|k| state.coords[k] + if k >= z { 0.5e-3 - low } else { 0.0 })
            .collect();
        let dipped = (0..n).filter(|&i| lifted[z + i] < radius[i]).count();
        assert!(dipped > 0, "{dims}D: no sphere dips into the wall");
        let mut m = Mobility::new(MobilityKind::RpyWall, MU);
        let (mut few, mut plain) = (vec![1.0; dims * n], vec![0.0; dims * n]);
        m.apply_sparse(dims, &radius, &lifted, &sources, &f, &mut few);
        m.apply_plain(dims, &radius, &lifted, &f, &mut plain);
        let scale = plain.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let worst = few.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
        assert!(worst <= 1e-13, "rpy-wall {dims}D: {worst:e}, {dipped} dipped");
    }
}
