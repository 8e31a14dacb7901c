//! The section "Sedimenting cloud": its mean speed against the drop law,
//! and pictures of its evolution.

use super::{Builder, Options};
use crate::error::Result;
use crate::plots::{self, Axis, Series};
use crate::state::Plane;
use crate::validation::cloud;
use std::fmt::Write as _;
use std::time::Instant;

pub(super) fn section(b: &mut Builder, opts: Options) -> Result<()> {
    b.section(
        "Sedimenting cloud",
        "A random spherical cloud of equal 1 mm spheres at volume fraction 0.01 (RPY, no wall) falls like a drop of equal viscosity: U/U0 = 1 + (6/5) N a/R in the dilute limit (Nitsche & Batchelor 1997).",
    );
    mean_speed(b, opts)?;
    evolution(b, opts)
}

/// The mean speed at each size against the drop law.
fn mean_speed(b: &mut Builder, opts: Options) -> Result<()> {
    let sizes: &[usize] = if opts.quick {
        &[250, 500, 1000]
    } else {
        &[250, 500, 1000, 2000, 4000]
    };
    let mut cases = vec![];
    let (mut got, mut theory) = (vec![], vec![]);
    for &n in sizes {
        let (g, t) = cloud::mean_speed(n, 0.01, 5);
        got.push((n as f64, g));
        theory.push((n as f64, t));
        cases.push(cloud::mean_speed_case(n, 0.01, 5));
    }
    b.table(cases);
    plots::chart(
        &b.path("cloud-speed.png"),
        "Sedimenting cloud: mean speed",
        Axis {
            label: "N",
            log: true,
            integer: false,
        },
        Axis {
            label: "U / U0",
            log: false,
            integer: false,
        },
        &[
            Series::markers("nadare (RPY)", got),
            Series::line("1 + 6/5 N a / R", theory),
        ],
    )?;
    b.figure(
        "cloud-speed.png",
        "Mean settling speed of the cloud over the single-sphere speed, against the dilute drop law.",
    );
    Ok(())
}

/// One cloud's positions as it falls some radii, seen across and along
/// gravity.
fn evolution(b: &mut Builder, opts: Options) -> Result<()> {
    let (n, falls) = if opts.quick { (300usize, 6.0) } else { (1000, 16.0) };
    let (u, r) = {
        let (g, _) = cloud::mean_speed(n, 0.01, 5);
        let p = crate::physics::Physics::default();
        (g * p.stokes_speed(Plane::ThreeD, 1e-3), 1e-3 * (n as f64 / 0.01).cbrt())
    };
    let t_end = falls * r / u;
    let tic = Instant::now();
    let frames = cloud::evolution(n, 0.01, 5, t_end, 5);
    let th = crate::physics::Physics::default().slope_deg.to_radians();
    let (g, e) = ([0.0, -th.sin(), -th.cos()], [0.0, th.cos(), -th.sin()]);
    let dot = |p: &[f64; 3], d: &[f64; 3]| p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
    let mut side = vec![];
    let mut below = vec![];
    for (t, pos) in &frames {
        let label = format!("fallen {:.1} R", t * u / r);
        side.push((label.clone(), pos.iter().map(|p| (p[0], -dot(p, &g))).collect()));
        below.push((label, pos.iter().map(|p| (p[0], dot(p, &e))).collect()));
    }
    plots::panels(
        &b.path("cloud-side.png"),
        &format!("Cloud of {n} seen across gravity (up = against gravity), in cloud radii"),
        3,
        2.5,
        ("x / R", "-g / R"),
        &side,
    )?;
    plots::panels(
        &b.path("cloud-below.png"),
        &format!("Cloud of {n} seen along gravity, in cloud radii (up: along the slope, across gravity)"),
        3,
        2.5,
        ("x / R", "along the slope, across g / R"),
        &below,
    )?;
    writeln!(
        b.md,
        "Evolution of a cloud of {n} over {falls} of its radii of fall ({} frames, {:.1} s wall): positions relative to the centroid. Metzger, Nicolas & Guazzelli (JFM 580, 2007) report that such a cloud leaks a tail, flattens into a torus and breaks up.\n",
        frames.len(),
        tic.elapsed().as_secs_f64()
    )
    .unwrap();
    b.figure(
        "cloud-side.png",
        "The cloud seen across gravity, in the frame of its centroid: spheres leak from its rear into a vertical tail.",
    );
    b.figure(
        "cloud-below.png",
        "The cloud seen along gravity: a torus would show as a ring with an empty centre.",
    );
    writeln!(
        b.md,
        "What the figures show is all that is claimed: over this distance the tail forms; whether the cloud goes on to flatten into a torus needs a longer run than this report makes.\n"
    )
    .unwrap();
    Ok(())
}
