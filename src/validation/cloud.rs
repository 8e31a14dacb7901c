//! The sedimenting cloud: mean speed against the dilute drop law, and its
//! evolution (it leaks a tail, flattens into a torus and breaks up).

use super::{Bound, Case};
use crate::integrators::{Problem, Settings};
use crate::mobility::MobilityKind;
use crate::physics::Physics;
use crate::scenes::starters;
use crate::state::{expand, Plane, State};
use crate::system::System;

/// A random spherical cloud of `n` equal spheres of 1 mm at volume fraction
/// `phi`, far above the slope (no wall): its system and coordinates.
pub fn cloud(n: usize, phi: f64, seed: u64) -> (System, Vec<f64>, f64) {
    let a = 1e-3;
    let radius = a * (n as f64 / phi).cbrt();
    let (pos, radii) = starters::ball(n, a, 0.0, radius, [0.0, 0.0, 1.0], seed).expect("a dilute cloud places");
    let state = State::from_positions(Plane::ThreeD, &pos, radii.clone());
    (
        System::new(Physics::default(), Plane::ThreeD, false, MobilityKind::Rpy, radii),
        state.coords,
        radius,
    )
}

/// Mean speed along gravity over the single-sphere speed, and the drop law
/// 1 + (6/5) N a / R.
pub fn mean_speed(n: usize, phi: f64, seed: u64) -> (f64, f64) {
    let (mut sys, y, cloud_radius) = cloud(n, phi, seed);
    let mut v = vec![0.0; y.len()];
    sys.velocity(&y, &mut v);
    let p = sys.physics;
    let th = p.slope_deg.to_radians();
    let g = [0.0, -th.sin(), -th.cos()];
    let mean = (0..n)
        .map(|i| (0..3).map(|d| v[d * n + i] * g[d]).sum::<f64>())
        .sum::<f64>()
        / n as f64;
    (
        mean / p.stokes_speed(Plane::ThreeD, 1e-3),
        1.0 + 1.2 * n as f64 * 1e-3 / cloud_radius,
    )
}

pub fn mean_speed_case(n: usize, phi: f64, seed: u64) -> Case {
    let (got, theory) = mean_speed(n, phi, seed);
    Case {
        id: format!("cloud/speed/N{n}"),
        checks: format!("mean settling speed of a random cloud of {n} spheres at volume fraction {phi}, over U0 (got {got:.3}, theory {theory:.3})"),
        truth: "U/U0 = 1 + (6/5) N a / R, Nitsche & Batchelor, JFM 340 (1997)".into(),
        measured: (got - theory).abs() / theory,
        unit: "relative",
        bound: Bound::AtMost(0.03),
    }
}

/// Positions (in the frame falling with the centroid, in cloud radii) at
/// each of `frames + 1` evenly spaced times up to `t_end`.
pub fn evolution(n: usize, phi: f64, seed: u64, t_end: f64, frames: usize) -> Vec<(f64, Vec<[f64; 3]>)> {
    let (mut sys, mut y, cloud_radius) = cloud(n, phi, seed);
    let spec = crate::integrators::find("adaptive").expect("registered");
    let mut integ = (spec.build)(&Settings {
        dt: 1e-6,
        tolerance: 1e-3,
    });
    let mut out = vec![];
    let mut t = 0.0;
    for k in 0..=frames {
        let target = t_end * k as f64 / frames as f64;
        while target - t > 1e-12 * t_end {
            match integ.advance(&mut sys, &mut y, target - t) {
                Ok(h) => t += h,
                Err(_) => return out,
            }
        }
        let pos: Vec<[f64; 3]> = (0..n).map(|i| expand(Plane::ThreeD, &y, n, i)).collect();
        let c: [f64; 3] = std::array::from_fn(|d| pos.iter().map(|p| p[d]).sum::<f64>() / n as f64);
        out.push((
            t,
            pos.iter()
                .map(|p| std::array::from_fn(|d| (p[d] - c[d]) / cloud_radius))
                .collect(),
        ));
    }
    out
}
