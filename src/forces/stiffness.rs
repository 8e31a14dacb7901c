//! The contact springs' stiffness K (normal part) at one configuration, and
//! the linear solve a linearly implicit step needs:
//!
//!     (I + c D K) x = b,   D = diag(1 / (6 pi mu a_i)),
//!
//! i.e. the springs relaxing through each sphere's own drag, solved as the
//! symmetric positive definite (D^-1 + c K) x = D^-1 b by conjugate
//! gradients with a Jacobi preconditioner, over the sparse contact list.
//! The tangential part of the spring Hessian, k d / r, is smaller by the
//! overlap ratio (~1e-4) and left out: it is not stiff.

use super::cells::Pair;
use crate::error::{Error, Result};

/// Relative residual at which conjugate gradients stop.
const CG_TOLERANCE: f64 = 1e-12;

#[derive(Debug, Clone, Default)]
pub struct Stiffness {
    dims: usize,
    k: f64,
    /// Sphere pairs in contact and their unit normals (packed dims).
    normals: Vec<(u32, u32, [f64; 3])>,
    /// Spheres touching the slope.
    wall: Vec<u32>,
    /// Storage slot of z, for the slope.
    wall_slot: usize,
    drag: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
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
        self.dims = dims;
        self.k = k;
        self.drag.clear();
        self.drag.extend_from_slice(drag);
        self.normals.clear();
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let mut nrm = [0.0; 3];
            let mut r2 = 0.0;
            for d in 0..dims {
                nrm[d] = coords[d * n + i] - coords[d * n + j];
                r2 += nrm[d] * nrm[d];
            }
            if r2 > 0.0 {
                let inv = 1.0 / r2.sqrt();
                nrm.iter_mut().for_each(|c| *c *= inv);
                self.normals.push((p.i, p.j, nrm));
            }
        }
        self.wall.clear();
        if let Some(zs) = wall_slot {
            self.wall_slot = zs;
            self.wall
                .extend((0..n).filter(|&i| coords[zs * n + i] < radius[i]).map(|i| i as u32));
        }
    }

    /// out = (D^-1 + c K) x.
    fn apply(&self, c: f64, x: &[f64], out: &mut [f64]) {
        let n = self.drag.len();
        let dims = self.dims;
        for d in 0..dims {
            for i in 0..n {
                out[d * n + i] = self.drag[i] * x[d * n + i];
            }
        }
        let ck = c * self.k;
        for &(i, j, nrm) in &self.normals {
            let (i, j) = (i as usize, j as usize);
            let s: f64 = (0..dims).map(|d| nrm[d] * (x[d * n + i] - x[d * n + j])).sum::<f64>() * ck;
            for d in 0..dims {
                out[d * n + i] += s * nrm[d];
                out[d * n + j] -= s * nrm[d];
            }
        }
        for &i in &self.wall {
            let at = self.wall_slot * n + i as usize;
            out[at] += ck * x[at];
        }
    }

    /// Solves (I + c D K) x = b.
    pub fn solve(&mut self, c: f64, b: &[f64], x: &mut [f64]) -> Result<()> {
        x.copy_from_slice(b);
        if self.normals.is_empty() && self.wall.is_empty() {
            return Ok(());
        }
        let len = b.len();
        let n = self.drag.len();
        let dims = self.dims;
        for v in [&mut self.r, &mut self.z, &mut self.p, &mut self.q, &mut self.diag] {
            v.resize(len, 0.0);
        }
        // Jacobi preconditioner: the diagonal of D^-1 + c K.
        for d in 0..dims {
            for i in 0..n {
                self.diag[d * n + i] = self.drag[i];
            }
        }
        let ck = c * self.k;
        for &(i, j, nrm) in &self.normals {
            for d in 0..dims {
                let kk = ck * nrm[d] * nrm[d];
                self.diag[d * n + i as usize] += kk;
                self.diag[d * n + j as usize] += kk;
            }
        }
        for &i in &self.wall {
            self.diag[self.wall_slot * n + i as usize] += ck;
        }
        // r = D^-1 b - A x, with x = b to start (exact without contacts).
        let mut q = std::mem::take(&mut self.q);
        self.apply(c, x, &mut q);
        let mut rhs_norm2 = 0.0;
        for d in 0..dims {
            for i in 0..n {
                let at = d * n + i;
                let rhs = self.drag[i] * b[at];
                rhs_norm2 += rhs * rhs;
                self.r[at] = rhs - q[at];
            }
        }
        let stop = CG_TOLERANCE * CG_TOLERANCE * rhs_norm2;
        for (z, (r, m)) in self.z.iter_mut().zip(self.r.iter().zip(&self.diag)) {
            *z = r / m;
        }
        self.p.copy_from_slice(&self.z);
        let mut rz: f64 = self.r.iter().zip(&self.z).map(|(a, b)| a * b).sum();
        let max_iter = 10 * len + 100;
        for _ in 0..max_iter {
            if self.r.iter().map(|v| v * v).sum::<f64>() <= stop {
                self.q = q;
                return Ok(());
            }
            self.apply(c, &self.p, &mut q);
            let pq: f64 = self.p.iter().zip(&q).map(|(a, b)| a * b).sum();
            let alpha = rz / pq;
            for k in 0..len {
                x[k] += alpha * self.p[k];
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
        Err(Error::Runtime(format!(
            "the implicit contact solve did not converge in {max_iter} iterations"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::cells::CellList;

    /// The solve inverts the operator it was built from.
    #[test]
    fn conjugate_gradients_solve_the_contact_system() {
        let (dims, n) = (2, 30);
        let radius = vec![1.0; n];
        // A chain of overlapping spheres, slightly zig-zag.
        let mut coords = vec![0.0; dims * n];
        for i in 0..n {
            coords[i] = 1.8 * i as f64;
            coords[n + i] = 0.3 * (i % 2) as f64;
        }
        let mut pairs = vec![];
        CellList::default().contacts(dims, &coords, &radius, &mut pairs);
        assert!(pairs.len() >= n - 1);
        let drag: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let mut s = Stiffness::default();
        s.prepare(dims, 10.0, None, &drag, &radius, &coords, &pairs);
        let b: Vec<f64> = (0..dims * n).map(|k| ((k * 37) % 11) as f64 - 5.0).collect();
        let mut x = vec![0.0; dims * n];
        let c = 1e3;
        s.solve(c, &b, &mut x).unwrap();
        // (D^-1 + cK) x must equal D^-1 b.
        let mut ax = vec![0.0; dims * n];
        s.apply(c, &x, &mut ax);
        for d in 0..dims {
            for i in 0..n {
                let want = drag[i] * b[d * n + i];
                assert!((ax[d * n + i] - want).abs() <= 1e-9 * want.abs().max(1.0), "{i} {d}");
            }
        }
    }
}
