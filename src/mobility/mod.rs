//! Mobilities: forces in, velocities out, v = M F.
//!
//! The self term F_i / (6 pi mu a_i) is common to all; the pair terms are
//! one of the kernels in [`kernels`]. `stokes-drag` does no pair work at all;
//! `rpy-wall` adds the slope's image terms ([`wall`]) to `rpy`.
//! The pair sum runs over rows in parallel; each row is summed by one thread
//! in a fixed order, so the result is bitwise the same for any thread count.
//! With `far_field = fmm` (see [`FarField`]) the pair sum (with the
//! wall's images for `rpy-wall`) is evaluated in O(N) by [`fmm`] instead,
//! to a requested accuracy.

mod damped;
pub mod dense;
pub mod fast;
pub mod fmm;
pub mod kernels;
mod kind;
mod resistance;
pub mod wall;

use kind::DEFAULT_FAR_FIELD;
pub use kind::{DefaultFarField, FarField, MobilityKind};

use crate::error::{Error, Result};
use crate::neighbours::{CellList, Pair};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Rows per parallel task of the plain sum.
const ROWS_PER_TASK: usize = 32;

/// Rows a run sums directly at each output frame to check `fmm`'s error
/// (128 N pairs, against the O(N) products between frames).
pub const CHECK_ROWS: usize = 128;

/// A mobility with its scratch space.
///
/// `rpy-wall` treats a sphere that dips into the wall (centre height z_i
/// below its radius, as resting spheres do by their contact overlap) as
/// Usabiaga et al. do (J. Chem. Phys. 146, 134104, 2017, appendix): the
/// whole mobility is evaluated with such heights raised to a_i and then
/// scaled by B_i = z_i / a_i on both sides, M = B M(z_eff) B, which keeps
/// it positive definite. A sphere whose centre reaches the wall (B_i = 0)
/// is held by it.
#[derive(Debug, Clone)]
pub struct Mobility {
    pub kind: MobilityKind,
    pub viscosity: f64,
    far_field: FarField,
    fmm: fmm::Fmm,
    wall_fmm: fmm::WallFmm,
    rows: Vec<[f64; 3]>,
    pad: fast::Padded,
    cells: CellList,
    near: Vec<Pair>,
    /// `fmm`: rungs tightened past the tables' row (see
    /// [`Mobility::tighten`]).
    tightened: usize,
    /// rpy-wall: damping B_i, raised coordinates and damped forces.
    damping: Vec<f64>,
    raised: Vec<f64>,
    damped: Vec<f64>,
}

