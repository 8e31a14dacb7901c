//! Random initial placements without contact (random sequential addition),
//! reproducible from a seed with a named generator (ChaCha8), so the same
//! seed gives the same spheres across crate upgrades.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// Tries per sphere before giving up: a packing this hard to fill is denser
/// than random sequential addition reaches.
const TRIES_PER_SPHERE: usize = 20_000;

/// Two sizes: the first `round(large_fraction * count)` spheres are
/// `size_ratio` times larger than the rest (radius a for the small ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixture {
    pub size_ratio: f64,
    pub large_fraction: f64,
}

/// Radii uniform in (1 +- polydispersity) a; with a mixture, its large
/// spheres scaled, first in the list so that random sequential addition
/// places them while there is room. The draws are the same with or without
/// one, so a mixture changes sizes, not the random stream.
fn radii(rng: &mut ChaCha8Rng, count: usize, a: f64, polydispersity: f64, mixture: Option<Mixture>) -> Vec<f64> {
    let large = mixture.map_or(0, |m| (m.large_fraction * count as f64).round() as usize);
    (0..count)
        .map(|k| {
            let r = a * (1.0 + polydispersity * (2.0 * rng.random::<f64>() - 1.0));
            match mixture {
                Some(m) if k < large => r * m.size_ratio,
                _ => r,
            }
        })
        .collect()
}

/// The radii a starter seeded with `seed` gives its spheres (they are drawn
/// before any position).
pub fn random_radii(count: usize, a: f64, polydispersity: f64, seed: u64) -> Vec<f64> {
    radii(&mut ChaCha8Rng::seed_from_u64(seed), count, a, polydispersity, None)
}

/// `count` spheres in the disk x^2 + y^2 <= R^2 of the plane z = 0, wholly
/// inside it and touching none other. Returns positions and radii, or a
/// message when the disk is too full.
pub fn disk(
    count: usize,
    a: f64,
    polydispersity: f64,
    mixture: Option<Mixture>,
    disk_radius: f64,
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, mixture);
    place(&mut rng, radius, |rng, ai| {
        let reach = disk_radius - ai;
        let (r, phi) = (reach.max(0.0) * rng.random::<f64>().sqrt(), std::f64::consts::TAU * rng.random::<f64>());
        [r * phi.cos(), r * phi.sin(), 0.0]
    })
    .map_err(|placed| {
        let fraction = count as f64 * a * a / (disk_radius * disk_radius);
        format!("could place only {placed} of {count} spheres without contact in a disk of radius {disk_radius} m (area fraction {fraction:.2}); use fewer or smaller spheres or a larger disk")
    })
}

/// `count` spheres in the band |x| <= L/2, |y| <= w/2 of the plane z = 0
/// (the paper's linear starter: a band across the slope), wholly inside it
/// and touching none other.
pub fn band(
    count: usize,
    a: f64,
    polydispersity: f64,
    mixture: Option<Mixture>,
    length: f64,
    thickness: f64,
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, mixture);
    place(&mut rng, radius, |rng, ai| {
        let (hx, hy) = ((0.5 * length - ai).max(0.0), (0.5 * thickness - ai).max(0.0));
        [hx * (2.0 * rng.random::<f64>() - 1.0), hy * (2.0 * rng.random::<f64>() - 1.0), 0.0]
    })
    .map_err(|placed| {
        let fraction = count as f64 * std::f64::consts::PI * a * a / (length * thickness);
        format!("could place only {placed} of {count} spheres without contact in a band of {length} m by {thickness} m (area fraction {fraction:.2}); use fewer or smaller spheres or a larger band")
    })
}

