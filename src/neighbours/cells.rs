//! Cell list for contact detection: O(N) pairs instead of all N^2.
//!
//! Cells are cubes (squares in 2D) of side at least the largest contact
//! distance, keyed by a linear index over the bounding box; only occupied
//! cells are stored, so a sparse avalanche spread over metres costs no more
//! than a dense one. Each unordered pair of cells is visited once, from the
//! cell with the smaller key, so the contact list comes out in one fixed
//! order for a given configuration.

/// One sphere-sphere contact candidate `i < j` closer than `a_i + a_j`.
use crate::state::separation;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    pub i: u32,
    pub j: u32,
}

/// Reusable buffers; `contacts` allocates only when the configuration needs
/// more room than any before it.
#[derive(Debug, Default, Clone)]
pub struct CellList {
    keyed: Vec<(u64, u32)>,
    sorted: Vec<(u64, u32)>,
    /// Dense mode: counts, then key -> cell index.
    slot: Vec<u32>,
    cell_keys: Vec<u64>,
    cell_start: Vec<u32>,
}

/// Enough cells per axis for any realistic scene, few enough that the
/// product of three fits in a u64 key.
const MAX_CELLS_PER_AXIS: f64 = (1u64 << 21) as f64;

impl CellList {
    /// Writes into `out` every pair closer than `a_i + a_j + margin` (with
    /// `margin = 0`: every overlapping pair), for `dims` packed coordinates
    /// per sphere.
    ///
    /// Over 100 lines on purpose: the key, sort and cell-pair sweep share
    /// their buffers and run once per neighbour-list rebuild in every
    /// step; kept whole so the order of the pairs (which the forces' sums
    /// follow, bit for bit) is visible in one place.
    pub fn contacts(&mut self, dims: usize, coords: &[f64], radius: &[f64], margin: f64, out: &mut Vec<Pair>) {
        out.clear();
        let n = radius.len();
        if n < 2 {
            return;
        }
        let a_max = radius.iter().cloned().fold(0.0, f64::max);
        let mut lo = [0.0f64; 3];
        let mut hi = [0.0f64; 3];
        for d in 0..dims {
            let c = &coords[d * n..(d + 1) * n];
            lo[d] = c.iter().cloned().fold(f64::INFINITY, f64::min);
            hi[d] = c.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        }
        let mut h = 2.0 * a_max + margin;
        for d in 0..dims {
            h = h.max((hi[d] - lo[d]) / MAX_CELLS_PER_AXIS);
        }
        if !(h > 0.0 && h.is_finite()) {
            return;
        }
        let mut ncell = [1u64; 3];
        for d in 0..dims {
            ncell[d] = ((hi[d] - lo[d]) / h) as u64 + 1;
        }
        let cell_of = |i: usize| -> [u64; 3] {
            let mut c = [0u64; 3];
            for d in 0..dims {
                // Saturating casts keep non-finite input in range; the
                // integrator reports such states, this only must not panic.
                c[d] = (((coords[d * n + i] - lo[d]) / h) as u64).min(ncell[d] - 1);
            }
            c
        };
        let key = |c: [u64; 3]| c[0] + ncell[0] * (c[1] + ncell[1] * c[2]);

        self.keyed.clear();
        self.keyed.extend((0..n).map(|i| (key(cell_of(i)), i as u32)));
        // A compact box gets a dense table from cell key to cell (a
        // counting sort, O(1) look-ups); a sparse one sorts the keys and
        // searches them. Both give the same order, hence the same pairs.
        let total = ncell[0] * ncell[1] * ncell[2];
        let dense = total <= 4 * n as u64 + 64;
        if dense {
            self.slot.clear();
            self.slot.resize(total as usize + 1, 0);
            for &(k, _) in &self.keyed {
                self.slot[k as usize + 1] += 1;
            }
            for k in 0..total as usize {
                self.slot[k + 1] += self.slot[k];
            }
            self.sorted.clear();
            self.sorted.resize(n, (0, 0));
            for &(k, i) in &self.keyed {
                let at = &mut self.slot[k as usize];
                self.sorted[*at as usize] = (k, i);
                *at += 1;
            }
            std::mem::swap(&mut self.keyed, &mut self.sorted);
        } else {
            self.keyed.sort_unstable();
        }
        self.cell_keys.clear();
        self.cell_start.clear();
        for (s, &(k, _)) in self.keyed.iter().enumerate() {
            if self.cell_keys.last() != Some(&k) {
                self.cell_keys.push(k);
                self.cell_start.push(s as u32);
            }
        }
        self.cell_start.push(n as u32);
        if dense {
            // Reuse the table: key -> cell index, u32::MAX when empty.
            self.slot.iter_mut().for_each(|s| *s = u32::MAX);
            for (c, &k) in self.cell_keys.iter().enumerate() {
                self.slot[k as usize] = c as u32;
            }
        }

        let offsets: &[[i64; 3]] = if dims == 2 { &OFFSETS_2D } else { &OFFSETS_3D };
        for (c, &ck) in self.cell_keys.iter().enumerate() {
            let members = self.cell_start[c] as usize..self.cell_start[c + 1] as usize;
            let first = self.keyed[members.start].1 as usize;
            let base = cell_of(first);
            for off in offsets {
                let mut nb = [0u64; 3];
                let mut inside = true;
                for d in 0..3 {
                    let v = base[d] as i64 + off[d];
                    inside &= v >= 0 && (v as u64) < ncell[d];
                    nb[d] = v.max(0) as u64;
                }
                if !inside {
                    continue;
                }
                let nk = key(nb);
                if nk < ck {
                    continue;
                }
                let nc = if dense {
                    match self.slot[nk as usize] {
                        u32::MAX => continue,
                        c => c as usize,
                    }
                } else {
                    match self.cell_keys.binary_search(&nk) {
                        Ok(c) => c,
                        Err(_) => continue,
                    }
                };
                let others = self.cell_start[nc] as usize..self.cell_start[nc + 1] as usize;
                for s in members.clone() {
                    let i = self.keyed[s].1 as usize;
                    let from = if nc == c { s + 1 } else { others.start };
                    for t in from..others.end {
                        let j = self.keyed[t].1 as usize;
                        let (_, r2) = separation(dims, coords, n, i, j);
                        let reach = radius[i] + radius[j] + margin;
                        if r2 < reach * reach {
                            let (i, j) = if i < j { (i, j) } else { (j, i) };
                            out.push(Pair {
                                i: i as u32,
                                j: j as u32,
                            });
                        }
                    }
                }
            }
        }
    }
}