impl Mobility {
    pub fn new(kind: MobilityKind, viscosity: f64) -> Self {
        Mobility {
            kind,
            viscosity,
            far_field: match kind {
                MobilityKind::StokesDrag => FarField::Direct,
                _ => *DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner()),
            },
            fmm: fmm::Fmm::default(),
            wall_fmm: fmm::WallFmm::default(),
            rows: Vec::new(),
            pad: fast::Padded::default(),
            cells: CellList::default(),
            near: Vec::new(),
            tightened: 0,
            damping: Vec::new(),
            raised: Vec::new(),
            damped: Vec::new(),
        }
    }

    /// The same mobility with its pair sum evaluated by `far_field`; the
    /// fast multipole method takes an accuracy within
    /// [`fmm::ACCURACY_RANGE`] (`stokes-drag` has no pair sum and ignores it).
    pub fn with_far_field(mut self, far_field: FarField) -> Result<Self> {
        if let FarField::Fmm { accuracy } = far_field {
            let (lo, hi) = fmm::ACCURACY_RANGE;
            if !(lo..=hi).contains(&accuracy) {
                return Err(Error::Argument {
                    option: "hydrodynamics.accuracy",
                    message: format!("{accuracy:e} is outside [{lo:e}, {hi:e}]"),
                });
            }
        }
        self.far_field = far_field;
        Ok(self)
    }

    /// `fmm` only: the relative error of the pair sum in velocities `v`
    /// (for forces `forces`) measured on `sample` rows summed
    /// directly, and the accuracy asked for.
    pub fn far_field_error(
        &self,
        dims: usize,
        radius: &[f64],
        coords: &[f64],
        forces: &[f64],
        v: &[f64],
        sample: usize,
    ) -> Option<(f64, f64)> {
        let FarField::Fmm { accuracy } = self.far_field else {
            return None;
        };
        let n = radius.len();
        // rpy-wall's rows are those of its raised heights and damped forces,
        // and its velocities are damped too: v = B (rows + B F / (6 pi a)) /
        // mu. A sphere held by the wall (B = 0) moves whatever its row and
        // is not sampled.
        let (mut b, mut at, mut f) = (vec![1.0; n], coords.to_vec(), forces.to_vec());
        if self.kind == MobilityKind::RpyWall {
            damped::damp(dims, radius, coords, forces, &mut b, &mut at, &mut f);
        }
        let rows: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                std::array::from_fn(|d| match d < dims && b[i] > 0.0 {
                    true => self.viscosity * v[d * n + i] / b[i] - f[d * n + i] / (6.0 * PI * radius[i]),
                    false => 0.0,
                })
            })
            .collect();
        let measured = fmm::sampled_error(self.kind, dims, radius, &at, &f, &rows, sample, |i| b[i] > 0.0);
        Some((measured, accuracy))
    }

    /// The fast far field's parameters, tightened as [`Mobility::tighten`]
    /// left them.
    fn params(&self, accuracy: f64, dims: usize) -> fmm::Params {
        fmm::Params::tightened(self.kind, accuracy, dims, self.tightened).expect("tighten stops at the last rung")
    }

    /// `fmm`: one rung tighter (a higher order or a smaller opening angle)
    /// for the products from now on, after a sampled error above the
    /// accuracy; false when there is none left (or no `fmm`).
    pub fn tighten(&mut self, dims: usize) -> bool {
        let FarField::Fmm { accuracy } = self.far_field else {
            return false;
        };
        let next = fmm::Params::tightened(self.kind, accuracy, dims, self.tightened + 1).is_some();
        self.tightened += next as usize;
        next
    }

    /// Rungs tightened so far, which a checkpoint keeps.
    pub fn tightened(&self) -> usize {
        self.tightened
    }

    pub fn set_tightened(&mut self, rungs: usize) {
        self.tightened = rungs;
    }

    /// The fast far field's work in the last product (`fmm` only).
    pub fn fmm_stats(&self) -> Option<fmm::Stats> {
        let wall = self.kind == MobilityKind::RpyWall;
        matches!(self.far_field, FarField::Fmm { .. })
            .then(|| if wall { self.wall_fmm.stats() } else { self.fmm.stats() })
    }

    /// v = M F for `dims` packed coordinates per sphere; finds the
    /// touching pairs itself.
    pub fn apply(&mut self, dims: usize, radius: &[f64], coords: &[f64], forces: &[f64], v: &mut [f64]) {
        let mut near = std::mem::take(&mut self.near);
        if self.kind != MobilityKind::StokesDrag {
            self.cells.contacts(dims, coords, radius, 0.0, &mut near);
        }
        self.apply_with_pairs(dims, radius, coords, forces, &near, v);
        self.near = near;
    }

    /// v = M F, given every pair closer than a_i + a_j (the force field's
    /// contact list), so that no second search is needed.
    pub fn apply_with_pairs(
        &mut self,
        dims: usize,
        radius: &[f64],
        coords: &[f64],
        forces: &[f64],
        near: &[Pair],
        v: &mut [f64],
    ) {
        if self.kind == MobilityKind::RpyWall {
            self.apply_wall(dims, radius, coords, forces, Some(near), v);
            return;
        }
        self.rows.clear();
        self.rows.resize(radius.len(), [0.0; 3]);
        match self.far_field {
            _ if self.kind == MobilityKind::StokesDrag => {}
            FarField::Fmm { accuracy } => {
                let input = fmm::Input {
                    kind: self.kind,
                    params: self.params(accuracy, dims),
                    dims,
                    radius,
                    coords,
                    forces,
                    near,
                };
                self.fmm.pair_sum(&input, &mut self.rows);
            }
            FarField::Direct => {
                let input = fast::Input {
                    dims,
                    radius,
                    coords,
                    forces,
                    near,
                };
                fast::pair_sum(self.kind, &input, &mut self.pad, &mut self.rows);
            }
        }
        self.finish(dims, radius, forces, v);
    }

    /// v = M F for forces that are zero but on the spheres `sources`
    /// (each once), in O(N |sources|): the contact programme's product of
    /// the few contacts a projection opened. Exact pair (and image) terms,
    /// also under `fmm`, whose products differ from them by its accuracy.
    pub fn apply_sparse(
        &self,
        dims: usize,
        radius: &[f64],
        coords: &[f64],
        sources: &[usize],
        forces: &[f64],
        v: &mut [f64],
    ) {
        if self.kind == MobilityKind::RpyWall {
            return self.wall_sparse(dims, radius, coords, sources, forces, v);
        }
        let n = radius.len();
        let inv_mu = 1.0 / self.viscosity;
        v.iter_mut().for_each(|x| *x = 0.0);
        for &j in sources {
            let self_mob = inv_mu / (6.0 * PI * radius[j]);
            for d in 0..dims {
                v[d * n + j] += self_mob * forces[d * n + j];
            }
            if self.kind == MobilityKind::StokesDrag {
                continue;
            }
            for i in (0..n).filter(|&i| i != j) {
                let mut dx = [0.0; 3];
                let (mut r2, mut rf) = (0.0, 0.0);
                for d in 0..dims {
                    dx[d] = coords[d * n + i] - coords[d * n + j];
                    r2 += dx[d] * dx[d];
                    rf += dx[d] * forces[d * n + j];
                }
                let (a, b) = self.kind.pair(radius[i], radius[j], r2).unwrap_or((0.0, 0.0));
                for d in 0..dims {
                    v[d * n + i] += inv_mu * (a * forces[d * n + j] + b * rf * dx[d]);
                }
            }
        }
    }

    /// The plain all-pairs sum, one branch per pair and no lanes: the
    /// reference the fast kernel is tested and benchmarked against.
    pub fn apply_plain(&mut self, dims: usize, radius: &[f64], coords: &[f64], forces: &[f64], v: &mut [f64]) {
        if self.kind == MobilityKind::RpyWall {
            let far_field = std::mem::replace(&mut self.far_field, FarField::Direct);
            self.apply_wall(dims, radius, coords, forces, None, v);
            self.far_field = far_field;
            return;
        }
        self.rows.clear();
        self.rows.resize(radius.len(), [0.0; 3]);
        match dims {
            2 => pair_sum::<2>(self.kind, radius, coords, forces, &mut self.rows),
            3 => pair_sum::<3>(self.kind, radius, coords, forces, &mut self.rows),
            _ => unreachable!("planes have 2 or 3 free coordinates"),
        }
        self.finish(dims, radius, forces, v);
    }

    /// v = (rows + F / (6 pi a)) / mu.
    fn finish(&self, dims: usize, radius: &[f64], forces: &[f64], v: &mut [f64]) {
        let n = radius.len();
        let inv_mu = 1.0 / self.viscosity;
        for (i, row) in self.rows.iter().enumerate() {
            let self_mob = 1.0 / (6.0 * PI * radius[i]);
            for d in 0..dims {
                v[d * n + i] = inv_mu * (row[d] + self_mob * forces[d * n + i]);
            }
        }
    }
}

