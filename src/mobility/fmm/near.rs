//! The near field of one leaf: its spheres and those of its near boxes,
//! gathered into padded lanes for [`fast`](crate::mobility::fast)'s kernel
//! (which masks touching pairs; they are added exactly from the contact
//! list).

use crate::mobility::fast::{Padded, LANES};

/// The near leaves' spheres, gathered (real coordinates and forces by
/// axis, radii; runs of tree order, so each is a copy).
pub(super) fn gather(
    dims: usize,
    ranges: impl Iterator<Item = (usize, usize)>,
    x: &[Vec<f64>; 3],
    f: &[Vec<f64>; 3],
    a: &[f64],
    pad: &mut Padded,
) {
    for d in 0..3 {
        pad.x[d].clear();
        pad.f[d].clear();
    }
    pad.a.clear();
    for (lo, hi) in ranges {
        for d in 0..dims {
            pad.x[d].extend_from_slice(&x[d][lo..hi]);
            pad.f[d].extend_from_slice(&f[d][lo..hi]);
        }
        pad.a.extend_from_slice(&a[lo..hi]);
    }
    // Zero force and radius: padding adds exactly nothing.
    let len = pad.a.len().div_ceil(LANES) * LANES;
    for d in 0..dims {
        pad.x[d].resize(len, 0.0);
        pad.f[d].resize(len, 0.0);
    }
    pad.a.resize(len, 0.0);
}
