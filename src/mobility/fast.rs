//! The fast pair sum: the far-field tensor for every pair, branch-free over
//! padded structure-of-arrays in 8 independent lanes (so the compiler
//! vectorises it), compiled for AVX-512 and AVX2 and picked at run time;
//! pairs closer than a_i + a_j are masked out here and added exactly from
//! the contact list (the overlap branches, or rp-paper's formula).
//!
//! On AVX-512 an explicit kernel replaces the division and square root by
//! the 14-bit reciprocal square root and two Newton steps (relative error
//! ~1e-16, so within 1e-12 of the plain sum, as `tests/mobility_matrix.rs`
//! checks); elsewhere the portable lanes are used.
//!
//! Each row is summed by one thread in a fixed order, so the result does
//! not depend on the thread count; nor on the MPI rank count, each rank
//! summing its block of rows ([`crate::ranks`]).

use super::MobilityKind;
use crate::neighbours::Pair;
use rayon::prelude::*;
use std::f64::consts::PI;

pub(super) const LANES: usize = 8;
pub(super) const ROWS_PER_TASK: usize = 32;

/// Padded copies of the inputs (zero force and radius in the padding, so
/// padded entries contribute exactly nothing).
#[derive(Debug, Clone, Default)]
pub struct Padded {
    pub(super) x: [Vec<f64>; 3],
    pub(super) f: [Vec<f64>; 3],
    pub(super) a: Vec<f64>,
}

impl Padded {
    pub(super) fn load(&mut self, dims: usize, radius: &[f64], coords: &[f64], forces: &[f64]) {
        let n = radius.len();
        let len = n.div_ceil(LANES) * LANES;
        for d in 0..dims {
            for (dst, src) in [(&mut self.x[d], coords), (&mut self.f[d], forces)] {
                dst.clear();
                dst.extend_from_slice(&src[d * n..(d + 1) * n]);
                dst.resize(len, 0.0);
            }
        }
        self.a.clear();
        self.a.extend_from_slice(radius);
        self.a.resize(len, 0.0);
    }
}

/// What the pair sum reads: packed coordinates and forces, and every pair
/// closer than a_i + a_j.
pub struct Input<'a> {
    pub dims: usize,
    pub radius: &'a [f64],
    pub coords: &'a [f64],
    pub forces: &'a [f64],
    pub near: &'a [Pair],
}

/// `rows[i] = sum_{j != i} mu M_ij F_j`.
pub fn pair_sum(kind: MobilityKind, input: &Input, pad: &mut Padded, rows: &mut [[f64; 3]]) {
    let Input {
        dims,
        radius,
        coords,
        forces,
        near,
    } = *input;
    pad.load(dims, radius, coords, forces);
    let p = &*pad;
    // This rank's rows only; the gather below brings the others'.
    let ranks = crate::ranks::world();
    let block = ranks.block(rows.len());
    let own = &mut rows[block.clone()];
    own.par_chunks_mut(ROWS_PER_TASK)
        .enumerate()
        .for_each(|(chunk, out)| far_rows_against(dims, p, p, block.start + chunk * ROWS_PER_TASK, Newton::Two, out));
    ranks.all_gather(rows.as_flattened_mut(), 3);
    // Every rank adds all the touching pairs, so all hold the same rows.
    add_touching(kind, dims, radius, coords, forces, near, rows);
}

/// The far-field part of rows start..start + out.len() alone, as
/// [`pair_sum`] computes them: a benchmark's sample of the O(N^2) sum.
pub fn sample_rows(dims: usize, radius: &[f64], coords: &[f64], forces: &[f64], start: usize, out: &mut [[f64; 3]]) {
    let mut pad = Padded::default();
    pad.load(dims, radius, coords, forces);
    out.par_chunks_mut(ROWS_PER_TASK)
        .enumerate()
        .for_each(|(chunk, rows)| far_rows_against(dims, &pad, &pad, start + chunk * ROWS_PER_TASK, Newton::Two, rows));
}

