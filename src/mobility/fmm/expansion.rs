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
//! s = |m|.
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
    /// T's recurrence: per m, (index of m - e_i or NONE) and (index of
    /// m - 2 e_i or NONE), i = 0..3.
    down1: Vec<[u32; 3]>,
    down2: Vec<[u32; 3]>,
    /// Index of m + e_i, or NONE past the order (or out of the plane).
    up: Vec<[u32; 3]>,
    /// M2L in factorial-scaled form, L_n n! = sum_k (m! T_m)|_{m = n + k}
    /// (-1)^|k| M_k / k!: per n, the pairs (k, n + k) in
    /// `m2l[m2l_start[n]..m2l_start[n + 1]]`; `fact` is m!, `sign_fact`
    /// (-1)^|k| / k!.
    m2l: Vec<(u16, u16)>,
    m2l_start: Vec<usize>,
    fact: Vec<f64>,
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
        assert!(list.len() < u16::MAX as usize, "expansion order {order} is too high");
        let factorial = |m: [u8; 3]| -> f64 { m.iter().map(|&c| (1..=c).map(f64::from).product::<f64>()).product() };
        let fact: Vec<f64> = list.iter().map(|&m| factorial(m)).collect();
        let sign_fact: Vec<f64> = list
            .iter()
            .map(|&k| if (k[0] + k[1] + k[2]) % 2 == 0 { 1.0 } else { -1.0 } / factorial(k))
            .collect();
        let mut m2l = Vec::new();
        let mut m2l_start = vec![0];
        let mut shift = Vec::new();
        for (ni, &n) in list.iter().enumerate() {
            for (ki, &k) in list.iter().enumerate() {
                let sum = [n[0] + k[0], n[1] + k[1], n[2] + k[2]];
                let nk = find(signed(sum));
                if nk != NONE {
                    m2l.push((ki as u16, nk as u16));
                }
                if (0..3).all(|d| k[d] <= n[d]) {
                    let diff = find(std::array::from_fn(|d| n[d] as i32 - k[d] as i32));
                    let c: f64 = (0..3).map(|d| binomial(n[d], k[d])).product();
                    shift.push((ni as u32, ki as u32, diff, c));
                }
            }
            m2l_start.push(m2l.len());
        }
        Indices {
            order,
            planar,
            list,
            parent,
            down1,
            down2,
            up,
            m2l,
            m2l_start,
            fact,
            sign_fact,
            shift,
        }
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Coefficient products of one field's M2L.
    pub fn m2l_len(&self) -> usize {
        self.m2l.len()
    }

    /// w_m = x^m for every index.
    pub fn monomials(&self, x: [f64; 3], w: &mut [f64]) {
        w[0] = 1.0;
        for m in 1..self.len() {
            let (p, d) = self.parent[m];
            w[m] = w[p as usize] * x[d as usize];
        }
    }

    /// T_m(R) for every index.
    #[allow(clippy::needless_range_loop)] // three axes, indexed alike
    pub fn derivatives(&self, r: [f64; 3], t: &mut [f64]) {
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        let inv_r2 = 1.0 / r2;
        t[0] = inv_r2.sqrt();
        for m in 1..self.len() {
            let mm = self.list[m];
            let s = (mm[0] + mm[1] + mm[2]) as f64;
            let mut one = 0.0;
            let mut two = 0.0;
            for d in 0..3 {
                let a = self.down1[m][d];
                if a != NONE {
                    one += r[d] * t[a as usize];
                }
                let b = self.down2[m][d];
                if b != NONE {
                    two += t[b as usize];
                }
            }
            t[m] = -((2.0 * s - 1.0) * one + (s - 1.0) * two) * inv_r2 / s;
        }
    }

    /// M += q_f x^k for every field f, and d . grad x^k for the last
    /// field, for one source at x (relative to the centre). Coefficients
    /// are interleaved by field: M[k F + f]. `w` is scratch.
    pub fn add_source<const F: usize>(&self, x: [f64; 3], q: [f64; F], dipole: [f64; 3], w: &mut [f64], m: &mut [f64]) {
        self.monomials(x, w);
        for (k, &wk) in w.iter().enumerate() {
            for f in 0..F {
                m[k * F + f] += q[f] * wk;
            }
        }
        // d_i k_i x^(k - e_i): the term sits at k = q + e_i for low q.
        for (low, &wl) in w.iter().enumerate() {
            for (d, &dd) in dipole.iter().enumerate() {
                let k = self.up[low][d];
                if k != NONE {
                    m[k as usize * F + F - 1] += dd * (self.list[low][d] as f64 + 1.0) * wl;
                }
            }
        }
    }

    /// Multipoles about a parent from a child's (`delta` = child - parent):
    /// M_k += sum_{m <= k} C(k, m) M^c_m delta^(k - m).
    pub fn m2m<const F: usize>(&self, child: &[f64], delta: [f64; 3], w: &mut [f64], parent: &mut [f64]) {
        self.shift::<F>(child, delta, w, parent, true)
    }

    /// Local expansion about a child from its parent's (`delta` = child -
    /// parent): L^c_n += sum_{m >= n} C(m, n) L_m delta^(m - n).
    pub fn l2l<const F: usize>(&self, parent: &[f64], delta: [f64; 3], w: &mut [f64], child: &mut [f64]) {
        self.shift::<F>(parent, delta, w, child, false)
    }

    /// Both binomial shifts over the pairs (high, low): `up` adds low's
    /// source coefficients into high's (M2M), else high's into low's (L2L).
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

    /// L += the local expansion of multipoles `m` about a centre at
    /// R = target - source; `t` and `scaled` are scratch (one and F
    /// coefficients per index).
    pub fn m2l<const F: usize>(&self, m: &[f64], r: [f64; 3], t: &mut [f64], scaled: &mut [f64], l: &mut [f64]) {
        self.derivatives(r, t);
        for (tm, f) in t.iter_mut().zip(&self.fact) {
            *tm *= f;
        }
        for (k, s) in self.sign_fact.iter().enumerate() {
            for f in 0..F {
                scaled[k * F + f] = m[k * F + f] * s;
            }
        }
        for n in 0..self.len() {
            let mut acc = [0.0; F];
            for &(k, nk) in &self.m2l[self.m2l_start[n]..self.m2l_start[n + 1]] {
                let g = t[nk as usize];
                let k = k as usize * F;
                for f in 0..F {
                    acc[f] += g * scaled[k + f];
                }
            }
            let inv = 1.0 / self.fact[n];
            for f in 0..F {
                l[n * F + f] += acc[f] * inv;
            }
        }
    }

    /// Value, gradient and Hessian of every field's local expansion at x
    /// (relative to its centre), given x's monomials `w`.
    #[allow(clippy::type_complexity, clippy::needless_range_loop)]
    pub fn evaluate<const F: usize>(&self, l: &[f64], w: &[f64]) -> ([f64; F], [[f64; 3]; F], [[[f64; 3]; 3]; F]) {
        let mut value = [0.0; F];
        let mut grad = [[0.0; 3]; F];
        let mut hess = [[[0.0; 3]; 3]; F];
        for (q, &wq) in w.iter().enumerate() {
            for f in 0..F {
                value[f] += l[q * F + f] * wq;
            }
            let qq = self.list[q];
            for i in 0..3 {
                let a = self.up[q][i];
                if a == NONE {
                    continue;
                }
                let ci = qq[i] as f64 + 1.0;
                for f in 0..F {
                    grad[f][i] += ci * l[a as usize * F + f] * wq;
                }
                for j in i..3 {
                    let b = self.up[a as usize][j];
                    if b != NONE {
                        // n = q + e_i + e_j: d_i d_j x^n = n_i (n_j - delta_ij) x^q.
                        let cj = if i == j { ci + 1.0 } else { qq[j] as f64 + 1.0 };
                        for f in 0..F {
                            hess[f][i][j] += ci * cj * l[b as usize * F + f] * wq;
                        }
                    }
                }
            }
        }
        for h in hess.iter_mut() {
            for i in 0..3 {
                for j in 0..i {
                    h[i][j] = h[j][i];
                }
            }
        }
        (value, grad, hess)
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

    /// The recurrence against derivatives written out.
    #[test]
    fn derivatives_are_those_of_one_over_r() {
        let ix = Indices::new(3, false);
        let r = [0.3, -0.7, 1.1];
        let mut t = vec![0.0; ix.len()];
        ix.derivatives(r, &mut t);
        let r2: f64 = r.iter().map(|v| v * v).sum();
        let rn = r2.sqrt();
        let at = |m: [u8; 3]| t[ix.list.iter().position(|&q| q == m).unwrap()];
        assert!((at([0, 0, 0]) - 1.0 / rn).abs() < 1e-15);
        assert!((at([1, 0, 0]) + r[0] / rn.powi(3)).abs() < 1e-15);
        // (1/2) d_x^2 (1/r) = (3 x^2 - r^2) / (2 r^5)
        assert!((at([2, 0, 0]) - (3.0 * r[0] * r[0] - r2) / (2.0 * rn.powi(5))).abs() < 1e-14);
        // d_x d_y (1/r) = 3 x y / r^5
        assert!((at([1, 1, 0]) - 3.0 * r[0] * r[1] / rn.powi(5)).abs() < 1e-14);
        // d_x d_y d_z (1/r) = -15 x y z / r^7
        assert!((at([1, 1, 1]) + 15.0 * r[0] * r[1] * r[2] / rn.powi(7)).abs() < 1e-14);
    }

    /// P2M, M2M, M2L, L2L and L2P in a chain against the direct potential
    /// and its derivatives (by central differences): the error falls with
    /// the order as the separation ratio's power.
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
        let (target_parent, target_child) = ([4.0, 1.0, -0.5], [4.2, 0.9, -0.4]);
        let x = [4.35, 1.1, -0.3];
        let mut errors = Vec::new();
        for order in [4usize, 8, 12] {
            let ix = Indices::new(order, false);
            let len = ix.len();
            let mut w = vec![0.0; len];
            let mut mc = vec![0.0; len];
            for &(y, q, d) in &sources {
                ix.add_source::<1>(std::array::from_fn(|k| y[k] - child[k]), [q], d, &mut w, &mut mc);
            }
            let mut mp = vec![0.0; len];
            ix.m2m::<1>(&mc, child, &mut w, &mut mp); // the parent is the origin
            let mut lp = vec![0.0; len];
            let (mut t, mut scaled) = (vec![0.0; len], vec![0.0; len]);
            ix.m2l::<1>(&mp, target_parent, &mut t, &mut scaled, &mut lp);
            let mut lc = vec![0.0; len];
            let delta = std::array::from_fn(|k| target_child[k] - target_parent[k]);
            ix.l2l::<1>(&lp, delta, &mut w, &mut lc);
            ix.monomials(std::array::from_fn(|k| x[k] - target_child[k]), &mut w);
            let (v, g, h) = ix.evaluate::<1>(&lc, &w);
            let (v, g, h) = (v[0], g[0], h[0]);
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
                err = err.max((h[i][i] - hii).abs() / want_v.abs());
            }
            errors.push(err);
        }
        // Separation ratio about 0.25: a decade or more per four orders,
        // down to the finite differences' own error (1e-7 in the Hessian).
        assert!(errors[0] < 1e-3 && errors[1] < errors[0] / 10.0, "{errors:?}");
        assert!(errors[2] < 1e-6, "{errors:?}");
    }
}
