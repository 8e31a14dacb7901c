//! The no-slip wall's image system as Laplace fields, for the fast far
//! field of `rpy-wall`: what each sphere and each mirror image puts into
//! the expansions (P2M), and the velocity a target reads from its leaf's
//! local expansion (L2P).
//!
//! With n the wall normal (the last packed coordinate), y* the mirror
//! image of sphere j at height h, R = x - y*, and g = f with its normal
//! component negated, the Faxen-corrected Blake image tensor of
//! [`kernels::wall`](crate::mobility::kernels::wall) is, times 8 pi mu,
//!
//! W f = -RPY(R; a_i, a_j) f + 2 d_i Phi + 2 x_n d_i Psi - 2 delta_in Psi
//!       + (2 a_i^2 / 3) d_i d_n Psi,
//!
//! Phi = sum_j -f_jn K_j, Psi = sum_j g_j . grad K_j, K_j = (h_j + (a_j^2 / 3)
//! d_n) (1 / |x - y_j*|). The first term is the free-space far field of a
//! force -f at the image, so images join the four free-space fields (phi_l,
//! chi) with force -f; Phi is a charge with a normal dipole, Psi a dipole
//! with a quadrupole. Checked against the tensor in `tests/far_field_wall.rs`
//! and derived in `docs/rpy-wall/fields.py`.
//!
//! Fields, interleaved per index: phi_0 .. phi_(dims-1), chi, Phi, Psi.

use super::expansion::Indices;

/// One point of the wall's tree (scaled units): a sphere or the mirror
/// image of one.
pub(super) struct Point {
    pub y: [f64; 3],
    pub f: [f64; 3],
    pub a: f64,
    pub image: bool,
}

/// A box's moments as its points are added: multipoles (F per index),
/// three dipole components per index for each of chi, Phi and Psi, and
/// the quadrupole's first-derivative moments (raised along n at the end).
pub(super) struct Moments<const F: usize> {
    m: Vec<f64>,
    e: Vec<f64>,
    q: Vec<f64>,
}

impl<const F: usize> Moments<F> {
    pub fn new(ix: &Indices) -> Self {
        let len = ix.len();
        Moments {
            m: vec![0.0; F * len],
            e: vec![0.0; 9 * len],
            q: vec![0.0; 3 * len],
        }
    }

    /// Adds one point at `rel` from the box centre; `w` is scratch.
    #[inline(always)]
    pub fn add(&mut self, ix: &Indices, dims: usize, p: &Point, rel: [f64; 3], w: &mut [f64]) {
        let n = dims - 1;
        let s = if p.image { -1.0 } else { 1.0 };
        let a2 = p.a * p.a / 3.0;
        let f = p.f;
        let mut charge = [0.0; F];
        for l in 0..dims {
            charge[l] = s * f[l];
        }
        charge[dims] = s * (p.y[0] * f[0] + p.y[1] * f[1] + p.y[2] * f[2]);
        let mut dipole = [[0.0; 3]; 3];
        dipole[0] = f.map(|c| s * a2 * c);
        let mut quad = [0.0; 3];
        if p.image {
            let h = -p.y[n];
            let mut g = f;
            g[n] = -g[n];
            charge[dims + 1] = -h * f[n];
            dipole[1][n] = a2 * f[n];
            dipole[2] = g.map(|c| -h * c);
            quad = g.map(|c| a2 * c);
        }
        ix.monomials(rel, w);
        // A sphere has no Phi or Psi: only its free-space fields' terms.
        let (fields, dipoles) = if p.image { (F, 3) } else { (dims + 1, 1) };
        for (k, &wk) in w.iter().enumerate() {
            for (v, c) in self.m[k * F..k * F + fields].iter_mut().zip(charge) {
                *v += c * wk;
            }
            for (v, d) in self.e[k * 9..k * 9 + 3 * dipoles].iter_mut().zip(dipole.as_flattened()) {
                *v += d * wk;
            }
        }
        if p.image {
            for (q, &wk) in self.q.chunks_exact_mut(3).zip(w.iter()) {
                for (v, c) in q.iter_mut().zip(quad) {
                    *v += c * wk;
                }
            }
        }
    }

