//! The near field of a contact-implicit step's programme: the pair tensors
//! inside blocks, stored as the symmetric blocks M_ij themselves so that a
//! product is a stream of multiply-adds with the plane's own dimension
//! (the product runs many times a step; building it, once); and, in a
//! free-space plane, a coarse level over the same blocks that carries the
//! far field's collective part.

mod product;

use crate::mobility::kernels;
use product::{block_product, plane_product};

/// The coarse level's spheres' radius, in block sides: tuned on
/// side-small (seed 1, 4 flow times; 0.4 to 1.0 were within a few per cent
/// of each other, docs/performance.md).
pub(super) const COARSE_RADIUS: f64 = 0.7;

/// Blocks of spheres with every pair's M_ij = M_ji inside each, the
/// tensors' upper triangles xx, xy, yy in the plane (xx, xy, xz, yy, yz, zz
/// in 3D). A block's forces are gathered into one short array per axis and
/// its velocities summed there; each sphere p's row of pairs (p, q > p) is
/// stored entry by entry (every q's xx, then every q's xy, ...), so the
/// pair loop runs over contiguous memory in vector lanes.
#[derive(Debug, Clone, Default)]
pub(super) struct NearField {
    dims: usize,
    /// The blocks' spheres, block after block; block b's are
    /// `members[bounds[b]..bounds[b + 1]]`.
    members: Vec<u32>,
    bounds: Vec<usize>,
    /// Each block's pairs (p, q), p < q in its order, row by row.
    tensors: Vec<f64>,
    /// Where the next pushed pair goes.
    cursor: Cursor,
    /// A block's forces and velocities, axis by axis.
    local: (Vec<f64>, Vec<f64>),
    /// The spheres' own mobilities, 1 / (6 pi mu a_i).
    inverse_drag: Vec<f64>,
    coarse: Coarse,
}

/// A block's next pair (p, q): the block's size, its row p, the place of q
/// in that row and where the row starts in `tensors`.
#[derive(Debug, Clone, Copy, Default)]
struct Cursor {
    size: usize,
    row: usize,
    place: usize,
    row_start: usize,
}

/// Each block's total force moves every sphere of every block by the RPY
/// tensor of spheres of one radius at the blocks' centroids: positive
/// definite (RPY is, for any placement of equal spheres), so the near
/// field stays a convex programme's matrix. It approximates the far
/// field's pairs across blocks by their blocks' monopoles (the pile's
/// weight carried down to the slope, which the blocks alone leave to the
/// outer iterations) and adds a uniform term inside each block.
#[derive(Debug, Clone, Default)]
struct Coarse {
    block_of: Vec<u32>,
    /// Blocks times the dimension; zero without a coarse level.
    dof: usize,
    /// dof x dof, row-major, block-major rows (block b, axis k at b dims + k).
    tensor: Vec<f64>,
    sums: Vec<f64>,
    moved: Vec<f64>,
}

/// Entries of a symmetric dims x dims tensor.
fn entries(dims: usize) -> usize {
    dims * (dims + 1) / 2
}

impl NearField {
    /// Empties the field, for spheres of inverse mobilities `drag` moving
    /// in `dims` dimensions.
    pub(super) fn reset(&mut self, dims: usize, drag: &[f64]) {
        self.dims = dims;
        self.members.clear();
        self.bounds.clear();
        self.bounds.push(0);
        self.tensors.clear();
        self.inverse_drag.clear();
        self.inverse_drag.extend(drag.iter().map(|d| 1.0 / d));
        self.coarse.dof = 0;
    }

    /// Adds the coarse level over blocks with centroids `centres`, sphere i
    /// in block `block_of[i]`, for coarse spheres of radius `radius` in a
    /// fluid of viscosity 1 / `inv_mu`; not where its dense tensor would
    /// hold more numbers than the pairs' (its product would then cost more
    /// than theirs: with some 60 spheres a block, past about 8 x 10^4
    /// spheres).
    pub(super) fn coarsen(&mut self, block_of: Vec<u32>, centres: &[[f64; 3]], radius: f64, inv_mu: f64) {
        let dims = self.dims;
        let dof = centres.len() * dims;
        if dof * dof > self.tensors.len() {
            return;
        }
        let c = &mut self.coarse;
        c.block_of = block_of;
        c.dof = dof;
        c.tensor.clear();
        c.tensor.resize(dof * dof, 0.0);
        for (b, xb) in centres.iter().enumerate() {
            for (e, xe) in centres.iter().enumerate() {
                let mut r = [0.0; 3];
                (0..dims).for_each(|d| r[d] = xb[d] - xe[d]);
                let (a, bb) = kernels::rpy(radius, radius, r.iter().map(|x| x * x).sum());
                for k in 0..dims {
                    for l in 0..dims {
                        let delta = if k == l { a } else { 0.0 };
                        c.tensor[(b * dims + k) * dof + e * dims + l] = (delta + bb * r[k] * r[l]) * inv_mu;
                    }
                }
            }
        }
    }

