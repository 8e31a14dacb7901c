//! Forward Euler: y += h f(y). First order, one evaluation per step.

use super::{non_finite, Integrator, Problem, Spec, Stats};
use crate::error::Result;

pub const SPEC: Spec = Spec {
    name: "euler",
    summary: "forward Euler, fixed step dt, first order",
    order: 1,
    adaptive: false,
    build: |s| {
        Box::new(Euler {
            dt: s.dt,
            v: Vec::new(),
            stats: Stats::default(),
        })
    },
};

pub struct Euler {
    dt: f64,
    v: Vec<f64>,
    stats: Stats,
}

impl Integrator for Euler {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> Result<f64> {
        let h = self.dt.min(h_max);
        self.v.resize(y.len(), 0.0);
        p.velocity(y, &mut self.v);
        self.stats.evaluations += 1;
        if self.v.iter().any(|v| !v.is_finite()) {
            return Err(non_finite(h));
        }
        for (yi, vi) in y.iter_mut().zip(&self.v) {
            *yi += h * vi;
        }
        self.stats.steps += 1;
        Ok(h)
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
