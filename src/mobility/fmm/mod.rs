//! The fast far field: the Rotne-Prager-Yamakawa pair sum in O(N) work by
//! a fast multipole method over Laplace potentials, with the near pairs
//! summed exactly.
//!
//! The far-field tensor of two spheres (r > a_i + a_j) is
//! (1 + a_i^2/6 lap_x)(1 + a_j^2/6 lap_y) of the Stokeslet, and the Stokeslet
//! is four harmonic potentials (Tornberg & Greengard, J. Comput. Phys. 227,
//! 1613, 2008): with phi_l = sum_j f_jl / |x - y_j| and chi = sum_j
//! (y_j . f_j) / |x - y_j| + (a_j^2 / 3) f_j . grad_y (1 / |x - y_j|),
//!
//! 8 pi u_k = phi_k - x_l d_k phi_l + d_k chi - (a_i^2 / 3) d_k d_l phi_l.
//!
//! The a_j^2 term is chi's dipoles, the a_i^2 term the Hessian of phi. In a
//! 2D scene f_z = 0 and every point lies in z = 0: three potentials, and
//! expansions in x and y only.
//!
//! Under MPI each rank computes the local expansions and rows of the
//! boxes that meet its block of tree order (the tree and multipoles on
//! every rank), then the rows are all-gathered: the same bits for any rank
//! count.
//!
//! Boxes are far when (reach_A + reach_B) <= theta d and no sphere of one
//! can touch a sphere of the other; every other pair of leaves, and far
//! boxes with fewer pairs than an expansion costs, is summed with the
//! exact tensor (Zuk's overlap branches included). Every box's
//! expansions and every sphere's row are computed by one task in a fixed
//! order, so the result does not depend on the thread count.
//!
//! Accuracy: `accuracy` e bounds the relative 2-norm error of the pair sum,
//! ||rows - rows_direct|| <= e ||rows_direct||, by the order and opening
//! angle of [`Params::for_accuracy`] (measured, see `tests/far_field.rs`);
//! [`sampled_error`] measures it on a sample of rows summed directly.

mod check;
mod expansion;
mod near;
mod params;
mod passes;
mod tree;
mod wall;
mod wall_terms;

use super::{fast, MobilityKind};
use crate::neighbours::Pair;
pub use check::sampled_error;
use expansion::Indices;
pub use fast::Newton;
pub use params::{Params, ACCURACY_RANGE};
use rayon::prelude::*;
use std::f64::consts::PI;
use tree::Tree;
pub use wall::WallFmm;

/// The fast far field's scratch: the tree and the expansions of the last
/// product.
#[derive(Debug, Clone, Default)]
pub struct Fmm {
    indices: Option<Indices>,
    tree: Tree,
    /// Tree-order copies: positions scaled into the unit box and scaled
    /// radii (expansions); real positions, radii and forces by axis (near
    /// sums, which gather them in runs; the expansions read the forces
    /// too).
    scaled: Vec<[f64; 3]>,
    scaled_a: Vec<f64>,
    near_x: [Vec<f64>; 3],
    a: Vec<f64>,
    near_f: [Vec<f64>; 3],
    multipoles: Vec<f64>,
    locals: Vec<f64>,
    sorted_rows: Vec<[f64; 3]>,
}

/// What one product reads: packed coordinates and forces, and every pair
/// closer than a_i + a_j.
pub struct Input<'a> {
    pub kind: MobilityKind,
    pub params: Params,
    pub dims: usize,
    pub radius: &'a [f64],
    pub coords: &'a [f64],
    pub forces: &'a [f64],
    pub near: &'a [Pair],
}

/// The work of the last product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub boxes: usize,
    /// Multipole-to-local translations.
    pub translations: usize,
    /// Sphere pairs summed directly.
    pub direct_pairs: usize,
    /// Bytes the scratch holds (tree, copies, expansions).
    pub bytes: usize,
}

