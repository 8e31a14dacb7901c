//! nadare's `rpy` and `rpy-wall` products against pystokes
//! (`reference/pystokes`).

use super::{plane_of, velocities, Velocities};
use crate::error::Result;
use crate::mobility::{DefaultFarField, MobilityKind};
use crate::validation::{Bound, Case};
use std::path::Path;

pub const PYSTOKES_FILES: [&str; 4] = ["top-50", "top-500", "3d-50", "3d-500"];

/// The wall cases: each file `wall-NAME.csv` has a twin `wall-NAME-small.csv`
/// on the same centres at a tenth of the radius.
pub const PYSTOKES_WALL_FILES: [&str; 3] = ["side-50", "3d-50", "3d-300"];

/// nadare's `rpy` product against pystokes' `mobilityTT` for the forces in
/// the file: the largest per-sphere |v - v_ref| / |v_ref|.
pub fn pystokes_case(dir: &Path, name: &str) -> Result<Case> {
    let path = dir.join("pystokes").join(format!("{name}.csv"));
    let plane = plane_of(name);
    let v = velocities(&path, plane, MobilityKind::Rpy)?;
    let (n, worst) = (v.rows.len(), v.worst_relative());
    // Under `validate --far-field fmm` the velocities are as exact as the
    // accuracy asked for.
    let fmm = DefaultFarField::accuracy();
    Ok(Case {
        id: format!("pystokes/{name}"),
        checks: format!(
            "RPY velocities of {n} equal separated spheres ({}) for random forces{}",
            plane.name(),
            fmm.map(|e| format!(", pair sum by fmm at accuracy {e:e}"))
                .unwrap_or_default()
        ),
        truth: "pystokes 2.3.2, pystokes.unbounded.Rbm.mobilityTT, reference/pystokes".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(fmm.unwrap_or(0.0).max(1e-10)),
    })
}

/// The Rotne-Prager-Blake self mobility of a sphere at height h, times
/// 6 pi mu a: (parallel, normal).
pub fn rpb_self(a: f64, h: f64) -> (f64, f64) {
    let x = a / h;
    (
        1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - x.powi(5) / 16.0,
        1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0 - x.powi(5) / 8.0,
    )
}

/// |v_ours - v_ref| over |v_ref - v_self| (2-norms over all spheres): the
/// pair part's relative difference, since both sides' self terms are the
/// Rotne-Prager-Blake ones.
fn pair_difference(v: &Velocities) -> f64 {
    let mu = crate::physics::Physics::default().viscosity;
    let (mut diff, mut pair) = (0.0, 0.0);
    for (r, got) in v.rows.iter().zip(&v.ours) {
        let (par, nor) = rpb_self(r[3], r[2]);
        let drag = 6.0 * std::f64::consts::PI * mu * r[3];
        let own = [par * r[4] / drag, par * r[5] / drag, nor * r[6] / drag];
        for d in 0..3 {
            diff += (got[d] - r[7 + d]).powi(2);
            pair += (r[7 + d] - own[d]).powi(2);
        }
    }
    (diff / pair).sqrt()
}

/// nadare's `rpy-wall` against pystokes' `wallBounded` on separated spheres
/// above the wall. The two write the finite-size image terms differently
/// (pystokes' are not symmetric, M_ij != M_ji^T; Swan & Brady's are), so the
/// cases check what must agree: the point-force (Blake) part, by the
/// difference shrinking as a^2 when the radius is cut tenfold on the same
/// centres, and bound the finite-size difference itself.
pub fn pystokes_wall_cases(dir: &Path, name: &str) -> Result<[Case; 2]> {
    let plane = plane_of(name);
    let file = |tag: &str| dir.join("pystokes").join(format!("wall-{name}{tag}.csv"));
    let full = velocities(&file(""), plane, MobilityKind::RpyWall)?;
    let small = velocities(&file("-small"), plane, MobilityKind::RpyWall)?;
    let (d_full, d_small) = (pair_difference(&full), pair_difference(&small));
    let n = full.rows.len();
    let truth = "pystokes 2.3.2, pystokes.wallBounded.Rbm.mobilityTT, reference/pystokes";
    Ok([
        Case {
            id: format!("pystokes/wall-{name}"),
            checks: format!(
                "rpy-wall pair velocities of {n} equal separated spheres ({}) above the wall: relative difference (finite-size image terms written differently)",
                full.plane.name()
            ),
            truth: truth.into(),
            measured: d_full,
            unit: "relative",
            bound: Bound::AtMost(0.02),
        },
        Case {
            id: format!("pystokes/wall-{name}-blake"),
            checks: "the same difference at a tenth of the radius over that at the full radius (a^2 scaling: 0.01, so the point-force Blake parts agree)".into(),
            truth: truth.into(),
            measured: d_small / d_full,
            unit: "ratio",
            bound: Bound::Within {
                target: 0.01,
                tolerance: 0.003,
            },
        },
    ])
}