/// `count` spheres in the side view's plane x = 0, inside the triangle
/// (`[base, height, apex]`) with its base on the slope from y = -base to
/// y = 0 and its apex at (apex, height), -base <= apex <= 0 (0: a right
/// triangle, its vertical side upslope): a pile resting on the slope.
/// Wholly inside it (so on or above the slope) and touching none other.
pub fn triangle(
    count: usize,
    a: f64,
    polydispersity: f64,
    mixture: Option<Mixture>,
    [base, height, apex]: [f64; 3],
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, mixture);
    place(&mut rng, radius, |rng, ai| {
        let (y, z) = in_triangle(rng, ai, [base, height, apex]);
        [0.0, y, z]
    })
    .map_err(|placed| {
        let fraction = count as f64 * std::f64::consts::PI * a * a / (0.5 * base * height);
        format!("could place only {placed} of {count} spheres without contact in a triangle of {base} m by {height} m (area fraction {fraction:.2}); use fewer or smaller spheres or a larger triangle")
    })
}

/// A centre (y, z) for a sphere of radius `ai` wholly inside the side
/// view's triangle of [`triangle`], drawn until one is.
fn in_triangle(rng: &mut ChaCha8Rng, ai: f64, [base, height, apex]: [f64; 3]) -> (f64, f64) {
    // The front face runs from (-base, 0) to the apex, `run` along y.
    let run = apex + base;
    let front = run.hypot(height);
    loop {
        let (y, z) = (-base * rng.random::<f64>(), height * rng.random::<f64>());
        // Distances inside the front face and the rear face (from (0, 0)
        // to the apex; the vertical y = 0 for the right triangle).
        let inside = (height * y - run * z + height * base) / front;
        let rear = if apex == 0.0 {
            -y
        } else {
            (apex * z - height * y) / apex.hypot(height)
        };
        if rear >= ai && z >= ai && inside >= ai {
            return (y, z);
        }
    }
}

/// `count` spheres in the triangle of [`triangle`] extruded across the
/// slope, |x| <= width / 2 (`[base, height, width]`): a 3D heap resting on
/// the slope, wholly inside it and touching none other.
pub fn wedge(
    count: usize,
    a: f64,
    polydispersity: f64,
    mixture: Option<Mixture>,
    [base, height, width]: [f64; 3],
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, mixture);
    place(&mut rng, radius, |rng, ai| {
        let x = (0.5 * width - ai).max(0.0) * (2.0 * rng.random::<f64>() - 1.0);
        let (y, z) = in_triangle(rng, ai, [base, height, 0.0]);
        [x, y, z]
    })
    .map_err(|placed| {
        let fraction = count as f64 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / (0.5 * base * height * width);
        format!("could place only {placed} of {count} spheres without contact in a wedge of {base} m by {height} m, {width} m wide (volume fraction {fraction:.2}); use fewer or smaller spheres or a larger wedge")
    })
}

/// `count` spheres in the box -length <= y <= 0, 0 <= z <= height,
/// |x| <= width / 2 (`[length, height, width]`): the line's band extruded,
/// a 3D layer resting on the slope with the wedge's footprint, wholly
/// inside it and touching none other.
pub fn layer(
    count: usize,
    a: f64,
    polydispersity: f64,
    mixture: Option<Mixture>,
    [length, height, width]: [f64; 3],
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, mixture);
    place(&mut rng, radius, |rng, ai| {
        let inside = |rng: &mut ChaCha8Rng, side: f64| ai + (side - 2.0 * ai).max(0.0) * rng.random::<f64>();
        let (x, y, z) = (inside(rng, width) - 0.5 * width, -inside(rng, length), inside(rng, height));
        [x, y, z]
    })
    .map_err(|placed| {
        let fraction = count as f64 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / (length * height * width);
        format!("could place only {placed} of {count} spheres without contact in a layer of {length} m by {height} m, {width} m wide (volume fraction {fraction:.2}); use fewer or smaller spheres or a larger layer")
    })
}

