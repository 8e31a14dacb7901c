//! The report's last section: what every ensemble cost.

use super::context::{Context, COST_HEADER};
use std::fmt::Write as _;

/// The table of what every ensemble cost.
pub fn costs(ctx: &Context, total: f64) -> String {
    // CPU seconds recorded, by kind of ensemble.
    let cpu =
        |pick: &dyn Fn(&str) -> bool| -> f64 { ctx.ran.iter().filter(|r| pick(&r.name)).fold(0.0, |a, r| a + r.cpu) };
    let adaptive = cpu(&|n| n.ends_with("-adaptive"));
    let side = cpu(&|n| n.starts_with("side") && !n.ends_with("-adaptive"));
    let top = cpu(&|n| n.starts_with("circle") || n.starts_with("line"));
    let reused: usize = ctx.ran.iter().map(|r| r.reused).sum();
    let made = ctx.ran.iter().map(|r| r.samples).sum::<usize>() - reused;
    let mut md = format!(
        "## Ensembles run\n\nThis `reproduce` took {total:.0} s of wall time: it made {made} runs and reused {reused} \
         (a scene under two names is run once and read twice). Runs reused from its work folder \
         (made earlier, by `reproduce` or by hand with the same scene) are counted with the wall time recorded \
         when they were made, where it was (a run made beside other jobs records a longer time than it needs). \
         The recorded runs took {:.0} CPU seconds (each run's wall time times its threads) for the top view, {:.0} \
         for the side view and {:.0} for the `adaptive` cross-check; on this 2-core machine a regeneration from an \
         empty work folder without the cross-check takes about half their sum in wall time.\n\n{COST_HEADER}",
        top, side, adaptive
    );
    for c in &ctx.ran {
        writeln!(md, "{}", c.row()).unwrap();
    }
    md.push_str(&side_ensembles(ctx));
    md
}

/// What the paper's side-view ensembles of each reading cost on an idle
/// machine: each preset's fastest run times its samples (runs made beside
/// other jobs record longer times), half that in wall time on 2 cores.
fn side_ensembles(ctx: &Context) -> String {
    let mut md = String::new();
    for reading in crate::reproduce::READINGS {
        let runs: Vec<_> = crate::reproduce::SIZES
            .iter()
            .filter_map(|(size, _)| {
                let name = crate::reproduce::preset_name("side", size, reading);
                ctx.ran.iter().find(|c| c.name == name && c.timed > 0)
            })
            .collect();
        if runs.is_empty() {
            continue;
        }
        let cpu: f64 = runs.iter().map(|c| c.fastest * c.samples as f64).sum();
        let samples = runs.iter().map(|c| c.samples).max().unwrap_or(0);
        writeln!(
            md,
            "\nThe side view's ensembles of the {} reading ({} sizes, {samples} samples each, 36 flow times): about {cpu:.0} \
             CPU s on an idle machine (each preset's fastest run times its samples), {:.0} minutes of wall time on \
             this 2-core machine with two runs at a time.",
            reading.name(),
            runs.len(),
            cpu / 2.0 / 60.0
        )
        .unwrap();
    }
    md
}
