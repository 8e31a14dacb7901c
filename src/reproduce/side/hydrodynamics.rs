//! What the slope's own hydrodynamics changes in the side view.

use super::{rows_of, small_pile, WALL_COUNT, WALL_TRIANGLE};
use crate::analysis::run::Findings;
use crate::error::Result;
use crate::mobility::MobilityKind;
use crate::plots::Series;
use crate::reproduce::context::{Context, Planned};
use crate::reproduce::results::{table, Row};
use crate::reproduce::stats::mean_sd;
use crate::reproduce::{preset_name, Plan};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The section's ensembles: the side-view triangle (smaller, for the cost
/// of `rpy-wall`) under each mobility.
pub(crate) fn planned(plan: &Plan) -> Result<Vec<(MobilityKind, Planned)>> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let mut out = vec![];
    for kind in [MobilityKind::Rpy, MobilityKind::RpyWall, MobilityKind::StokesDrag] {
        let mobility = kind.name();
        let mut config = small_pile(&base.config);
        config.hydrodynamics.mobility = kind;
        let p = Planned {
            name: format!("side-{mobility}"),
            scene: Scene::from_config(config, &base.source, &base.base)?,
            samples: plan.side_samples,
            what: format!("side-small-radius, {WALL_COUNT} spheres in {WALL_TRIANGLE:.0} radii, mobility {mobility}"),
        };
        out.push((kind, p));
    }
    Ok(out)
}

/// The same side-view triangle (smaller, for the cost of `rpy-wall`) with
/// the paper's hydrodynamics, the slope's images added, and none.
pub fn hydrodynamics(ctx: &mut Context) -> Result<String> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let mut md = format!(
        "## What the slope's hydrodynamics changes (side view)\n\n\
         The paper ignores the no-slip slope. `rpy-wall` adds its image terms (Swan & Brady, for unequal spheres, \
         `docs/hydrodynamics.md`); `stokes-drag` drops all hydrodynamic interaction. The side-small-radius triangle \
         scaled down to {WALL_COUNT} spheres in a right triangle of {WALL_TRIANGLE:.0} radii (its area fraction), \
         its {} flow times, `implicit` at tolerance {}, {} samples each. Last frame:\n\n",
        (base.t_end / base.flow_time() * ctx.plan.time_factor).round(),
        base.config.integrator.tolerance,
        ctx.plan.side_samples
    );
    let (mut rows, mut fronts, mut pictures) = (vec![], vec![], vec![]);
    for (kind, p) in planned(ctx.plan)? {
        let mobility = kind.name();
        let e = ctx.planned(&p)?;
        let name = p.name;
        let (a, flow) = (e.radius(), e.flow_time());
        let u0 = e.runs[0].stokes_speed;
        let mut r = rows_of(&e, "side-hydrodynamics", "small", mobility);
        let travel = |f: &Findings| -> f64 {
            match (f.side.first(), f.side.last()) {
                (Some(s0), Some(s1)) => (s0.pile.front_y - s1.pile.front_y) / a,
                _ => f64::NAN,
            }
        };
        let speed = |f: &Findings| f.side.last().map_or(f64::NAN, |s| s.front_speed / u0);
        let each = |g: &dyn Fn(&Findings) -> f64| mean_sd(&e.runs.iter().map(g).collect::<Vec<_>>());
        for (q, v) in [("front travel / a", each(&travel)), ("front speed / U0", each(&speed))] {
            r.insert(
                0,
                Row::measured("side-hydrodynamics", q, ("small", mobility), v, e.runs.len()),
            );
        }
        rows.extend(r);
        let f0 = &e.runs[0];
        fronts.push(Series::line(
            mobility,
            f0.side
                .iter()
                .map(|s| (s.time / flow, (f0.side[0].pile.front_y - s.pile.front_y) / a))
                .collect(),
        ));
        ctx.copy(&e.dirs[0].join("analysis/side-head.png"), &format!("{name}-head.png"))?;
        pictures.push(name);
    }
    md.push_str("(The reading column holds the mobility here.)\n\n");
    md.push_str(&table(&rows));
    ctx.chart(
        "side-hydrodynamics-front.png",
        "Side view: front travel with the paper's, the slope's and no hydrodynamics (sample 1)",
        "t U0 / a",
        "front travel / a",
        &fronts,
    )?;
    md.push_str(
        "\nNear the slope the image terms halve a resting sphere's along-slope mobility (Rotne-Prager-Blake at h = a: \
         1/2 parallel, 1/4 normal), and every sphere's push on the others falls off faster. Without hydrodynamic \
         interaction no sphere is carried by the flow the others make: the pile only slumps under its contacts.\n\n\
         ![front travel](side-hydrodynamics-front.png)\n\n",
    );
    for name in &pictures {
        writeln!(md, "![{name}]({name}-head.png)\n").unwrap();
    }
    ctx.rows.extend(rows);
    Ok(md)
}
