//! Cartesian Taylor expansions of the Laplace kernel 1/|x - y|, truncated
//! at total degree p: multipoles of charges and dipoles (P2M, M2M), their
//! translation to local expansions (M2L, with |n| + |k| <= p), local shifts
//! (L2L) and evaluation of a local expansion's value, gradient and Hessian
//! (L2P).
//!
//! With T_m(R) = (1/m!) d^m (1/|R|), a source set about c has the potential
//! sum_k (-1)^|k| T_k(x - c) M_k with M_k = sum_j q_j (y_j - c)^k +
//! d_j . grad_y (y_j - c)^k, and about a target centre c' the local
//! coefficients L_n = sum_k (-1)^|k| C(n + k, n) M_k T_{n+k}(c' - c).
//! T follows from the recurrence of Lindsay & Krasny (J. Comput. Phys. 172,
//! 879, 2001), written for derivatives in R:
//! s |R|^2 T_m + (2 s - 1) sum_i R_i T_{m - e_i} + (s - 1) sum_i T_{m - 2 e_i} = 0,
//! s = |m|; the M2L takes D_m = m! T_m = d^m (1/|R|), for which it reads
//! |R|^2 D_m = -sum_i m_i [(2 s - 1) R_i D_{m - e_i} + (s - 1)(m_i - 1) D_{m - 2 e_i}] / s.
//!
//! In 3D the M2L sums over half the indices: 1/|R| is harmonic, so
//! d_z^2 = -(d_x^2 + d_y^2) folds every source moment with k_z >= 2 onto
//! ones with k_z <= 1, and the local coefficients with n_z >= 2 follow
//! from those with n_z <= 1 (the truncated local expansion is harmonic
//! too, each degree on its own).
//!
//! A planar set (every point and centre at z = 0) needs only the indices
//! with m_z = 0: the others' moments vanish and their local terms are never
//! evaluated (only in-plane derivatives are).

const NONE: u32 = u32::MAX;

/// The multi-indices of one order and the tables of every operator on them.
#[derive(Debug, Clone)]
pub struct Indices {
    pub order: usize,
    /// Only the indices with m_z = 0.
    pub planar: bool,
    /// Multi-indices, by degree.
    pub list: Vec<[u8; 3]>,
    /// For index m > 0: (index of m - e_i, i) for the first i with m_i >= 1,
    /// so that w_m = w_{m - e_i} x_i builds monomials.
    parent: Vec<(u32, u8)>,
    /// D's recurrence's coefficients per m, of D_{m - e_i} and
    /// D_{m - 2 e_i}: (2 s - 1) m_i / s and (s - 1) m_i (m_i - 1) / s.
    rec1: Vec<[f64; 3]>,
    rec2: Vec<[f64; 3]>,
    /// Index of m + e_i, or NONE past the order (or out of the plane).
    up: Vec<[u32; 3]>,
    /// P2M's dipole terms: (low, low + e_i, i, low_i + 1) for every low
    /// and i with low + e_i within the order, since d_i grad_i x^k =
    /// k_i d_i x^(k - e_i).
    dipole: Vec<(u32, u32, u8, f64)>,
    /// M2L in factorial-scaled form, L_n n! = sum_k D_{n + k} (-1)^|k| M_k
    /// / k!; `inv_fact` is 1 / n!, `sign_fact` (-1)^|k| / k!.
    m2l: M2l,
    /// The harmonic reduction, for every index k with k_z >= 2 and the two
    /// of its degree with two fewer z: `fold` (highest k_z first) moves a
    /// source's -M_k onto them; `fill` (lowest first) gives a local
    /// expansion's L_k n! from theirs.
    fold: Vec<(u32, [u32; 2])>,
    fill: Vec<(u32, [u32; 2])>,
    inv_fact: Vec<f64>,
    sign_fact: Vec<f64>,
    /// M2M and L2L: (high m, low n, m - n, C(m, n)) for every n <= m.
    shift: Vec<(u32, u32, u32, f64)>,
}

fn binomial(n: u8, k: u8) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

