//! The contact springs' stiffness K (normal part) at one configuration, and
//! the linear solve a linearly implicit step needs:
//!
//! ```text
//! (I + c D K) x = b,   D = diag(1 / (6 pi mu a_i)),
//! ```
//!
//! i.e. the springs relaxing through each sphere's own drag, solved as the
//! symmetric positive definite (D^-1 + c K) x = D^-1 b by conjugate
//! gradients with a Jacobi preconditioner, over the sparse contact list and
//! only the spheres in contact (for the others x = b). The tangential part
//! of the spring Hessian, k d / r, is smaller by the overlap ratio (~1e-4)
//! and left out, which keeps the matrix positive definite; the price is
//! that Newton iterations on it converge linearly once c k d / (r 6 pi mu a)
//! is no longer small (steps of many contact times).

// The solver walks several index-parallel arrays at once.
#![allow(clippy::needless_range_loop)]

use crate::neighbours::Pair;

#[derive(Debug, Clone, Default)]
pub struct Stiffness {
    dims: usize,
    k: f64,
    n: usize,
    /// Spheres in contact (with a sphere or the slope), ascending.
    active: Vec<u32>,
    /// Sphere pairs in contact, as indices into `active`, with unit normals.
    normals: Vec<(u32, u32, [f64; 3])>,
    /// Local indices of the spheres touching the slope.
    wall: Vec<u32>,
    wall_slot: usize,
    /// 6 pi mu a of the active spheres.
    drag: Vec<f64>,
    local: Vec<u32>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    x: Vec<f64>,
    diag: Vec<f64>,
}

impl Stiffness {
    /// Records the contacts of `coords` (`pairs`: its overlapping pairs).
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        dims: usize,
        k: f64,
        wall_slot: Option<usize>,
        drag: &[f64],
        radius: &[f64],
        coords: &[f64],
        pairs: &[Pair],
    ) {
        let n = radius.len();
        (self.dims, self.k, self.n) = (dims, k, n);
        self.local.clear();
        self.local.resize(n, u32::MAX);
        let touching_wall = |i: usize| wall_slot.is_some_and(|zs| coords[zs * n + i] < radius[i]);
        for p in pairs {
            self.local[p.i as usize] = 0;
            self.local[p.j as usize] = 0;
        }
        self.active.clear();
        self.drag.clear();
        for i in 0..n {
            if self.local[i] == 0 || touching_wall(i) {
                self.local[i] = self.active.len() as u32;
                self.active.push(i as u32);
                self.drag.push(drag[i]);
            }
        }
        self.normals.clear();
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let (mut nrm, r2) = crate::state::separation(dims, coords, n, i, j);
            if r2 > 0.0 {
                let inv = 1.0 / r2.sqrt();
                nrm.iter_mut().for_each(|c| *c *= inv);
                self.normals.push((self.local[i], self.local[j], nrm));
            }
        }
        self.wall.clear();
        if let Some(zs) = wall_slot {
            self.wall_slot = zs;
            self.wall
                .extend((0..n).filter(|&i| touching_wall(i)).map(|i| self.local[i]));
        }
    }

    /// out = (D^-1 + c K) x over the active spheres (local layout d * m + l).
    fn apply(&self, c: f64, x: &[f64], out: &mut [f64]) {
        let m = self.active.len();
        let dims = self.dims;
        for d in 0..dims {
            for l in 0..m {
                out[d * m + l] = self.drag[l] * x[d * m + l];
            }
        }
        let ck = c * self.k;
        for &(i, j, nrm) in &self.normals {
            let (i, j) = (i as usize, j as usize);
            let s: f64 = (0..dims).map(|d| nrm[d] * (x[d * m + i] - x[d * m + j])).sum::<f64>() * ck;
            for d in 0..dims {
                out[d * m + i] += s * nrm[d];
                out[d * m + j] -= s * nrm[d];
            }
        }
        for &l in &self.wall {
            let at = self.wall_slot * m + l as usize;
            out[at] += ck * x[at];
        }
    }

    /// Solves (I + c D K) x = b (packed layout), to a residual of `rtol`
    /// times that of x = 0.
    pub fn solve(&mut self, c: f64, b: &[f64], x: &mut [f64], rtol: f64) -> Result<(), NotConverged> {
        x.copy_from_slice(b);
        let (m, n, dims) = (self.active.len(), self.n, self.dims);
        if m == 0 {
            return Ok(());
        }
        let len = dims * m;
        for v in [
            &mut self.r,
            &mut self.z,
            &mut self.p,
            &mut self.q,
            &mut self.x,
            &mut self.diag,
        ] {
            v.clear();
            v.resize(len, 0.0);
        }
        // Jacobi preconditioner: the diagonal of D^-1 + c K.
        for d in 0..dims {
            self.diag[d * m..(d + 1) * m].copy_from_slice(&self.drag);
        }
        let ck = c * self.k;
        for &(i, j, nrm) in &self.normals {
            for d in 0..dims {
                let kk = ck * nrm[d] * nrm[d];
                self.diag[d * m + i as usize] += kk;
                self.diag[d * m + j as usize] += kk;
            }
        }
        for &l in &self.wall {
            self.diag[self.wall_slot * m + l as usize] += ck;
        }
        // Start from x = b (exact without springs): r = D^-1 b - A b.
        for d in 0..dims {
            for (l, &i) in self.active.iter().enumerate() {
                self.x[d * m + l] = b[d * n + i as usize];
            }
        }
        let mut q = std::mem::take(&mut self.q);
        self.apply(c, &self.x, &mut q);
        let mut rhs_norm2 = 0.0;
        for d in 0..dims {
            for l in 0..m {
                let rhs = self.drag[l] * self.x[d * m + l];
                rhs_norm2 += rhs * rhs;
                self.r[d * m + l] = rhs - q[d * m + l];
            }
        }
        let stop = rtol * rtol * rhs_norm2;
        for (z, (r, dg)) in self.z.iter_mut().zip(self.r.iter().zip(&self.diag)) {
            *z = r / dg;
        }
        self.p.copy_from_slice(&self.z);
        let mut rz: f64 = self.r.iter().zip(&self.z).map(|(a, b)| a * b).sum();
        let max_iter = 10 * len + 100;
        let mut converged = false;
        for _ in 0..max_iter {
            if self.r.iter().map(|v| v * v).sum::<f64>() <= stop {
                converged = true;
                break;
            }
            self.apply(c, &self.p, &mut q);
            let pq: f64 = self.p.iter().zip(&q).map(|(a, b)| a * b).sum();
            let alpha = rz / pq;
            for k in 0..len {
                self.x[k] += alpha * self.p[k];
                self.r[k] -= alpha * q[k];
                self.z[k] = self.r[k] / self.diag[k];
            }
            let rz_new: f64 = self.r.iter().zip(&self.z).map(|(a, b)| a * b).sum();
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..len {
                self.p[k] = self.z[k] + beta * self.p[k];
            }
        }
        self.q = q;
        if !converged {
            return Err(NotConverged { iterations: max_iter });
        }
        for d in 0..dims {
            for (l, &i) in self.active.iter().enumerate() {
                x[d * n + i as usize] = self.x[d * m + l];
            }
        }
        Ok(())
    }
}

