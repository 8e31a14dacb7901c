//! Forces on the spheres: buoyant gravity, sphere-sphere contact springs and
//! the slope's contact spring. Reads positions, writes forces; knows nothing
//! of the fluid.

pub mod dashpot;
pub mod stiffness;

use crate::neighbours::Pair;
use crate::physics::Physics;
use crate::state::{separation, Plane};

/// Contact measures of one configuration, found while computing forces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactStats {
    /// Elastic energy sum k d^2 / 2 over sphere pairs and slope contacts (J).
    pub elastic_energy: f64,
    /// Largest overlap over the smaller radius of the pair (or the sphere's
    /// own radius for the slope): 0 when nothing touches.
    pub max_overlap_ratio: f64,
}

/// Everything needed to turn positions into forces, with reusable buffers.
#[derive(Debug, Clone)]
pub struct ForceField {
    dims: usize,
    stiffness: f64,
    /// Storage slot of z, when the slope is present and z is free.
    wall_slot: Option<usize>,
    /// Constant gravity, packed like the coordinates.
    gravity: Vec<f64>,
    /// Scratch space, per sphere.
    scratch: Vec<f64>,
    /// Several MPI ranks: every pair's [`Spring`], gathered.
    records: Vec<f64>,
}

/// One touching pair's spring: its overlap, its centre distance and the
/// force on sphere i (j feels the opposite).
struct Spring {
    i: usize,
    j: usize,
    overlap: f64,
    r: f64,
    force: [f64; 3],
}

// Inlined: called in two places, `new` and `add` were not, and one rank's
// springs took 15 % longer than the loop they replaced (measured, 8000
// touching spheres without hydrodynamics).
impl Spring {
    #[inline(always)]
    fn new(k: f64, dims: usize, radius: &[f64], coords: &[f64], p: &Pair) -> Spring {
        let (i, j) = (p.i as usize, p.j as usize);
        let (dx, r2) = separation(dims, coords, radius.len(), i, j);
        let r = r2.sqrt();
        let overlap = radius[i] + radius[j] - r;
        let mut force = [0.0; 3];
        // Coincident centres have no contact normal: no force, rather than NaN.
        if r > 0.0 {
            let s = k * overlap / r;
            for d in 0..dims {
                force[d] = s * dx[d];
            }
        }
        Spring {
            i,
            j,
            overlap,
            r,
            force,
        }
    }

    /// Numbers per pair, as gathered between ranks.
    fn width(dims: usize) -> usize {
        2 + dims
    }

    fn store(&self, rec: &mut [f64]) {
        let dims = rec.len() - 2;
        rec[0] = self.overlap;
        rec[1] = self.r;
        rec[2..].copy_from_slice(&self.force[..dims]);
    }

    fn load(p: &Pair, rec: &[f64]) -> Spring {
        let mut force = [0.0; 3];
        force[..rec.len() - 2].copy_from_slice(&rec[2..]);
        Spring {
            i: p.i as usize,
            j: p.j as usize,
            overlap: rec[0],
            r: rec[1],
            force,
        }
    }

    /// Adds the pair's elastic energy, overlap and forces (`out` packed,
    /// `dims` numbers per sphere).
    #[inline(always)]
    fn add(&self, k: f64, dims: usize, radius: &[f64], stats: &mut ContactStats, out: &mut [f64]) {
        let (i, j, n) = (self.i, self.j, radius.len());
        stats.elastic_energy += 0.5 * k * self.overlap * self.overlap;
        stats.max_overlap_ratio = stats.max_overlap_ratio.max(self.overlap / radius[i].min(radius[j]));
        if self.r > 0.0 {
            for d in 0..dims {
                out[d * n + i] += self.force[d];
                out[d * n + j] -= self.force[d];
            }
        }
    }
}

impl ForceField {
    /// `wall` is honoured only when z is free (`side`, `3d`); the scene
    /// reader refuses a wall in `top`.
    pub fn new(physics: &Physics, plane: Plane, wall: bool, radius: &[f64]) -> Self {
        let n = radius.len();
        let dims = plane.dims();
        let dir = physics.gravity_direction(plane);
        let mut gravity = vec![0.0; dims * n];
        for (i, &a) in radius.iter().enumerate() {
            let w = physics.buoyant_weight(a);
            for d in 0..dims {
                gravity[d * n + i] = w * dir[d];
            }
        }
        ForceField {
            dims,
            stiffness: physics.stiffness,
            wall_slot: if wall { plane.slot(2) } else { None },
            gravity,
            scratch: Vec::new(),
            records: Vec::new(),
        }
    }