impl Stats {
    /// The tree's share, and `f64s` and `triples` more of scratch.
    fn of(t: &Tree, f64s: usize, triples: usize) -> Stats {
        let count = |b: u32| t.nodes[b as usize].hi - t.nodes[b as usize].lo;
        let direct_pairs = t
            .near
            .iter()
            .enumerate()
            .map(|(a, l)| count(a as u32) * l.iter().map(|&b| count(b)).sum::<usize>())
            .sum();
        let lists: usize = t.far.iter().chain(&t.near).map(|l| l.capacity() * 4 + 24).sum();
        let nodes = t
            .nodes
            .iter()
            .map(|b| std::mem::size_of_val(b) + b.children.capacity() * 4)
            .sum::<usize>();
        Stats {
            boxes: t.nodes.len(),
            translations: t.far.iter().map(|l| l.len()).sum(),
            direct_pairs,
            bytes: lists + nodes + t.order.capacity() * 8 + f64s * 8 + triples * 24,
        }
    }
}

impl Fmm {
    pub fn stats(&self) -> Stats {
        let by_axis = axis_bytes(&self.near_x, &self.near_f);
        let f64s = self.multipoles.capacity()
            + self.locals.capacity()
            + self.a.capacity()
            + self.scaled_a.capacity()
            + by_axis;
        Stats::of(&self.tree, f64s, self.scaled.capacity() + self.sorted_rows.capacity())
    }

