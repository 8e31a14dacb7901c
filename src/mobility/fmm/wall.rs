//! The fast far field of `rpy-wall`: the free-space sum and the no-slip
//! wall's image terms together, in one tree over the spheres and their
//! mirror images (the fields of [`wall_terms`](super::wall_terms)).
//!
//! Images are sources only and spheres are targets (and sources): boxes
//! holding no sphere get no local expansion. Near a sphere, every other
//! sphere's free-space term is summed with the exact tensor (touching
//! pairs from the contact list, Zuk's branches), and every image's with
//! the exact image tensor of [`crate::mobility::wall`], its own included:
//! close pairs are the direct sum's formulas.
//!
//! Takes the raised heights and damped forces of
//! [`Mobility`](crate::mobility::Mobility)'s wall-overlap damping.

use super::expansion::Indices;
use super::tree::Tree;
use super::wall_terms::{self, Moments, Point, TERMS};
use super::{axis_bytes, gather_block, near, owns, passes, take_indices, Input, Newton};
use crate::mobility::{fast, wall, MobilityKind};
use rayon::prelude::*;
use std::f64::consts::PI;

/// The wall's scratch: the tree over 2 N points and the expansions.
#[derive(Debug, Clone, Default)]
pub struct WallFmm {
    indices: Option<Indices>,
    tree: Tree,
    /// Tree order, scaled: positions (images mirrored), radii; and per
    /// slot whether it is an image.
    scaled: Vec<[f64; 3]>,
    scaled_a: Vec<f64>,
    image: Vec<bool>,
    /// Spheres per box.
    spheres: Vec<usize>,
    /// Tree order, real units, an image carrying its sphere's values (the
    /// exact image tensor mirrors them itself).
    near_x: [Vec<f64>; 3],
    a: Vec<f64>,
    near_f: [Vec<f64>; 3],
    multipoles: Vec<f64>,
    locals: Vec<f64>,
}

impl WallFmm {
    pub fn stats(&self) -> super::Stats {
        let by_axis = axis_bytes(&self.near_x, &self.near_f);
        let f64s = self.multipoles.capacity()
            + self.locals.capacity()
            + self.a.capacity()
            + self.scaled_a.capacity()
            + by_axis;
        // Flags and counts, in f64s' worth.
        let small = (self.image.capacity() + self.spheres.capacity() * 8).div_ceil(8);
        super::Stats::of(&self.tree, f64s + small, self.scaled.capacity())
    }