/// rows[i] = sum_{j != i} mu M_ij F_j.
fn pair_sum<const D: usize>(kind: MobilityKind, radius: &[f64], coords: &[f64], forces: &[f64], rows: &mut [[f64; 3]]) {
    let n = radius.len();
    let x: [&[f64]; D] = std::array::from_fn(|d| &coords[d * n..(d + 1) * n]);
    let f: [&[f64]; D] = std::array::from_fn(|d| &forces[d * n..(d + 1) * n]);
    rows.par_chunks_mut(ROWS_PER_TASK).enumerate().for_each(|(chunk, out)| {
        for (k, row) in out.iter_mut().enumerate() {
            let i = chunk * ROWS_PER_TASK + k;
            let xi: [f64; D] = std::array::from_fn(|d| x[d][i]);
            let ai = radius[i];
            let mut acc = [0.0; D];
            let mut add = |j: usize| {
                let mut dx = [0.0; D];
                let mut r2 = 0.0;
                let mut rf = 0.0;
                for d in 0..D {
                    dx[d] = xi[d] - x[d][j];
                    r2 += dx[d] * dx[d];
                    rf += dx[d] * f[d][j];
                }
                let (a, b) = kind.pair(ai, radius[j], r2).unwrap_or((0.0, 0.0));
                for d in 0..D {
                    acc[d] += a * f[d][j] + b * rf * dx[d];
                }
            };
            (0..i).for_each(&mut add);
            (i + 1..n).for_each(&mut add);
            *row = [0.0; 3];
            row[..D].copy_from_slice(&acc);
        }
    });
}
