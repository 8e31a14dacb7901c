//! The section "Integrator convergence": observed order against the step,
//! and the adaptive integrators' error against the tolerance.

use super::{Builder, Options};
use crate::error::Result;
use crate::integrators::REGISTRY;
use crate::plots::{self, Axis, Series};
use crate::validation::{convergence, Bound, Case};

pub(super) fn section(b: &mut Builder, opts: Options) -> Result<()> {
    b.section(
        "Integrator convergence",
        "Error at t_end in sphere radii against the step, on two problems with closed-form solutions: two overlapping spheres separating (Stokes drag, overlap ~ exp(-lambda t)) and one sphere sliding on the slope while its height relaxes; and, for the integrators of spheres with inertia, one more: a sphere with mass sliding from rest on the slope while its height rings down on the spring, the dashpot and the drag, for one contact period (the error there counts a velocity error over the flow time). Every step is capped at dt; the adaptive integrator then runs its 3rd-order method at that step. The order is fitted between the two finest steps.",
    );
    // Fitted between the two finest steps: ROS2 reaches its asymptotic
    // order only below lambda dt ~ 0.01.
    let steps: Vec<f64> = if opts.quick {
        vec![16.0, 32.0, 64.0, 128.0, 256.0]
    } else {
        vec![8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 512.0, 1024.0]
    };
    let mut cases = orders(b, &steps)?;
    let tolerances = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7];
    let (slopes, tol_series) = tolerance_slopes(&tolerances);
    cases.extend(slopes);
    b.table(cases);
    plots::chart(
        &b.path("tolerance.png"),
        "Error against tolerance, the integrators that take one",
        Axis {
            label: "tolerance (radii)",
            log: true,
            integer: false,
        },
        Axis {
            label: "error (radii)",
            log: true,
            integer: false,
        },
        &tol_series,
    )?;
    b.figure(
        "tolerance.png",
        "Error at t_end against the requested tolerance (separating pair; for `exponential`, of inertia only, the ringing sphere).",
    );
    Ok(())
}

/// Every integrator's order on every problem at these steps; draws one
/// figure per problem.
fn orders(b: &mut Builder, steps: &[f64]) -> Result<Vec<Case>> {
    let mut cases = vec![];
    let overdamped = convergence::PROBLEMS.iter().map(|p| (p, false));
    for (problem, inertial) in overdamped.chain(convergence::INERTIAL_PROBLEMS.iter().map(|p| (p, true))) {
        let mut series = vec![];
        let mut name = "";
        for spec in REGISTRY
            .iter()
            .filter(|s| if inertial { s.inertial() } else { s.overdamped() })
        {
            let study = convergence::order_study(spec, *problem, steps);
            name = study.problem;
            cases.push(convergence::order_case(&study, spec.order));
            series.push(Series::line(
                format!("{} (order {:.2})", spec.name, study.order),
                study.dt.iter().cloned().zip(study.error.iter().cloned()).collect(),
            ));
        }
        let file = format!("convergence-{}.png", name.replace(' ', "-"));
        plots::chart(
            &b.path(&file),
            &format!("Convergence: {name}"),
            Axis {
                label: "dt (s)",
                log: true,
                integer: false,
            },
            Axis {
                label: "error (radii)",
                log: true,
                integer: false,
            },
            &series,
        )?;
        b.figure(
            &file,
            &format!("Error against dt, {name}, log-log, with the fitted orders."),
        );
    }
    Ok(cases)
}

/// The adaptive integrators' slope of error against tolerance, and the
/// curves for the figure (with the line error = tolerance).
fn tolerance_slopes(tolerances: &[f64]) -> (Vec<Case>, Vec<Series>) {
    let mut cases = vec![];
    let mut series = vec![];
    for (spec, p) in REGISTRY.iter().filter_map(|s| s.tolerance_exponent.map(|p| (s, p))) {
        let errors = convergence::tolerance_study(spec, tolerances);
        let slope = convergence::tolerance_slope(tolerances, &errors);
        cases.push(Case {
            id: format!("tolerance/{}", spec.name),
            checks: format!(
                "slope of log(error) against log(tolerance) for `{}`, free steps, {}",
                spec.name,
                if spec.overdamped() {
                    "separating pair"
                } else {
                    "ringing sphere"
                }
            ),
            truth: "closed-form solution; the declared error ~ tolerance^p".into(),
            measured: slope,
            unit: "",
            bound: Bound::Within {
                target: p,
                tolerance: 0.4 * p,
            },
        });
        series.push(Series::line(
            spec.name,
            tolerances.iter().cloned().zip(errors).collect(),
        ));
    }
    series.push(Series::line(
        "error = tolerance",
        tolerances.iter().map(|t| (*t, *t)).collect(),
    ));
    (cases, series)
}
