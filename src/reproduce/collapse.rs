//! The equal-alpha collapse: the model's one parameter is alpha, so two
//! scenes of equal alpha at radii a and 2 a must agree in reduced units.

use super::context::{Context, Cost};
use crate::driver;
use crate::error::Result;
use crate::plots::Series;
use crate::scenes::Scene;
use std::path::Path;
use std::time::Instant;

/// Length of the equal-alpha runs, in flow times a / U0.
const COLLAPSE_FLOW_TIMES: f64 = 10.0;
/// Their `mts` outer step (flow times) and tolerance (radii): the top
/// view's presets'.
const OUTER_STEP: f64 = 0.08;
const TOLERANCE: f64 = 0.1;

/// One reduced-unit scene run at radius a and 2 a: the same seed, so the
/// same starter in units of a; `mts` as the top view's presets run it
/// (its outer step in flow times, its inner steps' error in radii). Their
/// stiffnesses, fronts in radii against time in flow times, and the
/// largest difference of any sphere's position in radii at the end.
pub struct Collapse {
    pub alpha: [f64; 2],
    pub stiffness: [f64; 2],
    pub fronts: [Vec<(f64, f64)>; 2],
    pub deviation: f64,
}

/// Runs the two scenes of [`Collapse`] for `flow_times` flow times.
pub fn collapse(flow_times: f64) -> Result<Collapse> {
    // The paper's spring at 1 mm.
    let (paper, a) = (crate::physics::Physics::default(), 1e-3);
    let text = |radius: f64| {
        format!(
            "[units]\nreduced = true\n[contact]\nalpha = {:e}\n[initial]\ncount = 300\nradius = {radius:e}\ndisk_radius = 30.0\n[integrator]\nkind = \"mts\"\ndt = {OUTER_STEP:e}\ntolerance = {TOLERANCE:e}\n[run]\nt_end = {flow_times:e}\noutput_interval = {:e}\n",
            paper.alpha(a),
            flow_times / 10.0
        )
    };
    let mut c = Collapse {
        alpha: [0.0; 2],
        stiffness: [0.0; 2],
        fronts: Default::default(),
        deviation: 0.0,
    };
    let mut reduced: [Vec<f64>; 2] = Default::default();
    for (k, radius) in [a, 2.0 * a].into_iter().enumerate() {
        let scene = Scene::from_toml(&text(radius), Path::new("<collapse>"), Path::new("."))?;
        let flow = scene.flow_time();
        (c.alpha[k], c.stiffness[k]) = (scene.physics.alpha(radius), scene.physics.stiffness);
        let mut sim = driver::Simulation::new(&scene);
        let n = scene.initial.len();
        for frame in 0..=10 {
            sim.advance_to(frame as f64 * scene.output_interval)?;
            let pos: Vec<[f64; 3]> = (0..n)
                .map(|i| crate::state::expand(scene.plane, sim.positions(), n, i))
                .collect();
            c.fronts[k].push((sim.time / flow, crate::measures::front_mean(&pos, 0.01) / radius));
        }
        reduced[k] = sim.coords.iter().map(|x| x / radius).collect();
    }
    c.deviation = reduced[0]
        .iter()
        .zip(&reduced[1])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    Ok(c)
}

/// The report's section on the collapse, its cost counted with the
/// ensembles'.
pub fn section(ctx: &mut Context) -> Result<String> {
    let started = Instant::now();
    let flow_times = COLLAPSE_FLOW_TIMES * ctx.plan.time_factor;
    let c = collapse(flow_times)?;
    let wall = started.elapsed().as_secs_f64();
    ctx.ran.push(Cost {
        name: "collapse".into(),
        samples: 2,
        wall,
        cpu: wall * rayon::current_num_threads() as f64,
        fastest: wall * rayon::current_num_threads() as f64 / 2.0,
        timed: 2,
        reused: 0,
        what: "the equal-alpha pair below".into(),
    });
    ctx.chart(
        "collapse.png",
        "Equal alpha: front in radii against time in flow times",
        "t U0 / a",
        "front / a",
        &[
            Series::line("a = 1 mm, k = 10 N/m", c.fronts[0].clone()),
            Series::markers("a = 2 mm, k = 40 N/m", c.fronts[1].clone()),
        ],
    )?;
    Ok(format!(
        "## Dimensionless form\n\nThe model has one parameter, alpha = F_g / (k a). Two 300-sphere circular starters, \
         radius 1 mm with k = {:.0} N/m and radius 2 mm with k = {:.0} N/m (alphas {:.4e} and {:.4e}: the same), same \
         seed, `mts` as the top view's presets (outer step {OUTER_STEP} flow times, tolerance {TOLERANCE} radii), {flow_times:.0} flow times a/U0: the largest difference of any sphere's \
         position, in radii, at the end is {:.2e} (the two runs took {wall:.1} s of wall time). With a factor of 2 every quantity changes by a power of two, \
         which is exact in floating point, so the agreement is to the bit; any length or time hard-wired into the \
         forces, the mobility, the contact search or the integrators would break it. Their fronts in radii against \
         time in flow times lie on one curve:\n\n![collapse](collapse.png)\n\n",
        c.stiffness[0], c.stiffness[1], c.alpha[0], c.alpha[1], c.deviation
    ))
}
