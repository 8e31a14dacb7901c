//! The sections "Analytic laws" and "Energy-free relaxation".

use super::{Builder, Options};
use crate::error::Result;
use crate::integrators::REGISTRY;
use crate::mobility::MobilityKind;
use crate::plots::{self, Axis, Series};
use crate::state::Plane;
use crate::validation::analytic;
use std::fmt::Write as _;

pub(super) fn analytic(b: &mut Builder, opts: Options) {
    b.section(
        "Analytic laws",
        "Closed forms that nadare's kernels must reproduce to rounding.",
    );
    let (zuk, branches) = analytic::two_sphere_closed_form();
    let configurations = if opts.quick { 100 } else { 1000 };
    let mut laws = vec![
        analytic::stokes_law(),
        zuk,
        analytic::rpy_positive_definite(configurations),
    ];
    laws.extend(analytic::rpy_wall_positive_definite(configurations));
    laws.push(analytic::rp_paper_indefinite());
    b.table(laws);
    writeln!(
        b.md,
        "Pairs per RPY branch (separated, overlapping, nested): {branches:?}.\n"
    )
    .unwrap();
}

pub(super) fn relaxation(b: &mut Builder) -> Result<()> {
    b.section(
        "Energy-free relaxation",
        "No gravity, an overlapping polydisperse cluster (jittered lattice at spacing 1.8 a, radii 0.9-1.1 mm): the elastic energy may only fall, and must fall by 12 orders in 400 contact times. Rises are counted while E > 1e-18 E0 (below that, overlaps of ~1e-9 a, rounding moves spheres as much as the springs do).",
    );
    let mut cases = vec![];
    let mut curves = vec![];
    for plane in [Plane::Top, Plane::ThreeD] {
        for kind in [MobilityKind::Rpy, MobilityKind::StokesDrag] {
            for spec in REGISTRY.iter().filter(|s| s.overdamped()) {
                let r = analytic::relaxation(spec, kind, plane);
                cases.extend(analytic::relaxation_cases(spec, kind, plane, &r));
                if plane == Plane::ThreeD && kind == MobilityKind::Rpy {
                    let tau = crate::physics::Physics::default().contact_time(1e-3);
                    // A log axis cannot show E = 0: it is drawn at a floor,
                    // and the legend says so.
                    const FLOOR: f64 = 1e-30;
                    let points = r
                        .time
                        .iter()
                        .zip(&r.energy)
                        .map(|(t, e)| (t / tau, e.max(FLOOR)))
                        .collect();
                    let label = if r.energy.iter().any(|e| *e < FLOOR) {
                        format!("{} (E = 0 drawn at {FLOOR:e})", spec.name)
                    } else {
                        spec.name.to_string()
                    };
                    curves.push(Series::line(label, points));
                }
            }
        }
    }
    b.table(cases);
    plots::chart(
        &b.path("relaxation.png"),
        "Energy-free relaxation, 3D cluster, RPY",
        Axis {
            label: "t / tau_c",
            log: false,
            integer: false,
        },
        Axis {
            label: "E / E0",
            log: true,
            integer: false,
        },
        &curves,
    )?;
    b.figure(
        "relaxation.png",
        "Elastic energy against time for every integrator (3D, RPY): monotone, 12+ orders down.",
    );
    Ok(())
}
