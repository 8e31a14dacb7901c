//! Multiple time stepping with inertia: the costly fluid pair terms (a
//! resistance solve, or a mobility product) are evaluated once per outer
//! step of `dt` and held frozen ([`super::Inertial::freeze_far`]), while
//! `exponential`'s steps (drag exact, error control in radii) follow the
//! cheap near part: the contact springs, dashpots and gravity through each
//! sphere's mass. The inner steps resolve the contact period
//! 2 pi sqrt(m / k) at the cost of a neighbour pass each, so the outer
//! step is set by the flow and not by the Stokes number.
//!
//! Second order on a lone sphere, where nothing is frozen (the suite's
//! order case); where the pair terms change over an outer step, frozen at
//! its start, first order in `dt`, like `mts`. The pair resistance frozen
//! over a step longer than the drag time m / (6 pi mu a) is an explicit
//! fixed-point sweep that a touching pair's relative motion can make
//! diverge: keep `dt` below the drag time in the resistance form.

use super::exponential::Etd;
use super::{Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trials};

pub const SPEC: Spec = Spec {
    name: "mts-inertial",
    summary:
        "multiple time stepping with inertia: fluid pair terms frozen for dt, exponential inner steps, inertia only",
    order: 2,
    tolerance_exponent: Some(1.0),
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Inertial,
    trials: Trials::NONE,
    build: |s: &Settings| {
        Box::new(MtsInertial {
            dt: s.dt,
            inner: Etd::new(s),
            z: Vec::new(),
            stats: Stats::default(),
        })
    },
};

/// Inner steps shorter than this fraction of the outer step make no
/// progress worth the name.
const STALLED: f64 = 1e-9;

pub struct MtsInertial {
    dt: f64,
    inner: Etd,
    /// The inner state: `y` changes only when the whole outer step is done.
    z: Vec<f64>,
    stats: Stats,
}

impl Integrator for MtsInertial {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let span = self.dt.min(h_max);
        let fault = p.inertial().ok_or(StepError::NotInertial)?.freeze_far(y);
        if !fault.is_finite() {
            // The split's resistance solve failed, or the state is not finite.
            return Err(StepError::Unstable {
                h: span,
                fault,
                limit: p.fault_limit(),
                safe: p.safe_step(),
            });
        }
        self.z.clear();
        self.z.extend_from_slice(y);
        let before = self.inner.stats;
        let mut t = 0.0;
        while span - t > 1e-12 * span {
            let taken = self.inner.step(p, &mut self.z, span - t, true)?;
            if taken < STALLED * span {
                return Err(StepError::Stalled { h: taken, span });
            }
            t = if taken >= span - t { span } else { t + taken };
        }
        y.copy_from_slice(&self.z);
        self.stats.steps += 1;
        self.stats.substeps += self.inner.stats.steps - before.steps;
        self.stats.rejected += self.inner.stats.rejected - before.rejected;
        Ok(span)
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    /// The inner controller; the split is remade from the state each step.
    fn snapshot(&self) -> Snapshot {
        Snapshot::with(self.stats, &self.inner.control.state())
    }

    fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        self.inner.control.restore(s.state("mts-inertial")?);
        self.stats = s.stats;
        Ok(())
    }
}
