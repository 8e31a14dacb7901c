//! The multipole-to-local translation (M2L): the derivatives of 1/|R| by
//! the recurrence, a box's multipoles folded by the harmonic reduction, and
//! the batched, vectorised sum over the kept indices (an AVX-512 kernel and
//! a portable one, bitwise alike).

use super::{Indices, NONE};

impl Indices {
    /// Coefficient products of one field's M2L.
    pub fn m2l_len(&self) -> usize {
        self.m2l.sum.len()
    }

    /// D_m(R) = d^m (1/|R|) for every index the M2L reads (m_z <= 2: sums
    /// of kept indices), by position in `summed` (so that the M2L's
    /// working set stays in the first-level cache), for `BATCH` separations
    /// at once (lanes); the recurrence lowers m, so these need no others.
    #[allow(clippy::needless_range_loop)] // three axes, indexed alike
    #[inline(always)]
    fn derivatives_batch(&self, r: &[[f64; BATCH]; 3], t: &mut [[f64; BATCH]]) {
        let r2: [f64; BATCH] = std::array::from_fn(|b| r[0][b] * r[0][b] + r[1][b] * r[1][b] + r[2][b] * r[2][b]);
        let inv_r2 = r2.map(|x| 1.0 / x);
        t[0] = inv_r2.map(f64::sqrt);
        let m2l = &self.m2l;
        for (q, &m) in m2l.summed.iter().enumerate().skip(1) {
            let m = m as usize;
            let mut sum = [0.0; BATCH];
            for d in 0..3 {
                let a = m2l.down1[q][d];
                if a != NONE {
                    let (c, ta) = (self.rec1[m][d], t[a as usize]);
                    for b in 0..BATCH {
                        sum[b] += c * r[d][b] * ta[b];
                    }
                }
                let i = m2l.down2[q][d];
                if i != NONE {
                    let (c, ti) = (self.rec2[m][d], t[i as usize]);
                    for b in 0..BATCH {
                        sum[b] += c * ti[b];
                    }
                }
            }
            t[q] = std::array::from_fn(|b| -sum[b] * inv_r2[b]);
        }
    }

    /// A box's multipoles (F fields, interleaved) in the form the M2L takes
    /// them, M_k (-1)^|k| / k!: done once per box, after the upward pass,
    /// rather than at each of its translations. In 3D the harmonic
    /// reduction then folds the moments with k_z >= 2 onto the kept
    /// indices (k_z <= 1; about half the M2L's products), and the kept
    /// coefficients move to the front, where the M2L reads them.
    pub fn to_m2l_source<const F: usize>(&self, m: &mut [f64]) {
        for (mk, &s) in m.chunks_exact_mut(F).zip(&self.sign_fact) {
            for x in mk {
                *x *= s;
            }
        }
        for &(k, low) in &self.fold {
            for f in 0..F {
                let v = m[k as usize * F + f];
                for &j in &low {
                    m[j as usize * F + f] -= v;
                }
            }
        }
        // The kept coefficients to the front (in place: the q-th kept index
        // is at least q), where the M2L reads them in one run.
        for (q, &k) in self.m2l.kept.iter().enumerate() {
            for f in 0..F {
                m[q * F + f] = m[k as usize * F + f];
            }
        }
    }

