//! The far field's check: the relative 2-norm error of a product's rows
//! against the direct sum over a sample of them, with the direct sum's own
//! kernels (a run measures it at every frame, `nadare velocities` once).

use crate::mobility::{kernels, MobilityKind};
use rayon::prelude::*;

/// The relative 2-norm error of `rows` against the direct sum over
/// `sample` evenly spaced rows of those `keep` takes (all when there are
/// fewer): `kind`'s pair tensor, and for `rpy-wall` every sphere's image
/// tensor too (at the raised coordinates and damped forces given).
#[allow(clippy::too_many_arguments)]
pub fn sampled_error(
    kind: MobilityKind,
    dims: usize,
    radius: &[f64],
    coords: &[f64],
    forces: &[f64],
    rows: &[[f64; 3]],
    sample: usize,
    keep: impl Fn(usize) -> bool,
) -> f64 {
    let n = radius.len();
    let kept: Vec<usize> = (0..n).filter(|&i| keep(i)).collect();
    let m = sample.min(kept.len()).max(1);
    let z = dims - 1;
    let wall = kind.needs_wall();
    let picks: Vec<usize> = (0..m).filter_map(|k| kept.get(k * kept.len() / m).copied()).collect();
    let (num, den) = picks
        .par_iter()
        .map(|&i| {
            let mut want = [0.0; 3];
            for j in 0..n {
                let (dx, r2) = crate::state::separation(dims, coords, n, i, j);
                let fj: [f64; 3] = std::array::from_fn(|d| if d < dims { forces[d * n + j] } else { 0.0 });
                if j != i {
                    let (a, b) = kind.pair(radius[i], radius[j], r2).unwrap_or((0.0, 0.0));
                    let rf: f64 = (0..dims).map(|d| dx[d] * fj[d]).sum();
                    for d in 0..dims {
                        want[d] += a * fj[d] + b * rf * dx[d];
                    }
                }
                if wall {
                    let mut r = dx;
                    r[z] = coords[z * n + i] + coords[z * n + j];
                    let rho = (0..dims).map(|d| r[d] * r[d]).sum::<f64>().sqrt();
                    let [f1, f2, f3, f4, f5] = kernels::wall(radius[i], radius[j], rho, r[z] / rho, coords[z * n + j]);
                    let ef: f64 = (0..dims).map(|d| r[d] * fj[d]).sum::<f64>() / rho;
                    let along = (f2 * ef + f3 * fj[z]) / rho;
                    for d in 0..dims {
                        want[d] += f1 * fj[d] + along * r[d];
                    }
                    want[z] += f4 * ef + f5 * fj[z];
                }
            }
            let err: f64 = (0..dims).map(|d| (rows[i][d] - want[d]).powi(2)).sum();
            let norm: f64 = (0..dims).map(|d| want[d] * want[d]).sum();
            (err, norm)
        })
        .reduce(|| (0.0, 0.0), |p, q| (p.0 + q.0, p.1 + q.1));
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        num.sqrt()
    }
}
