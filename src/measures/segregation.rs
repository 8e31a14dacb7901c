//! Size segregation along the flow: the spheres' mean radius against their
//! distance behind the front, in bands of fixed width. A front that collects
//! the large spheres has its largest mean radius in the first band.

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

#[cfg(test)]
mod tests {
    use super::*;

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