    /// The multipoles: the dipole and quadrupole moments turned into
    /// charges' (d_i x^k = k_i x^(k - e_i), twice for the quadrupole: along
    /// its direction, then along n).
    pub fn finish(mut self, ix: &Indices, dims: usize) -> Vec<f64> {
        let n = dims - 1;
        let mut g = vec![0.0; ix.len()];
        for low in 0..ix.len() {
            for i in 0..3 {
                if let Some((k, c)) = ix.raised(low, i) {
                    for f in 0..3 {
                        self.m[k * F + dims + f] += c * self.e[low * 9 + f * 3 + i];
                    }
                    g[k] += c * self.q[low * 3 + i];
                }
            }
        }
        for (low, gl) in g.iter().enumerate() {
            if let Some((k, c)) = ix.raised(low, n) {
                self.m[k * F + dims + 2] += c * gl;
            }
        }
        self.m
    }
}

/// Slots of the local terms: V_k = phi_k + d_k chi, G_pk = d_k phi_p, H_k =
/// sum_p d_k d_p phi_p (the free-space ones), then d_k Phi, Psi, d_k Psi,
/// d_k d_n Psi.
pub(super) const TERMS: usize = 25;

struct Slots {
    v: usize,
    g: usize,
    h: usize,
    dphi: usize,
    psi: usize,
    dpsi: usize,
    ddpsi: usize,
}

fn slots(dims: usize) -> Slots {
    let g = dims;
    let h = g + dims * dims;
    let dphi = h + dims;
    let psi = dphi + dims;
    Slots {
        v: 0,
        g,
        h,
        dphi,
        psi,
        dpsi: psi + 1,
        ddpsi: psi + 1 + dims,
    }
}

/// Every term's coefficient at each index q, from a leaf's local
/// expansion `l` (F per index).
pub(super) fn local_terms<const F: usize>(ix: &Indices, l: &[f64], dims: usize, out: &mut Vec<[f64; TERMS]>) {
    let s = slots(dims);
    let (chi, phi, psi) = (dims, dims + 1, dims + 2);
    let n = dims - 1;
    out.clear();
    out.resize(ix.len(), [0.0; TERMS]);
    for (q, t) in out.iter_mut().enumerate() {
        t[s.psi] = l[q * F + psi];
        for k in 0..dims {
            t[s.v + k] = l[q * F + k];
            let Some((a, c)) = ix.raised(q, k) else { continue };
            t[s.v + k] += c * l[a * F + chi];
            t[s.dphi + k] = c * l[a * F + phi];
            t[s.dpsi + k] = c * l[a * F + psi];
            if let Some((b, c2)) = ix.raised(a, n) {
                t[s.ddpsi + k] = c * c2 * l[b * F + psi];
            }
            for p in 0..dims {
                t[s.g + p * dims + k] = c * l[a * F + p];
                if let Some((b, c2)) = ix.raised(a, p) {
                    t[s.h + k] += c * c2 * l[b * F + p];
                }
            }
        }
    }
}

/// One target's 8 pi mu u (scaled units) from the terms summed at it:
/// `x` its scaled position (the wall at x_n = 0), `a` its scaled radius.
#[inline(always)]
pub(super) fn velocity(sum: &[f64; TERMS], dims: usize, x: [f64; 3], a: f64) -> [f64; 3] {
    let s = slots(dims);
    let n = dims - 1;
    let a2 = a * a / 3.0;
    let mut u = [0.0; 3];
    for k in 0..dims {
        let mut uk = sum[s.v + k] - a2 * sum[s.h + k];
        for p in 0..dims {
            uk -= x[p] * sum[s.g + p * dims + k];
        }
        uk += 2.0 * sum[s.dphi + k] + 2.0 * x[n] * sum[s.dpsi + k] + 2.0 * a2 * sum[s.ddpsi + k];
        if k == n {
            uk -= 2.0 * sum[s.psi];
        }
        u[k] = uk;
    }
    u
}
