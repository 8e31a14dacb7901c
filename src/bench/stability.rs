//! `nadare bench stability`: the largest stable step of every integrator
//! against the contact stiffness and the sphere size.
//!
//! The test state: 300 spheres of radii (1 +- 0.05) s mm on a triangular
//! lattice of spacing 1.96 s mm in the top view, so that nearly every
//! neighbour pair overlaps (by up to 0.14 radii), with gravity and RPY. A
//! run covers 400 contact times tau_c = 6 pi mu a_min / k, or 8 steps if
//! that is longer. Two verdicts per run: no fault (every step accepted, no
//! overlap beyond 0.25 radii: an unstable step grows the overlaps
//! geometrically and the run stops with the integrator's fault message),
//! and close (no fault, and the end within one radius of `adaptive` at 1e-6
//! radii over the same span: a step that flings the spheres apart leaves no
//! overlap, but is not a solution either; over the longest spans the flow
//! itself is chaotic enough that even accurate runs part by a radius). Every integrator is tried at dt = 2^k tau_c for k = -2
//! to 12 (no bisection: `imex` is stable at some steps above ones where its
//! Newton iteration fails); for the adaptive integrators (tolerance 0.01
//! radii) dt is only the first trial step, so what counts for them is the
//! mean step they chose.

use crate::error::{Error, Result};
use crate::integrators::{Integrator, Settings, Spec, REGISTRY};
use crate::mobility::MobilityKind;
use crate::physics::Physics;
use crate::scenes::starters;
use crate::state::Plane;
use crate::system::System;
use std::fmt::Write as _;
use std::path::Path;

const SPHERES: usize = 300;
const SPAN: f64 = 400.0;
/// The steps tried, as log2(dt / tau_c).
const LADDER: std::ops::RangeInclusive<i32> = -2..=12;

/// One configuration of the table: stiffness factor and size factor s.
pub const CONFIGS: [(f64, f64); 5] = [(1.0, 1.0), (10.0, 1.0), (100.0, 1.0), (1.0, 2.5), (1.0, 5.0)];

/// The pressed lattice for spheres of radius s mm.
fn pressed(s: f64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let a = 1e-3 * s;
    let d = 1.96 * a;
    let side = (SPHERES as f64).sqrt().ceil() as usize;
    let pos: Vec<[f64; 3]> = (0..SPHERES)
        .map(|k| {
            let (i, j) = ((k % side) as f64, (k / side) as f64);
            [d * (i + 0.5 * (j % 2.0)), d * 0.75f64.sqrt() * j, 0.0]
        })
        .collect();
    (pos, starters::random_radii(SPHERES, a, 0.05, 7))
}

/// Runs over `span`; the final coordinates and the mean accepted step, or
/// None if a step failed.
fn attempt(
    spec: &Spec,
    physics: Physics,
    start: &(Vec<[f64; 3]>, Vec<f64>),
    settings: Settings,
    span: f64,
) -> Option<(Vec<f64>, f64)> {
    let (mut sys, mut y) = System::at(physics, Plane::Top, false, MobilityKind::Rpy, &start.0, &start.1);
    let mut integ: Box<dyn Integrator> = (spec.build)(&settings);
    let mut t = 0.0;
    while span - t > 1e-12 * span {
        t += integ.advance(&mut sys, &mut y, span - t).ok()?;
    }
    Some((y, span / integ.stats().steps as f64))
}

/// Largest distance between two packed states, in smallest radii.
fn distance(a: &[f64], b: &[f64], radius: &[f64]) -> f64 {
    let n = radius.len();
    let a_min = radius.iter().cloned().fold(f64::INFINITY, f64::min);
    (0..n)
        .map(|i| ((a[i] - b[i]).powi(2) + (a[n + i] - b[n + i]).powi(2)).sqrt() / a_min)
        .fold(0.0, f64::max)
}

/// One run: integrator, stiffness factor, size factor, contact time, the
/// step tried, the mean accepted step (`None`: a fault stopped the run), in
/// seconds, and the distance from the reference at the end (smallest radii).
pub struct Row {
    pub integrator: &'static str,
    pub k_factor: f64,
    pub s: f64,
    pub tau_c: f64,
    pub dt: f64,
    pub mean: Option<f64>,
    pub distance: f64,
}

