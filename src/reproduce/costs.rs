//! The report's last section: what every ensemble cost.

use super::context::Context;
use std::fmt::Write as _;

/// The table of what every ensemble cost.
pub fn costs(ctx: &Context, total: f64) -> String {
    // CPU seconds recorded, by kind of ensemble.
    let cpu =
        |pick: &dyn Fn(&str) -> bool| -> f64 { ctx.ran.iter().filter(|r| pick(&r.0)).map(|r| r.2 * r.5 as f64).sum() };
    let adaptive = cpu(&|n| n.ends_with("-adaptive"));
    let side = cpu(&|n| n.starts_with("side") && !n.ends_with("-adaptive"));
    let top = cpu(&|n| n.starts_with("circle") || n.starts_with("line"));
    let mut md = format!(
        "## Ensembles run\n\nThis `reproduce` took {total:.0} s of wall time; runs reused from its work folder \
         (made earlier, by `reproduce` or by hand with the same scene) are counted with the wall time recorded \
         when they were made, where it was. The recorded runs took {:.0} CPU seconds (wall time times threads) for \
         the top view, {:.0} for the side view and {:.0} for the `adaptive` cross-check; on this 2-core machine a \
         regeneration from an empty work folder without the cross-check takes about half their sum in wall time.\n\n\
         | ensemble | samples | wall (s) | runs timed | runs reused | threads | what |\n|---|---|---|---|---|---|---|\n",
        top, side, adaptive
    );
    for (name, samples, wall, timed, reused, threads, what) in &ctx.ran {
        writeln!(
            md,
            "| {name} | {samples} | {wall:.1} | {timed} | {reused} | {threads} | {what} |"
        )
        .unwrap();
    }
    md
}
