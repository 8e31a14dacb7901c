//! Validation cases: each measures one number against a truth nadare did
//! not produce (a closed form, an exact solution, a reference tool) and a
//! bound it can fail. The acceptance tests assert these cases; `nadare
//! validate` runs them all and writes a report with plots.

pub mod analytic;
pub mod cloud;
pub mod convergence;
pub mod references;
pub mod report;

/// What a case's measured value must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    AtMost(f64),
    AtLeast(f64),
    Within { target: f64, tolerance: f64 },
}

impl Bound {
    pub fn holds(self, x: f64) -> bool {
        match self {
            Bound::AtMost(b) => x <= b,
            Bound::AtLeast(b) => x >= b,
            Bound::Within { target, tolerance } => (x - target).abs() <= tolerance,
        }
    }
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Bound::AtMost(b) => write!(f, "<= {b:.3e}"),
            Bound::AtLeast(b) => write!(f, ">= {b:.3e}"),
            Bound::Within { target, tolerance } => write!(f, "{target:.4e} +- {tolerance:.1e}"),
        }
    }
}

/// One validation result.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Short identifier, e.g. `lammps/top-disk`.
    pub id: String,
    /// What it checks.
    pub checks: String,
    /// Where the truth comes from.
    pub truth: String,
    pub measured: f64,
    /// Unit of `measured` (e.g. "relative", "radii").
    pub unit: &'static str,
    pub bound: Bound,
}

impl Case {
    pub fn pass(&self) -> bool {
        self.measured.is_finite() && self.bound.holds(self.measured)
    }

    /// Panics with the whole case unless it passes: for the tests.
    pub fn assert(&self) {
        assert!(
            self.pass(),
            "{}: measured {:e} {}, bound {} ({})",
            self.id,
            self.measured,
            self.unit,
            self.bound,
            self.checks
        );
    }
}