/// The linear solve did not reach its tolerance in `iterations`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotConverged {
    pub iterations: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::CellList;

    /// The solve inverts the operator it was built from, and leaves the
    /// spheres out of contact alone.
    #[test]
    fn conjugate_gradients_solve_the_contact_system() {
        let (dims, n) = (2, 30);
        let radius = vec![1.0; n];
        // A zig-zag chain of overlapping spheres, and one sphere apart.
        let mut coords = vec![0.0; dims * n];
        for i in 0..n - 1 {
            coords[i] = 1.8 * i as f64;
            coords[n + i] = 0.3 * (i % 2) as f64;
        }
        coords[n - 1] = 100.0;
        let mut pairs = vec![];
        CellList::default().contacts(dims, &coords, &radius, 0.0, &mut pairs);
        assert!(pairs.len() >= n - 2);
        let drag: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let mut s = Stiffness::default();
        s.prepare(dims, 10.0, None, &drag, &radius, &coords, &pairs);
        assert_eq!(s.active.len(), n - 1);
        let b: Vec<f64> = (0..dims * n).map(|k| ((k * 37) % 11) as f64 - 5.0).collect();
        let mut x = vec![0.0; dims * n];
        let c = 1e3;
        s.solve(c, &b, &mut x, 1e-12).unwrap();
        for d in 0..dims {
            assert_eq!(x[d * n + n - 1], b[d * n + n - 1], "the free sphere");
        }
        // (D^-1 + cK) x must equal D^-1 b on the chain.
        let m = n - 1;
        let xl: Vec<f64> = (0..dims)
            .flat_map(|d| (0..m).map(move |l| (d, l)))
            .map(|(d, l)| x[d * n + l])
            .collect();
        let mut ax = vec![0.0; dims * m];
        s.apply(c, &xl, &mut ax);
        for d in 0..dims {
            for l in 0..m {
                let want = drag[l] * b[d * n + l];
                assert!((ax[d * m + l] - want).abs() <= 1e-9 * want.abs().max(1.0), "{l} {d}");
            }
        }
    }
}
