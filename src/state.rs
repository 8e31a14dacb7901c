//! The state of a scene: which coordinates are free, the spheres' radii and
//! their free coordinates packed structure-of-arrays.
//!
//! A 2D scene stores only its two free coordinates, so nothing downstream
//! (forces, mobility, integrators) can do work on the coordinate it holds
//! fixed. The fixed coordinate is zero: the slope plane z = 0 for `top`,
//! the section x = 0 for `side`.

use serde::{Deserialize, Serialize};

/// The plane the centres move in (the paper's models I and II, and 3D).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Plane {
    /// Seen from above: centres in z = 0, no slope contact.
    #[serde(rename = "top")]
    Top,
    /// Section along the flow: centres in x = 0, slope contact at z = 0.
    #[serde(rename = "side")]
    Side,
    /// All three coordinates free.
    #[serde(rename = "3d")]
    ThreeD,
}

/// By name, as the command line writes it (scene files go through serde).
impl std::str::FromStr for Plane {
    type Err = crate::error::Error;
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        [Plane::Top, Plane::Side, Plane::ThreeD]
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| crate::error::Error::Unknown {
                what: "plane",
                name: name.into(),
                valid: "top, side, 3d".into(),
            })
    }
}

impl Plane {
    /// The free axes (0 = x, 1 = y, 2 = z), in storage order.
    pub fn free_axes(self) -> &'static [usize] {
        match self {
            Plane::Top => &[0, 1],
            Plane::Side => &[1, 2],
            Plane::ThreeD => &[0, 1, 2],
        }
    }

    /// Number of free coordinates per sphere.
    pub fn dims(self) -> usize {
        self.free_axes().len()
    }

    /// Storage index of an axis, if it is free.
    pub fn slot(self, axis: usize) -> Option<usize> {
        self.free_axes().iter().position(|&a| a == axis)
    }

    pub fn name(self) -> &'static str {
        match self {
            Plane::Top => "top",
            Plane::Side => "side",
            Plane::ThreeD => "3d",
        }
    }
}

/// Spheres and their free coordinates: `coords[d * n + i]` is free axis `d`
/// of sphere `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub plane: Plane,
    pub radius: Vec<f64>,
    pub coords: Vec<f64>,
}

impl State {
    /// Builds a state from full 3D positions, dropping the fixed coordinate.
    pub fn from_positions(plane: Plane, positions: &[[f64; 3]], radius: Vec<f64>) -> Self {
        let n = positions.len();
        assert_eq!(n, radius.len(), "one radius per position");
        let axes = plane.free_axes();
        let mut coords = vec![0.0; axes.len() * n];
        for (d, &axis) in axes.iter().enumerate() {
            for (i, p) in positions.iter().enumerate() {
                coords[d * n + i] = p[axis];
            }
        }
        State { plane, radius, coords }
    }

    pub fn len(&self) -> usize {
        self.radius.len()
    }

    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Full 3D position of sphere `i`.
    pub fn position(&self, i: usize) -> [f64; 3] {
        expand(self.plane, &self.coords, self.len(), i)
    }
}

/// Full 3D vector of sphere `i` from a packed array of `n` spheres.
pub fn expand(plane: Plane, packed: &[f64], n: usize, i: usize) -> [f64; 3] {
    let mut p = [0.0; 3];
    for (d, &axis) in plane.free_axes().iter().enumerate() {
        p[axis] = packed[d * n + i];
    }
    p
}

/// r_i - r_j of two spheres in packed coordinates (zero beyond `dims`) and
/// its squared length. Every contact test uses this arithmetic (the pair
/// sum's lanes too), so the contact list and the pair sum's far-field mask
/// agree to the bit about which pairs touch.
#[inline(always)]
pub fn separation(dims: usize, coords: &[f64], n: usize, i: usize, j: usize) -> ([f64; 3], f64) {
    let mut dx = [0.0; 3];
    let mut r2 = 0.0;
    for d in 0..dims {
        dx[d] = coords[d * n + i] - coords[d * n + j];
        r2 += dx[d] * dx[d];
    }
    (dx, r2)
}