    /// Starts a block of spheres `members`: its m (m - 1) / 2 pairs are
    /// pushed next, in upper-triangle order.
    pub(super) fn block(&mut self, members: impl Iterator<Item = u32>) {
        let start = self.members.len();
        self.members.extend(members);
        self.bounds.push(self.members.len());
        let m = self.members.len() - start;
        self.cursor = Cursor {
            size: m,
            row: 0,
            place: 0,
            row_start: self.tensors.len(),
        };
        self.tensors.resize(
            self.tensors.len() + entries(self.dims) * m * m.saturating_sub(1) / 2,
            0.0,
        );
    }

    /// Adds the block's next pair with M_ij = a I + b r r^T.
    pub(super) fn push(&mut self, r: &[f64; 3], (a, b): (f64, f64)) {
        let Cursor {
            size,
            row,
            place: q,
            row_start: start,
        } = self.cursor;
        let len = size - 1 - row;
        let mut e = 0;
        for k in 0..self.dims {
            for l in k..self.dims {
                let delta = if k == l { a } else { 0.0 };
                self.tensors[start + e * len + q] = delta + b * r[k] * r[l];
                e += 1;
            }
        }
        self.cursor = if q + 1 == len {
            Cursor {
                size,
                row: row + 1,
                place: 0,
                row_start: start + e * len,
            }
        } else {
            Cursor {
                place: q + 1,
                ..self.cursor
            }
        };
    }

    /// v = D^-1 f + the pair terms, both ways, + the coarse level's.
    pub(super) fn apply(&mut self, f: &[f64], v: &mut [f64]) {
        let (n, dims) = (self.inverse_drag.len(), self.dims);
        for k in 0..dims {
            for ((v, f), m) in v[k * n..(k + 1) * n]
                .iter_mut()
                .zip(&f[k * n..(k + 1) * n])
                .zip(&self.inverse_drag)
            {
                *v = f * m;
            }
        }
        // A plane's spheres move in 2 dimensions, a 3D scene's in 3.
        match dims {
            2 => self.apply_fixed::<2>(n, f, v),
            _ => self.apply_fixed::<3>(n, f, v),
        }
        self.apply_coarse(n, f, v);
    }

    fn apply_coarse(&mut self, n: usize, f: &[f64], v: &mut [f64]) {
        let (c, dims) = (&mut self.coarse, self.dims);
        if c.dof == 0 {
            return;
        }
        c.sums.clear();
        c.sums.resize(c.dof, 0.0);
        for k in 0..dims {
            for (b, f) in c.block_of.iter().zip(&f[k * n..(k + 1) * n]) {
                c.sums[*b as usize * dims + k] += f;
            }
        }
        c.moved.clear();
        let rows = c.tensor.chunks_exact(c.dof);
        c.moved
            .extend(rows.map(|row| row.iter().zip(&c.sums).map(|(a, b)| a * b).sum::<f64>()));
        for k in 0..dims {
            for (b, v) in c.block_of.iter().zip(&mut v[k * n..(k + 1) * n]) {
                *v += c.moved[*b as usize * dims + k];
            }
        }
    }

