//! `rpy-wall`: the slope's image terms for unequal spheres are the Faxen
//! corrections of the Blake tensor (checked by finite differences of the
//! point-force part, independently of the closed form's derivation), the
//! matrix is symmetric positive definite also for spheres dipping into the
//! wall, the damping is continuous, and the fast sum is the dense matrix.

use nadare::mobility::{dense, kernels, Mobility, MobilityKind};
use nadare::validation::analytic::{crowded, rpy_wall_positive_definite};
use nalgebra::{DVector, Matrix3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MU: f64 = 1.82e-5;

/// The image tensor W_ij (times mu) for sphere i at `xi` and j at `xj`.
fn image(ai: f64, aj: f64, xi: [f64; 3], xj: [f64; 3]) -> Matrix3<f64> {
    let r = [xi[0] - xj[0], xi[1] - xj[1], xi[2] + xj[2]];
    let rho = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let e = r.map(|c| c / rho);
    let f = kernels::wall(ai, aj, rho, e[2], xj[2]);
    Matrix3::from_fn(|p, q| {
        let (zp, zq) = ((p == 2) as u8 as f64, (q == 2) as u8 as f64);
        f[0] * (p == q) as u8 as f64 + f[1] * e[p] * e[q] + f[2] * e[p] * zq + f[3] * zp * e[q] + f[4] * zp * zq
    })
}

/// Laplacian in the first (`at_i`) or second position by central
/// differences of step h.
fn laplacian(
    g: &dyn Fn([f64; 3], [f64; 3]) -> Matrix3<f64>,
    xi: [f64; 3],
    xj: [f64; 3],
    at_i: bool,
    h: f64,
) -> Matrix3<f64> {
    let mut sum = -6.0 * g(xi, xj);
    for d in 0..3 {
        for s in [-1.0, 1.0] {
            let (mut a, mut b) = (xi, xj);
            if at_i {
                a[d] += s * h;
            } else {
                b[d] += s * h;
            }
            sum += g(a, b);
        }
    }
    sum / (h * h)
}

#[test]
fn unequal_radius_terms_are_the_faxen_laplacians_of_the_blake_tensor() {
    let blake = |a: [f64; 3], b: [f64; 3]| image(0.0, 0.0, a, b);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let xi = [
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(1.5..4.0),
        ];
        let xj = [
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(1.5..4.0),
        ];
        let (ai, aj) = (rng.random_range(0.5..1.4), rng.random_range(0.5..1.4));
        let h = 1e-2;
        let lap_i = laplacian(&blake, xi, xj, true, h);
        let lap_j = laplacian(&blake, xi, xj, false, h);
        let lap_ij = laplacian(&|a, b| laplacian(&blake, a, b, false, h), xi, xj, true, h);
        let faxen =
            blake(xi, xj) + lap_i * (ai * ai / 6.0) + lap_j * (aj * aj / 6.0) + lap_ij * (ai * ai * aj * aj / 36.0);
        let got = image(ai, aj, xi, xj);
        let finite = got - blake(xi, xj);
        worst = worst.max((got - faxen).amax() / finite.amax());
    }
    // Central differences: O(h^2) ~ 1e-4 of the finite-size part.
    assert!(
        worst < 1e-3,
        "closed form vs Faxen laplacians: {worst:e} of the finite-size part"
    );
}

#[test]
fn rpy_wall_is_symmetric_positive_definite_into_the_wall() {
    for case in rpy_wall_positive_definite(300) {
        case.assert();
    }
    // The configurations do reach into the wall.
    let dipping = (0..300)
        .filter(|&seed| {
            let (c, r) = crowded(seed, 3);
            let n = r.len();
            (0..n).any(|i| c[2 * n + i] < r[i])
        })
        .count();
    assert!(dipping > 200, "only {dipping} of 300 configurations dip into the wall");
}

#[test]
fn damping_is_continuous_at_one_radius_and_quadratic_below() {
    let a = 1e-3;
    let speed = |h: f64| {
        let mut v = [0.0; 3];
        Mobility::new(MobilityKind::RpyWall, MU).apply(3, &[a], &[0.0, 0.0, h], &[1e-6, 0.0, 1e-6], &mut v);
        (v[0], v[2])
    };
    let (above, below) = (speed(a * (1.0 + 1e-12)), speed(a * (1.0 - 1e-12)));
    assert!((above.0 - below.0).abs() <= 1e-10 * above.0 && (above.1 - below.1).abs() <= 1e-10 * above.1);
    let half = speed(0.5 * a);
    assert!((half.0 / above.0 - 0.25).abs() < 1e-12 && (half.1 / above.1 - 0.25).abs() < 1e-12);
    // Rotne-Prager-Blake at h = a: parallel 1/2, normal 1/4 of Stokes.
    let stokes = 1e-6 / (6.0 * std::f64::consts::PI * MU * a);
    assert!((above.0 / stokes - 0.5).abs() < 1e-9 && (above.1 / stokes - 0.25).abs() < 1e-9);
}

#[test]
fn fast_wall_sum_equals_the_dense_matrix() {
    for seed in 0..30 {
        for dims in [2, 3] {
            let (coords, radius) = crowded(seed, dims);
            let n = radius.len();
            let mut rng = ChaCha8Rng::seed_from_u64(seed + 7);
            let f: Vec<f64> = (0..dims * n).map(|_| rng.random_range(-1e-6..1e-6)).collect();
            let m = dense::matrix(MobilityKind::RpyWall, MU, dims, &radius, &coords);
            let vd = m * DVector::from_fn(dims * n, |k, _| f[(k % dims) * n + k / dims]);
            let mut mob = Mobility::new(MobilityKind::RpyWall, MU);
            for plain in [false, true] {
                let mut v = vec![0.0; dims * n];
                if plain {
                    mob.apply_plain(dims, &radius, &coords, &f, &mut v);
                } else {
                    mob.apply(dims, &radius, &coords, &f, &mut v);
                }
                let scale = vd.amax();
                for k in 0..dims * n {
                    let got = v[(k % dims) * n + k / dims];
                    assert!(
                        (got - vd[k]).abs() <= 1e-12 * scale,
                        "{dims}D seed {seed} plain {plain}: {got} vs {}",
                        vd[k]
                    );
                }
            }
        }
    }
}

#[test]
fn far_above_the_wall_rpy_wall_tends_to_rpy() {
    let (coords, radius) = crowded(3, 3);
    let n = radius.len();
    let lifted: Vec<f64> = coords
        .iter()
        .enumerate()
        .map(|(k, &c)| if k >= 2 * n { c + 10.0 } else { c })
        .collect();
    let f: Vec<f64> = (0..3 * n).map(|k| 1e-6 * ((k % 7) as f64 - 3.0)).collect();
    let (mut free, mut wall) = (vec![0.0; 3 * n], vec![0.0; 3 * n]);
    Mobility::new(MobilityKind::Rpy, MU).apply(3, &radius, &lifted, &f, &mut free);
    Mobility::new(MobilityKind::RpyWall, MU).apply(3, &radius, &lifted, &f, &mut wall);
    let scale = free.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let worst = free.iter().zip(&wall).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    // 10 m above: the image terms are ~ (9/16) a / h ~ 1e-4 of the self term.
    assert!(worst < 2e-4 && worst > 1e-6, "{worst:e}");
}
