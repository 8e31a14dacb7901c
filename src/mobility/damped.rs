//! `rpy-wall`'s evaluation with the wall-overlap damping of Usabiaga et
//! al. (see [`Mobility`]): the heights raised to the radius, the forces
//! and velocities scaled by B on both sides, the pair sum direct or by the
//! fast far field in between.

use super::{fast, fmm, pair_sum, wall, FarField, Mobility, MobilityKind};
use crate::neighbours::Pair;

impl Mobility {
    /// rpy-wall: v = B M(z_eff) B F (see [`Mobility`]).
    pub(super) fn apply_wall(
        &mut self,
        dims: usize,
        radius: &[f64],
        coords: &[f64],
        forces: &[f64],
        near: Option<&[Pair]>,
        v: &mut [f64],
    ) {
        self.raise(dims, radius, coords, forces);
        let n = radius.len();
        self.rows.clear();
        self.rows.resize(n, [0.0; 3]);
        let mut raised_near = std::mem::take(&mut self.near);
        match (near, self.far_field) {
            (_, FarField::Fmm { accuracy }) => {
                let pairs = self.raised_pairs(dims, radius, near, &mut raised_near);
                let input = fmm::Input {
                    kind: MobilityKind::RpyWall,
                    params: self.params(accuracy, dims),
                    dims,
                    radius,
                    coords: &self.raised,
                    forces: &self.damped,
                    near: pairs,
                };
                self.wall_fmm.pair_sum(&input, &mut self.rows);
            }
            (Some(near), FarField::Direct) => {
                let pairs = self.raised_pairs(dims, radius, Some(near), &mut raised_near);
                let input = fast::Input {
                    dims,
                    radius,
                    coords: &self.raised,
                    forces: &self.damped,
                    near: pairs,
                };
                fast::pair_sum(MobilityKind::Rpy, &input, &mut self.pad, &mut self.rows);
                // The pad holds the raised coordinates and damped forces.
                wall::add(dims, &self.pad, &mut self.rows);
            }
            (None, FarField::Direct) => {
                match dims {
                    2 => pair_sum::<2>(MobilityKind::Rpy, radius, &self.raised, &self.damped, &mut self.rows),
                    _ => pair_sum::<3>(MobilityKind::Rpy, radius, &self.raised, &self.damped, &mut self.rows),
                }
                self.pad.load(dims, radius, &self.raised, &self.damped);
                wall::add(dims, &self.pad, &mut self.rows);
            }
        }
        self.near = raised_near;
        let damped = std::mem::take(&mut self.damped);
        self.finish(dims, radius, &damped, v);
        self.damped = damped;
        for (k, vk) in v.iter_mut().enumerate() {
            *vk *= self.damping[k % n];
        }
    }

    /// rpy-wall's [`Mobility::apply_sparse`]: v = B M(z_eff) B F for forces
    /// on the spheres `sources` alone, the free-space pair terms and the
    /// images (each source's own included) summed directly, as
    /// [`wall::rows_against`] does for every source.
    pub(super) fn wall_sparse(
        &self,
        dims: usize,
        radius: &[f64],
        coords: &[f64],
        sources: &[usize],
        forces: &[f64],
        v: &mut [f64],
    ) {
        let n = radius.len();
        let z = dims - 1;
        let height = |i: usize| coords[z * n + i];
        let damping = |i: usize| (height(i) / radius[i]).clamp(0.0, 1.0);
        let raised = |d: usize, i: usize| {
            if d == z {
                height(i).max(radius[i])
            } else {
                coords[d * n + i]
            }
        };
        let inv_mu = 1.0 / self.viscosity;
        v.iter_mut().for_each(|x| *x = 0.0);
        for &j in sources {
            let fj: Vec<f64> = (0..dims).map(|d| damping(j) * forces[d * n + j]).collect();
            let (aj, zj) = (radius[j], raised(z, j));
            for d in 0..dims {
                v[d * n + j] += fj[d] / (6.0 * std::f64::consts::PI * aj);
            }
            for i in 0..n {
                let ai = radius[i];
                let (mut dx, mut r) = ([0.0; 3], [0.0; 3]);
                for d in 0..dims {
                    dx[d] = raised(d, i) - raised(d, j);
                    r[d] = dx[d];
                }
                r[z] = raised(z, i) + zj;
                if i != j {
                    let r2: f64 = dx.iter().map(|x| x * x).sum();
                    let rf: f64 = (0..dims).map(|d| dx[d] * fj[d]).sum();
                    let (a, b) = MobilityKind::Rpy.pair(ai, aj, r2).unwrap_or((0.0, 0.0));
                    for d in 0..dims {
                        v[d * n + i] += a * fj[d] + b * rf * dx[d];
                    }
                }
                let rho = r.iter().map(|x| x * x).sum::<f64>().sqrt();
                let inv = 1.0 / rho;
                let [f1, f2, f3, f4, f5] = super::kernels::wall(ai, aj, rho, r[z] * inv, zj);
                let ef = (0..dims).map(|d| r[d] * fj[d]).sum::<f64>() * inv;
                let along = (f2 * ef + f3 * fj[z]) * inv;
                for d in 0..dims {
                    v[d * n + i] += f1 * fj[d] + along * r[d];
                }
                v[z * n + i] += f4 * ef + f5 * fj[z];
            }
        }
        for (k, vk) in v.iter_mut().enumerate() {
            *vk *= inv_mu * damping(k % n);
        }
    }

    /// rpy-wall: the damping B, the raised coordinates and damped forces
    /// of `coords` and `forces`.
    fn raise(&mut self, dims: usize, radius: &[f64], coords: &[f64], forces: &[f64]) {
        damp(
            dims,
            radius,
            coords,
            forces,
            &mut self.damping,
            &mut self.raised,
            &mut self.damped,
        );
    }

    /// The touching pairs at the raised coordinates: `near` where no sphere
    /// was raised (raising moves some apart), else found again into
    /// `scratch`; all found when `near` is `None`.
    fn raised_pairs<'a>(
        &mut self,
        dims: usize,
        radius: &[f64],
        near: Option<&'a [Pair]>,
        scratch: &'a mut Vec<Pair>,
    ) -> &'a [Pair] {
        match near {
            Some(near) if self.damping.iter().all(|&b| b >= 1.0) => near,
            _ => {
                self.cells.contacts(dims, &self.raised, radius, 0.0, scratch);
                scratch
            }
        }
    }
}

/// rpy-wall's damping B_i = clamp(z_i / a_i, 0, 1), the coordinates with
/// heights raised to at least a_i, and the forces times B.
pub(super) fn damp(
    dims: usize,
    radius: &[f64],
    coords: &[f64],
    forces: &[f64],
    damping: &mut Vec<f64>,
    raised: &mut Vec<f64>,
    damped: &mut Vec<f64>,
) {
    let n = radius.len();
    let z = (dims - 1) * n;
    damping.clear();
    damping.extend(radius.iter().zip(&coords[z..]).map(|(a, h)| (h / a).clamp(0.0, 1.0)));
    raised.clear();
    raised.extend_from_slice(coords);
    for (h, a) in raised[z..].iter_mut().zip(radius) {
        *h = h.max(*a);
    }
    damped.clear();
    damped.extend(forces.iter().enumerate().map(|(k, f)| f * damping[k % n]));
}
