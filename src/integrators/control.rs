//! Step-size control shared by the adaptive integrators: accept or reject
//! a step from its error (in units of the tolerance) and propose the next
//! one with a PI controller (Gustafsson; gains of Hairer & Wanner, IV.2).

use super::StepError;

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;
const MAX_REJECTIONS_IN_A_ROW: u32 = 60;

/// The controller's state; `h` is the next step it proposes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    pub h: f64,
    err_prev: f64,
    rejected_last: bool,
    /// Order of the error estimate plus one.
    k: f64,
    rejections: u32,
}

/// What to do with a tried step.
pub enum Verdict {
    Accept,
    Retry,
}

impl Controller {
    /// `estimate_order`: the error estimate is O(h^estimate_order).
    pub fn new(h: f64, estimate_order: u32) -> Self {
        Controller {
            h,
            err_prev: 1.0,
            rejected_last: false,
            k: estimate_order as f64,
            rejections: 0,
        }
    }

    /// The step to try now, at most `h_max`, and whether it was cut to fit.
    pub fn trial(&self, h_max: f64) -> (f64, bool) {
        (self.h.min(h_max), self.h > h_max)
    }

    /// Judges a step of length `h` with error `err` (1 = the tolerance);
    /// `physical` is false for an unphysical result, which is refused
    /// whatever its error and shrinks the step hard.
    pub fn judge(&mut self, h: f64, truncated: bool, err: f64, physical: bool) -> Result<Verdict, StepError> {
        let ok = physical && err.is_finite();
        if ok && err <= 1.0 {
            let e = err.max(1e-10);
            let cap = if self.rejected_last { 1.0 } else { FAC_MAX };
            let fac = (SAFETY * e.powf(-0.7 / self.k) * self.err_prev.powf(0.4 / self.k)).clamp(FAC_MIN, cap);
            let proposal = h * fac;
            // A step cut short to land on an output time says nothing
            // against the longer step the controller wanted.
            self.h = if truncated { proposal.max(self.h) } else { proposal };
            self.err_prev = e.max(1e-4);
            self.rejected_last = false;
            self.rejections = 0;
            return Ok(Verdict::Accept);
        }
        self.rejections += 1;
        self.rejected_last = true;
        let fac = if ok {
            (SAFETY * err.powf(-1.0 / self.k)).clamp(FAC_MIN, 1.0)
        } else {
            FAC_MIN
        };
        self.h = h * fac;
        if self.rejections >= MAX_REJECTIONS_IN_A_ROW || self.h < 1e-300 {
            return Err(StepError::Unrecoverable {
                rejections: self.rejections,
                h: self.h,
            });
        }
        Ok(Verdict::Retry)
    }

    /// The state a checkpoint keeps.
    pub fn state(&self) -> ControlState {
        ControlState {
            h: self.h,
            err_prev: self.err_prev,
            rejected_last: self.rejected_last,
        }
    }

    /// Restores what [`Controller::state`] gave.
    pub fn restore(&mut self, s: ControlState) {
        self.h = s.h;
        self.err_prev = s.err_prev;
        self.rejected_last = s.rejected_last;
    }
}

/// The controller's state between steps.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlState {
    h: f64,
    err_prev: f64,
    rejected_last: bool,
}
