//! The dense 3N x 3N (2N x 2N in 2D) mobility matrix, for small-N checks
//! only: symmetry, positive definiteness, and products against the pair sum.

use super::MobilityKind;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Dense mobility matrix for `dims` packed coordinates per sphere, indexed
/// `dims * i + d` (sphere-major, unlike the packed state).
pub fn matrix(kind: MobilityKind, viscosity: f64, dims: usize, radius: &[f64], coords: &[f64]) -> DMatrix<f64> {
    let n = radius.len();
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
