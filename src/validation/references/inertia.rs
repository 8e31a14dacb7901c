//! nadare with inertia against LAMMPS running the same model
//! (`reference/lammps/inertia-*`, INERTIA.md there): every dumped frame,
//! sphere by sphere while two LAMMPS runs that differ only in summation
//! order still agree, and by the pile's aggregates after.

use crate::error::{Error, Result};
use crate::io::lammps::DumpFrame;
use crate::state::expand;
use crate::validation::{Bound, Case};
use std::path::Path;

pub const INERTIA_CASES: [&str; 3] = ["inertia-settle", "inertia-collision", "inertia-pile"];

/// The pile's frames compared sphere by sphere: up to 0.0375 s. Before the
/// first contact (0.03 s) nadare and LAMMPS differ by round-off, 1e-17 to
/// 4e-15 radii (the weight's last bit, the drag's operation order), and
/// the collisions amplify that about a thousandfold per 7.5 ms, as they
/// amplify the difference of LAMMPS's twin run (INERTIA.md): 6.5e-10 radii
/// at 0.0375 s, 2.9e-4 at 0.045 s (measured).
pub const PILE_PER_SPHERE_FRAMES: usize = 6;

/// Per dumped frame: the largest position difference over the radius, the
/// largest velocity difference over the frame's largest LAMMPS speed, and
/// the aggregates of the pile (centroid distance in radii of the mean
/// sphere, relative differences of the centroid speed and of the rms speed
/// about it, and the near-contact counts within 0.01 radii, ours and
/// LAMMPS's).
#[derive(Debug, Clone, Default)]
pub struct InertiaComparison {
    pub case: String,
    pub spheres: usize,
    pub time: Vec<f64>,
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub centroid: Vec<f64>,
    pub centroid_speed: Vec<f64>,
    pub rms_speed: Vec<f64>,
    pub near: Vec<(usize, usize)>,
}

/// A sphere's position, velocity and radius.
type Sphere = ([f64; 3], [f64; 3], f64);

/// Positions and velocities of a frame's rows, in sphere order.
fn rows(f: &DumpFrame, path: &Path, n: usize) -> Result<Vec<Sphere>> {
    let (Some(x), Some(v), Some(r)) = (f.column("x"), f.column("vx"), f.column("radius")) else {
        return Err(Error::Data {
            path: path.into(),
            message: "needs columns radius x y z vx vy vz".into(),
        });
    };
    if f.rows.len() != n {
        return Err(Error::Data {
            path: path.into(),
            message: format!("{} atoms, the scene has {n}", f.rows.len()),
        });
    }
    Ok(f.rows
        .iter()
        .map(|row| {
            (
                [row[x], row[x + 1], row[x + 2]],
                [row[v], row[v + 1], row[v + 2]],
                row[r],
            )
        })
        .collect())
}

/// Centroid, centroid speed and rms speed about it, and the spheres within
/// 0.01 radii of another or of the slope.
fn aggregates(s: &[Sphere], wall: bool) -> ([f64; 3], f64, f64, usize) {
    let n = s.len() as f64;
    let mut c = [0.0; 3];
    let mut u = [0.0; 3];
    for (x, v, _) in s {
        for d in 0..3 {
            c[d] += x[d] / n;
            u[d] += v[d] / n;
        }
    }
    let rms = (s
        .iter()
        .map(|(_, v, _)| (0..3).map(|d| (v[d] - u[d]).powi(2)).sum::<f64>())
        .sum::<f64>()
        / n)
        .sqrt();
    let near = (0..s.len())
        .filter(|&i| {
            let (xi, _, ai) = s[i];
            (wall && xi[2] - ai < 0.01 * ai)
                || (0..s.len()).any(|j| {
                    let (xj, _, aj) = s[j];
                    let r = (0..3).map(|d| (xi[d] - xj[d]).powi(2)).sum::<f64>().sqrt();
                    j != i && r - ai - aj < 0.01 * ai.min(aj)
                })
        })
        .count();
    let speed = (0..3).map(|d| u[d] * u[d]).sum::<f64>().sqrt();
    (c, speed, rms, near)
}

