//! Cases against reference data from tools nobody here wrote, committed in
//! `reference/` beside the scripts that regenerate them.

use super::analytic::rpy_pair_speed;
use super::{Bound, Case};
use crate::error::{Error, Result};
use crate::integrators::{self, Settings};
use crate::io::lammps::read_dump;
use crate::mobility::{Mobility, MobilityKind};
use crate::scenes::Scene;
use crate::state::{Plane, State};
use crate::system::System;
use std::path::{Path, PathBuf};

/// Where the reference data are: `NADARE_REFERENCE`, else the source tree's
/// `reference/` (when it still exists), else `./reference`.
pub fn default_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("NADARE_REFERENCE") {
        return d.into();
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    if built.is_dir() {
        built
    } else {
        PathBuf::from("reference")
    }
}

pub const LAMMPS_CASES: [&str; 3] = ["pair", "side-cluster", "top-disk"];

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

pub fn compare_lammps(dir: &Path, case: &str) -> Result<LammpsComparison> {
    let case_dir = dir.join("lammps").join(case);
    let scene = Scene::from_file(&case_dir.join("scene.toml"))?;
    let dump_path = case_dir.join("dump.lammpstrj");
    let text = std::fs::read_to_string(&dump_path).map_err(|e| Error::io(&dump_path, e))?;
    let frames = read_dump(&text, &dump_path)?;
    let n = scene.initial.len();
    let mut sys = System::new(
        scene.physics,
        scene.plane,
        scene.wall,
        scene.mobility,
        scene.initial.radius.clone(),
    )
    .with_overlap_limit(1.0);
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
            return Err(Error::Runtime(format!(
                "{}: needs columns radius x y z",
                dump_path.display()
            )));
        };
        if f.rows.len() != n {
            return Err(Error::Runtime(format!(
                "{}: {} atoms, the scene has {n}",
                dump_path.display(),
                f.rows.len()
            )));
        }
        while at < f.step {
            integ.advance(&mut sys, &mut y, dt)?;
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

pub const PYSTOKES_FILES: [&str; 4] = ["top-50", "top-500", "3d-50", "3d-500"];

/// nadare's `rpy` product against pystokes' `mobilityTT` for the forces in
/// the file: the largest per-sphere |v - v_ref| / |v_ref|.
pub fn pystokes_case(dir: &Path, name: &str) -> Result<Case> {
    let path = dir.join("pystokes").join(format!("{name}.csv"));
    let file = std::fs::File::open(&path).map_err(|e| Error::io(&path, e))?;
    let mut rows: Vec<[f64; 10]> = vec![];
    for (k, rec) in csv::Reader::from_reader(file).records().enumerate() {
        let rec = rec.map_err(|e| Error::Row {
            path: path.clone(),
            row: k + 2,
            message: e.to_string(),
        })?;
        let mut row = [0.0; 10];
        for (c, v) in row.iter_mut().enumerate() {
            *v = rec.get(c).and_then(|s| s.parse().ok()).ok_or_else(|| Error::Row {
                path: path.clone(),
                row: k + 2,
                message: format!("column {c} is not a number"),
            })?;
        }
        rows.push(row);
    }
    let plane = if name.starts_with("top") {
        Plane::Top
    } else {
        Plane::ThreeD
    };
    let pos: Vec<[f64; 3]> = rows.iter().map(|r| [r[0], r[1], r[2]]).collect();
    let radius: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    let state = State::from_positions(plane, &pos, radius.clone());
    let forces = State::from_positions(
        plane,
        &rows.iter().map(|r| [r[4], r[5], r[6]]).collect::<Vec<_>>(),
        radius.clone(),
    );
    let mut v = vec![0.0; state.coords.len()];
    let mu = crate::physics::Physics::default().viscosity;
    Mobility::new(MobilityKind::Rpy, mu).apply(plane.dims(), &radius, &state.coords, &forces.coords, &mut v);
    let n = rows.len();
    let mut worst: f64 = 0.0;
    for (i, r) in rows.iter().enumerate() {
        let got = crate::state::expand(plane, &v, n, i);
        let diff: f64 = (0..3).map(|d| (got[d] - r[7 + d]).powi(2)).sum::<f64>().sqrt();
        let norm: f64 = (0..3).map(|d| r[7 + d].powi(2)).sum::<f64>().sqrt();
        worst = worst.max(diff / norm);
    }
    Ok(Case {
        id: format!("pystokes/{name}"),
        checks: format!(
            "RPY velocities of {n} equal separated spheres ({}) for random forces",
            plane.name()
        ),
        truth: "pystokes 2.3.2, pystokes.unbounded.Rbm.mobilityTT, reference/pystokes".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(1e-10),
    })
}

/// One row of `reference/exact/two_spheres.csv`.
#[derive(Debug, Clone, Copy)]
pub struct ExactRow {
    pub x: f64,
    pub exact_along: f64,
    pub exact_broadside: f64,
    pub rpy_along: f64,
    pub rpy_broadside: f64,
}

pub fn exact_table(dir: &Path) -> Result<Vec<ExactRow>> {
    let path = dir.join("exact").join("two_spheres.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    text.lines()
        .skip(1)
        .enumerate()
        .map(|(k, l)| {
            let v: Vec<f64> = l.split(',').filter_map(|c| c.trim().parse().ok()).collect();
            match v[..] {
                [x, exact_along, exact_broadside, rpy_along, rpy_broadside] => Ok(ExactRow {
                    x,
                    exact_along,
                    exact_broadside,
                    rpy_along,
                    rpy_broadside,
                }),
                _ => Err(Error::Row {
                    path: path.clone(),
                    row: k + 2,
                    message: "needs five numbers".into(),
                }),
            }
        })
        .collect()
}

/// The kernel reproduces the tabulated RPY values, and its deviation from
/// exact hydrodynamics at contact is the known one.
pub fn exact_cases(rows: &[ExactRow]) -> [Case; 3] {
    let table = rows
        .iter()
        .map(|r| {
            (rpy_pair_speed(r.x, true) - r.rpy_along)
                .abs()
                .max((rpy_pair_speed(r.x, false) - r.rpy_broadside).abs())
        })
        .fold(0.0, f64::max);
    let c = rows[0];
    [
        Case {
            id: "exact/rpy-table".into(),
            checks: format!(
                "RPY two-sphere speeds at {} separations against the tabulated RPY values (4 decimals)",
                rows.len()
            ),
            truth: "RPY closed forms as tabulated in reference/exact/two_spheres.csv".into(),
            measured: table,
            unit: "U0",
            bound: Bound::AtMost(6e-5),
        },
        Case {
            id: "exact/along-at-contact".into(),
            checks: format!("RPY over exact, along the line of centres, r/a = {}", c.x),
            truth: "twin-multipole exact hydrodynamics (Wilson 2013; Townsend 2023)".into(),
            measured: rpy_pair_speed(c.x, true) / c.exact_along - 1.0,
            unit: "relative",
            bound: Bound::Within {
                target: 0.048,
                tolerance: 0.001,
            },
        },
        Case {
            id: "exact/broadside-at-contact".into(),
            checks: format!("RPY over exact, broadside, r/a = {}", c.x),
            truth: "twin-multipole exact hydrodynamics (Wilson 2013; Townsend 2023)".into(),
            measured: rpy_pair_speed(c.x, false) / c.exact_broadside - 1.0,
            unit: "relative",
            bound: Bound::Within {
                target: 0.030,
                tolerance: 0.002,
            },
        },
    ]
}
