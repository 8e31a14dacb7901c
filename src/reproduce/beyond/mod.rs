//! `nadare reproduce --beyond`: the questions the paper leaves open,
//! answered by runs (`validation/paper/BEYOND.md`, its numbers in
//! `results.csv` beside the paper's): what sets the head count and size,
//! whether size mixtures sort, and a 3D avalanche; with a design note on
//! particle inertia.

mod law;
mod mixtures;
mod three_d;

use super::context::{Context, COST_HEADER};
use crate::error::Result;
use std::fmt::Write as _;

/// The document: each question with its runs, figures, fitted numbers and
/// answer, then what it cost.
pub fn beyond(ctx: &mut Context) -> Result<String> {
    let before = ctx.ran.len();
    let mut md = String::from(
        "# Beyond the paper\n\n\
         Made by `nadare reproduce --beyond`, with the paper's report (`REPORT.md`) and in the same work folder, so \
         runs the two share are run once. The paper (Niiya, Awazu & Nishimori) closes with what it did not settle: \
         what determines the mean head size, whether mixed particle sizes sort between the front and the rear, \
         particle inertia, and three-dimensional simulation. Every number below is a row of `results.csv` \
         (figures `beyond-law`, `beyond-mixture`, `beyond-3d`).\n\n",
    );
    md.push_str(&law::section(ctx)?);
    md.push_str(&mixtures::section(ctx)?);
    md.push_str(&three_d::section(ctx)?);
    md.push_str(INERTIA);
    md.push_str("\n## Runs\n\n");
    md.push_str(COST_HEADER);
    for c in &ctx.ran[before..] {
        writeln!(md, "{}", c.row()).unwrap();
    }
    md.push_str(
        "\nWall times are those recorded when each run was made (a reused run keeps its own, and a run made beside \
         other jobs records a longer time than it needs); CPU seconds are each run's wall time times its threads.\n",
    );
    Ok(md)
}

/// Item 4 of the open questions: what inertia would take, not built.
const INERTIA: &str = "\n## 4. Particle inertia (a design note; not built)\n\n\
The model is overdamped: velocities follow forces at once, v = M F. Inertia adds m dv/dt = F_h + F, the \
hydrodynamic force F_h = -M^-1 (v - v_fluid) in the resistance form, so each sphere carries a velocity as well as a \
position (the state doubles). Its size is the Stokes number St = tau_p / (a / U0), tau_p = m / (6 pi mu a) = \
2 rho_p a^2 / (9 mu): for the paper's spheres in air (rho_p = 20 kg/m^3, mu = 1.82e-5 Pa s, a = 0.5-5 mm) \
tau_p = 0.6-61 ms against flow times of 1.3-20 ms, so St = 0.5 to 3 and not small: inertia is not negligible for \
the paper's own particles, which makes the question real.\n\n\
What it would change here:\n\
- The integrator interface: `Problem::velocity` gives dy/dt; with inertia the right-hand side needs M^-1 (a \
mobility solve, not a product) for the drag of every sphere, or the mobility form m dv/dt = M^-1 (M F - v), one \
iterative solve per evaluation (conjugate gradients on M, tens of products) where today there is one product. \
That is the cost: 10-50 times an overdamped evaluation, unless the drag is taken as the self term only (Stokes \
drag, St defined per sphere) with the pair interaction explicit.\n\
- Stiffness: the contact springs then make an oscillator of period 2 pi sqrt(m / k) (0.2-7 ms here) damped by the \
drag; stiff-aware integrators need a second-order form (velocity Verlet with the drag implicit, or the contact-implicit \
QP of `implicit` written for impulses).\n\
- Checkpoints keep the velocities; every measure is unchanged.\n\n\
A clean extension would be a `Problem` with a doubled state and an `Inertial` wrapper around `System`, leaving the \
overdamped integrators as they are; it is not built, because the contact-implicit step, the part that makes the \
side view fast, would have to be rederived for impulses first.\n";
