//! A 3D avalanche on the slope cut into slices along it, each a few radii
//! thick across the slope, and each slice measured as a side-view pile
//! ([`super::side`]): the front, the head and the frontal angle as
//! functions of the position across the slope, and the head's height
//! profile behind its local front.
//!
//! A slice of [`THICKNESS`] a holds about two spheres across, so its
//! projection onto the side reads as dense as the side view's pile (at
//! volume fraction phi, a projected area fraction of about 0.75 phi
//! THICKNESS), and the side view's criterion applies unchanged.

use super::side::{profile, SideProfile};

/// Slice thickness across the slope, in mean radii.
pub const THICKNESS: f64 = 4.0;
/// The fewest spheres a slice is measured with.
pub const MIN_SPHERES: usize = 8;

/// One slice with a pile.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// The slice's centre across the slope (m).
    pub x: f64,
    pub spheres: usize,
    pub pile: SideProfile,
}

/// The slices of one 3D frame with a pile, ordered across the slope. The
/// slices stand at fixed places, [k t, (k + 1) t) for t = [`THICKNESS`] a,
/// so that the same slice compares across frames.
pub fn slices(position: &[[f64; 3]], radius: &[f64]) -> Vec<Slice> {
    if position.is_empty() {
        return vec![];
    }
    let a = radius.iter().sum::<f64>() / radius.len() as f64;
    let t = THICKNESS * a;
    let index = |p: &[f64; 3]| (p[0] / t).floor() as i64;
    let first = position.iter().map(index).min().unwrap_or(0);
    let count = (position.iter().map(index).max().unwrap_or(0) - first + 1) as usize;
    let mut members: Vec<(Vec<[f64; 3]>, Vec<f64>)> = vec![(vec![], vec![]); count];
    for (p, &r) in position.iter().zip(radius) {
        let k = (index(p) - first) as usize;
        members[k].0.push(*p);
        members[k].1.push(r);
    }
    members
        .into_iter()
        .enumerate()
        .filter(|(_, (p, _))| p.len() >= MIN_SPHERES)
        .filter_map(|(k, (p, r))| {
            profile(&p, &r).map(|pile| Slice {
                x: ((first + k as i64) as f64 + 0.5) * t,
                spheres: p.len(),
                pile,
            })
        })
        .collect()
}

/// The mean height of the slices' outlines against the distance behind
/// each slice's own front, on bins of `step` from 0 to `length` (m): the
/// head's height profile. Bins no slice reaches are left out.
pub fn height_behind_front(slices: &[&Slice], step: f64, length: f64) -> Vec<(f64, f64)> {
    let bins = (length / step).ceil() as usize;
    let (mut sum, mut n) = (vec![0.0; bins], vec![0usize; bins]);
    for s in slices {
        // Each slice counts once per bin: the mean of its columns there.
        let (mut own, mut own_n) = (vec![0.0; bins], vec![0usize; bins]);
        for &(y, h) in &s.pile.outline {
            let d = y - s.pile.front_y;
            if (0.0..length).contains(&d) {
                let k = ((d / step) as usize).min(bins - 1);
                own[k] += h;
                own_n[k] += 1;
            }
        }
        for k in 0..bins {
            if own_n[k] > 0 {
                sum[k] += own[k] / own_n[k] as f64;
                n[k] += 1;
            }
        }
    }
    (0..bins)
        .filter(|&k| n[k] > 0)
        .map(|k| ((k as f64 + 0.5) * step, sum[k] / n[k] as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 1e-3;

    /// Touching spheres of radius A: columns 2 A apart across the slope
    /// over [0, width) (at odd multiples of A, inside the slices), and in
    /// each column the side view's hexagonal lattice (rows 2 A apart along
    /// the slope, sqrt(3) A in height) wherever a sphere fits wholly under
    /// `top(x, y)`, y in [0, 400 A].
    fn layer(width: f64, top: impl Fn(f64, f64) -> f64) -> Vec<[f64; 3]> {
        let mut pos = vec![];
        let mut x = A;
        while x < width {
            for row in 0..40 {
                let z = A + row as f64 * 3f64.sqrt() * A;
                let mut y = if row % 2 == 1 { A } else { 0.0 };
                while y <= 400.0 * A {
                    if z + A <= top(x, y) + 1e-12 {
                        pos.push([x, y, z]);
                    }
                    y += 2.0 * A;
                }
            }
            x += 2.0 * A;
        }
        pos
    }

    /// A head 30 A high whose front face rises at `angle` degrees, then a
    /// flat top to 200 A: its front rests at y = 0.
    fn head(angle: f64, y: f64) -> f64 {
        (y * angle.to_radians().tan()).min(30.0 * A)
    }

    /// Half the layer's width with a front at 60 degrees, half at 30: each
    /// slice reads its own half's angle and height, and its front at 0.
    #[test]
    fn each_slice_reads_the_front_angle_where_it_stands() {
        let pos = layer(160.0 * A, |x, y| head(if x < 80.0 * A { 60.0 } else { 30.0 }, y));
        let s = slices(&pos, &vec![A; pos.len()]);
        assert_eq!(s.len(), 40, "160 A in slices of 4 A");
        for sl in &s {
            let want = if sl.x < 80.0 * A { 60.0 } else { 30.0 };
            assert!(
                (sl.pile.angle_fit_deg - want).abs() < 4.0,
                "at x = {} a: {} against {want}",
                sl.x / A,
                sl.pile.angle_fit_deg
            );
            assert!(
                (sl.pile.head_height / A - 30.0).abs() < 2.0,
                "{}",
                sl.pile.head_height / A
            );
            assert!(sl.pile.front_y.abs() < 5.0 * A, "{}", sl.pile.front_y / A);
        }
    }

    /// A front staggered across the slope (every other 20 A set back by
    /// 50 A): the slices' fronts follow it, and the height profile behind
    /// each slice's own front is the head's, rising at 45 degrees to 30 A.
    #[test]
    fn the_height_profile_is_taken_behind_each_slices_own_front() {
        let back = |x: f64| {
            if ((x / (20.0 * A)) as usize) % 2 == 1 {
                50.0 * A
            } else {
                0.0
            }
        };
        let pos = layer(80.0 * A, |x, y| head(45.0, y - back(x)));
        let s = slices(&pos, &vec![A; pos.len()]);
        for sl in &s {
            assert!(
                (sl.pile.front_y - back(sl.x)).abs() < 4.0 * A,
                "at x = {} a: {} a",
                sl.x / A,
                sl.pile.front_y / A
            );
        }
        let all: Vec<&Slice> = s.iter().collect();
        let p = height_behind_front(&all, 2.0 * A, 60.0 * A);
        assert_eq!(p.len(), 30);
        for &(d, h) in &p {
            let want = head(45.0, d);
            assert!(
                (h - want).abs() < 3.0 * A,
                "at {} a: {} against {}",
                d / A,
                h / A,
                want / A
            );
        }
    }

    #[test]
    fn no_spheres_no_slices() {
        assert!(slices(&[], &[]).is_empty());
        let few = layer(2.0 * A, |_, y| head(45.0, y))
            .into_iter()
            .take(3)
            .collect::<Vec<_>>();
        assert!(slices(&few, &[A; 3]).is_empty(), "fewer than MIN_SPHERES");
    }
}