    /// Adds to `scratch` the local expansions of up to `BATCH` multipole
    /// sets about a centre at R_b = target - source_b (`m(b)` gives set
    /// b's coefficients in the form of [`Indices::to_m2l_source`], `r[d][b]`
    /// its separation; `count` sets are used), for
    /// [`Indices::m2l_finish`] to add to a local expansion. Vectorised over
    /// the sets: every coefficient product of the M2L is one lane-wide
    /// multiply-add.
    #[inline(always)]
    pub fn m2l_batch<'a, const F: usize>(
        &self,
        m: impl Fn(usize) -> &'a [f64],
        mut r: [[f64; BATCH]; 3],
        count: usize,
        scratch: &mut M2lScratch<F>,
    ) {
        let len = self.len();
        // Unused lanes: a harmless separation and zero multipoles.
        for (d, axis) in r.iter_mut().enumerate() {
            axis[count..].fill(if d == 0 { 1.0 } else { 0.0 });
        }
        let kept = &self.m2l.kept;
        scratch.t.resize(self.m2l.summed.len(), [0.0; BATCH]);
        scratch.scaled.resize(kept.len(), [[0.0; BATCH]; F]);
        scratch.lam.resize(len * F, 0.0);
        self.derivatives_batch(&r, &mut scratch.t);
        // By kept coefficient, the eight sets' values side by side (unused
        // lanes read zeros).
        let run = kept.len() * F;
        scratch.zeros.resize(run, 0.0);
        let sets: [&[f64]; BATCH] =
            std::array::from_fn(|b| if b < count { &m(b)[..run] } else { &scratch.zeros[..run] });
        transpose(&sets, scratch.scaled.as_flattened_mut());
        m2l_lanes::<F>(&self.m2l, &scratch.t, &scratch.scaled, &mut scratch.lam);
    }

    /// L += the batches' sum since the last call (their n! L_n for the
    /// kept n, the others by harmonicity), which is then cleared: once per
    /// box with far boxes, after its batches.
    #[inline(always)]
    pub fn m2l_finish<const F: usize>(&self, scratch: &mut M2lScratch<F>, l: &mut [f64]) {
        let lam = &mut scratch.lam;
        for &(k, [a, b]) in &self.fill {
            for f in 0..F {
                lam[k as usize * F + f] = -lam[a as usize * F + f] - lam[b as usize * F + f];
            }
        }
        for ((lk, mk), &inv) in l.chunks_exact_mut(F).zip(lam.chunks_exact(F)).zip(&self.inv_fact) {
            for (x, y) in lk.iter_mut().zip(mk) {
                *x += y * inv;
            }
        }
        lam.fill(0.0);
    }
}

/// Translations vectorised together in one M2L.
pub const BATCH: usize = 8;

/// The batched M2L's scratch: scaled derivatives and multipoles (F fields),
/// by lane.
#[derive(Debug)]
pub struct M2lScratch<const F: usize> {
    t: Vec<[f64; BATCH]>,
    scaled: Vec<[[f64; BATCH]; F]>,
    zeros: Vec<f64>,
    lam: Vec<f64>,
}

impl<const F: usize> Default for M2lScratch<F> {
    fn default() -> Self {
        M2lScratch {
            t: Vec::new(),
            scaled: Vec::new(),
            zeros: Vec::new(),
            lam: Vec::new(),
        }
    }
}

/// The M2L's sums over the indices with z-index at most 1 (targets and
/// sources; every index in a planar set): for the target at position q of
/// `kept`, the indices n + k (by position in `summed`) of the sources k at
/// positions 0, 1, ... with |n + k| <= p in `sum[start[q]..start[q + 1]]`;
/// the targets of degree s are at positions `degree[s]..degree[s + 1]`,
/// and all have the same k.
#[derive(Debug, Clone)]
pub(super) struct M2l {
    kept: Vec<u16>,
    /// Every n + k, in index order, and its recurrence's m - e_i and
    /// m - 2 e_i by position in this list (NONE where absent).
    summed: Vec<u16>,
    down1: Vec<[u32; 3]>,
    down2: Vec<[u32; 3]>,
    sum: Vec<u16>,
    start: Vec<usize>,
    degree: Vec<usize>,
}

