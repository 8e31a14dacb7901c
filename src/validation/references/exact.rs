//! Tables of exact hydrodynamics (`reference/exact`): one sphere near the
//! wall, two spheres sedimenting.

use crate::error::{Error, Result};
use crate::mobility::{Mobility, MobilityKind};
use crate::validation::analytic::rpy_pair_speed;
use crate::validation::{Bound, Case};
use std::path::Path;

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
