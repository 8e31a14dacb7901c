//! Forces on the spheres: buoyant gravity, sphere-sphere contact springs and
//! the slope's contact spring. Reads positions, writes forces; knows nothing
//! of the fluid.

pub mod cells;
pub mod stiffness;

use crate::physics::Physics;
use crate::state::{moved_apart, separation, Plane};
use cells::{CellList, Pair};

/// Verlet skin, in units of the smallest radius.
const SKIN: f64 = 0.4;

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
    cells: CellList,
    pairs: Vec<Pair>,
    /// The coordinates `pairs` was found for: a state checked by
    /// [`ForceField::max_overlap`] and then evaluated is searched once.
    pairs_at: Vec<f64>,
    /// Verlet list: every pair within `skin` of touching at `built_at`.
    /// While no sphere has moved `skin / 2` since (after the common motion
    /// is taken out, see [`moved_apart`]), every overlapping pair is among
    /// them, so only they are tested.
    candidates: Vec<Pair>,
    built_at: Vec<f64>,
    skin: f64,
    /// Scratch space, per sphere.
    scratch: Vec<f64>,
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
            cells: CellList::default(),
            pairs: Vec::new(),
            pairs_at: Vec::new(),
            candidates: Vec::new(),
            built_at: Vec::new(),
            skin: SKIN * radius.iter().cloned().fold(f64::INFINITY, f64::min),
            scratch: Vec::new(),
        }
    }

    /// The contacts found by the last call to `evaluate` (or
    /// `max_overlap`).
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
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
    /// over the touching pairs and the slope. The springs' tangential part,
    /// smaller by the overlap ratio, is covered by a 5 % margin; a contact
    /// made during a step is not, and shows as that step's error.
    pub fn stiffness_bound(&mut self, radius: &[f64], drag: &[f64], coords: &[f64]) -> f64 {
        self.find_pairs(radius, coords);
        let n = radius.len();
        let k = self.stiffness;
        self.scratch.clear();
        self.scratch.resize(n, 0.0);
        for p in &self.pairs {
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

    /// Records the contact stiffness at `coords` for linearly implicit steps.
    pub fn prepare_stiffness(&mut self, radius: &[f64], drag: &[f64], coords: &[f64], out: &mut stiffness::Stiffness) {
        self.find_pairs(radius, coords);
        out.prepare(
            self.dims,
            self.stiffness,
            self.wall_slot,
            drag,
            radius,
            coords,
            &self.pairs,
        );
    }

    fn find_pairs(&mut self, radius: &[f64], coords: &[f64]) {
        if self.pairs_at == coords {
            return;
        }
        let n = radius.len();
        let dims = self.dims;
        if moved_apart(dims, coords, &self.built_at, n, 0.5 * self.skin, &mut self.scratch) {
            self.cells
                .contacts(dims, coords, radius, self.skin, &mut self.candidates);
            // One order for a given set of pairs, whatever the positions the
            // list was built at: forces then do not depend on when it was.
            self.candidates.sort_unstable_by_key(|p| (p.i, p.j));
            self.built_at.clear();
            self.built_at.extend_from_slice(coords);
        }
        // The same test, in the same arithmetic, as a fresh cell search.
        self.pairs.clear();
        for p in &self.candidates {
            let (i, j) = (p.i as usize, p.j as usize);
            let (_, r2) = separation(dims, coords, n, i, j);
            let reach = radius[i] + radius[j];
            if r2 < reach * reach {
                self.pairs.push(*p);
            }
        }
        self.pairs_at.clear();
        self.pairs_at.extend_from_slice(coords);
    }

    /// Largest overlap ratio at `coords` (sphere pairs and slope), infinite
    /// when a coordinate is not finite.
    pub fn max_overlap(&mut self, radius: &[f64], coords: &[f64]) -> f64 {
        if !coords.iter().all(|c| c.is_finite()) {
            return f64::INFINITY;
        }
        self.find_pairs(radius, coords);
        let n = radius.len();
        let dims = self.dims;
        let mut worst: f64 = 0.0;
        for p in &self.pairs {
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

    /// Total force on every sphere at `coords`, written to `out` (packed).
    pub fn evaluate(&mut self, radius: &[f64], coords: &[f64], out: &mut [f64]) -> ContactStats {
        let n = radius.len();
        let dims = self.dims;
        out.copy_from_slice(&self.gravity);
        let mut stats = ContactStats::default();
        let k = self.stiffness;

        self.find_pairs(radius, coords);
        for p in &self.pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let (dx, r2) = separation(dims, coords, n, i, j);
            let r = r2.sqrt();
            let overlap = radius[i] + radius[j] - r;
            stats.elastic_energy += 0.5 * k * overlap * overlap;
            stats.max_overlap_ratio = stats.max_overlap_ratio.max(overlap / radius[i].min(radius[j]));
            // Coincident centres have no contact normal: no force, rather than NaN.
            if r > 0.0 {
                let s = k * overlap / r;
                for d in 0..dims {
                    out[d * n + i] += s * dx[d];
                    out[d * n + j] -= s * dx[d];
                }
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// As spheres move, a little or a lot, the Verlet list's contacts are
    /// exactly a fresh search's.
    #[test]
    fn the_verlet_list_finds_exactly_the_fresh_contacts() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 300;
        let radius: Vec<f64> = (0..n).map(|_| rng.random_range(0.9e-3..1.1e-3)).collect();
        let mut coords: Vec<f64> = (0..2 * n).map(|_| rng.random_range(0.0..0.03)).collect();
        let mut field = ForceField::new(&Physics::default(), Plane::Top, false, &radius);
        let mut f = vec![0.0; 2 * n];
        let mut rebuilt = 0;
        for step in 0..200 {
            let scale = if step % 50 == 49 { 1e-3 } else { 2e-6 };
            coords.iter_mut().for_each(|c| *c += rng.random_range(-scale..scale));
            let before = field.built_at.clone();
            field.evaluate(&radius, &coords, &mut f);
            rebuilt += (field.built_at != before) as usize;
            let mut fresh = vec![];
            CellList::default().contacts(2, &coords, &radius, 0.0, &mut fresh);
            let key = |p: &Pair| (p.i, p.j);
            let mut got: Vec<_> = field.pairs().iter().map(key).collect();
            let mut want: Vec<_> = fresh.iter().map(key).collect();
            got.sort();
            want.sort();
            assert_eq!(got, want, "step {step}");
        }
        assert!((4..100).contains(&rebuilt), "rebuilt {rebuilt} times in 200 steps");
    }
}
