//! The report's opening sections: what was run, and the two readings of
//! the paper's sizes with the presets of each.

use super::Plan;
use crate::scenes::{Scene, PRESETS};
use std::fmt::Write as _;

/// The report's title, sources and how much was run.
pub fn intro(plan: &Plan) -> String {
    let mut md = String::from(
        "# The paper's avalanches, reproduced\n\n\
         Made by `nadare reproduce`: the paper's runs as presets (`nadare presets`), sample k with seed k, \
         each run analysed as `nadare analyze` does (heads of the top view: `src/measures/heads.rs`; the side \
         view's pile, head, tail and frontal angle: `src/measures/side/`). Paper: Niiya, Awazu & Nishimori \
         (`../shared/seed/`). Every compared number is also in `results.csv` \
         (`figure,quantity,size,reading,paper,ours,spread,samples`; spread: the standard deviation over samples, \
         or the standard error of a fitted number), from the same rows as the tables below.\n\n",
    );
    {
        use crate::measures::heads::{CELL, DENSE, MIN_SPHERES, PROMINENCE, SMOOTH};
        writeln!(
            md,
            "A top-view head is a tip of the dense front (area fraction at least {DENSE}, on cells of {CELL} a \
             smoothed over {SMOOTH} a) that stands out at least {PROMINENCE} a downslope from the clefts on either \
             side and holds at least {MIN_SPHERES} spheres. A lobe that stands out less is not a head of its \
             own (it lies inside a neighbour's outline or outside any), and dense spheres upslope of a gap in a column's dense layer are not part of the front: the \
             pictures outline the heads counted, so a lobe drawn without an outline is one of these.\n"
        )
        .unwrap();
    }
    writeln!(
        md,
        "Samples per size and reading: {} (circular and linear starters; the paper used 10), {} (side view). \
         Each run covers {} of its preset's t_end, with a frame every flow time a/U0 (U0: the Stokes speed of one \
         sphere of the mean radius).\n",
        plan.samples,
        plan.side_samples,
        if plan.time_factor == 1.0 {
            "all".to_string()
        } else {
            format!("a fraction {} ", plan.time_factor)
        }
    )
    .unwrap();
    md
}

/// The argument for reading the paper's sizes as diameters, and the
/// presets of both readings.
pub fn readings() -> String {
    let mut md = String::from(
        "## Two readings of the paper's sizes\n\n\
         The paper gives the particle size as \"(1 +- 0.05) s x 1e-3 m\" (s = 1, 2.5, 5) and calls it the radius. \
         It also says that its linear starter holds 2000 particles in a band 0.35 / 0.85 / 1.7 m long and \
         \"10 particles thick\", placed without touching. Read as a radius, that band is 20 s mm thick and its \
         spheres would cover 2000 pi (s mm)^2 / (L x 20 s mm) = 0.90 of it: above the densest random packing \
         of disks (about 0.82-0.84) and near hexagonal packing (0.91), so the placement the paper states is \
         impossible with 5 % polydispersity. Read as a diameter (radius 0.5 s mm), the band is 10 s mm thick \
         and the spheres cover 0.45 of it, which random placement reaches. So the diameter reading is the only \
         one in which the paper's stated geometry is possible, and it is the reading of the presets without \
         suffix; the literal reading keeps its presets as `*-radius`, with a band 20 diameters thick (area \
         fraction 0.45; the paper's 10 cannot hold the spheres). The choice rests on the geometry alone, not on \
         which reading matches the paper's results; both are run and shown below.\n\n\
         | preset | reading | radius (mm) | spheres | starter | area fraction | alpha = F_g/(k a) | t_end (flow times) | integrator |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for p in PRESETS.iter().filter(|p| p.reading.is_some()) {
        let Ok(scene) = Scene::preset(p.name) else { continue };
        let a = scene.config.initial.radius;
        let (starter, phi) = scene.starter().unwrap_or_default();
        writeln!(
            md,
            "| `{}` | {} | {:.3} | {} | {starter} | {phi:.2} | {:.2e} | {:.0} | `{}` |",
            p.name,
            p.reading.map_or("", |r| r.name()),
            a * 1e3,
            scene.initial.len(),
            scene.physics.alpha(a),
            scene.t_end / scene.flow_time(),
            scene.integrator.name
        )
        .unwrap();
    }
    md.push_str(
        "\nIn units of the radius the two readings' starters differ only in the band thickness (20 against 40 \
         radii) and the disk radius (130 against 65 radii); the side view's triangle is 180 radii in both (the \
         paper gives no size). The readings also differ in alpha, by a factor 4.\n\n",
    );
    md
}
