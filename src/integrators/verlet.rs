//! Velocity Verlet for spheres with inertia, as LAMMPS's `fix nve/sphere`
//! steps them: kick half a step, drift, forces at the new positions and
//! the half-step velocities, kick half a step. One evaluation per step. The
//! drag and the dashpots see the half-step velocity, which makes the
//! scheme first order for them (second order for forces of the positions
//! alone); it is here to meet LAMMPS's runs step for step.

use super::{
    check_fixed_step, Dynamics, Integrator, Problem, Settings, Snapshot, Spec, Stats, StepError, StepResult, Trials,
};

pub const SPEC: Spec = Spec {
    name: "velocity-verlet",
    summary: "velocity Verlet (LAMMPS fix nve/sphere), fixed step dt, inertia only, first order with drag",
    order: 1,
    tolerance_exponent: None,
    pressed_piles: false,
    hard_spheres: false,
    dynamics: Dynamics::Inertial,
    trials: Trials::NONE,
    build: |s: &Settings| {
        Box::new(Verlet {
            dt: s.dt,
            carried: None,
            b: Vec::new(),
            stage: Vec::new(),
            stats: Stats::default(),
        })
    },
};

/// What a step hands the next: the acceleration at the end state.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct Carried {
    at: Vec<f64>,
    acceleration: Vec<f64>,
}

pub struct Verlet {
    dt: f64,
    carried: Option<Carried>,
    b: Vec<f64>,
    stage: Vec<f64>,
    stats: Stats,
}

/// The acceleration b - lambda v at state `y` into `a`; the fault measure.
fn acceleration(
    p: &mut dyn Problem,
    y: &[f64],
    b: &mut Vec<f64>,
    a: &mut Vec<f64>,
) -> std::result::Result<f64, StepError> {
    let half = y.len() / 2;
    let inertial = p.inertial().ok_or(StepError::NotInertial)?;
    b.resize(half, 0.0);
    let fault = inertial.forcing(y, b);
    a.clear();
    a.extend(
        b.iter()
            .zip(&y[half..])
            .zip(inertial.rates())
            .map(|((b, v), r)| b - r * v),
    );
    Ok(fault)
}

impl Integrator for Verlet {
    fn advance(&mut self, p: &mut dyn Problem, y: &mut [f64], h_max: f64) -> StepResult {
        let h = self.dt.min(h_max);
        let half = y.len() / 2;
        // The run's setup (or a state changed from outside): forces at y.
        let mut carried = match self.carried.take() {
            Some(c) if c.at == y => c,
            _ => {
                let mut a = Vec::new();
                acceleration(p, y, &mut self.b, &mut a)?;
                Carried {
                    at: y.to_vec(),
                    acceleration: a,
                }
            }
        };
        self.stage.clear();
        self.stage.extend_from_slice(y);
        let (x, v) = self.stage.split_at_mut(half);
        for ((x, v), a) in x.iter_mut().zip(v.iter_mut()).zip(&carried.acceleration) {
            *v += 0.5 * h * a;
            *x += h * *v;
        }
        // On an error y is unchanged and nothing is carried: the next try
        // evaluates its forces afresh.
        acceleration(p, &self.stage, &mut self.b, &mut carried.acceleration)?;
        for (v, a) in self.stage[half..].iter_mut().zip(&carried.acceleration) {
            *v += 0.5 * h * a;
        }
        check_fixed_step(p, &self.stage, h)?;
        y.copy_from_slice(&self.stage);
        carried.at.clear();
        carried.at.extend_from_slice(y);
        self.carried = Some(carried);
        self.stats.steps += 1;
        Ok(h)
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot::with(self.stats, &self.carried)
    }

    fn restore(&mut self, s: &Snapshot) -> std::result::Result<(), String> {
        self.carried = s.state("velocity-verlet")?;
        self.stats = s.stats;
        Ok(())
    }
}