    /// `rows[i] = sum_{j != i} mu M_ij F_j + sum_j mu W_ij F_j` (free space
    /// and images) by the fast multipole method.
    pub fn pair_sum(&mut self, input: &Input, rows: &mut [[f64; 3]]) {
        let Input {
            params,
            dims,
            radius,
            coords,
            forces,
            near: pairs,
            ..
        } = *input;
        let n = radius.len();
        if n == 0 {
            return;
        }
        let planar = dims == 2;
        let ix = take_indices(&mut self.indices, params.order, planar);
        // The unit box about the spheres' and images' centre: the wall stays
        // at x_n = 0, where the image fields need it.
        let (origin, scale) = bounds(dims, n, coords);
        let inv = 1.0 / scale;
        let z = dims - 1;
        let pos: Vec<[f64; 3]> = (0..2 * n)
            .map(|k| {
                let (i, s) = if k < n { (k, 1.0) } else { (k - n, -1.0) };
                std::array::from_fn(|d| match d {
                    _ if d == z => s * coords[d * n + i] * inv,
                    _ if d < dims => (coords[d * n + i] - origin[d]) * inv,
                    _ => 0.0,
                })
            })
            .collect();
        let scaled_radius: Vec<f64> = (0..2 * n).map(|k| radius[k % n] * inv).collect();
        let fields = dims + 3;
        let direct_below = (ix.m2l_len() * fields) as f64 / 4.0;
        // The wall a third of the way up the root box, so that it lies on no
        // box's face at any level (1/3 is no dyadic fraction): at every
        // level a layer of boxes straddles it, a sphere near the wall shares
        // them with its image, and their fields, which cancel far away,
        // cancel in the multipoles rather than after two translations.
        let mut centre = [0.0; 3];
        centre[z] = 0.5;
        self.tree = Tree::build_in(
            centre,
            1.5 * (1.0 + 1e-12),
            &pos,
            &scaled_radius,
            planar,
            params.leaf,
            params.theta,
            direct_below,
        );
        // Spheres before images within each leaf, so a leaf's targets are
        // one run.
        for id in 0..self.tree.nodes.len() {
            let node = &self.tree.nodes[id];
            if node.is_leaf() {
                self.tree.order[node.lo..node.hi].sort_by_key(|&k| (k >= n, k));
            }
        }
        let order = &self.tree.order;
        self.spheres = self
            .tree
            .nodes
            .iter()
            .map(|b| order[b.lo..b.hi].iter().filter(|&&k| k < n).count())
            .collect();
        self.scaled = order.iter().map(|&k| pos[k]).collect();
        self.scaled_a = order.iter().map(|&k| scaled_radius[k]).collect();
        self.image = order.iter().map(|&k| k >= n).collect();
        for d in 0..3 {
            let pick = |src: &[f64]| -> Vec<f64> {
                order
                    .iter()
                    .map(|&k| if d < dims { src[d * n + k % n] } else { 0.0 })
                    .collect()
            };
            self.near_x[d] = pick(coords);
            self.near_f[d] = pick(forces);
        }
        self.a = order.iter().map(|&k| radius[k % n]).collect();
        if planar {
            self.passes::<5>(&ix, dims, inv, params.newton, rows);
        } else {
            self.passes::<6>(&ix, dims, inv, params.newton, rows);
        }
        self.indices = Some(ix);
        fast::add_touching(MobilityKind::Rpy, dims, radius, coords, forces, pairs, rows);
    }

    fn passes<const F: usize>(&mut self, ix: &Indices, dims: usize, inv: f64, newton: Newton, rows: &mut [[f64; 3]]) {
        let stride = F * ix.len();
        let expand = self.tree.far.iter().any(|l| !l.is_empty());
        if expand {
            let mut multipoles = std::mem::take(&mut self.multipoles);
            passes::upward::<F>(&self.tree, ix, &mut multipoles, |id, w, _| {
                leaf_multipoles::<F>(self, ix, dims, id, w)
            });
            multipoles
                .par_chunks_exact_mut(stride)
                .for_each(|m| ix.to_m2l_source::<F>(m));
            let (tree, spheres) = (&self.tree, &self.spheres);
            passes::downward::<F>(tree, ix, &multipoles, &mut self.locals, |id| {
                spheres[id] > 0 && owns(tree, id)
            });
            self.multipoles = multipoles;
        }
        let tree = &self.tree;
        let leaves: Vec<u32> = (0..tree.nodes.len() as u32)
            .filter(|&id| {
                let id = id as usize;
                tree.nodes[id].is_leaf() && self.spheres[id] > 0 && owns(tree, id)
            })
            .collect();
        let far_scale = inv / (8.0 * PI);
        let made: Vec<Vec<[f64; 3]>> = leaves
            .par_iter()
            .map_init(
                || [(); 3].map(|_| fast::Padded::default()),
                |[targets, spheres, images], &id| {
                    let id = id as usize;
                    let node = &tree.nodes[id];
                    let count = self.spheres[id];
                    let mut out = vec![[0.0; 3]; count];
                    if expand {
                        let l = &self.locals[id * stride..(id + 1) * stride];
                        local_rows::<F>(self, ix, l, id, dims, far_scale, &mut out);
                    }
                    let (x, f, a) = (&self.near_x, &self.near_f, &self.a);
                    near::gather(dims, std::iter::once((node.lo, node.lo + count)), x, f, a, targets);
                    // Each near box's leaves hold their spheres first, then
                    // their images: two runs per leaf.
                    let mut under = Vec::new();
                    for &b in &tree.near[id] {
                        leaves_under(tree, b, &mut under);
                    }
                    let split = |&b: &u32| {
                        let s = &tree.nodes[b as usize];
                        (s.lo, s.lo + self.spheres[b as usize], s.hi)
                    };
                    near::gather(
                        dims,
                        under.iter().map(split).map(|(lo, mid, _)| (lo, mid)),
                        x,
                        f,
                        a,
                        spheres,
                    );
                    near::gather(
                        dims,
                        under.iter().map(split).map(|(_, mid, hi)| (mid, hi)),
                        x,
                        f,
                        a,
                        images,
                    );
                    fast::far_rows_against(dims, targets, spheres, 0, newton, &mut out);
                    wall::rows_against(dims, targets, images, 0, &mut out);
                    out
                },
            )
            .collect();
        let mut sorted = vec![[0.0; 3]; tree.order.len()];
        for (&id, out) in leaves.iter().zip(made) {
            let lo = tree.nodes[id as usize].lo;
            sorted[lo..lo + out.len()].copy_from_slice(&out);
        }
        gather_block(&mut sorted);
        for (row, &k) in sorted.iter().zip(&tree.order) {
            if k < rows.len() {
                rows[k] = *row;
            }
        }
    }
}