/// Whether some sphere has moved more than `limit` since `then`, after the
/// motion common to all (the mean displacement) is taken out. While this is
/// false no pair distance has changed by more than `2 limit`, however far
/// the spheres travelled together, so a neighbour list stays valid through
/// an avalanche's collective motion. NaN counts as moved.
pub fn moved_apart(dims: usize, now: &[f64], then: &[f64], n: usize, limit: f64) -> bool {
    if now.len() != then.len() || now.len() != dims * n {
        return true;
    }
    if n == 0 {
        return false;
    }
    let mut mean = [0.0; 3];
    for (d, m) in mean.iter_mut().enumerate().take(dims) {
        let (a, b) = (&now[d * n..(d + 1) * n], &then[d * n..(d + 1) * n]);
        *m = lane_sum(n, |i| a[i] - b[i]) / n as f64;
    }
    // Block by block, stopping after the first block where a sphere moved:
    // the check runs at every evaluation of a top-view run's inner steps,
    // and inside a block it has no branch, so it runs in vector lanes.
    let limit2 = limit * limit;
    match dims {
        2 => moved_beyond::<2>(now, then, n, &mean, limit2),
        _ => moved_beyond::<3>(now, then, n, &mean, limit2),
    }
}

/// The sum of `term(k)` over k < m in four interleaved partial sums: a
/// fixed order (so fixed bits) that does not wait on one running total.
pub fn lane_sum(m: usize, term: impl Fn(usize) -> f64) -> f64 {
    const LANES: usize = 4;
    let mut acc = [0.0; LANES];
    let whole = m / LANES * LANES;
    for c in (0..whole).step_by(LANES) {
        for (l, a) in acc.iter_mut().enumerate() {
            *a += term(c + l);
        }
    }
    for k in whole..m {
        acc[k - whole] += term(k);
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

fn moved_beyond<const D: usize>(now: &[f64], then: &[f64], n: usize, mean: &[f64; 3], limit2: f64) -> bool {
    const BLOCK: usize = 256;
    (0..n).step_by(BLOCK).any(|start| {
        let end = (start + BLOCK).min(n);
        let mut moved = false;
        for i in start..end {
            let mut s = 0.0;
            for d in 0..D {
                let e = now[d * n + i] - then[d * n + i] - mean[d];
                s += e * e;
            }
            // NaN must count as moved.
            moved |= (s > limit2) | s.is_nan();
        }
        moved
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn moving_together_is_not_moving_apart() {
        let then = vec![0.0, 1.0, 2.0, 0.0, 0.0, 0.0];
        let shifted: Vec<f64> = then.iter().map(|c| c + 5.0).collect();
        assert!(!moved_apart(2, &shifted, &then, 3, 1e-9));
        let mut one = shifted.clone();
        one[1] += 0.1;
        assert!(moved_apart(2, &one, &then, 3, 0.05));
        assert!(!moved_apart(2, &one, &then, 3, 0.1));
        one[4] = f64::NAN;
        assert!(moved_apart(2, &one, &then, 3, 1e9));
    }

    /// The promise a neighbour list relies on: unless `moved_apart`, no pair
    /// distance changed by more than twice the limit.
    #[test]
    fn not_moved_apart_bounds_every_pair_distance_change() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (n, dims, limit) = (40, 3, 0.1);
        for _ in 0..200 {
            let then: Vec<f64> = (0..dims * n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let drift: Vec<f64> = (0..dims).map(|_| rng.random_range(-10.0..10.0)).collect();
            let now: Vec<f64> = (0..dims * n)
                .map(|k| then[k] + drift[k / n] + rng.random_range(-0.07..0.07))
                .collect();
            if moved_apart(dims, &now, &then, n, limit) {
                continue;
            }
            for i in 0..n {
                for j in 0..i {
                    let (_, a) = separation(dims, &then, n, i, j);
                    let (_, b) = separation(dims, &now, n, i, j);
                    assert!((a.sqrt() - b.sqrt()).abs() <= 2.0 * limit);
                }
            }
        }
    }
}
