//! nadare's `rpy-wall` against Swan & Brady's closed form
//! (`reference/swan-brady`).

use super::{plane_of, velocities};
use crate::error::Result;
use crate::mobility::{DefaultFarField, MobilityKind};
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
    // Under `validate --far-field fmm` the velocities are as exact as the
    // accuracy asked for.
    let fmm = DefaultFarField::accuracy();
    Ok(Case {
        id: format!("swan-brady/{name}"),
        checks: format!(
            "rpy-wall velocities of {} equal spheres ({}) from 1.02 radii above the wall and 2.02 apart{}",
            v.rows.len(),
            plane.name(),
            fmm.map(|e| format!(", pair sum by fmm at accuracy {e:e}"))
                .unwrap_or_default()
        ),
        truth: "Swan & Brady, Phys. Fluids 19, 113306 (2007), closed form in reference/swan-brady".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(fmm.unwrap_or(0.0).max(1e-12)),
    })
}
