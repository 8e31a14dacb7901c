//! The no-slip slope's image terms of `rpy-wall`, summed over every pair and
//! every sphere with itself (its own image), in 8 lanes over the padded
//! arrays of [`fast`](super::fast), so the compiler vectorises it.
//!
//! The last packed coordinate is the height above the wall (side view: y,
//! z; 3D: x, y, z). Heights are the damped ones (at least the radius, see
//! [`super::Mobility`]), so the mirror distance is never below 2 a_i.

use super::fast::{Padded, LANES, ROWS_PER_TASK};
use super::kernels;
use rayon::prelude::*;

/// `rows[i] += sum_j mu W_ij F_j` over all j, i included; each MPI rank
/// sums its block of rows ([`crate::ranks`]), then all get every row.
pub fn add(dims: usize, pad: &Padded, rows: &mut [[f64; 3]]) {
    let ranks = crate::ranks::world();
    let block = ranks.block(rows.len());
    let own = &mut rows[block.clone()];
    own.par_chunks_mut(ROWS_PER_TASK).enumerate().for_each(|(chunk, out)| {
        let start = block.start + chunk * ROWS_PER_TASK;
        rows_against(dims, pad, pad, start, out)
    });
    ranks.all_gather(rows.as_flattened_mut(), 3);
}

/// The image terms of rows start..start + out.len() alone, added to
/// `out`: a benchmark's sample of the O(N^2) sum.
pub fn sample_rows(dims: usize, radius: &[f64], coords: &[f64], forces: &[f64], start: usize, out: &mut [[f64; 3]]) {
    let mut pad = Padded::default();
    pad.load(dims, radius, coords, forces);
    out.par_chunks_mut(ROWS_PER_TASK)
        .enumerate()
        .for_each(|(chunk, rows)| rows_against(dims, &pad, &pad, start + chunk * ROWS_PER_TASK, rows));
}

/// `out[k] += sum_j mu W_ij F_j` over the spheres j of `sources` (their
/// real positions: the mirror is taken here), for the target i = start + k
/// of `targets`.
pub fn rows_against(dims: usize, targets: &Padded, sources: &Padded, start: usize, out: &mut [[f64; 3]]) {
    if dims == 2 {
        rows_2d(targets, sources, start, out)
    } else {
        rows_3d(targets, sources, start, out)
    }
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn rows_2d(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    image_rows::<2>(t, p, start, out)
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn rows_3d(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    image_rows::<3>(t, p, start, out)
}

#[inline(always)]
fn image_rows<const D: usize>(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    let z = D - 1;
    let len = p.a.len();
    for (k, row) in out.iter_mut().enumerate() {
        let i = start + k;
        let xi: [f64; D] = std::array::from_fn(|d| t.x[d][i]);
        let ai = t.a[i];
        let mut acc = [[0.0f64; LANES]; D];
        let mut j = 0;
        while j < len {
            let xj: [&[f64; LANES]; D] = std::array::from_fn(|d| p.x[d][j..j + LANES].try_into().unwrap());
            let fj: [&[f64; LANES]; D] = std::array::from_fn(|d| p.f[d][j..j + LANES].try_into().unwrap());
            let aj: &[f64; LANES] = p.a[j..j + LANES].try_into().unwrap();
            for l in 0..LANES {
                // From j's mirror image to i; padding has zero force and
                // height, and a mirror distance of at least z_i > 0.
                let mut r = [0.0; D];
                for d in 0..z {
                    r[d] = xi[d] - xj[d][l];
                }
                r[z] = xi[z] + xj[z][l];
                let rho2: f64 = r.iter().map(|v| v * v).sum();
                let rho = rho2.sqrt();
                let inv = 1.0 / rho;
                let c = r[z] * inv;
                let [f1, f2, f3, f4, f5] = kernels::wall(ai, aj[l], rho, c, xj[z][l]);
                let mut ef = 0.0;
                for d in 0..D {
                    ef += r[d] * fj[d][l];
                }
                ef *= inv;
                let fz = fj[z][l];
                let along = (f2 * ef + f3 * fz) * inv;
                for d in 0..D {
                    acc[d][l] += f1 * fj[d][l] + along * r[d];
                }
                acc[z][l] += f4 * ef + f5 * fz;
            }
            j += LANES;
        }
        for d in 0..D {
            row[d] += acc[d].iter().sum::<f64>();
        }
    }
}