    fn apply_fixed<const D: usize>(&mut self, n: usize, f: &[f64], v: &mut [f64]) {
        let (fl, vl) = &mut self.local;
        let mut start = 0;
        for w in self.bounds.windows(2) {
            let members = &self.members[w[0]..w[1]];
            let m = members.len();
            fl.clear();
            fl.extend((0..D).flat_map(|k| members.iter().map(move |&i| f[k * n + i as usize])));
            vl.clear();
            vl.resize(fl.len(), 0.0);
            let size = entries(D) * m * m.saturating_sub(1) / 2;
            if D == 2 {
                plane_product(m, &self.tensors[start..start + size], fl, vl);
            } else {
                block_product::<D>(m, &self.tensors[start..start + size], fl, vl);
            }
            start += size;
            for k in 0..D {
                for (&i, x) in members.iter().zip(&vl[k * m..(k + 1) * m]) {
                    v[k * n + i as usize] += x;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense mobility of `inverse_drag.len()` spheres (axis-major rows
    /// and columns) holding their own terms only.
    fn dense_self(dims: usize, inverse_drag: &[f64]) -> Vec<f64> {
        let n = inverse_drag.len();
        let mut dense = vec![0.0; n * dims * n * dims];
        for (i, m) in inverse_drag.iter().enumerate() {
            for k in 0..dims {
                dense[(k * n + i) * n * dims + k * n + i] = *m;
            }
        }
        dense
    }

    /// Adds a I + b r r^T to `dense`'s block of spheres (i, j), of n.
    fn add_tensor(
        dense: &mut [f64],
        (n, dims): (usize, usize),
        (i, j): (usize, usize),
        r: &[f64; 3],
        (a, b): (f64, f64),
    ) {
        for k in 0..dims {
            for l in 0..dims {
                dense[(k * n + i) * n * dims + l * n + j] += if k == l { a } else { 0.0 } + b * r[k] * r[l];
            }
        }
    }

    /// `near`'s product of `f` is `dense`'s (row-major, square) to `tol`.
    fn assert_dense(near: &mut NearField, dense: &[f64], f: &[f64], tol: f64) {
        let mut v = vec![0.0; f.len()];
        near.apply(f, &mut v);
        let m = f.len();
        for (row, v) in v.iter().enumerate() {
            let want: f64 = f.iter().enumerate().map(|(c, x)| dense[row * m + c] * x).sum();
            assert!((v - want).abs() < tol, "row {row}: {v} against {want}");
        }
    }

    /// The stored product is the dense one of a I + b r r^T, both ways,
    /// with the self terms and the coarse level's blocks, in the plane and
    /// in 3D.
    #[test]
    fn the_product_is_the_dense_one() {
        for dims in [2, 3] {
            let n = 4;
            let drag = [1.0, 0.5, 2.0, 1.0 / 3.0];
            let inverse_drag: Vec<f64> = drag.iter().map(|d| 1.0 / d).collect();
            // One block of the four spheres, in the order 2, 0, 3, 1: its
            // pairs in that order's upper triangle.
            let order = [2u32, 0, 3, 1];
            let pairs = [
                (2u32, 0u32, [0.3, -1.2, 0.7], (0.4, 0.25)),
                (2, 3, [-0.6, 0.9, 0.5], (0.3, 0.05)),
                (2, 1, [0.7, -0.1, 0.9], (0.05, 0.04)),
                (0, 3, [-0.2, 0.8, 0.1], (0.15, -0.03)),
                (0, 1, [0.5, 0.5, -0.3], (0.1, 0.02)),
                (3, 1, [1.1, 0.2, -0.4], (0.2, -0.1)),
            ];
            let mut near = NearField::default();
            near.reset(dims, &drag);
            near.block(order.into_iter());
            let mut dense = dense_self(dims, &inverse_drag);
            for &(i, j, r, ab) in &pairs {
                near.push(&r, ab);
                let (i, j) = (i as usize, j as usize);
                add_tensor(&mut dense, (n, dims), (i, j), &r, ab);
                add_tensor(&mut dense, (n, dims), (j, i), &r, ab);
            }
            // Spheres 0 and 2 in one block, 1 and 3 in another (all six pairs
            // pushed, so that the coarse tensor is not the larger).
            let centres = [[0.1, 0.4, -0.2], [1.9, 0.3, 0.6]];
            near.coarsen(vec![0, 1, 0, 1], &centres, 0.8, 1.0);
            assert_eq!(near.coarse.dof, 2 * dims);
            for (i, b) in [0, 1, 0, 1].into_iter().enumerate() {
                for (j, e) in [0, 1, 0, 1].into_iter().enumerate() {
                    let mut r = [0.0; 3];
                    (0..dims).for_each(|d| r[d] = centres[b][d] - centres[e][d]);
                    let ab = kernels::rpy(0.8, 0.8, r.iter().map(|x| x * x).sum());
                    add_tensor(&mut dense, (n, dims), (i, j), &r, ab);
                }
            }
            let f: Vec<f64> = (0..n * dims).map(|k| (k as f64 * 0.7).sin()).collect();
            assert_dense(&mut near, &dense, &f, 1e-14);
        }
    }

    /// The coarse level is positive definite on its own: f . M f > 0 for
    /// random forces, with the spheres' own terms negligible and the pairs'
    /// zero, over blocks whose coarse spheres overlap (where the far-field
    /// formula alone would not be); and it is left out where its tensor
    /// would outgrow the pairs'.
    #[test]
    fn the_coarse_level_is_positive_definite() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (n, dims, blocks) = (60, 2, 6);
        let mut near = NearField::default();
        near.reset(dims, &vec![1e12; n]);
        let centres: Vec<[f64; 3]> = (0..blocks)
            .map(|b| [b as f64 * 0.9, rng.random::<f64>(), 0.0])
            .collect();
        let block_of = || (0..n as u32).map(|i| i % blocks as u32).collect::<Vec<_>>();
        near.coarsen(block_of(), &centres, 1.0, 1.0);
        assert_eq!(near.coarse.dof, 0, "a coarse level bigger than its near field");
        near.block(0..n as u32);
        (0..n * (n - 1) / 2).for_each(|_| near.push(&[1.0, 0.0, 0.0], (0.0, 0.0)));
        near.coarsen(block_of(), &centres, 1.0, 1.0);
        assert_eq!(near.coarse.dof, blocks * dims);
        let mut v = vec![0.0; n * dims];
        for _ in 0..200 {
            let f: Vec<f64> = (0..n * dims).map(|_| rng.random::<f64>() - 0.5).collect();
            near.apply(&f, &mut v);
            let energy: f64 = f.iter().zip(&v).map(|(a, b)| a * b).sum();
            assert!(energy > 0.0, "f . M f = {energy}");
        }
    }

    /// Blocks longer than the pair loop's lanes (13 and 6 spheres, in a
    /// shuffled order): the product is the dense one of their pairs, in the
    /// plane and in 3D.
    #[test]
    fn long_blocks_are_the_dense_product() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for dims in [2, 3] {
            let n = 19;
            let drag: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..2.0)).collect();
            let mut order: Vec<u32> = (0..n as u32).collect();
            order.sort_by_key(|i| (i * 7) % 19);
            let mut near = NearField::default();
            near.reset(dims, &drag);
            let inverse_drag: Vec<f64> = drag.iter().map(|d| 1.0 / d).collect();
            let mut dense = dense_self(dims, &inverse_drag);
            for members in [&order[..13], &order[13..]] {
                near.block(members.iter().copied());
                for (p, &i) in members.iter().enumerate() {
                    for &j in &members[p + 1..] {
                        let r: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                        let ab = (rng.random_range(0.0..0.3), rng.random_range(-0.1..0.1));
                        near.push(&r, ab);
                        let (i, j) = (i as usize, j as usize);
                        add_tensor(&mut dense, (n, dims), (i, j), &r, ab);
                        add_tensor(&mut dense, (n, dims), (j, i), &r, ab);
                    }
                }
            }
            let f: Vec<f64> = (0..n * dims).map(|k| (k as f64 * 0.37).cos()).collect();
            assert_dense(&mut near, &dense, &f, 1e-13);
        }
    }

    /// The plane's written-out product is the generic one's, bit for bit,
    /// over rows both longer and shorter than the lanes.
    #[test]
    fn the_plane_product_is_the_generic_one_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let m = 23;
        let tensors: Vec<f64> = (0..3 * m * (m - 1) / 2).map(|_| rng.random_range(-1.0..1.0)).collect();
        let f: Vec<f64> = (0..2 * m).map(|_| rng.random_range(-1.0..1.0)).collect();
        let (mut plane, mut generic) = (vec![0.5; 2 * m], vec![0.5; 2 * m]);
        plane_product(m, &tensors, &f, &mut plane);
        block_product::<2>(m, &tensors, &f, &mut generic);
        assert_eq!(plane, generic);
    }
}
