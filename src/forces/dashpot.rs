//! The contacts' normal dashpot, for spheres with inertia: reads positions
//! and velocities, adds forces.

use crate::neighbours::Pair;
use crate::state::separation;

/// What the dashpot needs of the spheres: their masses, LAMMPS's gamma_n
/// (1/s, per unit effective mass) and, when the slope's contact is damped,
/// the packed slot of z.
pub struct Dashpot<'a> {
    pub dims: usize,
    pub mass: &'a [f64],
    pub gamma_n: f64,
    pub slope: Option<usize>,
}

impl Dashpot<'_> {
    /// Adds -m_eff gamma_n (v_ij . n) n to sphere i (and the opposite to j)
    /// for each overlapping pair in `pairs`, and -m_i gamma_n v_z e_z for a
    /// sphere in the slope, at positions `x` and velocities `v` (packed).
    pub fn add(&self, radius: &[f64], x: &[f64], v: &[f64], pairs: &[Pair], out: &mut [f64]) {
        if self.gamma_n == 0.0 {
            return;
        }
        let n = radius.len();
        let dims = self.dims;
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let (dx, r2) = separation(dims, x, n, i, j);
            // Coincident centres have no normal: no force, as for the spring.
            if r2 == 0.0 {
                continue;
            }
            let (dv, _) = separation(dims, v, n, i, j);
            let vn: f64 = (0..dims).map(|d| dv[d] * dx[d]).sum();
            let (mi, mj) = (self.mass[i], self.mass[j]);
            let s = -mi * mj / (mi + mj) * self.gamma_n * vn / r2;
            for d in 0..dims {
                out[d * n + i] += s * dx[d];
                out[d * n + j] -= s * dx[d];
            }
        }
        if let Some(zs) = self.slope {
            for i in 0..n {
                if x[zs * n + i] < radius[i] {
                    out[zs * n + i] -= self.mass[i] * self.gamma_n * v[zs * n + i];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two spheres approaching along x feel equal and opposite forces
    /// against their approach, m_eff gamma_n times it; sliding past each
    /// other (v normal to the line of centres) they feel none.
    #[test]
    fn opposes_the_normal_approach_only() {
        let radius = [1.0, 1.0];
        let mass = [2.0, 6.0];
        let d = Dashpot {
            dims: 2,
            mass: &mass,
            gamma_n: 3.0,
            slope: None,
        };
        let pairs = [Pair { i: 0, j: 1 }];
        let x = [0.0, 1.5, 0.0, 0.0];
        let mut out = [0.0; 4];
        d.add(&radius, &x, &[0.5, -0.5, 0.0, 0.0], &pairs, &mut out);
        let m_eff = 2.0 * 6.0 / 8.0;
        assert!((out[0] + m_eff * 3.0 * 1.0).abs() < 1e-12, "{out:?}");
        assert!((out[1] - m_eff * 3.0 * 1.0).abs() < 1e-12, "{out:?}");
        let mut slide = [0.0; 4];
        d.add(&radius, &x, &[0.0, 0.0, 0.3, -0.3], &pairs, &mut slide);
        assert_eq!(slide, [0.0; 4]);
    }

    /// The slope's dashpot acts on a sphere below z = a only, on its normal
    /// speed.
    #[test]
    fn the_slope_damps_only_what_touches_it() {
        let radius = [1.0, 1.0];
        let mass = [2.0, 2.0];
        let d = Dashpot {
            dims: 2,
            mass: &mass,
            gamma_n: 5.0,
            slope: Some(1),
        };
        // (y, z): sphere 0 in the slope, sphere 1 above it; their y the
        // other way round, so reading y for z fails.
        let x = [10.0, 0.0, 0.9, 1.5];
        let mut out = [0.0; 4];
        d.add(&radius, &x, &[1.0, 1.0, -0.2, -0.2], &[], &mut out);
        assert_eq!(out, [0.0, 0.0, 2.0 * 5.0 * 0.2, 0.0]);
    }
}
