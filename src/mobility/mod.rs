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

pub mod dense;
pub mod fast;
pub mod fmm;
pub mod kernels;
pub mod wall;

use crate::error::{Error, Result};
use crate::neighbours::{CellList, Pair};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Which hydrodynamic interaction to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MobilityKind {
    /// Self term only: no hydrodynamic interaction.
    StokesDrag,
    /// The paper's far-field Rotne-Prager tensor at every distance.
    RpPaper,
    /// Rotne-Prager-Yamakawa with the overlap branches (default).
    Rpy,
    /// `rpy` above the no-slip slope z = 0: the image terms of Swan & Brady
    /// for unequal spheres, with the wall-overlap damping of Usabiaga et al.
    /// (see [`Mobility`]). Needs a scene with a slope (side or 3d).
    RpyWall,
}

impl MobilityKind {
    pub const ALL: [MobilityKind; 4] = [
        MobilityKind::Rpy,
        MobilityKind::RpyWall,
        MobilityKind::RpPaper,
        MobilityKind::StokesDrag,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MobilityKind::StokesDrag => "stokes-drag",
            MobilityKind::RpPaper => "rp-paper",
            MobilityKind::Rpy => "rpy",
            MobilityKind::RpyWall => "rpy-wall",
        }
    }

    /// Whether the last packed coordinate must be the height above a wall.
    pub fn needs_wall(self) -> bool {
        self == MobilityKind::RpyWall
    }

    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| Error::Unknown {
                what: "mobility",
                name: name.to_string(),
                valid: Self::ALL.map(|k| k.name()).join(", "),
            })
    }

    /// Pair coefficients (A, B) of M_ij = A I + B r r, in units of 1/mu;
    /// `None` for a mobility without pair terms. For `rpy-wall` the
    /// free-space part (its image terms are [`wall`]'s).
    #[inline(always)]
    pub fn pair(self, ai: f64, aj: f64, r2: f64) -> Option<(f64, f64)> {
        match self {
            MobilityKind::StokesDrag => None,
            MobilityKind::RpPaper => Some(kernels::rp_paper(ai, aj, r2)),
            MobilityKind::Rpy | MobilityKind::RpyWall => Some(kernels::rpy(ai, aj, r2)),
        }
    }
}

/// How the pair sum is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FarField {
    /// Every pair, O(N^2): bitwise reproducible against the plain sum.
    Direct,
    /// The fast multipole method ([`fmm`]), O(N), with the pair sum's
    /// relative 2-norm error below `accuracy`.
    Fmm { accuracy: f64 },
}

impl FarField {
    /// The accuracy `fmm` takes when a scene names none.
    pub const DEFAULT_ACCURACY: f64 = 1e-3;

    pub fn name(self) -> &'static str {
        match self {
            FarField::Direct => "direct",
            FarField::Fmm { .. } => "fmm",
        }
    }
}

/// The far field every new [`Mobility`] with a pair sum takes (all but
/// `stokes-drag`); `direct` unless a
/// [`DefaultFarField`] is alive. `nadare validate --far-field fmm` runs its
/// whole suite so.
static DEFAULT_FAR_FIELD: std::sync::Mutex<FarField> = std::sync::Mutex::new(FarField::Direct);

/// Sets the default far field while it lives; dropping it restores the
/// one before.
pub struct DefaultFarField(FarField);

impl DefaultFarField {
    pub fn set(far_field: FarField) -> DefaultFarField {
        let mut current = DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner());
        DefaultFarField(std::mem::replace(&mut *current, far_field))
    }

    /// The accuracy new `rpy` mobilities are held to: `None` while the
    /// default is `direct` (exact to rounding).
    pub fn accuracy() -> Option<f64> {
        match *DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner()) {
            FarField::Fmm { accuracy } => Some(accuracy),
            FarField::Direct => None,
        }
    }
}

impl Drop for DefaultFarField {
    fn drop(&mut self) {
        *DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner()) = self.0;
    }
}

/// By name, as scene files and the command line write it.
impl serde::Serialize for MobilityKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for MobilityKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        MobilityKind::from_name(&name).map_err(serde::de::Error::custom)
    }
}

impl std::str::FromStr for MobilityKind {
    type Err = Error;
    fn from_str(name: &str) -> Result<Self> {
        MobilityKind::from_name(name)
    }
}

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
        if self.kind == MobilityKind::RpyWall {
            return Some((self.wall_error(dims, radius, coords, forces, v, sample), accuracy));
        }
        let n = radius.len();
        let rows: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                std::array::from_fn(|d| {
                    if d < dims {
                        let k = d * n + i;
                        self.viscosity * v[k] - forces[k] / (6.0 * PI * radius[i])
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        let measured = fmm::sampled_error(self.kind, dims, radius, coords, forces, &rows, sample);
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

    /// rpy-wall: v = B M(z_eff) B F (see [`Mobility`]).
    fn apply_wall(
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

    /// rpy-wall under `fmm`: the pair sum's sampled error in the velocities
    /// `v`, its rows recovered from them as v = B (rows + B F / (6 pi a))
    /// / mu (a sphere held by the wall, B = 0, moves whatever its row, and
    /// is not sampled).
    fn wall_error(&self, dims: usize, radius: &[f64], coords: &[f64], forces: &[f64], v: &[f64], sample: usize) -> f64 {
        let (mut b, mut raised, mut damped) = (Vec::new(), Vec::new(), Vec::new());
        damp(dims, radius, coords, forces, &mut b, &mut raised, &mut damped);
        let n = radius.len();
        let rows: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                std::array::from_fn(|d| match d < dims && b[i] > 0.0 {
                    true => self.viscosity * v[d * n + i] / b[i] - damped[d * n + i] / (6.0 * PI * radius[i]),
                    false => 0.0,
                })
            })
            .collect();
        fmm::wall::sampled_error(dims, radius, &raised, &damped, &rows, sample, |i| b[i] > 0.0)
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

/// rpy-wall's damping B_i = clamp(z_i / a_i, 0, 1), the coordinates with
/// heights raised to at least a_i, and the forces times B.
fn damp(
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
