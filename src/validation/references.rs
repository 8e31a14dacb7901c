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

pub const PYSTOKES_FILES: [&str; 4] = ["top-50", "top-500", "3d-50", "3d-500"];

/// The wall cases: each file `wall-NAME.csv` has a twin `wall-NAME-small.csv`
/// on the same centres at a tenth of the radius.
pub const PYSTOKES_WALL_FILES: [&str; 3] = ["side-50", "3d-50", "3d-300"];

/// A velocity file (x,y,z,radius,fx,fy,fz,vx,vy,vz), and nadare's
/// velocities for the same spheres and forces.
struct Velocities {
    plane: Plane,
    rows: Vec<[f64; 10]>,
    ours: Vec<[f64; 3]>,
}

impl Velocities {
    /// The largest per-sphere |v - v_ref| / |v_ref|.
    fn worst_relative(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for (r, got) in self.rows.iter().zip(&self.ours) {
            let diff: f64 = (0..3).map(|d| (got[d] - r[7 + d]).powi(2)).sum::<f64>().sqrt();
            let norm: f64 = (0..3).map(|d| r[7 + d].powi(2)).sum::<f64>().sqrt();
            worst = worst.max(diff / norm);
        }
        worst
    }
}

fn velocities(path: &Path, plane: Plane, kind: MobilityKind) -> Result<Velocities> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rows: Vec<[f64; 10]> = vec![];
    for (k, rec) in csv::Reader::from_reader(file).records().enumerate() {
        let rec = rec.map_err(|e| Error::Row {
            path: path.to_path_buf(),
            row: k + 2,
            message: e.to_string(),
        })?;
        let mut row = [0.0; 10];
        for (c, v) in row.iter_mut().enumerate() {
            *v = rec.get(c).and_then(|s| s.parse().ok()).ok_or_else(|| Error::Row {
                path: path.to_path_buf(),
                row: k + 2,
                message: format!("column {c} is not a number"),
            })?;
        }
        rows.push(row);
    }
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
    Mobility::new(kind, mu).apply(plane.dims(), &radius, &state.coords, &forces.coords, &mut v);
    let n = rows.len();
    let ours = (0..n).map(|i| crate::state::expand(plane, &v, n, i)).collect();
    Ok(Velocities { plane, rows, ours })
}

/// The plane a reference file's name starts with (`top`, `side`, else 3d).
fn plane_of(name: &str) -> Plane {
    if name.starts_with("top") {
        Plane::Top
    } else if name.starts_with("side") {
        Plane::Side
    } else {
        Plane::ThreeD
    }
}

