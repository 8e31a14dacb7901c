//! Size segregation along the flow: the spheres' mean radius against their
//! distance behind the front, in bands of fixed width (a front that collects
//! the large spheres has its largest mean radius in the first band); and
//! the segregation index of a two-size mixture, the large spheres' share of
//! a front part less their share of the rest.

/// One band behind the front (band k starts k widths behind it): the
/// spheres in it and their mean radius (m; NaN for an empty band).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    pub count: usize,
    pub mean_radius: f64,
}

/// The spheres of a frame in bands of `width` behind the front (the most
/// downslope centre, smallest y), from the front to the rear.
pub fn bands(position: &[[f64; 3]], radius: &[f64], width: f64) -> Vec<Band> {
    let front = position.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let mut sums: Vec<(usize, f64)> = vec![];
    for (p, r) in position.iter().zip(radius) {
        let k = ((p[1] - front) / width).floor() as usize;
        if sums.len() <= k {
            sums.resize(k + 1, (0, 0.0));
        }
        sums[k].0 += 1;
        sums[k].1 += r;
    }
    sums.iter()
        .map(|&(count, sum)| Band {
            count,
            mean_radius: if count > 0 { sum / count as f64 } else { f64::NAN },
        })
        .collect()
}

/// A two-size mixture split into a front part and the rest: the large
/// spheres' share of each and their mean radii (m; NaN for an empty part).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    pub front_large: f64,
    pub rest_large: f64,
    pub front_radius: f64,
    pub rest_radius: f64,
}

impl Split {
    /// Of the spheres `part` puts in front (`Some(true)`) or in the rest
    /// (`Some(false)`); `None` leaves a sphere out. A sphere is large
    /// above `threshold` (m).
    pub fn of(radius: &[f64], threshold: f64, part: impl Fn(usize) -> Option<bool>) -> Split {
        // [front, rest]: (spheres, large ones, sum of radii).
        let mut sums = [(0usize, 0usize, 0.0); 2];
        for (i, &r) in radius.iter().enumerate() {
            if let Some(front) = part(i) {
                let s = &mut sums[usize::from(!front)];
                s.0 += 1;
                s.1 += usize::from(r > threshold);
                s.2 += r;
            }
        }
        let share = |(n, large, _): (usize, usize, f64)| large as f64 / n as f64;
        let mean = |(n, _, sum): (usize, usize, f64)| sum / n as f64;
        Split {
            front_large: share(sums[0]),
            rest_large: share(sums[1]),
            front_radius: mean(sums[0]),
            rest_radius: mean(sums[1]),
        }
    }

    /// The segregation index: 0 for a mixed state, positive when the
    /// large spheres lead (1 when the front holds only large spheres and
    /// the rest none), negative when they trail.
    pub fn index(&self) -> f64 {
        self.front_large - self.rest_large
    }
}

/// Which spheres make the leading `share` of the count along the slope
/// (smallest y first). By count, not by distance from the most downslope
/// sphere, so that a few stragglers ahead of the front cannot make the
/// front part on their own.
pub fn leading(position: &[[f64; 3]], share: f64) -> Vec<bool> {
    let mut order: Vec<usize> = (0..position.len()).collect();
    order.sort_by(|&i, &j| position[i][1].total_cmp(&position[j][1]).then(i.cmp(&j)));
    let count = ((share * position.len() as f64).round() as usize).clamp(1, position.len().max(1));
    let mut front = vec![false; position.len()];
    for &i in order.iter().take(count) {
        front[i] = true;
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1000 spheres one radius apart down a line (sphere 0 the most
    /// downslope), one in five large (radius 2, else 1) as `large` says.
    fn pile(large: impl Fn(usize) -> bool) -> (Vec<[f64; 3]>, Vec<f64>) {
        let position = (0..1000).map(|k| [0.0, k as f64, 0.0]).collect();
        let radius = (0..1000).map(|k| if large(k) { 2.0 } else { 1.0 }).collect();
        (position, radius)
    }

    fn index_of(position: &[[f64; 3]], radius: &[f64]) -> Split {
        let front = leading(position, 0.1);
        Split::of(radius, 1.5, |i| Some(front[i]))
    }

    #[test]
    fn the_index_of_built_states_is_what_they_were_built_to_be() {
        // Perfectly sorted: the 200 large spheres lead; the front tenth is
        // all large, the rest holds 100 of 900.
        let (p, r) = pile(|k| k < 200);
        let s = index_of(&p, &r);
        assert_eq!((s.front_large, s.front_radius), (1.0, 2.0));
        assert!((s.index() - (1.0 - 100.0 / 900.0)).abs() < 1e-15, "{s:?}");
        // Mixed: every fifth sphere large, so every part holds a fifth.
        let (p, r) = pile(|k| k % 5 == 0);
        assert!(index_of(&p, &r).index().abs() < 1e-15);
        // Large spheres only at the rear: negative, the rest's whole share.
        let (p, r) = pile(|k| k >= 800);
        let s = index_of(&p, &r);
        assert!(
            (s.index() + 200.0 / 900.0).abs() < 1e-15 && s.rest_radius > s.front_radius,
            "{s:?}"
        );
    }

    #[test]
    fn stragglers_ahead_of_a_mixed_front_do_not_make_it_sorted() {
        // The mixed pile, and 10 small spheres 100 radii ahead of it.
        let (mut p, mut r) = pile(|k| k % 5 == 0);
        for k in 0..10 {
            p.push([0.0, -100.0 - k as f64, 0.0]);
            r.push(1.0);
        }
        let s = index_of(&p, &r);
        assert!(s.index().abs() < 0.03, "{s:?}");
        // A band measured from the most downslope sphere holds only them.
        let first = bands(&p, &r, 20.0)[0];
        assert_eq!((first.count, first.mean_radius), (10, 1.0));
        // Left out (as the side view leaves its stragglers out), the pile is mixed again.
        let front = leading(&p[..1000], 0.1);
        let s = Split::of(&r, 1.5, |i| (i < 1000).then(|| front[i]));
        assert!(s.index().abs() < 1e-15);
    }

    /// Large spheres at the front show as a larger mean radius in the first
    /// band; the same spheres mixed show none.
    #[test]
    fn a_front_of_large_spheres_shows_in_the_first_band() {
        let pos: Vec<[f64; 3]> = (0..40).map(|k| [0.0, k as f64, 0.0]).collect();
        let sorted: Vec<f64> = (0..40).map(|k| if k < 10 { 2.0 } else { 1.0 }).collect();
        let b = bands(&pos, &sorted, 10.0);
        assert_eq!(b.len(), 4);
        assert_eq!((b[0].count, b[0].mean_radius), (10, 2.0));
        assert!(b[1..].iter().all(|x| x.mean_radius == 1.0));
        let mixed: Vec<f64> = (0..40).map(|k| if k % 5 == 0 { 2.0 } else { 1.0 }).collect();
        let b = bands(&pos, &mixed, 10.0);
        assert!(b.iter().all(|x| (x.mean_radius - 1.2).abs() < 1e-12), "{b:?}");
    }
}