impl M2l {
    pub(super) fn new(list: &[[u8; 3]], find: impl Fn([i32; 3]) -> u32, down1: &[[u32; 3]], down2: &[[u32; 3]]) -> M2l {
        let kept: Vec<u16> = (0..list.len()).filter(|&i| list[i][2] <= 1).map(|i| i as u16).collect();
        let summed: Vec<u16> = (0..list.len()).filter(|&i| list[i][2] <= 2).map(|i| i as u16).collect();
        let mut at = vec![NONE; list.len()];
        for (q, &m) in summed.iter().enumerate() {
            at[m as usize] = q as u32;
        }
        let position = |i: u32| if i == NONE { NONE } else { at[i as usize] };
        let mut m2l = M2l {
            down1: summed.iter().map(|&m| down1[m as usize].map(position)).collect(),
            down2: summed.iter().map(|&m| down2[m as usize].map(position)).collect(),
            summed,
            sum: Vec::new(),
            start: vec![0],
            degree: vec![0],
            kept,
        };
        let degree = |i: u16| list[i as usize].iter().sum::<u8>();
        for (q, &ni) in m2l.kept.iter().enumerate() {
            let n = list[ni as usize];
            for (p, &ki) in m2l.kept.iter().enumerate() {
                let k = list[ki as usize];
                let nk = find(std::array::from_fn(|d| (n[d] + k[d]) as i32));
                if nk != NONE {
                    // The k with |n + k| <= p come first, by degree.
                    assert_eq!(p, m2l.sum.len() - m2l.start[q]);
                    m2l.sum.push(at[nk as usize] as u16);
                }
            }
            m2l.start.push(m2l.sum.len());
            if m2l.kept.get(q + 1).is_none_or(|&next| degree(next) > degree(ni)) {
                m2l.degree.push(q + 1);
            }
        }
        m2l
    }

    /// Blocks of up to `ROWS` targets of one degree: (first position, count).
    fn blocks(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.degree
            .windows(2)
            .flat_map(|d| (d[0]..d[1]).step_by(ROWS).map(move |q| (q, (d[1] - q).min(ROWS))))
    }

    /// Per target of the block at position q: its n + k, for every k.
    fn rows<const R: usize>(&self, q: usize) -> [&[u16]; R] {
        std::array::from_fn(|r| &self.sum[self.start[q + r]..self.start[q + r + 1]])
    }
}

/// Targets of one degree summed together, so that each source coefficient
/// is loaded once for all of them (the kernel is bound by loads).
const ROWS: usize = 4;

/// lam_n += L_n n! = sum over lanes and k of D_{n+k} M_k for the kept
/// targets n: with AVX-512 one vector per field, else the portable lanes
/// (the same bits: both fuse each multiply-add, in the same order, and sum
/// the lanes in the same order).
fn m2l_lanes<const F: usize>(m2l: &M2l, t: &[[f64; BATCH]], scaled: &[[[f64; BATCH]; F]], lam: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU has AVX-512F, checked just above.
        unsafe { avx512::m2l_lanes::<F>(m2l, t, scaled, lam) };
        return;
    }
    m2l_portable::<F>(m2l, t, scaled, lam)
}

/// [`m2l_lanes`] without explicit vectors (compiled with FMA where the CPU
/// has it, so that `mul_add` is one instruction).
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn m2l_portable<const F: usize>(m2l: &M2l, t: &[[f64; BATCH]], scaled: &[[[f64; BATCH]; F]], lam: &mut [f64]) {
    // One target at a time: each target's chain over k is the same as in
    // the blocked kernel, so blocking changes no bits.
    for (q, &n) in m2l.kept.iter().enumerate() {
        let mut acc = [[0.0; BATCH]; F];
        for (s, &nk) in scaled.iter().zip(&m2l.sum[m2l.start[q]..m2l.start[q + 1]]) {
            let g = &t[nk as usize];
            for f in 0..F {
                for b in 0..BATCH {
                    acc[f][b] = g[b].mul_add(s[f][b], acc[f][b]);
                }
            }
        }
        for f in 0..F {
            lam[n as usize * F + f] += lane_sum(acc[f]);
        }
    }
}

/// out[i][b] = sets[b][i]: with AVX-512 by 8 x 8 blocks of shuffles (the
/// compiler's gathers are slow on some CPUs), else element by element.
fn transpose(sets: &[&[f64]; BATCH], out: &mut [[f64; BATCH]]) {
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU has AVX-512F, checked just above.
        done = unsafe { avx512::transpose(sets, out) };
    }
    for (i, lanes) in out.iter_mut().enumerate().skip(done) {
        *lanes = std::array::from_fn(|b| sets[b][i]);
    }
}