    /// Buoyant gravity on every sphere, packed like the coordinates.
    pub fn gravity(&self) -> &[f64] {
        &self.gravity
    }

    /// The storage slot of the height above the slope, if the scene has one.
    pub fn wall_slot(&self) -> Option<usize> {
        self.wall_slot
    }

    /// An upper bound on the spectral radius of D K, the contact springs'
    /// stiffness K through the spheres' own mobility D = 1 / drag, at
    /// `coords`: block Gershgorin on the similar symmetric D^1/2 K D^1/2,
    /// over the touching `pairs` and the slope. The springs' tangential part,
    /// smaller by the overlap ratio, is covered by a 5 % margin; a contact
    /// made during a step is not, and shows as that step's error.
    pub fn stiffness_bound(&mut self, radius: &[f64], drag: &[f64], pairs: &[Pair]) -> f64 {
        let n = radius.len();
        let k = self.stiffness;
        self.scratch.clear();
        self.scratch.resize(n, 0.0);
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let off = k / (drag[i] * drag[j]).sqrt();
            self.scratch[i] += k / drag[i] + off;
            self.scratch[j] += k / drag[j] + off;
        }
        let wall = self.wall_slot.is_some();
        let worst = (0..n)
            .map(|i| self.scratch[i] + if wall { k / drag[i] } else { 0.0 })
            .fold(0.0, f64::max);
        1.05 * worst
    }

    /// Records the contact stiffness at `coords`, with its touching `pairs`,
    /// for linearly implicit steps.
    pub fn prepare_stiffness(
        &self,
        radius: &[f64],
        drag: &[f64],
        coords: &[f64],
        pairs: &[Pair],
        out: &mut stiffness::Stiffness,
    ) {
        out.prepare(self.dims, self.stiffness, self.wall_slot, drag, radius, coords, pairs);
    }

    /// Largest overlap ratio at `coords` (the touching `pairs` and the
    /// slope).
    pub fn max_overlap(&self, radius: &[f64], coords: &[f64], pairs: &[Pair]) -> f64 {
        let n = radius.len();
        let dims = self.dims;
        let mut worst: f64 = 0.0;
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let (_, r2) = separation(dims, coords, n, i, j);
            worst = worst.max((radius[i] + radius[j] - r2.sqrt()) / radius[i].min(radius[j]));
        }
        if let Some(zs) = self.wall_slot {
            for i in 0..n {
                worst = worst.max((radius[i] - coords[zs * n + i]) / radius[i]);
            }
        }
        worst
    }

    /// Total force on every sphere at `coords`, with its touching `pairs`,
    /// written to `out` (packed).
    ///
    /// With several MPI ranks each evaluates a block of the pairs and all
    /// of them add every pair's force in pair order, as one rank does, so
    /// the sums are bitwise the same for any rank count.
    pub fn evaluate(&mut self, radius: &[f64], coords: &[f64], pairs: &[Pair], out: &mut [f64]) -> ContactStats {
        let n = radius.len();
        let dims = self.dims;
        out.copy_from_slice(&self.gravity);
        let mut stats = ContactStats::default();
        let k = self.stiffness;
        let spring = |p: &Pair| Spring::new(k, dims, radius, coords, p);
        let ranks = crate::ranks::world();
        if ranks.size() == 1 {
            for p in pairs {
                spring(p).add(k, dims, radius, &mut stats, out);
            }
        } else {
            let width = Spring::width(dims);
            self.records.clear();
            self.records.resize(width * pairs.len(), 0.0);
            let block = ranks.block(pairs.len());
            let own = self.records[block.start * width..block.end * width].chunks_exact_mut(width);
            for (p, rec) in pairs[block].iter().zip(own) {
                spring(p).store(rec);
            }
            ranks.all_gather(&mut self.records, width);
            for (p, rec) in pairs.iter().zip(self.records.chunks_exact(width)) {
                Spring::load(p, rec).add(k, dims, radius, &mut stats, out);
            }
        }

        if let Some(zs) = self.wall_slot {
            for i in 0..n {
                let overlap = radius[i] - coords[zs * n + i];
                if overlap > 0.0 {
                    out[zs * n + i] += k * overlap;
                    stats.elastic_energy += 0.5 * k * overlap * overlap;
                    stats.max_overlap_ratio = stats.max_overlap_ratio.max(overlap / radius[i]);
                }
            }
        }
        stats
    }
}