/// Newton steps on the AVX-512 kernel's 14-bit reciprocal square root:
/// two leave a relative error of about 1e-16 in 1/r, one about 6e-9
/// (1.5 * 2^-28), which a sum asked for to 1e-5 or coarser can take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Newton {
    One,
    #[default]
    Two,
}

impl Newton {
    /// A bound on each pair term's relative error: with y = 1/r to e, the
    /// tensor's y^3 (1 - s y^2) errs by at most 5 e (s y^2 <= 1/2 for
    /// separated spheres), e = 1.5 (2^-14)^2 after one step.
    pub fn pair_error(self) -> f64 {
        match self {
            Newton::One => 3e-8,
            Newton::Two => 1e-15,
        }
    }
}

/// Whether the pair sum takes its AVX-512 kernel on this CPU (else the
/// portable lanes). The two round differently, so runs with pair
/// hydrodynamics part in their last bits between CPUs (docs/design.md).
#[inline]
pub fn avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx512f");
    #[allow(unreachable_code)]
    false
}

/// out[k] += sum_j mu M_ij F_j over the spheres j of `sources`, for the
/// target sphere i = start + k of `targets`, far pairs only (pairs closer
/// than a_i + a_j, the self pair among them, are masked).
pub(super) fn far_rows_against(
    dims: usize,
    targets: &Padded,
    sources: &Padded,
    start: usize,
    newton: Newton,
    out: &mut [[f64; 3]],
) {
    #[cfg(target_arch = "x86_64")]
    if avx512() {
        // SAFETY: the CPU has AVX-512F, checked just above.
        unsafe {
            match (dims, newton) {
                (2, Newton::One) => avx512::far_rows::<2, 1>(targets, sources, start, out),
                (2, Newton::Two) => avx512::far_rows::<2, 2>(targets, sources, start, out),
                (_, Newton::One) => avx512::far_rows::<3, 1>(targets, sources, start, out),
                (_, Newton::Two) => avx512::far_rows::<3, 2>(targets, sources, start, out),
            }
        }
        return;
    }
    if dims == 2 {
        far_rows_2d(targets, sources, start, out)
    } else {
        far_rows_3d(targets, sources, start, out)
    }
}

