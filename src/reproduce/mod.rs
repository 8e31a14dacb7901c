//! `nadare reproduce`: ensembles of the paper's presets under both readings
//! of its sizes, analysed, and a report of the paper's findings beside ours
//! (`REPORT.md` with its figures, and `results.csv`, one row per compared
//! number). Nothing is tuned to match: the presets are the paper's
//! parameters (where they differ, the preset says why), the criteria are
//! the ones `nadare analyze` documents.
//!
//! Runs already in the work folder are reused when their recorded scene is
//! the one planned and they finished, and resumed from their checkpoint
//! when they stopped; so an interrupted `reproduce` loses nothing, and a
//! report can be rewritten from its runs without running them again.

pub mod results;
pub mod stats;

mod beyond;
mod collapse;
mod context;
mod costs;
mod intro;
mod queue;
mod side;
mod top;

use crate::error::{Error, Result};
use crate::scenes::Reading;
pub use collapse::{collapse, Collapse};
use context::{Context, Planned};
use std::path::Path;
use std::time::Instant;

/// The paper's presets place their spheres at random (a preset that did
/// not would be a bug here, not an input error).
const PAPER_PRESETS_ARE_RANDOM: &str = "the paper's presets are random starters";

/// The paper's sizes: name and s.
pub const SIZES: [(&str, f64); 3] = [("small", 1.0), ("medium", 2.5), ("large", 5.0)];
/// The readings, the paper's presumed one first.
pub const READINGS: [Reading; 2] = [Reading::Diameter, Reading::Radius];

/// How much to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Samples per size and reading of the circular and linear starters.
    pub samples: usize,
    /// Samples per size and reading of the side view (slow).
    pub side_samples: usize,
    /// Fraction of each preset's t_end to run (1 for the report).
    pub time_factor: f64,
    /// The sizes to run (names from [`SIZES`]).
    pub sizes: Vec<String>,
    /// Side presets run again with `adaptive` at 1e-2 to check `implicit`
    /// against (slow: hours for the small spheres).
    pub cross_check: Vec<String>,
    /// Whether to answer the paper's open questions (`BEYOND.md`) too.
    pub beyond: Beyond,
    /// With [`Beyond::Only`], the questions to answer again (`law`,
    /// `mixtures`, `3d`, `inertia`, `frontal`; empty: all); the others'
    /// text, rows and runs are kept from OUT's `BEYOND.md` and
    /// `results.csv`.
    pub questions: Vec<String>,
}

/// What `reproduce` writes besides the paper's report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beyond {
    /// The report alone; `results.csv` keeps `BEYOND.md`'s rows it holds.
    No,
    /// The report and `BEYOND.md`.
    Also,
    /// `BEYOND.md` alone; `results.csv` keeps the report's rows it holds.
    Only,
}

impl Plan {
    fn sizes(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        SIZES.into_iter().filter(|(s, _)| self.sizes.iter().any(|x| x == s))
    }
}

/// The preset of a starter, size and reading.
pub fn preset_name(kind: &str, size: &str, reading: Reading) -> String {
    match reading {
        Reading::Diameter => format!("{kind}-{size}"),
        Reading::Radius => format!("{kind}-{size}-radius"),
    }
}

/// Every ensemble the report reads, longest runs first, the short ones
/// last to fill the cores at the end: [`Context::prefetch`] runs them in
/// one queue. The sections read their own lists, so what is run here is
/// what they ask for; the cross-check's `adaptive` runs are made apart.
fn planned(plan: &Plan) -> Result<Vec<Planned>> {
    let presets = |kind: &str, samples: usize| -> Result<Vec<Planned>> {
        let mut out = vec![];
        for reading in READINGS {
            for (size, _) in plan.sizes() {
                out.push(Planned::preset(&preset_name(kind, size, reading), samples)?);
            }
        }
        Ok(out)
    };
    let mut out = presets("side", plan.side_samples)?;
    out.extend(top::scaling_planned(plan)?.into_iter().map(|(_, p)| p));
    out.extend(top::control_planned(plan)?);
    out.extend(presets("circle", plan.samples)?);
    out.extend(presets("line", plan.samples)?);
    out.extend(side::hydrodynamics_planned(plan)?.into_iter().map(|(_, p)| p));
    out.extend(side::alpha_planned(plan)?.into_iter().map(|(_, p)| p));
    Ok(out)
}

/// Runs the ensembles in `work` and writes the report, its figures and
/// `results.csv` into `out`.
pub fn reproduce(plan: &Plan, work: &Path, out: &Path, progress: &mut dyn FnMut(&str)) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let started = Instant::now();
    let mut ctx = Context::new(plan, work, out, progress);
    let results = out.join("results.csv");
    let questions = beyond::select(&plan.questions)?;
    if plan.beyond == Beyond::Only {
        let path = out.join("BEYOND.md");
        let existing = if questions.len() < beyond::Question::ALL.len() {
            Some(std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?)
        } else {
            None
        };
        let md = beyond::beyond(&mut ctx, &questions, existing.as_deref().map(|d| (d, path.as_path())))?;
        std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
        let answered = |figure: &str, reading: &str| questions.iter().any(|q| q.owns_row(figure, reading));
        return results::write_keeping_ranked(&results, |f, r| !answered(f, r), &ctx.rows, beyond::rank);
    }
    if !plan.questions.is_empty() {
        return Err(Error::Invalid {
            path: out.join("BEYOND.md"),
            key: "--question".into(),
            message: "answers questions again in an existing document: use it with --beyond-only".into(),
        });
    }
    ctx.prefetch(&planned(plan)?)?;
    let mut md = intro::intro(plan);
    md.push_str(&intro::readings());
    md.push_str(&top::circle(&mut ctx)?);
    md.push_str(&top::line(&mut ctx)?);
    md.push_str(&top::scaling(&mut ctx)?);
    md.push_str(&side::side_view(&mut ctx)?);
    md.push_str(&side::hydrodynamics(&mut ctx)?);
    md.push_str(&side::alpha(&mut ctx)?);
    md.push_str(&side::cross_check(&mut ctx)?);
    md.push_str(&collapse::section(&mut ctx)?);
    md.push_str(&costs::costs(&ctx, started.elapsed().as_secs_f64()));
    let path = out.join("REPORT.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
    if plan.beyond == Beyond::Also {
        let md = beyond::beyond(&mut ctx, &questions, None)?;
        let path = out.join("BEYOND.md");
        std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
        return results::write(&results, &ctx.rows);
    }
    // The report again: BEYOND.md's rows, made by an earlier --beyond, stay.
    results::write_keeping_ranked(&results, |f, r| beyond::rank(f, r) > 0, &ctx.rows, beyond::rank)
}
