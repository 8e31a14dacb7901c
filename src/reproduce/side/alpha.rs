//! The side view against alpha, down to hard spheres.

use super::{mean_measures, small_pile, MEASURES, WALL_COUNT};
use crate::error::Result;
use crate::reproduce::context::{Context, Planned};
use crate::reproduce::{preset_name, Plan};
use crate::scenes::{Reading, Scene};
use std::fmt::Write as _;

/// The section's ensembles, each with its label: the hydrodynamics
/// section's pile with the paper's spring at several alphas and with
/// `contact.rigid`.
pub(crate) fn planned(plan: &Plan) -> Result<Vec<(String, Planned)>> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let alphas = [1e-2, 1e-3, base.physics.alpha(base.config.initial.radius), 1e-5];
    let mut out = vec![];
    for alpha in alphas.iter().map(|&x| Some(x)).chain([None]) {
        let mut config = small_pile(&base.config);
        config.contact.stiffness = None;
        config.contact.alpha = alpha;
        config.contact.rigid = alpha.is_none();
        let label = alpha.map_or("hard spheres".to_string(), |x| format!("alpha = {x:.1e}"));
        let p = Planned {
            name: alpha.map_or("side-rigid".to_string(), |x| format!("side-alpha-{x:.0e}")),
            scene: Scene::from_config(config, &base.source, &base.base)?,
            samples: plan.side_samples,
            what: format!("the {WALL_COUNT}-sphere pile, {label}"),
        };
        out.push((label, p));
    }
    Ok(out)
}

/// The side view as alpha = F_g / (k a) falls to the hard-sphere limit: the
/// hydrodynamics section's pile with the paper's spring at several alphas
/// and with `contact.rigid`.
pub fn alpha(ctx: &mut Context) -> Result<String> {
    let base = Scene::preset(&preset_name("side", "small", Reading::Radius))?;
    let a = base.config.initial.radius;
    let mut md = format!(
        "## The side view against alpha, down to hard spheres\n\n\
         The model's one parameter is alpha = F_g / (k a); the paper's runs have 1.9e-5 to 1.9e-3. The pile of the \
         section above ({WALL_COUNT} spheres, `rpy`, `implicit`) with alpha from 1e-2 to 1e-5 and with hard spheres \
         (`contact.rigid`, the limit alpha -> 0), {} samples, last frame:\n\n| contact | ",
        ctx.plan.side_samples
    );
    md.push_str(&MEASURES.join(" | "));
    md.push_str(" |\n|---|---|---|---|---|---|---|\n");
    let mut runs = vec![];
    for (label, p) in planned(ctx.plan)? {
        let e = ctx.planned(&p)?;
        let mean = mean_measures(&e.runs, a).to_vec();
        writeln!(
            md,
            "| {label} | {} |",
            mean.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(" | ")
        )
        .unwrap();
        runs.push((label, mean));
    }
    let hard = runs.last().map(|r| r.1.clone()).unwrap_or_default();
    md.push_str(
        "\nLargest relative difference from hard spheres over these measures (the angle's in degrees over 60):\n\n",
    );
    for (label, mean) in &runs[..runs.len() - 1] {
        let d = mean
            .iter()
            .zip(&hard)
            .enumerate()
            .map(|(k, (m, h))| {
                if k == 5 {
                    (m - h).abs() / 60.0
                } else {
                    (m - h).abs() / h.abs().max(1e-9)
                }
            })
            .fold(0.0, f64::max);
        writeln!(md, "- {label}: {:.1} %", 100.0 * d).unwrap();
    }
    md.push('\n');
    Ok(md)
}