/// Runs a case's scene with its own integrator at its dt, one step at a
/// time, and compares every frame of LAMMPS's dump.
pub fn compare_inertia(dir: &Path, case: &str) -> Result<InertiaComparison> {
    let (scene, frames, dump_path, mut sys) = super::lammps::read_case(dir, case)?;
    let n = scene.initial.len();
    let mut y = [&scene.initial.coords[..], &scene.initial_velocity].concat();
    let dt = scene.settings.dt;
    let mut integ = (scene.integrator.build)(&scene.settings);
    let mut out = InertiaComparison {
        case: case.into(),
        spheres: n,
        ..Default::default()
    };
    let mut at = 0u64;
    let mean_radius = scene.initial.radius.iter().sum::<f64>() / n as f64;
    for f in &frames {
        let theirs = rows(f, &dump_path, n)?;
        while at < f.step {
            integ
                .advance(&mut sys, &mut y, dt)
                .map_err(|e| Error::Runtime(format!("{}: {e}", dump_path.display())))?;
            at += 1;
        }
        let half = y.len() / 2;
        let ours: Vec<_> = (0..n)
            .map(|i| {
                (
                    expand(scene.plane, &y[..half], n, i),
                    expand(scene.plane, &y[half..], n, i),
                    scene.initial.radius[i],
                )
            })
            .collect();
        let fastest = theirs
            .iter()
            .map(|(_, v, _)| (0..3).map(|d| v[d] * v[d]).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let (mut dx, mut dv): (f64, f64) = (0.0, 0.0);
        for ((x, v, a), (p, u, _)) in theirs.iter().zip(&ours) {
            for d in 0..3 {
                dx = dx.max((x[d] - p[d]).abs() / a);
                dv = dv.max((v[d] - u[d]).abs() / fastest.max(f64::MIN_POSITIVE));
            }
        }
        let (c1, s1, r1, n1) = aggregates(&theirs, scene.wall);
        let (c2, s2, r2, n2) = aggregates(&ours, scene.wall);
        let rel = |a: f64, b: f64| {
            if a == 0.0 && b == 0.0 {
                0.0
            } else {
                (a - b).abs() / a.abs().max(b.abs())
            }
        };
        out.time.push(f.step as f64 * dt);
        out.position.push(dx);
        out.velocity.push(dv);
        out.centroid
            .push((0..3).map(|d| (c1[d] - c2[d]).powi(2)).sum::<f64>().sqrt() / mean_radius);
        out.centroid_speed.push(rel(s1, s2));
        out.rms_speed.push(rel(r1, r2));
        out.near.push((n2, n1));
    }
    Ok(out)
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, f64::max)
}

/// The cases of one comparison: every frame sphere by sphere for the settle
/// and the collision, for the pile its first frames so and its aggregates
/// over all, to the bounds INERTIA.md derives.
pub fn inertia_cases(c: &InertiaComparison) -> Vec<Case> {
    let truth = format!(
        "LAMMPS 2025.7.22 (fix nve/sphere, gran/hooke with gamma_n, fix viscous), reference/lammps/{}",
        c.case
    );
    let case = |what: &str, checks: String, measured: f64, unit: &'static str, bound: f64| Case {
        id: format!("lammps/{}/{what}", c.case),
        checks,
        truth: truth.clone(),
        measured,
        unit,
        bound: Bound::AtMost(bound),
    };
    let frames = c.time.len();
    if c.case != "inertia-pile" {
        return vec![
            case(
                "positions",
                format!(
                    "positions of {} spheres in all {frames} frames, nadare velocity-verlet at LAMMPS's dt",
                    c.spheres
                ),
                max(&c.position),
                "radii",
                1e-9,
            ),
            case(
                "velocities",
                format!("velocities in all {frames} frames, over the frame's largest speed"),
                max(&c.velocity),
                "relative",
                1e-9,
            ),
        ];
    }
    let k = PILE_PER_SPHERE_FRAMES.min(frames);
    let near = c.near.iter().map(|(a, b)| a.abs_diff(*b) as f64).fold(0.0, f64::max);
    vec![
        case(
            "positions",
            format!(
                "positions of {} spheres in the first {k} frames (to {:.4} s), before round-off chaos",
                c.spheres,
                c.time[k - 1]
            ),
            max(&c.position[..k]),
            "radii",
            1e-9,
        ),
        case(
            "centroid",
            format!("centroid distance over all {frames} frames"),
            max(&c.centroid),
            "radii",
            2e-2,
        ),
        case(
            "centroid-speed",
            "centroid speed, relative difference, every frame".into(),
            max(&c.centroid_speed),
            "relative",
            1e-2,
        ),
        case(
            "rms-speed",
            "rms speed about the centroid, relative difference, every frame".into(),
            max(&c.rms_speed),
            "relative",
            5e-2,
        ),
        case(
            "near-contacts",
            "spheres within 0.01 radii of a contact, count difference, every frame".into(),
            near,
            "spheres",
            5.0,
        ),
    ]
}
