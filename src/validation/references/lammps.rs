//! nadare against LAMMPS running the same model (`reference/lammps`):
//! every dumped frame, and LAMMPS's `pair` against the closed forms.

use crate::error::{Error, Result};
use crate::integrators::{self, Settings};
use crate::io::lammps::{read_dump, DumpFrame};
use crate::scenes::Scene;
use crate::state::State;
use crate::system::System;
use crate::validation::{Bound, Case};
use std::path::{Path, PathBuf};

pub const LAMMPS_CASES: [&str; 4] = ["pair", "side-cluster", "top-disk", "side-pile"];

/// nadare's `euler` with `stokes-drag` against one LAMMPS case, frame by
/// frame: the largest position difference over the radius, per frame.
pub struct LammpsComparison {
    pub case: String,
    pub steps: Vec<u64>,
    pub error: Vec<f64>,
    pub spheres: usize,
    /// The LAMMPS frames' positions (for the closed-form check of `pair`).
    pub lammps_x: Vec<Vec<[f64; 3]>>,
    pub dt: f64,
}

/// A LAMMPS case in `dir/lammps/case`: nadare's scene, LAMMPS's frames, the
/// dump's path (for errors) and a system for the scene that lets the
/// spheres overlap as deeply as LAMMPS does.
pub(super) fn read_case(dir: &Path, case: &str) -> Result<(Scene, Vec<DumpFrame>, PathBuf, System)> {
    let case_dir = dir.join("lammps").join(case);
    let scene = Scene::from_file(&case_dir.join("scene.toml"))?;
    let dump_path = case_dir.join("dump.lammpstrj");
    let text = std::fs::read_to_string(&dump_path).map_err(|e| Error::io(&dump_path, e))?;
    let frames = read_dump(&text, &dump_path)?;
    let sys = System::new(
        scene.physics,
        scene.plane,
        scene.wall,
        scene.mobility,
        scene.initial.radius.clone(),
    )
    .with_overlap_limit(1.0)
    .with_inertia(scene.inertia);
    Ok((scene, frames, dump_path, sys))
}

pub fn compare_lammps(dir: &Path, case: &str) -> Result<LammpsComparison> {
    let (scene, frames, dump_path, mut sys) = read_case(dir, case)?;
    let n = scene.initial.len();
    let mut y = scene.initial.coords.clone();
    let euler = integrators::find("euler")?;
    let dt = scene.settings.dt;
    let mut integ = (euler.build)(&Settings {
        dt,
        tolerance: f64::INFINITY,
    });
    let mut at = 0u64;
    let mut out = LammpsComparison {
        case: case.into(),
        steps: vec![],
        error: vec![],
        spheres: n,
        lammps_x: vec![],
        dt,
    };
    for f in &frames {
        let (cx, cr) = (f.column("x"), f.column("radius"));
        let (Some(cx), Some(cr)) = (cx, cr) else {
            return Err(Error::Data {
                path: dump_path.clone(),
                message: "needs columns radius x y z".into(),
            });
        };
        if f.rows.len() != n {
            return Err(Error::Data {
                path: dump_path.clone(),
                message: format!("{} atoms, the scene has {n}", f.rows.len()),
            });
        }
        while at < f.step {
            integ
                .advance(&mut sys, &mut y, dt)
                .map_err(|e| Error::Runtime(format!("{}: {e}", dir.display())))?;
            at += 1;
        }
        let state = State {
            plane: scene.plane,
            radius: scene.initial.radius.clone(),
            coords: y.clone(),
        };
        let mut worst: f64 = 0.0;
        let mut xs = Vec::with_capacity(n);
        for (i, row) in f.rows.iter().enumerate() {
            let p = state.position(i);
            let q = [row[cx], row[cx + 1], row[cx + 2]];
            for d in 0..3 {
                worst = worst.max((p[d] - q[d]).abs() / row[cr]);
            }
            xs.push(q);
        }
        out.steps.push(f.step);
        out.error.push(worst);
        out.lammps_x.push(xs);
    }
    Ok(out)
}

pub fn lammps_case(c: &LammpsComparison) -> Case {
    Case {
        id: format!("lammps/{}", c.case),
        checks: format!(
            "positions of {} spheres in every one of {} dumped frames, nadare euler + stokes-drag at the same dt",
            c.spheres,
            c.steps.len()
        ),
        truth: format!(
            "LAMMPS 2025.7.22 (fix brownian rng none, gran/hooke, wall/harmonic), reference/lammps/{}",
            c.case
        ),
        measured: c.error.iter().cloned().fold(0.0, f64::max),
        unit: "radii",
        bound: Bound::AtMost(1e-9),
    }
}

/// LAMMPS's `pair` frames against the closed forms: the discrete Euler
/// solution d_n = d0 (1 - lambda dt)^n (which LAMMPS must reproduce to
/// rounding) and the exact exponential (which it meets to O(dt)).
pub fn lammps_pair_closed_form(c: &LammpsComparison) -> [Case; 2] {
    let p = crate::physics::Physics::default();
    let (a1, a2, d0) = (1.0e-3, 0.8e-3, 0.2e-3);
    let (g1, g2) = (p.drag(a1), p.drag(a2));
    let lambda = p.stiffness * (1.0 / g1 + 1.0 / g2);
    let (mut discrete, mut exact): (f64, f64) = (0.0, 0.0);
    for (step, xs) in c.steps.iter().zip(&c.lammps_x) {
        let t = *step as f64 * c.dt;
        let moved_euler = d0 * (1.0 - (1.0 - lambda * c.dt).powi(*step as i32)) / lambda;
        let moved_exact = d0 * (1.0 - (-lambda * t).exp()) / lambda;
        let x1 = xs[0][0];
        discrete = discrete.max((x1 + p.stiffness / g1 * moved_euler).abs() / a1);
        exact = exact.max((x1 + p.stiffness / g1 * moved_exact).abs() / a1);
    }
    [
        Case {
            id: "lammps/pair/discrete-euler".into(),
            checks: "LAMMPS's separating pair against the discrete Euler solution d0 (1 - lambda dt)^n".into(),
            truth: "closed form of forward Euler on the linear spring".into(),
            measured: discrete,
            unit: "radii",
            bound: Bound::AtMost(1e-9),
        },
        Case {
            id: "lammps/pair/exponential".into(),
            checks: format!(
                "LAMMPS's separating pair against exp(-lambda t), lambda dt = {:.3}",
                lambda * c.dt
            ),
            truth: "exact solution of the overdamped linear spring".into(),
            measured: exact,
            unit: "radii",
            // Forward Euler's global error: at most lambda dt / 2 of the travel.
            bound: Bound::AtMost(0.5 * lambda * c.dt * d0 / lambda * p.stiffness / g1 / a1),
        },
    ]
}
