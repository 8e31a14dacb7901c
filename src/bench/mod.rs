//! Measurements a user runs (`nadare bench`): the pair sum's throughput,
//! and wall time against error for every integrator on the benchmark scene.
//! Timings belong here, never in tests.

pub mod scaling;
pub mod stability;
mod work_precision;

pub use work_precision::{sweep_circle, sweep_side, work_precision, Benchmark, Setting, BENCHMARKS};

use crate::error::{Error, Result};
use crate::mobility::{Mobility, MobilityKind};
use crate::neighbours::CellList;
use crate::scenes::starters;
use crate::state::{Plane, State};
use std::time::{Duration, Instant};

/// Pair throughput of the fast kernel and of the plain sum, and their
/// largest difference relative to the largest velocity.
pub struct MobilityBench {
    pub fast: f64,
    pub plain: f64,
    pub difference: f64,
}

/// Repeats `f` for at least `least`, returns seconds per call.
fn time_per_call(least: Duration, mut f: impl FnMut()) -> f64 {
    f();
    let start = Instant::now();
    let mut calls = 0u32;
    while calls == 0 || start.elapsed() < least {
        f();
        calls += 1;
    }
    start.elapsed().as_secs_f64() / calls as f64
}

/// `n` spheres of 1 mm at area fraction 0.3 (top, side) or volume fraction
/// 0.1 (3d), random forces; the touching pairs are found once, as a run's
/// force evaluation does. In the side view the disk stands in the yz plane;
/// with the wall, the lowest sphere rests one radius above it.
pub fn mobility(plane: Plane, n: usize, kind: MobilityKind) -> Result<MobilityBench> {
    let a = 1e-3;
    let (mut pos, radius) = match plane {
        Plane::ThreeD => starters::ball(n, a, 0.05, a * (n as f64 / 0.1).cbrt(), [0.0; 3], 1),
        _ => starters::disk(n, a, 0.05, None, a * (n as f64 / 0.3).sqrt(), 1),
    }
    .map_err(Error::Runtime)?;
    if plane == Plane::Side {
        pos = pos.iter().map(|p| [0.0, p[0], p[1]]).collect();
    }
    if kind.needs_wall() {
        let lift = pos
            .iter()
            .zip(&radius)
            .map(|(p, r)| r - p[2])
            .fold(f64::NEG_INFINITY, f64::max);
        pos.iter_mut().for_each(|p| p[2] += lift);
    }
    let state = State::from_positions(plane, &pos, radius);
    let dims = plane.dims();
    let f: Vec<f64> = (0..state.coords.len())
        .map(|k| ((k * 7919) % 1000) as f64 * 1e-9 - 5e-7)
        .collect();
    let mut near = vec![];
    CellList::default().contacts(dims, &state.coords, &state.radius, 0.0, &mut near);
    let mut m = Mobility::new(kind, 1.82e-5);
    let (mut fast, mut plain) = (vec![0.0; f.len()], vec![0.0; f.len()]);
    let pairs = (n * (n - 1)) as f64;
    let t_fast = time_per_call(Duration::from_secs(1), || {
        m.apply_with_pairs(dims, &state.radius, &state.coords, &f, &near, &mut fast)
    });
    let t_plain = time_per_call(Duration::from_millis(500), || {
        m.apply_plain(dims, &state.radius, &state.coords, &f, &mut plain)
    });
    let scale = plain.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let difference = fast.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    Ok(MobilityBench {
        fast: pairs / t_fast,
        plain: pairs / t_plain,
        difference,
    })
}
