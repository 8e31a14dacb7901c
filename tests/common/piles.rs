//! Configurations built to break the fast far field: piles of touching,
//! overlapping polydisperse spheres whose forces are mostly contact forces
//! (equal and opposite pairs, whose far fields cancel), pressed onto the
//! wall z = 0 or in free space, and clouds touching the wall or far above
//! it. Packed coordinates (x, y[, z]), the last one the height.

use nadare::neighbours::CellList;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub const A: f64 = 1e-3;

pub struct Config {
    pub name: String,
    pub dims: usize,
    pub radius: Vec<f64>,
    pub coords: Vec<f64>,
    pub forces: Vec<f64>,
}

/// `n` spheres of radii A (0.9 .. 1.1) on a jittered lattice of spacing
/// 1.75 A, twice as wide as high, the lowest centres at 0.9 A (dipping into
/// the wall), so neighbours overlap by up to about half a radius. Forces:
/// linear springs on every overlap (and on the wall's), plus a weight of
/// `weight` times the mean contact force (downward).
pub fn pile(dims: usize, n: usize, seed: u64, weight: f64) -> Config {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let h = 1.75 * A;
    // Columns across (per axis along the wall) and layers up.
    let layers = ((n as f64) / 2f64.powi(dims as i32 - 1))
        .powf(1.0 / dims as f64)
        .ceil()
        .max(1.0) as usize;
    let across = 2 * layers;
    let mut coords = vec![0.0; dims * n];
    let radius: Vec<f64> = (0..n).map(|_| A * (0.9 + 0.2 * rng.random::<f64>())).collect();
    for i in 0..n {
        let mut k = i;
        for d in 0..dims {
            let count = if d + 1 == dims { usize::MAX } else { across };
            let cell = k % count;
            k /= count.max(1);
            let jitter = 0.1 * A * (rng.random::<f64>() - 0.5);
            coords[d * n + i] = cell as f64 * h + jitter + if d + 1 == dims { 0.9 * A } else { 0.0 };
        }
    }
    let mut pairs = Vec::new();
    CellList::default().contacts(dims, &coords, &radius, 0.0, &mut pairs);
    let mut forces = vec![0.0; dims * n];
    let mut total = 0.0;
    for p in &pairs {
        let (i, j) = (p.i as usize, p.j as usize);
        let (dx, r2) = nadare::state::separation(dims, &coords, n, i, j);
        let r = r2.sqrt();
        let overlap = radius[i] + radius[j] - r;
        for d in 0..dims {
            let f = overlap * dx[d] / r;
            forces[d * n + i] += f;
            forces[d * n + j] -= f;
        }
        total += overlap;
    }
    let z = (dims - 1) * n;
    for i in 0..n {
        forces[z + i] += (radius[i] - coords[z + i]).max(0.0);
        forces[z + i] -= weight * total / n as f64;
    }
    Config {
        name: format!("pile {dims}d N={n} weight {weight}"),
        dims,
        radius,
        coords,
        forces,
    }
}

/// The same pile `lift` above the wall (in free space: anywhere).
pub fn lifted(mut c: Config, lift: f64) -> Config {
    let n = c.radius.len();
    for h in &mut c.coords[(c.dims - 1) * n..] {
        *h += lift;
    }
    c.name = format!("{} lifted {lift:e}", c.name);
    c
}

/// A cloud of `n` spheres at volume (or area) fraction `fraction`, its
/// lowest touching the wall, random forces with a net part `bias`.
pub fn cloud(dims: usize, n: usize, seed: u64, fraction: f64, bias: f64) -> Config {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius: Vec<f64> = (0..n).map(|_| A * (0.7 + 0.6 * rng.random::<f64>())).collect();
    let side = if dims == 2 {
        (n as f64 * std::f64::consts::PI * A * A / fraction).sqrt()
    } else {
        (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * A * A * A / fraction).cbrt()
    };
    let mut coords: Vec<f64> = (0..dims * n).map(|_| side * rng.random::<f64>()).collect();
    let z = (dims - 1) * n;
    for i in 0..n {
        coords[z + i] += radius[i];
    }
    let forces = (0..dims * n).map(|_| rng.random::<f64>() - bias).collect();
    Config {
        name: format!("cloud {dims}d N={n} fraction {fraction} bias {bias}"),
        dims,
        radius,
        coords,
        forces,
    }
}