/// The lanes summed pairwise, as AVX-512's reduction does.
fn lane_sum(x: [f64; BATCH]) -> f64 {
    let h: [f64; 4] = std::array::from_fn(|i| x[i] + x[i + 4]);
    let q = [h[0] + h[2], h[1] + h[3]];
    q[0] + q[1]
}

#[cfg(target_arch = "x86_64")]
mod avx512;

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX-512 M2L kernel gives the portable lanes' bits.
    #[test]
    fn m2l_kernels_agree_bitwise() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            let ix = Indices::new(6, false);
            let len = ix.len();
            let wave = |i: usize| ((i * 7919) % 1013) as f64 / 1013.0 - 0.5;
            let t: Vec<[f64; BATCH]> = (0..len).map(|m| std::array::from_fn(|b| wave(m * BATCH + b))).collect();
            let scaled: Vec<[[f64; BATCH]; 4]> = (0..len)
                .map(|k| std::array::from_fn(|f| std::array::from_fn(|b| wave(3 + (k * 4 + f) * BATCH + b))))
                .collect();
            let (mut fast, mut plain) = (vec![0.0; len * 4], vec![0.0; len * 4]);
            // SAFETY: the CPU has AVX-512F, checked above.
            unsafe { avx512::m2l_lanes::<4>(&ix.m2l, &t, &scaled, &mut fast) };
            m2l_portable::<4>(&ix.m2l, &t, &scaled, &mut plain);
            assert!(fast.iter().any(|&x| x != 0.0));
            assert!(fast.iter().zip(&plain).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    /// The AVX-512 transpose against the definition, over whole blocks and
    /// a remainder.
    #[test]
    fn transpose_is_a_transpose() {
        let rows: Vec<Vec<f64>> = (0..BATCH)
            .map(|b| (0..21).map(|i| (b * 100 + i) as f64).collect())
            .collect();
        let sets: [&[f64]; BATCH] = std::array::from_fn(|b| &rows[b][..]);
        let mut out = vec![[0.0; BATCH]; 21];
        transpose(&sets, &mut out);
        for (i, lanes) in out.iter().enumerate() {
            for (b, &v) in lanes.iter().enumerate() {
                assert_eq!(v, (b * 100 + i) as f64, "entry {i}, lane {b}");
            }
        }
    }

    /// The recurrence against derivatives written out, in every lane of
    /// a batch (each lane its own separation).
    #[test]
    fn derivatives_are_those_of_one_over_r() {
        let ix = Indices::new(3, false);
        let lanes: [[f64; 3]; BATCH] = std::array::from_fn(|b| [0.3 + 0.1 * b as f64, -0.7, 1.1 - 0.3 * b as f64]);
        let r: [[f64; BATCH]; 3] = std::array::from_fn(|d| std::array::from_fn(|b| lanes[b][d]));
        let mut t = vec![[0.0; BATCH]; ix.m2l.summed.len()];
        ix.derivatives_batch(&r, &mut t);
        for (b, r) in lanes.iter().enumerate() {
            let r2: f64 = r.iter().map(|v| v * v).sum();
            let rn = r2.sqrt();
            let at = |m: [u8; 3]| {
                let i = ix.list.iter().position(|&q| q == m).unwrap();
                t[ix.m2l.summed.iter().position(|&q| q as usize == i).unwrap()][b]
            };
            assert!((at([0, 0, 0]) - 1.0 / rn).abs() < 1e-15);
            assert!((at([1, 0, 0]) + r[0] / rn.powi(3)).abs() < 1e-15);
            // d_x^2 (1/r) = (3 x^2 - r^2) / r^5
            assert!((at([2, 0, 0]) - (3.0 * r[0] * r[0] - r2) / rn.powi(5)).abs() < 1e-14);
            // d_x d_y (1/r) = 3 x y / r^5
            assert!((at([1, 1, 0]) - 3.0 * r[0] * r[1] / rn.powi(5)).abs() < 1e-14);
            // d_x d_y d_z (1/r) = -15 x y z / r^7
            assert!((at([1, 1, 1]) + 15.0 * r[0] * r[1] * r[2] / rn.powi(7)).abs() < 1e-14);
        }
    }
}
