//! nadare's `rpy-wall` against Swan & Brady's closed form
//! (`reference/swan-brady`).

use super::{plane_of, velocities};
use crate::error::Result;
use crate::mobility::MobilityKind;
use crate::validation::{Bound, Case};
use std::path::Path;

pub const SWAN_BRADY_FILES: [&str; 2] = ["side-40", "3d-60"];

/// nadare's `rpy-wall` against Swan & Brady's equal-radius closed form
/// (transcribed in reference/swan-brady) on spheres near the wall and near
/// each other: the largest per-sphere |v - v_ref| / |v_ref|.
pub fn swan_brady_case(dir: &Path, name: &str) -> Result<Case> {
    let path = dir.join("swan-brady").join(format!("{name}.csv"));
    let plane = plane_of(name);
    let v = velocities(&path, plane, MobilityKind::RpyWall)?;
    let worst = v.worst_relative();
    Ok(Case {
        id: format!("swan-brady/{name}"),
        checks: format!(
            "rpy-wall velocities of {} equal spheres ({}) from 1.02 radii above the wall and 2.02 apart",
            v.rows.len(),
            plane.name()
        ),
        truth: "Swan & Brady, Phys. Fluids 19, 113306 (2007), closed form in reference/swan-brady".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(1e-12),
    })
}