/// `count` spheres wholly inside a ball of radius R centred at `centre`,
/// touching none other (a sedimenting cloud).
pub fn ball(
    count: usize,
    a: f64,
    polydispersity: f64,
    ball_radius: f64,
    centre: [f64; 3],
    seed: u64,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = radii(&mut rng, count, a, polydispersity, None);
    place(&mut rng, radius, |rng, ai| loop {
        let p: [f64; 3] = std::array::from_fn(|_| 2.0 * rng.random::<f64>() - 1.0);
        if p.iter().map(|c| c * c).sum::<f64>() <= 1.0 {
            let reach = (ball_radius - ai).max(0.0);
            break std::array::from_fn(|d| centre[d] + reach * p[d]);
        }
    })
    .map_err(|placed| {
        format!("could place only {placed} of {count} spheres without contact in a ball of radius {ball_radius} m")
    })
}

/// Random sequential addition: candidates from `sample` until one touches
/// nothing placed so far. Err carries how many were placed.
fn place(
    rng: &mut ChaCha8Rng,
    radius: Vec<f64>,
    mut sample: impl FnMut(&mut ChaCha8Rng, f64) -> [f64; 3],
) -> Result<(Vec<[f64; 3]>, Vec<f64>), usize> {
    let a_max = radius.iter().cloned().fold(0.0, f64::max);
    let h = 2.0 * a_max;
    let cell = |p: &[f64; 3]| -> [i64; 3] { std::array::from_fn(|d| (p[d] / h).floor() as i64) };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut positions: Vec<[f64; 3]> = Vec::with_capacity(radius.len());
    for (i, &ai) in radius.iter().enumerate() {
        let mut placed = false;
        for _ in 0..TRIES_PER_SPHERE {
            let p = sample(rng, ai);
            let c = cell(&p);
            let free = (0..27).all(|k| {
                let nb = [c[0] + k % 3 - 1, c[1] + (k / 3) % 3 - 1, c[2] + k / 9 - 1];
                grid.get(&nb).is_none_or(|members| {
                    members.iter().all(|&j| {
                        let q = positions[j];
                        let r2: f64 = (0..3).map(|d| (p[d] - q[d]).powi(2)).sum();
                        r2 >= (ai + radius[j]).powi(2)
                    })
                })
            });
            if free {
                grid.entry(c).or_default().push(i);
                positions.push(p);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(i);
        }
    }
    Ok((positions, radius))
}

#[cfg(test)]
mod tests {

    /// A mixture scales the first round(f N) radii by its ratio and leaves
    /// the random stream, so the rest and the small ones' sizes, as without.
    #[test]
    fn a_mixture_scales_the_first_spheres_only() {
        let mix = Mixture {
            size_ratio: 2.0,
            large_fraction: 0.3,
        };
        let (_, plain) = disk(40, 1e-3, 0.05, None, 0.05, 4).unwrap();
        let (_, mixed) = disk(40, 1e-3, 0.05, Some(mix), 0.05, 4).unwrap();
        for (k, (p, m)) in plain.iter().zip(&mixed).enumerate() {
            let want = if k < 12 { 2.0 * p } else { *p };
            assert_eq!(*m, want, "sphere {k}");
        }
    }

    use super::*;

    #[test]
    fn disk_spheres_do_not_touch_and_stay_inside() {
        let (p, r) = disk(500, 1e-3, 0.05, None, 0.05, 3).unwrap();
        for i in 0..p.len() {
            assert!((p[i][0].hypot(p[i][1]) + r[i]) <= 0.05 + 1e-15);
            assert!((r[i] - 1e-3).abs() <= 0.05e-3 + 1e-18);
            for j in 0..i {
                let d = ((p[i][0] - p[j][0]).powi(2) + (p[i][1] - p[j][1]).powi(2)).sqrt();
                assert!(d >= r[i] + r[j], "{i} and {j} touch");
            }
        }
    }

    /// No two spheres of a placement touch; `inside` holds for each.
    fn apart_and_inside(p: &[[f64; 3]], r: &[f64], inside: impl Fn(&[f64; 3], f64) -> bool) {
        for i in 0..p.len() {
            assert!(inside(&p[i], r[i]), "sphere {i} at {:?} is not inside", p[i]);
            for j in 0..i {
                let d2: f64 = (0..3).map(|d| (p[i][d] - p[j][d]).powi(2)).sum();
                assert!(d2 >= (r[i] + r[j]).powi(2), "{i} and {j} touch");
            }
        }
    }

    #[test]
    fn band_spheres_do_not_touch_and_stay_inside() {
        let (p, r) = band(200, 1e-3, 0.05, None, 0.1, 0.02, 5).unwrap();
        assert_eq!(p.len(), 200);
        apart_and_inside(&p, &r, |q, a| {
            q[0].abs() + a <= 0.05 + 1e-15 && q[1].abs() + a <= 0.01 + 1e-15 && q[2] == 0.0
        });
    }

    #[test]
    fn triangle_spheres_rest_inside_the_pile() {
        let (base, height) = (0.06, 0.04);
        let (p, r) = triangle(100, 1e-3, 0.05, None, [base, height, 0.0], 6).unwrap();
        let hyp = f64::hypot(base, height);
        apart_and_inside(&p, &r, |q, a| {
            q[0] == 0.0 && q[1] <= -a && q[2] >= a && (height * q[1] - base * q[2] + height * base) / hyp >= a - 1e-15
        });
        let e = triangle(3000, 1e-3, 0.0, None, [base, height, 0.0], 6).unwrap_err();
        assert!(e.contains("triangle"), "{e}");
    }

    #[test]
    fn wedge_spheres_rest_inside_the_heap() {
        let (base, height, width) = (0.03, 0.02, 0.012);
        let (p, r) = wedge(120, 1e-3, 0.05, None, [base, height, width], 7).unwrap();
        let hyp = f64::hypot(base, height);
        apart_and_inside(&p, &r, |q, a| {
            q[0].abs() + a <= 0.5 * width + 1e-15
                && q[1] <= -a
                && q[2] >= a
                && (height * q[1] - base * q[2] + height * base) / hyp >= a - 1e-15
        });
        // Spread across the slope, not in one plane.
        assert!(p.iter().any(|q| q[0] > 0.002) && p.iter().any(|q| q[0] < -0.002));
        let e = wedge(3000, 1e-3, 0.0, None, [base, height, width], 7).unwrap_err();
        assert!(e.contains("wedge") && e.contains("volume fraction"), "{e}");
    }

    #[test]
    fn layer_spheres_rest_inside_the_box() {
        let (length, height, width) = (0.02, 0.006, 0.012);
        let (p, r) = layer(80, 1e-3, 0.05, None, [length, height, width], 8).unwrap();
        apart_and_inside(&p, &r, |q, a| {
            q[0].abs() + a <= 0.5 * width + 1e-15
                && q[1] <= -a
                && q[1] - a >= -length - 1e-15
                && q[2] >= a
                && q[2] + a <= height + 1e-15
        });
        // It fills the box, not one corner of it: spheres near every face.
        for (d, lo, hi) in [(0, -0.5 * width, 0.5 * width), (1, -length, 0.0), (2, 0.0, height)] {
            assert!(
                p.iter().any(|q| q[d] < lo + 0.002) && p.iter().any(|q| q[d] > hi - 0.002),
                "axis {d}"
            );
        }
        let e = layer(3000, 1e-3, 0.0, None, [length, height, width], 8).unwrap_err();
        assert!(e.contains("layer") && e.contains("volume fraction"), "{e}");
    }

    #[test]
    fn same_seed_same_spheres_other_seed_others() {
        assert_eq!(disk(50, 1e-3, 0.05, None, 0.03, 9), disk(50, 1e-3, 0.05, None, 0.03, 9));
        assert_ne!(
            disk(50, 1e-3, 0.05, None, 0.03, 9),
            disk(50, 1e-3, 0.05, None, 0.03, 10)
        );
    }

    #[test]
    fn an_overfull_disk_is_an_error_not_a_hang() {
        let e = disk(2000, 1e-3, 0.0, None, 0.02, 1).unwrap_err();
        assert!(e.contains("could place only"), "{e}");
    }
}
