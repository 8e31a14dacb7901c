//! `nadare reproduce --beyond`: the questions the paper leaves open,
//! answered by runs (`validation/paper/BEYOND.md`, its numbers in
//! `results.csv` beside the paper's): what sets the head count and size,
//! whether size mixtures sort, a 3D avalanche and particle inertia.

mod frontal;
mod inertia;
mod inertia_law;
mod inertia_top;
mod law;
mod mixtures;
mod parts;
mod three_d;
mod three_d_answer;
mod three_d_rows;

use super::context::{Context, COST_HEADER};
use crate::error::Result;
pub use parts::{select, Question};
use std::fmt::Write as _;
use std::path::Path;

/// The document: each question with its runs, figures, fitted numbers and
/// answer, then what it cost. The questions not in `questions` are kept
/// as they stand in `existing` (a document and its path), text and Runs
/// lines alike.
pub fn beyond(ctx: &mut Context, questions: &[Question], existing: Option<(&str, &Path)>) -> Result<String> {
    let mut md = String::from(
        "# Beyond the paper\n\n\
         Made by `nadare reproduce --beyond`, with the paper's report (`REPORT.md`) and in the same work folder, so \
         runs the two share are run once, or alone by `nadare reproduce --beyond-only` (one question again by `--question NAME`). The paper (Niiya, Awazu & Nishimori) closes with what it did not settle: \
         what determines the mean head size, whether mixed particle sizes sort between the front and the rear, \
         particle inertia, and three-dimensional simulation. Every number below is a row of `results.csv` \
         (figures `beyond-law`, `beyond-mixture`, `beyond-3d`, `beyond-inertia`, `beyond-inertia-top`, `beyond-inertia-law`, `frontal-angle-long`).\n\n",
    );
    let mut runs = vec![];
    for q in Question::ALL {
        if questions.contains(&q) {
            let before = ctx.ran.len();
            let text = match q {
                Question::Law => law::section(ctx)?,
                Question::Mixtures => mixtures::section(ctx)?,
                Question::ThreeD => three_d::section(ctx)?,
                Question::Inertia => inertia::section(ctx)?,
                Question::InertiaTop => inertia_top::section(ctx)?,
                Question::InertiaLaw => inertia_law::section(ctx)?,
                Question::Frontal => frontal::section(ctx, inertia::paper_stokes()?)?,
                Question::FrontalInertia => frontal::finite(ctx)?,
            };
            md.push_str(&text);
            runs.extend(ctx.ran[before..].iter().map(|c| c.row()));
        } else {
            let (doc, path) = existing.ok_or_else(|| crate::error::Error::Invalid {
                path: "BEYOND.md".into(),
                key: "--question".into(),
                message: "the questions not asked for are kept from the document, and there is none".into(),
            })?;
            md.push_str(&parts::kept_text(doc, q, path)?);
            runs.extend(parts::kept_runs(doc, |name| q.owns_ensemble(name)));
        }
    }
    // A part may read another's runs (the line's law, the top view's at one
    // length): the Runs table lists each ensemble once, where it first comes.
    let name = |line: &str| line.split('|').nth(1).map(str::trim).unwrap_or_default().to_string();
    let mut seen = std::collections::HashSet::new();
    runs.retain(|line| seen.insert(name(line)));
    md.push_str(parts::RUNS);
    md.push('\n');
    md.push_str(COST_HEADER);
    for line in runs {
        writeln!(md, "{line}").unwrap();
    }
    md.push_str(
        "\nWall times are those recorded when each run was made (a reused run keeps its own, and a run made beside \
         other jobs records a longer time than it needs); CPU seconds are each run's wall time times its threads.\n",
    );
    Ok(md)
}

/// Where a row of `results.csv` goes: the report's first, then each
/// question's in the document's order.
pub fn rank(figure: &str, reading: &str) -> usize {
    Question::ALL
        .iter()
        .position(|q| q.owns_row(figure, reading))
        .map_or(0, |k| k + 1)
}

/// Each paper preset's inertial scales, from its own parameters.
fn presets_stokes() -> Result<String> {
    let mut md = String::from(
        "Each paper preset's scales (`src/reproduce/beyond/mod.rs` computes them; U0 is one sphere's Stokes speed in \
         the preset's plane, tau_p = m / (6 pi mu a) with m = rho_p V):\n\n\
| preset | a (mm) | tau_p (s) | a / U0 (s) | St | 2 pi sqrt(m/k) (s) | contact time 6 pi mu a / k (s) |\n\
|---|---|---|---|---|---|---|\n",
    );
    for p in crate::scenes::PRESETS
        .iter()
        .filter(|p| p.reading.is_some() && !p.name.starts_with("line"))
    {
        let scene = crate::scenes::Scene::preset(p.name)?;
        let (phys, a) = (&scene.physics, scene.config.initial.radius);
        let mass = phys.particle_density * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3);
        let tau = mass / phys.drag(a);
        let flow = scene.flow_time();
        writeln!(
            md,
            "| {} | {} | {:.3e} | {:.3e} | {:.0} | {:.3e} | {:.3e} |",
            p.name,
            a * 1e3,
            tau,
            flow,
            tau / flow,
            2.0 * std::f64::consts::PI * (mass / phys.stiffness).sqrt(),
            phys.contact_time(a)
        )
        .unwrap();
    }
    Ok(md)
}
