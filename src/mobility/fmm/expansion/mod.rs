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

mod m2l;
mod tables;

use m2l::M2l;
pub use m2l::{M2lScratch, BATCH};
use tables::{harmonic, multi_indices, recurrences, shifts, signed, Lookup};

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

impl Indices {
    pub fn new(order: usize, planar: bool) -> Self {
        let list = multi_indices(order, planar);
        let lookup = Lookup::new(&list, order);
        let mut parent = Vec::with_capacity(list.len());
        let mut down1 = Vec::with_capacity(list.len());
        let mut down2 = Vec::with_capacity(list.len());
        let mut up = Vec::with_capacity(list.len());
        for &m in &list {
            let s = signed(m);
            let shifted = |d: usize, by: i32| {
                let mut t = s;
                t[d] += by;
                lookup.find(t)
            };
            down1.push(std::array::from_fn(|d| shifted(d, -1)));
            down2.push(std::array::from_fn(|d| shifted(d, -2)));
            up.push(std::array::from_fn(|d| shifted(d, 1)));
            parent.push(match (0..3).find(|&d| m[d] > 0) {
                Some(d) => (shifted(d, -1), d as u8),
                None => (NONE, 0),
            });
        }
        let (rec1, rec2) = recurrences(&list);
        assert!(list.len() < u16::MAX as usize, "expansion order {order} is too high");
        let factorial = |m: [u8; 3]| -> f64 { m.iter().map(|&c| (1..=c).map(f64::from).product::<f64>()).product() };
        let inv_fact = list.iter().map(|&m| 1.0 / factorial(m)).collect();
        let sign_fact: Vec<f64> = list
            .iter()
            .map(|&k| if (k[0] + k[1] + k[2]) % 2 == 0 { 1.0 } else { -1.0 } / factorial(k))
            .collect();
        let shift = shifts(&list, &lookup);
        let m2l = M2l::new(&list, |m| lookup.find(m), &down1, &down2);
        let dipole = (0..list.len())
            .flat_map(|low| (0..3).map(move |d| (low, d)))
            .filter(|&(low, d)| up[low][d] != NONE)
            .map(|(low, d)| (low as u32, up[low][d], d as u8, list[low][d] as f64 + 1.0))
            .collect();
        let (fold, fill) = harmonic(&list, &lookup);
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

    /// d_i x^(q + e_i) = c x^q: the index of q + e_i and c = q_i + 1, or
    /// None past the order (or out of the plane). A local expansion's
    /// derivative along i has coefficient c L_{q + e_i} at q.
    #[inline(always)]
    pub fn raised(&self, q: usize, i: usize) -> Option<(usize, f64)> {
        let a = self.up[q][i];
        (a != NONE).then(|| (a as usize, self.list[q][i] as f64 + 1.0))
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
