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

/// The prefix of the figures (results.csv's first column) of this document's rows.
pub const FIGURES: &str = "beyond-";

/// The document: each question with its runs, figures, fitted numbers and
/// answer, then what it cost.
pub fn beyond(ctx: &mut Context) -> Result<String> {
    let before = ctx.ran.len();
    let mut md = String::from(
        "# Beyond the paper\n\n\
         Made by `nadare reproduce --beyond`, with the paper's report (`REPORT.md`) and in the same work folder, so \
         runs the two share are run once, or alone by `nadare reproduce --beyond-only`. The paper (Niiya, Awazu & Nishimori) closes with what it did not settle: \
         what determines the mean head size, whether mixed particle sizes sort between the front and the rear, \
         particle inertia, and three-dimensional simulation. Every number below is a row of `results.csv` \
         (figures `beyond-law`, `beyond-mixture`, `beyond-3d`).\n\n",
    );
    md.push_str(&law::section(ctx)?);
    md.push_str(&mixtures::section(ctx)?);
    md.push_str(&three_d::section(ctx)?);
    md.push_str(&inertia()?);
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

/// Item 4 of the open questions: what inertia would take, not built,
/// with its scales computed from each paper preset's physics.
fn inertia() -> Result<String> {
    let mut md = String::from(
        "\n## 4. Particle inertia (a design note; not built)\n\n\
The model is overdamped: velocities follow forces at once, v = M F. Inertia adds m dv/dt = F_h + F, the \
hydrodynamic force F_h = -M^-1 (v - v_fluid) in the resistance form, so each sphere carries a velocity as well as a \
position (the state doubles). Its size is the Stokes number St = tau_p / (a / U0), the particle's response time \
tau_p = m / (6 pi mu a) = 2 rho_p a^2 / (9 mu) (m = rho_p V, no added mass) over the flow time, and the contact \
springs make an oscillator of period 2 pi sqrt(m / k). For each paper preset, from its own parameters \
(`src/reproduce/beyond/mod.rs` computes them; U0 is one sphere's Stokes speed in the preset's plane):\n\n\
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
    md.push_str(INERTIA);
    Ok(md)
}

/// The rest of the inertia note: what it would change.
const INERTIA: &str = "\n\
St is far above 1 for every preset, and it grows as a^3: for the paper's own particles in air, inertia is not a \
small correction to the overdamped model, which makes the question real.\n\n\
What it would change here:\n\
- The integrator interface: `Problem::velocity` gives dy/dt; with inertia the right-hand side needs M^-1 (a \
mobility solve, not a product) for the drag of every sphere, or the mobility form m dv/dt = M^-1 (M F - v), one \
iterative solve per evaluation (conjugate gradients on M, tens of products) where today there is one product. \
That is the cost, unless the drag is taken as the self term only (Stokes drag, St defined per sphere) with the \
pair interaction explicit.\n\
- Stiffness: the spring period above is shorter than tau_p by orders of magnitude, so the drag no longer damps a \
contact within one oscillation; contacts need a dashpot, and stiff-aware integrators a second-order form (velocity \
Verlet with the drag implicit, or the contact-implicit QP of `implicit` written for impulses).\n\
- Checkpoints keep the velocities; every measure is unchanged.\n\n\
A clean extension would be a `Problem` with a doubled state and an `Inertial` wrapper around `System`, leaving the \
overdamped integrators as they are; it is not built, because the contact-implicit step, the part that makes the \
side view fast, would have to be rederived for impulses first.\n";