pub fn table(progress: &mut dyn FnMut(&str)) -> Result<Vec<Row>> {
    let mut rows = vec![];
    for (kf, s) in CONFIGS {
        let physics = Physics {
            stiffness: kf * Physics::default().stiffness,
            ..Physics::default()
        };
        let start = pressed(s);
        let tau = physics.contact_time(start.1.iter().cloned().fold(f64::INFINITY, f64::min));
        let reference = crate::integrators::find("adaptive")?;
        let mut references: std::collections::HashMap<u64, Vec<f64>> = Default::default();
        for spec in REGISTRY.iter().filter(|s| s.overdamped()) {
            let (mut no_fault, mut close) = (String::new(), String::new());
            for k in LADDER {
                let dt = tau * (k as f64).exp2();
                let span = (SPAN * tau).max(8.0 * dt);
                let want = match references.entry(span.to_bits()) {
                    std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::hash_map::Entry::Vacant(e) => {
                        let tight = Settings {
                            dt: 0.1 * tau,
                            tolerance: 1e-6,
                        };
                        let (y, _) = attempt(reference, physics, &start, tight, span)
                            .ok_or_else(|| Error::Runtime("the reference run failed".into()))?;
                        e.insert(y)
                    }
                };
                let run = attempt(spec, physics, &start, Settings { dt, tolerance: 1e-2 }, span);
                let d = run.as_ref().map_or(f64::INFINITY, |(y, _)| distance(y, want, &start.1));
                no_fault.push(if run.is_some() { '+' } else { '.' });
                close.push(if d <= 1.0 { '+' } else { '.' });
                rows.push(Row {
                    integrator: spec.name,
                    k_factor: kf,
                    s,
                    tau_c: tau,
                    dt,
                    mean: run.map(|(_, m)| m),
                    distance: d,
                });
            }
            progress(&format!(
                "{:10} k x{kf:<4} s {s:<4}: no fault {no_fault}  close {close}  (dt = 2^k tau_c, k = -2..12)",
                spec.name
            ));
        }
    }
    Ok(rows)
}

/// Runs the table and writes `stability.csv` into `out`.
pub fn write(out: &Path, progress: &mut dyn FnMut(&str)) -> Result<usize> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let rows = table(progress)?;
    let mut csv = String::from(
        "integrator,k_factor,s,tau_c,dt_over_tau_c,no_fault,mean_step_over_tau_c,distance_from_reference_radii\n",
    );
    for r in &rows {
        let mean = r.mean.map_or(String::new(), |m| format!("{:.3}", m / r.tau_c));
        writeln!(
            csv,
            "{},{},{},{:e},{},{},{mean},{:.3e}",
            r.integrator,
            r.k_factor,
            r.s,
            r.tau_c,
            r.dt / r.tau_c,
            r.mean.is_some(),
            r.distance
        )
        .unwrap();
    }
    let path = out.join("stability.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))?;
    Ok(rows.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The test state is as documented: overlaps up to ~0.14 radii, below
    /// the fault limit, on most lattice neighbours.
    #[test]
    fn the_pressed_lattice_overlaps_as_documented() {
        let (pos, radius) = pressed(1.0);
        let (mut neighbours, mut touching, mut deepest) = (0, 0, 0.0f64);
        for i in 0..pos.len() {
            for j in 0..i {
                let r = ((pos[i][0] - pos[j][0]).powi(2) + (pos[i][1] - pos[j][1]).powi(2)).sqrt();
                if r < 2.0e-3 {
                    neighbours += 1;
                    let overlap = (radius[i] + radius[j] - r) / radius[i].min(radius[j]);
                    if overlap > 0.0 {
                        touching += 1;
                        deepest = deepest.max(overlap);
                    }
                }
            }
        }
        assert!(touching as f64 > 0.7 * neighbours as f64, "{touching} of {neighbours}");
        assert!((0.1..0.2).contains(&deepest), "deepest overlap {deepest}");
    }
}