/// nadare's `rpy` product against pystokes' `mobilityTT` for the forces in
/// the file: the largest per-sphere |v - v_ref| / |v_ref|.
pub fn pystokes_case(dir: &Path, name: &str) -> Result<Case> {
    let path = dir.join("pystokes").join(format!("{name}.csv"));
    let plane = plane_of(name);
    let v = velocities(&path, plane, MobilityKind::Rpy)?;
    let (n, worst) = (v.rows.len(), v.worst_relative());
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

/// The Rotne-Prager-Blake self mobility of a sphere at height h, times
/// 6 pi mu a: (parallel, normal).
pub fn rpb_self(a: f64, h: f64) -> (f64, f64) {
    let x = a / h;
    (
        1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - x.powi(5) / 16.0,
        1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0 - x.powi(5) / 8.0,
    )
}

/// |v_ours - v_ref| over |v_ref - v_self| (2-norms over all spheres): the
/// pair part's relative difference, since both sides' self terms are the
/// Rotne-Prager-Blake ones.
fn pair_difference(v: &Velocities) -> f64 {
    let mu = crate::physics::Physics::default().viscosity;
    let (mut diff, mut pair) = (0.0, 0.0);
    for (r, got) in v.rows.iter().zip(&v.ours) {
        let (par, nor) = rpb_self(r[3], r[2]);
        let drag = 6.0 * std::f64::consts::PI * mu * r[3];
        let own = [par * r[4] / drag, par * r[5] / drag, nor * r[6] / drag];
        for d in 0..3 {
            diff += (got[d] - r[7 + d]).powi(2);
            pair += (r[7 + d] - own[d]).powi(2);
        }
    }
    (diff / pair).sqrt()
}

/// nadare's `rpy-wall` against pystokes' `wallBounded` on separated spheres
/// above the wall. The two write the finite-size image terms differently
/// (pystokes' are not symmetric, M_ij != M_ji^T; Swan & Brady's are), so the
/// cases check what must agree: the point-force (Blake) part, by the
/// difference shrinking as a^2 when the radius is cut tenfold on the same
/// centres, and bound the finite-size difference itself.
pub fn pystokes_wall_cases(dir: &Path, name: &str) -> Result<[Case; 2]> {
    let plane = plane_of(name);
    let file = |tag: &str| dir.join("pystokes").join(format!("wall-{name}{tag}.csv"));
    let full = velocities(&file(""), plane, MobilityKind::RpyWall)?;
    let small = velocities(&file("-small"), plane, MobilityKind::RpyWall)?;
    let (d_full, d_small) = (pair_difference(&full), pair_difference(&small));
    let n = full.rows.len();
    let truth = "pystokes 2.3.2, pystokes.wallBounded.Rbm.mobilityTT, reference/pystokes";
    Ok([
        Case {
            id: format!("pystokes/wall-{name}"),
            checks: format!(
                "rpy-wall pair velocities of {n} equal separated spheres ({}) above the wall: relative difference (finite-size image terms written differently)",
                full.plane.name()
            ),
            truth: truth.into(),
            measured: d_full,
            unit: "relative",
            bound: Bound::AtMost(0.02),
        },
        Case {
            id: format!("pystokes/wall-{name}-blake"),
            checks: "the same difference at a tenth of the radius over that at the full radius (a^2 scaling: 0.01, so the point-force Blake parts agree)".into(),
            truth: truth.into(),
            measured: d_small / d_full,
            unit: "ratio",
            bound: Bound::Within {
                target: 0.01,
                tolerance: 0.003,
            },
        },
    ])
}

pub const SWAN_BRADY_FILES: [&str; 2] = ["side-40", "3d-60"];

/// nadare's `rpy-wall` against Swan & Brady's equal-radius closed form
/// (transcribed in reference/swan-brady) on spheres near the wall and near
/// each other: the largest per-sphere |v - v_ref| / |v_ref|.
pub fn swan_brady_case(dir: &Path, name: &str) -> Result<Case> {
    let path = dir.join("swan-brady").join(format!("{name}.csv"));
    let plane = plane_of(name);
    let v = velocities(&path, plane, MobilityKind::RpyWall)?;
    let worst = v.worst_relative();
    Ok(Case {
        id: format!("swan-brady/{name}"),
        checks: format!(
            "rpy-wall velocities of {} equal spheres ({}) from 1.02 radii above the wall and 2.02 apart",
            v.rows.len(),
            plane.name()
        ),
        truth: "Swan & Brady, Phys. Fluids 19, 113306 (2007), closed form in reference/swan-brady".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(1e-12),
    })
}

/// `rpy-wall`'s self mobility of one sphere at height h a above the wall,
/// over 1/(6 pi mu a): (parallel, normal).
pub fn wall_self_mobility(h: f64) -> (f64, f64) {
    let (a, mu) = (1e-3, crate::physics::Physics::default().viscosity);
    let mut v = [0.0; 3];
    Mobility::new(MobilityKind::RpyWall, mu).apply(3, &[a], &[0.0, 0.0, h * a], &[1.0, 0.0, 1.0], &mut v);
    let drag = 6.0 * std::f64::consts::PI * mu * a;
    (v[0] * drag, v[2] * drag)
}

/// `rpy-wall`'s self terms against the tabulated Rotne-Prager-Blake values,
/// and their deviation from exact near-wall hydrodynamics at h = 1.1 a.
pub fn wall_self_cases(dir: &Path) -> Result<[Case; 3]> {
    let path = dir.join("exact").join("wall_self.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let mut rows = vec![];
    for (k, l) in text.lines().skip(1).enumerate() {
        let v: Vec<f64> = l.split(',').filter_map(|c| c.trim().parse().ok()).collect();
        let [h, rpb_par, exact_par, rpb_nor, exact_nor] = v[..] else {
            return Err(Error::Row {
                path: path.clone(),
                row: k + 2,
                message: "needs five numbers".into(),
            });
        };
        rows.push((h, rpb_par, exact_par, rpb_nor, exact_nor));
    }
    let table = rows
        .iter()
        .map(|&(h, rp, _, rn, _)| {
            let (p, n) = wall_self_mobility(h);
            (p - rp).abs().max((n - rn).abs())
        })
        .fold(0.0, f64::max);
    let (h, rpb_par, exact_par, rpb_nor, exact_nor) = rows[0];
    let (par, nor) = wall_self_mobility(h);
    // The targets come from the table alone: the tabulated Rotne-Prager-
    // Blake value over the exact one, within what rounding both to four
    // decimals allows.
    let rounding = |rpb: f64, exact: f64| 0.5e-4 * (1.0 / exact + rpb / (exact * exact));
    let truth = "reference/exact/wall_self.csv (Faxen series parallel, Brenner 1961 normal)";
    Ok([
        Case {
            id: "exact/wall-rpb-table".into(),
            checks: format!(
                "rpy-wall self mobility at {} heights against the tabulated Rotne-Prager-Blake values (4 decimals)",
                rows.len()
            ),
            truth: "Rotne-Prager-Blake self terms as tabulated in reference/exact/wall_self.csv".into(),
            measured: table,
            unit: "1/(6 pi mu a)",
            bound: Bound::AtMost(6e-5),
        },
        Case {
            id: "exact/wall-parallel-near".into(),
            checks: format!("rpy-wall over exact, parallel self mobility, h/a = {h}"),
            truth: truth.into(),
            measured: par / exact_par - 1.0,
            unit: "relative",
            bound: Bound::Within {
                target: rpb_par / exact_par - 1.0,
                tolerance: rounding(rpb_par, exact_par),
            },
        },
        Case {
            id: "exact/wall-normal-near".into(),
            checks: format!("rpy-wall over exact, normal self mobility, h/a = {h}"),
            truth: truth.into(),
            measured: nor / exact_nor - 1.0,
            unit: "relative",
            bound: Bound::Within {
                target: rpb_nor / exact_nor - 1.0,
                tolerance: rounding(rpb_nor, exact_nor),
            },
        },
    ])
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