impl Indices {
    pub fn new(order: usize, planar: bool) -> Self {
        let mut list = Vec::new();
        for s in 0..=order {
            for i in (0..=s).rev() {
                for j in (0..=s - i).rev() {
                    let k = s - i - j;
                    if !planar || k == 0 {
                        list.push([i as u8, j as u8, k as u8]);
                    }
                }
            }
        }
        let side = order + 1;
        let mut lookup = vec![NONE; side * side * side];
        let key = |m: [u8; 3]| (m[0] as usize * side + m[1] as usize) * side + m[2] as usize;
        for (idx, &m) in list.iter().enumerate() {
            lookup[key(m)] = idx as u32;
        }
        let find = |m: [i32; 3]| -> u32 {
            if m.iter().any(|&c| c < 0) || m.iter().sum::<i32>() as usize > order {
                return NONE;
            }
            lookup[key([m[0] as u8, m[1] as u8, m[2] as u8])]
        };
        let signed = |m: [u8; 3]| [m[0] as i32, m[1] as i32, m[2] as i32];
        let mut parent = Vec::with_capacity(list.len());
        let mut down1 = Vec::with_capacity(list.len());
        let mut down2 = Vec::with_capacity(list.len());
        let mut up = Vec::with_capacity(list.len());
        for &m in &list {
            let s = signed(m);
            let shifted = |d: usize, by: i32| {
                let mut t = s;
                t[d] += by;
                find(t)
            };
            down1.push(std::array::from_fn(|d| shifted(d, -1)));
            down2.push(std::array::from_fn(|d| shifted(d, -2)));
            up.push(std::array::from_fn(|d| shifted(d, 1)));
            parent.push(match (0..3).find(|&d| m[d] > 0) {
                Some(d) => (shifted(d, -1), d as u8),
                None => (NONE, 0),
            });
        }
        let degree = |m: &[u8; 3]| (m[0] + m[1] + m[2]) as f64;
        let rec1 = list
            .iter()
            .map(|m| {
                m.map(|c| {
                    if c == 0 {
                        0.0
                    } else {
                        (2.0 * degree(m) - 1.0) * c as f64 / degree(m)
                    }
                })
            })
            .collect();
        let rec2 = list
            .iter()
            .map(|m| {
                m.map(|c| {
                    if c < 2 {
                        0.0
                    } else {
                        (degree(m) - 1.0) * (c * (c - 1)) as f64 / degree(m)
                    }
                })
            })
            .collect();
        assert!(list.len() < u16::MAX as usize, "expansion order {order} is too high");
        let factorial = |m: [u8; 3]| -> f64 { m.iter().map(|&c| (1..=c).map(f64::from).product::<f64>()).product() };
        let inv_fact = list.iter().map(|&m| 1.0 / factorial(m)).collect();
        let sign_fact: Vec<f64> = list
            .iter()
            .map(|&k| if (k[0] + k[1] + k[2]) % 2 == 0 { 1.0 } else { -1.0 } / factorial(k))
            .collect();
        let mut shift = Vec::new();
        for (ni, &n) in list.iter().enumerate() {
            for (ki, &k) in list.iter().enumerate() {
                if (0..3).all(|d| k[d] <= n[d]) {
                    let diff = find(std::array::from_fn(|d| n[d] as i32 - k[d] as i32));
                    let c: f64 = (0..3).map(|d| binomial(n[d], k[d])).product();
                    shift.push((ni as u32, ki as u32, diff, c));
                }
            }
        }
        // d_z^2 (1/r) = -(d_x^2 + d_y^2)(1/r): an index with m_z >= 2 is
        // two of the same degree with two fewer z, down to m_z <= 1.
        let lowered = |m: [u8; 3]| -> [u32; 2] {
            let mut s = signed(m);
            s[2] -= 2;
            [0, 1].map(|d| {
                let mut t = s;
                t[d] += 2;
                find(t)
            })
        };
        let by_z = |rev: bool| {
            let mut v: Vec<(u32, [u32; 2])> = (0..list.len())
                .filter(|&i| list[i][2] >= 2)
                .map(|i| (i as u32, lowered(list[i])))
                .collect();
            v.sort_by_key(|&(i, _)| (list[i as usize][2], i));
            if rev {
                v.reverse();
            }
            v
        };
        let m2l = M2l::new(&list, find, &down1, &down2);
        let dipole = (0..list.len())
            .flat_map(|low| (0..3).map(move |d| (low, d)))
            .filter(|&(low, d)| up[low][d] != NONE)
            .map(|(low, d)| (low as u32, up[low][d], d as u8, list[low][d] as f64 + 1.0))
            .collect();
        let (fold, fill) = (by_z(true), by_z(false));
        Indices {
            order,
            planar,
            list,
            parent,
            rec1,
            rec2,
            dipole,
            up,
            m2l,
            fold,
            fill,
            sign_fact,
            inv_fact,
            shift,
        }
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Coefficient products of one field's M2L.
    pub fn m2l_len(&self) -> usize {
        self.m2l.sum.len()
    }

    /// w_m = x^m for every index.
    #[inline(always)]
    pub fn monomials(&self, x: [f64; 3], w: &mut [f64]) {
        w[0] = 1.0;
        for m in 1..self.len() {
            let (p, d) = self.parent[m];
            w[m] = w[p as usize] * x[d as usize];
        }
    }

    /// M += q_f x^k for every field f, for one source at x (relative to
    /// the centre), and E += d_i x^k, its dipole's moments, which
    /// [`Indices::add_dipoles`] turns into the last field's d . grad x^k
    /// once per box. Coefficients are interleaved: M[k F + f], E[3 k + i].
    /// `w` is scratch.
    #[inline(always)]
    pub fn add_source<const F: usize>(
        &self,
        x: [f64; 3],
        q: [f64; F],
        dipole: [f64; 3],
        w: &mut [f64],
        m: &mut [f64],
        e: &mut [f64],
    ) {
        self.monomials(x, w);
        for ((mk, ek), &wk) in m.chunks_exact_mut(F).zip(e.chunks_exact_mut(3)).zip(w.iter()) {
            for (v, qf) in mk.iter_mut().zip(q) {
                *v += qf * wk;
            }
            for (v, di) in ek.iter_mut().zip(dipole) {
                *v += di * wk;
            }
        }
    }

    /// M's last field += sum_i k_i E_i[k - e_i] (d_i grad_i x^k summed over
    /// a box's sources), and E is cleared.
    #[inline(always)]
    pub fn add_dipoles<const F: usize>(&self, e: &mut [f64], m: &mut [f64]) {
        for &(low, k, d, c) in &self.dipole {
            m[k as usize * F + F - 1] += c * e[low as usize * 3 + d as usize];
        }
        e.fill(0.0);
    }

    /// Multipoles about a parent from a child's (`delta` = child - parent):
    /// M_k += sum_{m <= k} C(k, m) M^c_m delta^(k - m).
    #[inline(always)]
    pub fn m2m<const F: usize>(&self, child: &[f64], delta: [f64; 3], w: &mut [f64], parent: &mut [f64]) {
        self.shift::<F>(child, delta, w, parent, true)
    }

    /// Local expansion about a child from its parent's (`delta` = child -
    /// parent): L^c_n += sum_{m >= n} C(m, n) L_m delta^(m - n).
    #[inline(always)]
    pub fn l2l<const F: usize>(&self, parent: &[f64], delta: [f64; 3], w: &mut [f64], child: &mut [f64]) {
        self.shift::<F>(parent, delta, w, child, false)
    }

    /// Both binomial shifts over the pairs (high, low): `up` adds low's
    /// source coefficients into high's (M2M), else high's into low's (L2L).
    #[inline(always)]
    fn shift<const F: usize>(&self, src: &[f64], delta: [f64; 3], w: &mut [f64], dst: &mut [f64], up: bool) {
        self.monomials(delta, w);
        for &(high, low, diff, c) in &self.shift {
            let g = c * w[diff as usize];
            let (high, low) = (high as usize * F, low as usize * F);
            let (from, to) = if up { (low, high) } else { (high, low) };
            for f in 0..F {
                dst[to + f] += g * src[from + f];
            }
        }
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

    /// d_i x^(q + e_i) = c x^q: the index of q + e_i and c = q_i + 1, or
    /// None past the order (or out of the plane). A local expansion's
    /// derivative along i has coefficient c L_{q + e_i} at q.
    #[inline(always)]
    pub fn raised(&self, q: usize, i: usize) -> Option<(usize, f64)> {
        let a = self.up[q][i];
        (a != NONE).then(|| (a as usize, self.list[q][i] as f64 + 1.0))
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
struct M2l {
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
    fn new(list: &[[u8; 3]], find: impl Fn([i32; 3]) -> u32, down1: &[[u32; 3]], down2: &[[u32; 3]]) -> M2l {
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
mod avx512 {
    use super::{M2l, BATCH};
    use std::arch::x86_64::*;

    /// [`super::m2l_lanes`] in 8-lane vectors.
    ///
    /// # Safety
    /// The CPU must support AVX-512F.
    #[target_feature(enable = "avx512f")]
    pub unsafe fn m2l_lanes<const F: usize>(
        m2l: &M2l,
        t: &[[f64; BATCH]],
        scaled: &[[[f64; BATCH]; F]],
        lam: &mut [f64],
    ) {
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
}

#[cfg(test)]
mod tests {
    use super::*;

    fn potential(sources: &[([f64; 3], f64, [f64; 3])], x: [f64; 3]) -> f64 {
        sources
            .iter()
            .map(|&(y, q, d)| {
                let r: [f64; 3] = std::array::from_fn(|k| x[k] - y[k]);
                let r2: f64 = r.iter().map(|v| v * v).sum();
                let inv = 1.0 / r2.sqrt();
                // d . grad_y (1/|x - y|) = d . r / |r|^3.
                q * inv + (0..3).map(|k| d[k] * r[k]).sum::<f64>() * inv * inv * inv
            })
            .sum()
    }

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

    /// P2M, M2M, M2L, L2L and L2P in a chain against the direct potential
    /// and its derivatives (by central differences): the error falls with
    /// the order as the separation ratio's power. The sources lie in two
    /// boxes: one shifted to its parent first, both translated in one
    /// batch.
    #[test]
    fn the_expansion_chain_converges_with_its_order() {
        let sources: Vec<([f64; 3], f64, [f64; 3])> = (0..20)
            .map(|i| {
                let s = i as f64;
                (
                    [0.3 * (s * 0.7).sin(), 0.3 * (s * 1.3).cos(), 0.3 * (s * 2.1).sin()],
                    1.0 + 0.1 * s,
                    [0.05 * s.cos(), -0.02, 0.03 * (s * 0.4).sin()],
                )
            })
            .collect();
        let child = [0.1, -0.1, 0.05];
        // The second box's sources, about its own centre.
        let other = [-0.2, 0.3, 0.1];
        let (near_other, far_other): (Vec<_>, Vec<_>) = sources.iter().enumerate().partition(|(i, _)| i % 3 != 0);
        let (target_parent, target_child) = ([4.0, 1.0, -0.5], [4.2, 0.9, -0.4]);
        let x = [4.35, 1.1, -0.3];
        let mut errors = Vec::new();
        for order in [4usize, 8, 12] {
            let ix = Indices::new(order, false);
            let len = ix.len();
            let mut w = vec![0.0; len];
            let (mut mc, mut mo) = (vec![0.0; len], vec![0.0; len]);
            let mut e = vec![0.0; 3 * len];
            for (set, centre, m) in [(&near_other, child, &mut mc), (&far_other, other, &mut mo)] {
                for (_, &(y, q, d)) in set {
                    let x = std::array::from_fn(|k| y[k] - centre[k]);
                    ix.add_source::<1>(x, [q], d, &mut w, m, &mut e);
                }
                ix.add_dipoles::<1>(&mut e, m);
            }
            let mut mp = vec![0.0; len];
            ix.m2m::<1>(&mc, child, &mut w, &mut mp); // the parent is the origin
            let mut lp = vec![0.0; len];
            let r = std::array::from_fn(|d| {
                let mut lanes = [0.0; BATCH];
                lanes[0] = target_parent[d];
                lanes[1] = target_parent[d] - other[d];
                lanes
            });
            ix.to_m2l_source::<1>(&mut mp);
            ix.to_m2l_source::<1>(&mut mo);
            let sets = [&mp, &mo];
            let mut scratch = M2lScratch::default();
            ix.m2l_batch::<1>(|b| sets[b], r, 2, &mut scratch);
            ix.m2l_finish::<1>(&mut scratch, &mut lp);
            let mut lc = vec![0.0; len];
            let delta = std::array::from_fn(|k| target_child[k] - target_parent[k]);
            ix.l2l::<1>(&lp, delta, &mut w, &mut lc);
            ix.monomials(std::array::from_fn(|k| x[k] - target_child[k]), &mut w);
            // The value, gradient and Hessian's diagonal of the local
            // expansion, by its raised indices.
            let v: f64 = w.iter().zip(&lc).map(|(w, l)| w * l).sum();
            let mut g = [0.0; 3];
            let mut h = [0.0; 3];
            for (q, &wq) in w.iter().enumerate() {
                for i in 0..3 {
                    if let Some((a, c)) = ix.raised(q, i) {
                        g[i] += c * lc[a] * wq;
                        if let Some((b, c2)) = ix.raised(a, i) {
                            h[i] += c * c2 * lc[b] * wq;
                        }
                    }
                }
            }
            let e = 1e-4;
            let at = |dx: [f64; 3]| potential(&sources, std::array::from_fn(|k| x[k] + dx[k]));
            let want_v = at([0.0; 3]);
            let mut err: f64 = (v - want_v).abs() / want_v.abs();
            for i in 0..3 {
                let mut p = [0.0; 3];
                p[i] = e;
                let m = p.map(|c| -c);
                let gi = (at(p) - at(m)) / (2.0 * e);
                err = err.max((g[i] - gi).abs() / want_v.abs());
                let hii = (at(p) - 2.0 * want_v + at(m)) / (e * e);
                err = err.max((h[i] - hii).abs() / want_v.abs());
            }
            errors.push(err);
        }
        // Separation ratio about 0.25: a decade or more per four orders,
        // down to the finite differences' own error (1e-7 in the Hessian).
        assert!(errors[0] < 1e-3 && errors[1] < errors[0] / 10.0, "{errors:?}");
        assert!(errors[2] < 1e-6, "{errors:?}");
    }
}
