//! The side view's integrator, checked against `adaptive`.

use super::{mean_measures, measures, MEASURES};
use crate::error::Result;
use crate::reproduce::context::{Context, Ensemble};
use crate::reproduce::results::number;
use crate::reproduce::stats::mean_sd;
use crate::scenes::Scene;
use std::fmt::Write as _;

/// `adaptive` samples per preset. The flow is chaotic: one seed's two runs
/// part as two seeds' do, so one pair's difference has sqrt(2) spreads of
/// noise and "within two spreads" would fail one measure in six by chance
/// alone. The means of three paired seeds differ by 0.82 spreads of noise,
/// which two spreads hold at 2.4 standard deviations; an integrator that
/// shifts a measure by more than two spreads still shows.
const ADAPTIVE_SAMPLES: usize = 3;

/// The side presets' `implicit` runs against `adaptive` at tolerance 1e-2
/// (the integrator the side view used before `implicit`; its steps held
/// near the contact time) with the direct sum: the mean over samples 1 to
/// [`ADAPTIVE_SAMPLES`] of each, last frame.
pub fn cross_check(ctx: &mut Context) -> Result<String> {
    let presets = ctx.plan.cross_check.clone();
    let k = ADAPTIVE_SAMPLES.min(ctx.plan.side_samples);
    if presets.is_empty() {
        return Ok(String::new());
    }
    let mut md = format!(
        "## The side view's integrator, checked\n\n\
         The side presets run `implicit` (contact-implicit Euler, `docs/model.md`). The same scenes with `adaptive` at \
         tolerance 1e-2 and every pair summed (the presets use the fast multipole method), last frame, the mean over samples 1 to {k} of each (the same seeds; `implicit` / `adaptive`), and their cost (wall time of one run, its threads):\n\n\
         | preset | ",
    );
    md.push_str(&MEASURES.join(" | "));
    md.push_str(" | wall (s), implicit / adaptive |\n|---|---|---|---|---|---|---|---|\n");
    // Per measure: the largest implicit-adaptive difference, and the
    // largest spread of the implicit samples, to judge the one by the other.
    let (mut gaps, mut spreads) = (vec![0.0f64; MEASURES.len()], vec![0.0f64; MEASURES.len()]);
    for name in &presets {
        let name = name.as_str();
        let samples = ctx.preset(name, ctx.plan.side_samples)?;
        let per_sample: Vec<[f64; 6]> = samples.runs.iter().map(|r| measures(r, samples.radius())).collect();
        for (m, spread) in spreads.iter_mut().enumerate() {
            let v: Vec<f64> = per_sample.iter().map(|x| x[m]).collect();
            *spread = spread.max(mean_sd(&v).1);
        }
        let base = Scene::preset(name)?;
        let mut config = base.config.clone();
        config.integrator.kind = "adaptive".into();
        config.integrator.tolerance = 1e-2;
        config.integrator.dt = None;
        // Every pair summed: the check holds the presets' fast far field too.
        config.hydrodynamics.direct();
        let scene = Scene::from_config(config, &base.source, &base.base)?;
        let slow = ctx.ensemble(
            &format!("{name}-adaptive"),
            &scene,
            k,
            &format!("{name} with adaptive at 1e-2, every pair summed"),
        )?;
        let a = samples.radius();
        let (f, s) = (mean_measures(&samples.runs[..k], a), mean_measures(&slow.runs, a));
        for (m, gap) in gaps.iter_mut().enumerate() {
            *gap = gap.max((f[m] - s[m]).abs());
        }
        let cells: Vec<String> = f.iter().zip(&s).map(|(f, s)| format!("{f:.3} / {s:.3}")).collect();
        let wall = |e: &Ensemble| {
            if e.timed > 0 {
                format!(
                    "{:.0} ({} thread{})",
                    e.wall / e.timed as f64,
                    e.threads,
                    if e.threads == 1 { "" } else { "s" }
                )
            } else {
                "-".into()
            }
        };
        writeln!(
            md,
            "| {name} | {} | {} / {} |",
            cells.join(" | "),
            wall(&samples),
            wall(&slow)
        )
        .unwrap();
    }
    md.push_str(&format!(
        "\nThe largest difference of the two integrators' means, against the largest spread \
         (standard deviation) of the `implicit` runs over their {} samples, measure by measure:\n\n",
        ctx.plan.side_samples
    ));
    for ((m, gap), spread) in MEASURES.iter().zip(&gaps).zip(&spreads) {
        writeln!(
            md,
            "- {m}: {} against {} ({})",
            number(*gap),
            number(*spread),
            if gap <= &(2.0 * spread) {
                "within two spreads: the integrators agree as well as samples do"
            } else {
                "beyond two spreads: the integrator changes it"
            }
        )
        .unwrap();
    }
    md.push('\n');
    Ok(md)
}
