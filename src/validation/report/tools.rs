//! The section "Reference tools": LAMMPS, pystokes, Swan & Brady and the
//! tables of exact hydrodynamics.

use super::Builder;
use crate::error::Result;
use crate::plots::{self, Axis, Series};
use crate::validation::references::{self, ExactRow};
use crate::validation::{analytic, Case};
use std::path::Path;

pub(super) fn section(b: &mut Builder, reference: &Path) -> Result<()> {
    b.section(
        "Reference tools",
        "Data from tools nobody here wrote, committed in `reference/` with the scripts that regenerate them. LAMMPS runs the same model (overdamped Euler, linear springs, slope spring); nadare runs `euler` with `stokes-drag` at the same dt and is compared at every dumped frame. With inertia (reference/lammps/INERTIA.md), LAMMPS's `fix nve/sphere` with a dashpot and `fix viscous` against nadare's `velocity-verlet`: the settling sphere and the collision in every frame, the pile of 150 sphere by sphere until round-off chaos (LAMMPS's own twin run parts from it there too) and by its aggregates over the whole run.",
    );
    let (mut cases, series) = lammps(reference)?;
    cases.extend(inertia(b, reference)?);
    for name in references::PYSTOKES_FILES {
        cases.push(references::pystokes_case(reference, name)?);
    }
    for name in references::PYSTOKES_WALL_FILES {
        cases.extend(references::pystokes_wall_cases(reference, name)?);
    }
    for name in references::SWAN_BRADY_FILES {
        cases.push(references::swan_brady_case(reference, name)?);
    }
    cases.extend(references::wall_self_cases(reference)?);
    let rows = references::exact_table(reference)?;
    cases.extend(references::exact_cases(&rows));
    b.table(cases);
    plots::chart(
        &b.path("lammps.png"),
        "nadare against LAMMPS, every dumped frame",
        Axis {
            label: "step",
            log: false,
            integer: false,
        },
        Axis {
            label: "max |x - x_LAMMPS| / a",
            log: true,
            integer: false,
        },
        &series,
    )?;
    b.figure(
        "lammps.png",
        "Largest position difference from LAMMPS over the radius, per frame (1e-18 stands for exact agreement).",
    );
    two_spheres(b, &rows)
}

/// Every LAMMPS case, and its difference per frame for the figure.
fn lammps(reference: &Path) -> Result<(Vec<Case>, Vec<Series>)> {
    let mut cases = vec![];
    let mut series = vec![];
    for case in references::LAMMPS_CASES {
        let c = references::compare_lammps(reference, case)?;
        cases.push(references::lammps_case(&c));
        if case == "pair" {
            cases.extend(references::lammps_pair_closed_form(&c));
        }
        // A difference of exactly zero has no logarithm: such frames are
        // drawn at the floor FLOOR and the legend says so.
        const FLOOR: f64 = 1e-18;
        let zeros = c.error.iter().filter(|&&e| e == 0.0).count();
        let label = match zeros {
            0 => case.to_string(),
            z if z == c.error.len() => format!("{case}: identical in every frame (drawn at {FLOOR:e})"),
            z => format!(
                "{case}: identical in {z} of {} frames (drawn at {FLOOR:e})",
                c.error.len()
            ),
        };
        let points = c.steps.iter().zip(&c.error).map(|(s, e)| (*s as f64, e.max(FLOOR)));
        series.push(Series::markers(label, points.collect()));
    }
    Ok((cases, series))
}

/// The inertia cases, and their figure: the largest position difference per
/// frame against the time over the run's length.
fn inertia(b: &mut Builder, reference: &Path) -> Result<Vec<Case>> {
    let mut cases = vec![];
    let mut series = vec![];
    const FLOOR: f64 = 1e-18;
    for case in references::INERTIA_CASES {
        let c = references::compare_inertia(reference, case)?;
        cases.extend(references::inertia_cases(&c));
        let end = c.time.last().cloned().unwrap_or(1.0);
        let points = c.time.iter().zip(&c.position).map(|(t, e)| (t / end, e.max(FLOOR)));
        series.push(Series::markers(
            format!("{case} (0 drawn at {FLOOR:e})"),
            points.collect(),
        ));
    }
    plots::chart(
        &b.path("lammps-inertia.png"),
        "nadare with inertia against LAMMPS, every dumped frame",
        Axis {
            label: "t / t_end",
            log: false,
            integer: false,
        },
        Axis {
            label: "max |x - x_LAMMPS| / a",
            log: true,
            integer: false,
        },
        &series,
    )?;
    b.figure(
        "lammps-inertia.png",
        "Largest position difference from LAMMPS over the radius, per frame, with inertia. The pile's grows from round-off once its spheres collide (0.2 of the run); past 0.25 it is judged by its aggregates.",
    );
    Ok(cases)
}

/// The figure of a sedimenting pair's speed: RPY against the exact table.
fn two_spheres(b: &mut Builder, rows: &[ExactRow]) -> Result<()> {
    let xs: Vec<f64> = (0..=300).map(|k| 2.0 + 3.0 * k as f64 / 300.0).collect();
    let curve = |along: bool| xs.iter().map(|&x| (x, analytic::rpy_pair_speed(x, along))).collect();
    plots::chart(
        &b.path("two-spheres.png"),
        "Two sedimenting spheres: RPY against exact hydrodynamics",
        Axis {
            label: "r / a",
            log: false,
            integer: false,
        },
        Axis {
            label: "U / U0",
            log: false,
            integer: false,
        },
        &[
            Series::line("RPY along", curve(true)),
            Series::markers("exact along", rows.iter().map(|r| (r.x, r.exact_along)).collect()),
            Series::line("RPY broadside", curve(false)),
            Series::markers(
                "exact broadside",
                rows.iter().map(|r| (r.x, r.exact_broadside)).collect(),
            ),
        ],
    )?;
    b.figure("two-spheres.png", "Speed of a sedimenting pair over the Stokes speed: nadare's RPY kernel (lines) and exact twin-multipole values (markers).");
    Ok(())
}
