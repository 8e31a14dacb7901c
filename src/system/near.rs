//! The near field of a contact-implicit step's programme: the pair tensors
//! inside blocks, stored as the symmetric blocks M_ij themselves so that a
//! product is a stream of multiply-adds with the plane's own dimension
//! (the product runs many times a step; building it, once).

/// Pairs (i, j) with M_ij = M_ji in upper-triangle order: xx, xy, yy in
/// the plane; xx, xy, xz, yy, yz, zz in 3D.
#[derive(Debug, Clone, Default)]
pub(super) struct NearField {
    dims: usize,
    pairs: Vec<[u32; 2]>,
    tensors: Vec<f64>,
    /// The spheres' own mobilities, 1 / (6 pi mu a_i).
    inverse_drag: Vec<f64>,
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
        self.pairs.clear();
        self.tensors.clear();
        self.inverse_drag.clear();
        self.inverse_drag.extend(drag.iter().map(|d| 1.0 / d));
    }

    /// Adds the pair (i, j) with M_ij = a I + b r r^T.
    pub(super) fn push(&mut self, i: u32, j: u32, r: &[f64; 3], (a, b): (f64, f64)) {
        self.pairs.push([i, j]);
        for k in 0..self.dims {
            for l in k..self.dims {
                let delta = if k == l { a } else { 0.0 };
                self.tensors.push(delta + b * r[k] * r[l]);
            }
        }
    }

    /// v = D^-1 f + the pair terms, both ways.
    pub(super) fn apply(&self, f: &[f64], v: &mut [f64]) {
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
    }

    fn apply_fixed<const D: usize>(&self, n: usize, f: &[f64], v: &mut [f64]) {
        let s = entries(D);
        for (&[i, j], t) in self.pairs.iter().zip(self.tensors.chunks_exact(s)) {
            let (i, j) = (i as usize, j as usize);
            let (mut fi, mut fj) = ([0.0; D], [0.0; D]);
            for k in 0..D {
                fi[k] = f[k * n + i];
                fj[k] = f[k * n + j];
            }
            let mut e = 0;
            let (mut vi, mut vj) = ([0.0; D], [0.0; D]);
            for k in 0..D {
                for l in k..D {
                    let m = t[e];
                    e += 1;
                    vi[k] += m * fj[l];
                    vj[k] += m * fi[l];
                    if l != k {
                        vi[l] += m * fj[k];
                        vj[l] += m * fi[k];
                    }
                }
            }
            for k in 0..D {
                v[k * n + i] += vi[k];
                v[k * n + j] += vj[k];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored product is the dense one of a I + b r r^T, both ways,
    /// with the self terms, in the plane and in 3D.
    #[test]
    fn the_product_is_the_dense_one() {
        for dims in [2, 3] {
            let n = 4;
            let drag = [1.0, 0.5, 2.0, 1.0 / 3.0];
            let inverse_drag: Vec<f64> = drag.iter().map(|d| 1.0 / d).collect();
            let pairs = [
                (0u32, 2u32, [0.3, -1.2, 0.7], (0.4, 0.25)),
                (1, 3, [1.1, 0.2, -0.4], (0.2, -0.1)),
                (2, 3, [-0.6, 0.9, 0.5], (0.3, 0.05)),
            ];
            let mut near = NearField::default();
            near.reset(dims, &drag);
            let mut dense = vec![0.0; n * dims * n * dims];
            for i in 0..n {
                for k in 0..dims {
                    dense[(k * n + i) * n * dims + k * n + i] = inverse_drag[i];
                }
            }
            for &(i, j, r, (a, b)) in &pairs {
                near.push(i, j, &r, (a, b));
                for k in 0..dims {
                    for l in 0..dims {
                        let m = if k == l { a } else { 0.0 } + b * r[k] * r[l];
                        let (i, j) = (i as usize, j as usize);
                        dense[(k * n + i) * n * dims + l * n + j] += m;
                        dense[(k * n + j) * n * dims + l * n + i] += m;
                    }
                }
            }
            let f: Vec<f64> = (0..n * dims).map(|k| (k as f64 * 0.7).sin()).collect();
            let mut v = vec![0.0; n * dims];
            near.apply(&f, &mut v);
            for (row, v) in v.iter().enumerate() {
                let want: f64 = (0..n * dims).map(|c| dense[row * n * dims + c] * f[c]).sum();
                assert!((v - want).abs() < 1e-14, "dims {dims} row {row}: {v} against {want}");
            }
        }
    }
}
