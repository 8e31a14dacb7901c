//! The M2L kernel and the transpose of its sources in AVX-512 vectors
//! (the portable lanes of the parent are the reference they match bitwise).

use super::{M2l, BATCH};
use std::arch::x86_64::*;

/// [`super::m2l_lanes`] in 8-lane vectors.
///
/// # Safety
/// The CPU must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub unsafe fn m2l_lanes<const F: usize>(m2l: &M2l, t: &[[f64; BATCH]], scaled: &[[[f64; BATCH]; F]], lam: &mut [f64]) {
    for (q, count) in m2l.blocks() {
        // SAFETY: the CPU has AVX-512F (this function's contract).
        unsafe {
            match count {
                4 => block::<F, 4>(m2l, q, t, scaled, lam),
                3 => block::<F, 3>(m2l, q, t, scaled, lam),
                2 => block::<F, 2>(m2l, q, t, scaled, lam),
                _ => block::<F, 1>(m2l, q, t, scaled, lam),
            }
        }
    }
}

/// [`super::transpose`]'s whole blocks of eight; returns how many
/// entries it wrote.
///
/// # Safety
/// The CPU must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub unsafe fn transpose(sets: &[&[f64]; BATCH], out: &mut [[f64; BATCH]]) -> usize {
    let n = out.len().min(sets.iter().map(|s| s.len()).min().unwrap_or(0));
    let whole = n / BATCH * BATCH;
    for (block, cols) in out[..whole].chunks_exact_mut(BATCH).enumerate() {
        let at = block * BATCH;
        // SAFETY: at + 8 <= the length of every set.
        let r: [__m512d; BATCH] = std::array::from_fn(|b| unsafe { _mm512_loadu_pd(sets[b].as_ptr().add(at)) });
        // Pairs of rows interleaved, then 128-bit halves, then 256-bit.
        let t: [__m512d; BATCH] = std::array::from_fn(|k| {
            let (a, b) = (r[k / 2 * 2], r[k / 2 * 2 + 1]);
            if k % 2 == 0 {
                _mm512_unpacklo_pd(a, b)
            } else {
                _mm512_unpackhi_pd(a, b)
            }
        });
        // Even or odd 128-bit halves of two vectors.
        let halves = |a, b, odd: bool| {
            if odd {
                _mm512_shuffle_f64x2::<0xDD>(a, b)
            } else {
                _mm512_shuffle_f64x2::<0x88>(a, b)
            }
        };
        let pairs = [(0, 2), (1, 3), (4, 6), (5, 7)];
        let s: [__m512d; BATCH] = std::array::from_fn(|k| {
            let (a, b) = pairs[k / 2];
            halves(t[a], t[b], k % 2 == 1)
        });
        // Element j of every row: j = 0 and 4 sit in s[0] and s[4],
        // 1 and 5 in s[2] and s[6], 2 and 6 in s[1] and s[5], 3 and 7
        // in s[3] and s[7].
        let from = [(0, 4), (2, 6), (1, 5), (3, 7)];
        let columns: [__m512d; BATCH] = std::array::from_fn(|j| {
            let (a, b) = from[j % 4];
            halves(s[a], s[b], j >= 4)
        });
        for (col, v) in cols.iter_mut().zip(columns) {
            // SAFETY: stores one [f64; 8].
            unsafe { _mm512_storeu_pd(col.as_mut_ptr(), v) };
        }
    }
    whole
}

/// R targets from position q on, of one degree.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn block<const F: usize, const R: usize>(
    m2l: &M2l,
    q: usize,
    t: &[[f64; BATCH]],
    scaled: &[[[f64; BATCH]; F]],
    lam: &mut [f64],
) {
    let sums = m2l.rows::<R>(q);
    let mut acc = [[_mm512_setzero_pd(); F]; R];
    for (k, s) in scaled[..sums[0].len()].iter().enumerate() {
        // SAFETY: each load reads one [f64; 8].
        let sv: [__m512d; F] = std::array::from_fn(|f| unsafe { _mm512_loadu_pd(s[f].as_ptr()) });
        for r in 0..R {
            let g = &t[sums[r][k] as usize];
            let gv = unsafe { _mm512_loadu_pd(g.as_ptr()) };
            for f in 0..F {
                acc[r][f] = _mm512_fmadd_pd(gv, sv[f], acc[r][f]);
            }
        }
    }
    for (acc, &n) in acc.iter().zip(&m2l.kept[q..q + R]) {
        let n = n as usize;
        for f in 0..F {
            let mut x = [0.0; BATCH];
            // SAFETY: stores one [f64; 8].
            unsafe { _mm512_storeu_pd(x.as_mut_ptr(), acc[f]) };
            lam[n * F + f] += super::lane_sum(x);
        }
    }
}