/// Appends the leaves under box `b` (itself if a leaf).
fn leaves_under(tree: &Tree, b: u32, out: &mut Vec<u32>) {
    let node = &tree.nodes[b as usize];
    if node.is_leaf() {
        out.push(b);
    }
    for &c in &node.children {
        leaves_under(tree, c, out);
    }
}

/// A leaf's multipoles from its spheres and images (compiled for AVX-512
/// and AVX2 too).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn leaf_multipoles<const F: usize>(fmm: &WallFmm, ix: &Indices, dims: usize, id: usize, w: &mut [f64]) -> Vec<f64> {
    let node = &fmm.tree.nodes[id];
    let mut moments = Moments::<F>::new(ix);
    for k in node.lo..node.hi {
        let p = Point {
            y: fmm.scaled[k],
            f: std::array::from_fn(|d| fmm.near_f[d][k]),
            a: fmm.scaled_a[k],
            image: fmm.image[k],
        };
        let rel = std::array::from_fn(|d| p.y[d] - node.centre[d]);
        moments.add(ix, dims, &p, rel, w);
    }
    moments.finish(ix, dims)
}

/// A leaf's spheres' rows from its local expansion (compiled as
/// [`leaf_multipoles`]).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
fn local_rows<const F: usize>(
    fmm: &WallFmm,
    ix: &Indices,
    l: &[f64],
    id: usize,
    dims: usize,
    far_scale: f64,
    out: &mut [[f64; 3]],
) {
    let node = &fmm.tree.nodes[id];
    let mut terms = Vec::new();
    wall_terms::local_terms::<F>(ix, l, dims, &mut terms);
    let mut w = vec![0.0; ix.len()];
    for (k, row) in (node.lo..).zip(out.iter_mut()) {
        let x = fmm.scaled[k];
        ix.monomials(std::array::from_fn(|d| x[d] - node.centre[d]), &mut w);
        let mut sum = [0.0; TERMS];
        for (t, &wq) in terms.iter().zip(&w) {
            for (s, c) in sum.iter_mut().zip(t) {
                *s += c * wq;
            }
        }
        let u = wall_terms::velocity(&sum, dims, x, fmm.scaled_a[k]);
        for d in 0..dims {
            row[d] = u[d] * far_scale;
        }
    }
}

/// The centre of the spheres' bounding box along the wall (0 across it),
/// and the largest half-width of the box holding spheres and images.
fn bounds(dims: usize, n: usize, coords: &[f64]) -> ([f64; 3], f64) {
    let mut origin = [0.0; 3];
    let mut half: f64 = 0.0;
    for d in 0..dims {
        let c = &coords[d * n..(d + 1) * n];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if d + 1 == dims {
            half = half.max(hi.abs().max(lo.abs()));
        } else {
            origin[d] = 0.5 * (lo + hi);
            half = half.max(0.5 * (hi - lo));
        }
    }
    (origin, if half > 0.0 { half } else { 1.0 })
}