const OFFSETS_2D: [[i64; 3]; 9] = {
    let mut o = [[0i64; 3]; 9];
    let mut k = 0;
    while k < 9 {
        o[k] = [(k % 3) as i64 - 1, (k / 3) as i64 - 1, 0];
        k += 1;
    }
    o
};

const OFFSETS_3D: [[i64; 3]; 27] = {
    let mut o = [[0i64; 3]; 27];
    let mut k = 0;
    while k < 27 {
        o[k] = [(k % 3) as i64 - 1, ((k / 3) % 3) as i64 - 1, (k / 9) as i64 - 1];
        k += 1;
    }
    o
};

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute(dims: usize, coords: &[f64], radius: &[f64]) -> Vec<(u32, u32)> {
        let n = radius.len();
        let mut v = vec![];
        for i in 0..n {
            for j in i + 1..n {
                let r2: f64 = (0..dims).map(|d| (coords[d * n + i] - coords[d * n + j]).powi(2)).sum();
                if r2 < (radius[i] + radius[j]).powi(2) {
                    v.push((i as u32, j as u32));
                }
            }
        }
        v
    }

    #[test]
    fn cell_list_finds_exactly_the_brute_force_contacts() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for dims in [2, 3] {
            for n in [2, 17, 400] {
                let radius: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..1.5)).collect();
                let side = (n as f64).powf(1.0 / dims as f64) * 1.6;
                let mut coords: Vec<f64> = (0..dims * n).map(|_| rng.random_range(0.0..side)).collect();
                if n == 400 {
                    // Two far-apart halves: a box too large for the dense table.
                    coords[..n / 2].iter_mut().for_each(|x| *x += 1e4);
                }
                let mut cl = CellList::default();
                let mut out = vec![];
                cl.contacts(dims, &coords, &radius, 0.0, &mut out);
                let mut got: Vec<(u32, u32)> = out.iter().map(|p| (p.i, p.j)).collect();
                got.sort();
                let want = brute(dims, &coords, &radius);
                assert!(!want.is_empty() || n == 2);
                assert_eq!(got, want, "dims {dims} n {n}");
            }
        }
    }
}