/// The pairs closer than a_i + a_j (masked in the lanes) with the exact
/// tensor: few, so serial (and so in a fixed order).
pub(super) fn add_touching(
    kind: MobilityKind,
    dims: usize,
    radius: &[f64],
    coords: &[f64],
    forces: &[f64],
    near: &[Pair],
    rows: &mut [[f64; 3]],
) {
    let n = radius.len();
    for pr in near {
        let (i, j) = (pr.i as usize, pr.j as usize);
        let (dx, r2) = crate::state::separation(dims, coords, n, i, j);
        let Some((a, b)) = kind.pair(radius[i], radius[j], r2) else {
            continue;
        };
        let (mut fi_r, mut fj_r) = (0.0, 0.0);
        for d in 0..dims {
            fi_r += dx[d] * forces[d * n + i];
            fj_r += dx[d] * forces[d * n + j];
        }
        for d in 0..dims {
            rows[i][d] += a * forces[d * n + j] + b * fj_r * dx[d];
            rows[j][d] += a * forces[d * n + i] + b * fi_r * dx[d];
        }
    }
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn far_rows_2d(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    far_rows::<2>(t, p, start, out)
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn far_rows_3d(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    far_rows::<3>(t, p, start, out)
}

#[inline(always)]
fn far_rows<const D: usize>(t: &Padded, p: &Padded, start: usize, out: &mut [[f64; 3]]) {
    let c8 = 1.0 / (8.0 * PI);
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
                let mut dx = [0.0; D];
                let mut r2 = 0.0;
                let mut rf = 0.0;
                for d in 0..D {
                    dx[d] = xi[d] - xj[d][l];
                    r2 += dx[d] * dx[d];
                    rf += dx[d] * fj[d][l];
                }
                let reach = ai + aj[l];
                let inv_r2 = 1.0 / r2;
                let c = c8 * inv_r2.sqrt();
                let s = ai * ai + aj[l] * aj[l];
                let a = c * (1.0 + s * inv_r2 * (1.0 / 3.0));
                let b = c * inv_r2 * (1.0 - s * inv_r2);
                // The self pair (r = 0) and touching pairs are masked; a
                // select, so NaN or infinity from them goes nowhere.
                let far = r2 >= reach * reach;
                for d in 0..D {
                    let term = a * fj[d][l] + b * rf * dx[d];
                    acc[d][l] += if far { term } else { 0.0 };
                }
            }
            j += LANES;
        }
        for d in 0..D {
            row[d] += acc[d].iter().sum::<f64>();
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{Padded, LANES};
    use std::arch::x86_64::*;
    use std::f64::consts::PI;

    /// The far-field rows with 8-lane AVX-512 vectors.
    ///
    /// # Safety
    /// The CPU must support AVX-512F.
    #[target_feature(enable = "avx512f")]
    pub unsafe fn far_rows<const D: usize, const NEWTON: usize>(
        t: &Padded,
        p: &Padded,
        start: usize,
        out: &mut [[f64; 3]],
    ) {
        let len = p.a.len();
        let c8 = _mm512_set1_pd(1.0 / (8.0 * PI));
        let third = _mm512_set1_pd(1.0 / 3.0);
        let one = _mm512_set1_pd(1.0);
        let half = _mm512_set1_pd(0.5);
        let three_halves = _mm512_set1_pd(1.5);
        for (k, row) in out.iter_mut().enumerate() {
            let i = start + k;
            let xi: [__m512d; D] = std::array::from_fn(|d| _mm512_set1_pd(t.x[d][i]));
            let ai = _mm512_set1_pd(t.a[i]);
            let ai2 = _mm512_mul_pd(ai, ai);
            let mut acc = [_mm512_setzero_pd(); D];
            let mut j = 0;
            while j < len {
                // SAFETY: j + LANES <= len, the padded length of every array.
                let (aj, mut r2, mut rf) = unsafe {
                    (
                        _mm512_loadu_pd(p.a.as_ptr().add(j)),
                        _mm512_setzero_pd(),
                        _mm512_setzero_pd(),
                    )
                };
                let mut dx = [_mm512_setzero_pd(); D];
                let mut fj = [_mm512_setzero_pd(); D];
                for d in 0..D {
                    // SAFETY: as above.
                    let (xj, f) = unsafe {
                        (
                            _mm512_loadu_pd(p.x[d].as_ptr().add(j)),
                            _mm512_loadu_pd(p.f[d].as_ptr().add(j)),
                        )
                    };
                    dx[d] = _mm512_sub_pd(xi[d], xj);
                    fj[d] = f;
                    // Multiply then add, not fused: the same bits as the
                    // contact list's r2, so no pair is both masked here and
                    // missing there, or counted twice.
                    r2 = _mm512_add_pd(r2, _mm512_mul_pd(dx[d], dx[d]));
                    rf = _mm512_fmadd_pd(dx[d], f, rf);
                }
                let reach = _mm512_add_pd(ai, aj);
                let far = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(r2, _mm512_mul_pd(reach, reach));
                // 1/r: 14-bit estimate, Newton steps y (3/2 - r2 y^2 / 2).
                let mut y = _mm512_rsqrt14_pd(r2);
                let hr2 = _mm512_mul_pd(half, r2);
                for _ in 0..NEWTON {
                    y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(y, y), three_halves));
                }
                let inv_r2 = _mm512_mul_pd(y, y);
                let c = _mm512_mul_pd(c8, y);
                let s = _mm512_fmadd_pd(aj, aj, ai2);
                let si = _mm512_mul_pd(s, inv_r2);
                let a = _mm512_mul_pd(c, _mm512_fmadd_pd(si, third, one));
                let b = _mm512_mul_pd(_mm512_mul_pd(c, inv_r2), _mm512_sub_pd(one, si));
                let brf = _mm512_mul_pd(b, rf);
                for d in 0..D {
                    let term = _mm512_fmadd_pd(a, fj[d], _mm512_mul_pd(brf, dx[d]));
                    acc[d] = _mm512_mask_add_pd(acc[d], far, acc[d], term);
                }
                j += LANES;
            }
            for d in 0..D {
                row[d] += _mm512_reduce_add_pd(acc[d]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The portable lanes (used where the CPU has no AVX-512, so never on
    /// this project's machines unless called directly) against the
    /// Rotne-Prager-Yamakawa far field written out, pair by pair, and
    /// against the AVX-512 kernel where there is one.
    #[test]
    fn portable_lanes_are_the_far_field() {
        for dims in [2usize, 3] {
            let n = 21; // not a multiple of the lanes: padding is exercised
            let radius: Vec<f64> = (0..n).map(|i| 1.0 + 0.02 * i as f64).collect();
            // Spheres 3 apart on a skewed lattice: every pair is far.
            let mut coords = vec![0.0; dims * n];
            for i in 0..n {
                coords[i] = 3.0 * (i % 5) as f64 + 0.3 * (i / 5) as f64;
                coords[n + i] = 3.0 * (i / 5) as f64;
                if dims == 3 {
                    coords[2 * n + i] = 0.7 * (i % 3) as f64;
                }
            }
            let forces: Vec<f64> = (0..dims * n).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
            let mut pad = Padded::default();
            pad.load(dims, &radius, &coords, &forces);
            let mut rows = vec![[0.0; 3]; n];
            if dims == 2 {
                far_rows::<2>(&pad, &pad, 0, &mut rows);
            } else {
                far_rows::<3>(&pad, &pad, 0, &mut rows);
            }
            for i in 0..n {
                let mut want = [0.0; 3];
                for j in (0..n).filter(|&j| j != i) {
                    let dx: Vec<f64> = (0..dims).map(|d| coords[d * n + i] - coords[d * n + j]).collect();
                    let r2: f64 = dx.iter().map(|x| x * x).sum();
                    let r = r2.sqrt();
                    let s = radius[i].powi(2) + radius[j].powi(2);
                    let a = (1.0 + s / (3.0 * r2)) / (8.0 * PI * r);
                    let b = (1.0 - s / r2) / (8.0 * PI * r * r2);
                    let rf: f64 = (0..dims).map(|d| dx[d] * forces[d * n + j]).sum();
                    for d in 0..dims {
                        want[d] += a * forces[d * n + j] + b * rf * dx[d];
                    }
                }
                for d in 0..dims {
                    assert!(
                        (rows[i][d] - want[d]).abs() <= 1e-13 * want[d].abs().max(1.0),
                        "{dims}d row {i}: {rows:?}"
                    );
                }
                #[cfg(target_arch = "x86_64")]
                if avx512() {
                    let mut fast = vec![[0.0; 3]; n];
                    // SAFETY: the CPU has AVX-512F, checked just above.
                    unsafe {
                        if dims == 2 {
                            avx512::far_rows::<2, 2>(&pad, &pad, 0, &mut fast)
                        } else {
                            avx512::far_rows::<3, 2>(&pad, &pad, 0, &mut fast)
                        }
                    }
                    // One Newton step: 1/r to about 6e-9, each term to under 3e-8.
                    let mut rough = vec![[0.0; 3]; n];
                    // SAFETY: as above.
                    unsafe {
                        if dims == 2 {
                            avx512::far_rows::<2, 1>(&pad, &pad, 0, &mut rough)
                        } else {
                            avx512::far_rows::<3, 1>(&pad, &pad, 0, &mut rough)
                        }
                    }
                    for d in 0..dims {
                        assert!((fast[i][d] - want[d]).abs() <= 1e-12 * want[d].abs().max(1.0));
                        assert!((rough[i][d] - want[d]).abs() <= 1e-7 * want[d].abs().max(1.0));
                    }
                }
            }
        }
    }
}