    /// `rows[i] = sum_{j != i} mu M_ij F_j` by the fast multipole method.
    pub fn pair_sum(&mut self, input: &Input, rows: &mut [[f64; 3]]) {
        let Input {
            kind,
            params,
            dims,
            radius,
            coords,
            forces,
            near,
        } = *input;
        let n = radius.len();
        if n == 0 {
            return;
        }
        let planar = dims == 2;
        let ix = take_indices(&mut self.indices, params.order, planar);
        // Expansions work in the unit box about the centre of the bounding
        // box, so that high orders neither overflow nor underflow, and the
        // potential's x_l d_k phi_l cancels as little as possible.
        let (origin, scale) = bounds(dims, n, coords);
        let inv = 1.0 / scale;
        let pos: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                std::array::from_fn(|d| {
                    if d < dims {
                        (coords[d * n + i] - origin[d]) * inv
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        let scaled_radius: Vec<f64> = radius.iter().map(|a| a * inv).collect();
        // Far boxes with fewer pairs than this are summed directly. The
        // divisor was measured on this project's machines (3D, 1e-3): 4, 6
        // and 8 cost the same within noise at N = 1e5, 4 is the fastest at
        // 3e4, and the tables were fitted with it. With the harmonic
        // reduction an M2L has fewer products (1365 for 3003 at order 8),
        // and 4 and 8 again cost the same at N = 1e5.
        let direct_below = (ix.m2l_len() * (dims + 1)) as f64 / 4.0;
        self.tree = Tree::build(&pos, &scaled_radius, planar, params.leaf, params.theta, direct_below);
        let order = &self.tree.order;
        self.scaled = order.iter().map(|&i| pos[i]).collect();
        for d in 0..3 {
            self.near_x[d] = order
                .iter()
                .map(|&i| if d < dims { coords[d * n + i] } else { 0.0 })
                .collect();
            self.near_f[d] = order
                .iter()
                .map(|&i| if d < dims { forces[d * n + i] } else { 0.0 })
                .collect();
        }
        self.a = order.iter().map(|&i| radius[i]).collect();
        self.scaled_a = order.iter().map(|&i| scaled_radius[i]).collect();
        if planar {
            self.passes::<3>(&ix, dims, inv, params.newton);
        } else {
            self.passes::<4>(&ix, dims, inv, params.newton);
        }
        self.indices = Some(ix);
        for (k, &i) in self.tree.order.iter().enumerate() {
            rows[i] = self.sorted_rows[k];
        }
        fast::add_touching(kind, dims, radius, coords, forces, near, rows);
    }

    /// F fields: dims potentials phi_l and chi.
    fn passes<const F: usize>(&mut self, ix: &Indices, dims: usize, inv: f64, newton: Newton) {
        let stride = F * ix.len();
        // Without a single translation (small N, or a tight accuracy) the
        // expansions would all be zero: only the near sums are done.
        let expand = self.tree.far.iter().any(|l| !l.is_empty());
        if expand {
            let mut multipoles = std::mem::take(&mut self.multipoles);
            passes::upward::<F>(&self.tree, ix, &mut multipoles, |id, w, e| {
                leaf_multipoles::<F>(self, ix, id, w, e)
            });
            multipoles
                .par_chunks_exact_mut(stride)
                .for_each(|m| ix.to_m2l_source::<F>(m));
            let tree = &self.tree;
            passes::downward::<F>(tree, ix, &multipoles, &mut self.locals, |id| owns(tree, id));
            self.multipoles = multipoles;
        }
        self.leaves::<F>(ix, stride, dims, inv, expand, newton);
    }

    /// Every sphere's row: its leaf's local expansion (scaled units, so
    /// times `inv`), and the near leaves summed directly (real units).
    fn leaves<const F: usize>(
        &mut self,
        ix: &Indices,
        stride: usize,
        dims: usize,
        inv: f64,
        expand: bool,
        newton: Newton,
    ) {
        let tree = &self.tree;
        let leaves: Vec<u32> = (0..tree.nodes.len() as u32)
            .filter(|&id| tree.nodes[id as usize].is_leaf() && owns(tree, id as usize))
            .collect();
        let far_scale = inv / (8.0 * PI);
        let (scaled, scaled_a, locals) = (&self.scaled, &self.scaled_a, &self.locals);
        let (x, a, f) = (&self.near_x, &self.a, &self.near_f);
        // Each worker reuses its gathering buffers.
        let made: Vec<Vec<[f64; 3]>> = leaves
            .par_iter()
            .map_init(
                || (fast::Padded::default(), fast::Padded::default()),
                |(targets, sources), &id| {
                    let node = &tree.nodes[id as usize];
                    let mut out = vec![[0.0; 3]; node.hi - node.lo];
                    if expand {
                        local_rows::<F>(
                            ix,
                            &locals[id as usize * stride..(id as usize + 1) * stride],
                            node,
                            scaled,
                            scaled_a,
                            dims,
                            far_scale,
                            &mut out,
                        );
                    }
                    near::gather(dims, std::iter::once((node.lo, node.hi)), x, f, a, targets);
                    let ranges = tree.near[id as usize].iter().map(|&b| {
                        let s = &tree.nodes[b as usize];
                        (s.lo, s.hi)
                    });
                    near::gather(dims, ranges, x, f, a, sources);
                    fast::far_rows_against(dims, targets, sources, 0, newton, &mut out);
                    out
                },
            )
            .collect();
        self.sorted_rows.clear();
        self.sorted_rows.resize(a.len(), [0.0; 3]);
        for (&id, rows) in leaves.iter().zip(made) {
            let lo = tree.nodes[id as usize].lo;
            self.sorted_rows[lo..lo + rows.len()].copy_from_slice(&rows);
        }
        gather_block(&mut self.sorted_rows);
    }
}

/// Whether this MPI rank computes box `id`'s local expansion and rows: its
/// spheres meet the rank's block of tree order (a leaf on a block's edge
/// is done by both ranks, the same bits by each).
fn owns(tree: &Tree, id: usize) -> bool {
    let block = crate::ranks::world().block(tree.order.len());
    let node = &tree.nodes[id];
    node.lo < block.end && node.hi > block.start
}

/// Every rank's block of tree-ordered rows, to every rank.
fn gather_block(sorted: &mut [[f64; 3]]) {
    let ranks = crate::ranks::world();
    if ranks.size() > 1 {
        let block = ranks.block(sorted.len());
        // Rows outside the block may be a neighbour's leaf's: cleared, so
        // the gather takes the owner's.
        sorted[..block.start].fill([0.0; 3]);
        sorted[block.end..].fill([0.0; 3]);
        ranks.all_gather(sorted.as_flattened_mut(), 3);
    }
}

/// The cached tables if they are of `order` and `planar`, else new ones
/// (taken out of the cache while the passes borrow the rest).
fn take_indices(cache: &mut Option<Indices>, order: usize, planar: bool) -> Indices {
    match cache.take() {
        Some(ix) if ix.order == order && ix.planar == planar => ix,
        _ => Indices::new(order, planar),
    }
}

/// Bytes of the by-axis copies.
fn axis_bytes(x: &[Vec<f64>; 3], f: &[Vec<f64>; 3]) -> usize {
    x.iter().chain(f).map(Vec::capacity).sum()
}

/// A leaf's multipoles from its spheres. Compiled for AVX-512 and AVX2
/// too, with the expansions' loops inlined.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn leaf_multipoles<const F: usize>(fmm: &Fmm, ix: &Indices, id: usize, w: &mut [f64], e: &mut [f64]) -> Vec<f64> {
    let node = &fmm.tree.nodes[id];
    let mut m = vec![0.0; F * ix.len()];
    for k in node.lo..node.hi {
        let y = fmm.scaled[k];
        let rel = std::array::from_fn(|d| y[d] - node.centre[d]);
        let f: [f64; 3] = std::array::from_fn(|d| fmm.near_f[d][k]);
        let a2 = fmm.scaled_a[k] * fmm.scaled_a[k] / 3.0;
        // phi_l's charges f_l, chi's y . f and dipole a^2 f / 3.
        let q: [f64; F] = std::array::from_fn(|l| {
            if l + 1 < F {
                f[l]
            } else {
                y[0] * f[0] + y[1] * f[1] + y[2] * f[2]
            }
        });
        ix.add_source::<F>(rel, q, f.map(|c| a2 * c), w, &mut m, e);
    }
    ix.add_dipoles::<F>(e, &mut m);
    m
}

/// The polynomials a leaf's velocities are evaluated from, per
/// coefficient q: with V_k = phi_k + d_k chi, G_pk = d_k phi_p and H_k =
/// sum_p d_k d_p phi_p, 8 pi u_k = V_k - x_p G_pk - (a^2/3) H_k. Slots:
/// V_k at k, G_pk at dims + p dims + k, H_k at dims + dims^2 + k.
const TERMS: usize = 16;

/// Every term's local coefficients at q from the leaf's fields `l`
/// (F per q, chi last).
#[inline(always)]
fn velocity_terms<const F: usize>(ix: &Indices, l: &[f64], dims: usize, out: &mut Vec<[f64; TERMS]>) {
    out.clear();
    out.resize(ix.len(), [0.0; TERMS]);
    for (q, t) in out.iter_mut().enumerate() {
        for k in 0..dims {
            t[k] = l[q * F + k];
            if let Some((a, c)) = ix.raised(q, k) {
                t[k] += c * l[a * F + F - 1];
                for p in 0..dims {
                    t[dims + p * dims + k] = c * l[a * F + p];
                    if let Some((b, c2)) = ix.raised(a, p) {
                        t[dims + dims * dims + k] += c * c2 * l[b * F + p];
                    }
                }
            }
        }
    }
}

/// A leaf's rows from its local expansion (scaled units, times
/// `far_scale`), compiled as [`upward_box`].
#[allow(clippy::too_many_arguments)]
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn local_rows<const F: usize>(
    ix: &Indices,
    l: &[f64],
    node: &tree::Node,
    scaled: &[[f64; 3]],
    scaled_a: &[f64],
    dims: usize,
    far_scale: f64,
    out: &mut [[f64; 3]],
) {
    let mut terms = Vec::new();
    velocity_terms::<F>(ix, l, dims, &mut terms);
    let mut w = vec![0.0; ix.len()];
    for (i, row) in (node.lo..node.hi).zip(out.iter_mut()) {
        let xi = scaled[i];
        ix.monomials(std::array::from_fn(|d| xi[d] - node.centre[d]), &mut w);
        let mut sum = [0.0; TERMS];
        for (t, &wq) in terms.iter().zip(&w) {
            for (s, c) in sum.iter_mut().zip(t) {
                *s += c * wq;
            }
        }
        let a2 = scaled_a[i] * scaled_a[i] / 3.0;
        for k in 0..dims {
            let mut uk = sum[k] - a2 * sum[dims + dims * dims + k];
            for p in 0..dims {
                uk -= xi[p] * sum[dims + p * dims + k];
            }
            row[k] = uk * far_scale;
        }
    }
}

/// The centre of the bounding box and its largest half-width (at least a
/// tiny positive length, so that one sphere or coincident ones scale).
fn bounds(dims: usize, n: usize, coords: &[f64]) -> ([f64; 3], f64) {
    let mut origin = [0.0; 3];
    let mut half: f64 = 0.0;
    for d in 0..dims {
        let c = &coords[d * n..(d + 1) * n];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        origin[d] = 0.5 * (lo + hi);
        half = half.max(0.5 * (hi - lo));
    }
    (origin, if half > 0.0 { half } else { 1.0 })
}
