//! Which spheres touch: a cell list (`cells.rs`) and, over it, a Verlet
//! list. The system finds the touching pairs once per evaluation and hands
//! them to the forces (contact springs) and to the mobility (its overlap
//! branches).

pub mod cells;

pub use cells::{CellList, Pair};

use crate::state::{moved_apart, separation};

/// Verlet skin, in units of the smallest radius.
const SKIN: f64 = 0.4;

/// The touching pairs of a configuration, with reusable buffers.
#[derive(Debug, Clone)]
pub struct Neighbours {
    dims: usize,
    cells: CellList,
    pairs: Vec<Pair>,
    /// The coordinates `pairs` was found for: a state checked for overlaps
    /// and then evaluated is searched once.
    pairs_at: Vec<f64>,
    /// Verlet list: every pair within `skin` of touching at `built_at`.
    /// While no sphere has moved `skin / 2` since (after the common motion
    /// is taken out, see [`moved_apart`]), every overlapping pair is among
    /// them, so only they are tested.
    candidates: Vec<Pair>,
    built_at: Vec<f64>,
    skin: f64,
}

impl Neighbours {
    /// For `dims` packed coordinates per sphere of radii `radius`.
    pub fn new(dims: usize, radius: &[f64]) -> Self {
        Neighbours {
            dims,
            cells: CellList::default(),
            pairs: Vec::new(),
            pairs_at: Vec::new(),
            candidates: Vec::new(),
            built_at: Vec::new(),
            skin: SKIN * radius.iter().cloned().fold(f64::INFINITY, f64::min),
        }
    }

    /// Every pair closer than a_i + a_j at `coords` (finite), in one order
    /// for a given set of pairs.
    pub fn touching(&mut self, radius: &[f64], coords: &[f64]) -> &[Pair] {
        if !same_bits(&self.pairs_at, coords) {
            self.find(radius, coords);
        }
        &self.pairs
    }

    fn find(&mut self, radius: &[f64], coords: &[f64]) {
        let n = radius.len();
        let dims = self.dims;
        if moved_apart(dims, coords, &self.built_at, n, 0.5 * self.skin) {
            self.cells
                .contacts(dims, coords, radius, self.skin, &mut self.candidates);
            // One order for a given set of pairs, whatever the positions the
            // list was built at: forces then do not depend on when it was.
            self.candidates.sort_unstable_by_key(|p| (p.i, p.j));
            self.built_at.clear();
            self.built_at.extend_from_slice(coords);
        }
        // The same test, in the same arithmetic, as a fresh cell search;
        // every candidate written and the touching ones kept, without a
        // branch the test's outcome would mispredict.
        self.pairs.clear();
        self.pairs.extend_from_slice(&self.candidates);
        let mut kept = 0;
        for c in 0..self.candidates.len() {
            let p = self.candidates[c];
            let (i, j) = (p.i as usize, p.j as usize);
            let (_, r2) = separation(dims, coords, n, i, j);
            let reach = radius[i] + radius[j];
            self.pairs[kept] = p;
            kept += (r2 < reach * reach) as usize;
        }
        self.pairs.truncate(kept);
        self.pairs_at.clear();
        self.pairs_at.extend_from_slice(coords);
    }
}

/// Whether `a` and `b` hold the same bits: then a search of one is the
/// other's. A loop over blocks without a branch inside, so it runs in
/// vector lanes (the test runs at every evaluation).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.chunks(256)
            .zip(b.chunks(256))
            .all(|(x, y)| x.iter().zip(y).fold(0u64, |d, (x, y)| d | (x.to_bits() ^ y.to_bits())) == 0)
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
        let mut list = Neighbours::new(2, &radius);
        let mut rebuilt = 0;
        for step in 0..200 {
            let scale = if step % 50 == 49 { 1e-3 } else { 2e-6 };
            coords.iter_mut().for_each(|c| *c += rng.random_range(-scale..scale));
            let before = list.built_at.clone();
            let key = |p: &Pair| (p.i, p.j);
            let mut got: Vec<_> = list.touching(&radius, &coords).iter().map(key).collect();
            rebuilt += (list.built_at != before) as usize;
            let mut fresh = vec![];
            CellList::default().contacts(2, &coords, &radius, 0.0, &mut fresh);
            let mut want: Vec<_> = fresh.iter().map(key).collect();
            got.sort();
            want.sort();
            assert_eq!(got, want, "step {step}");
        }
        assert!((4..100).contains(&rebuilt), "rebuilt {rebuilt} times in 200 steps");
    }
}
