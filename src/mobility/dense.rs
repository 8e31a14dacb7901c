//! The dense 3N x 3N (2N x 2N in 2D) mobility matrix, for small-N checks
//! only: symmetry, positive definiteness, and products against the pair sum.

use super::MobilityKind;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Dense mobility matrix for `dims` packed coordinates per sphere, indexed
/// `dims * i + d` (sphere-major, unlike the packed state).
///
/// For `rpy-wall` the last coordinate is the height; heights below the
/// radius are raised to it and the matrix damped, B M B (see
/// [`super::Mobility`]).
pub fn matrix(kind: MobilityKind, viscosity: f64, dims: usize, radius: &[f64], coords: &[f64]) -> DMatrix<f64> {
    let n = radius.len();
    if kind == MobilityKind::RpyWall {
        return wall_matrix(viscosity, dims, radius, coords);
    }
    let mut m = DMatrix::zeros(dims * n, dims * n);
    for i in 0..n {
        for d in 0..dims {
            m[(dims * i + d, dims * i + d)] = 1.0 / (6.0 * PI * viscosity * radius[i]);
        }
        for j in 0..n {
            if i == j {
                continue;
            }
            let dx: Vec<f64> = (0..dims).map(|d| coords[d * n + i] - coords[d * n + j]).collect();
            let r2: f64 = dx.iter().map(|v| v * v).sum();
            if let Some((a, b)) = kind.pair(radius[i], radius[j], r2) {
                for p in 0..dims {
                    for q in 0..dims {
                        let delta = if p == q { a } else { 0.0 };
                        m[(dims * i + p, dims * j + q)] = (delta + b * dx[p] * dx[q]) / viscosity;
                    }
                }
            }
        }
    }
    m
}

fn wall_matrix(viscosity: f64, dims: usize, radius: &[f64], coords: &[f64]) -> DMatrix<f64> {
    let n = radius.len();
    let z = dims - 1;
    let height = |i: usize| coords[z * n + i];
    let mut raised = coords.to_vec();
    for i in 0..n {
        raised[z * n + i] = height(i).max(radius[i]);
    }
    let mut m = matrix(MobilityKind::Rpy, viscosity, dims, radius, &raised);
    for i in 0..n {
        for j in 0..n {
            let mut r: Vec<f64> = (0..dims).map(|d| raised[d * n + i] - raised[d * n + j]).collect();
            r[z] = raised[z * n + i] + raised[z * n + j];
            let rho = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            let e: Vec<f64> = r.iter().map(|v| v / rho).collect();
            let f = super::kernels::wall(radius[i], radius[j], rho, e[z], raised[z * n + j]);
            for p in 0..dims {
                for q in 0..dims {
                    let (zp, zq) = ((p == z) as u8 as f64, (q == z) as u8 as f64);
                    let delta = (p == q) as u8 as f64;
                    let w = f[0] * delta + f[1] * e[p] * e[q] + f[2] * e[p] * zq + f[3] * zp * e[q] + f[4] * zp * zq;
                    m[(dims * i + p, dims * j + q)] += w / viscosity;
                }
            }
        }
    }
    for i in 0..n {
        let bi = (height(i) / radius[i]).clamp(0.0, 1.0);
        for j in 0..n {
            let bj = (height(j) / radius[j]).clamp(0.0, 1.0);
            for p in 0..dims {
                for q in 0..dims {
                    m[(dims * i + p, dims * j + q)] *= bi * bj;
                }
            }
        }
    }
    m
}
