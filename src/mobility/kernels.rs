//! Pair mobility tensors, written as M_ij = A I + B r r (r = r_i - r_j, not
//! normalised), so that M_ij F = A F + B (r . F) r.
//!
//! All prefactors carry 1/mu; the caller multiplies by `1/mu` once.

use std::f64::consts::PI;

/// Coefficients (A, B) of the Rotne-Prager-Yamakawa tensor for unequal and
/// overlapping spheres (Zuk, Wajnryb, Mizerski, Szymczak, JFM 741 R5, 2014),
/// times mu. Positive semi-definite for every configuration.
#[inline(always)]
pub fn rpy(ai: f64, aj: f64, r2: f64) -> (f64, f64) {
    let reach = ai + aj;
    if r2 > reach * reach {
        far_field(ai, aj, r2)
    } else {
        let r = r2.sqrt();
        let diff = (ai - aj).abs();
        if r <= diff {
            // One sphere inside the other: they move as the larger one.
            (1.0 / (6.0 * PI * ai.max(aj)), 0.0)
        } else {
            let c = 1.0 / (6.0 * PI * ai * aj * 32.0 * r2 * r);
            let d2 = diff * diff;
            let q = d2 + 3.0 * r2;
            let a = c * (16.0 * r2 * r * reach - q * q);
            let b = c * 3.0 * (d2 - r2) * (d2 - r2) / r2;
            (a, b)
        }
    }
}

/// The paper's eq. (4), the far-field Rotne-Prager tensor, with a^2 replaced
/// by (a_i^2 + a_j^2)/2 for unequal spheres, at every distance (not positive
/// definite once spheres overlap).
#[inline(always)]
pub fn rp_paper(ai: f64, aj: f64, r2: f64) -> (f64, f64) {
    far_field(ai, aj, r2)
}

/// (1/(8 pi r)) [(1 + s/(3 r^2)) I + (1 - s/r^2) rr/r^2], s = a_i^2 + a_j^2.
#[inline(always)]
fn far_field(ai: f64, aj: f64, r2: f64) -> (f64, f64) {
    let inv_r2 = 1.0 / r2;
    let c = inv_r2.sqrt() / (8.0 * PI);
    let s = ai * ai + aj * aj;
    (c * (1.0 + s * inv_r2 / 3.0), c * inv_r2 * (1.0 - s * inv_r2))
}

/// The no-slip wall's image terms for unequal spheres, times mu: the
/// Faxen-corrected Blake tensor (1 + a_i^2/6 lap_i)(1 + a_j^2/6 lap_j) of the
/// image system of a point force, which for equal radii is Swan & Brady's
/// (Phys. Fluids 19, 113306, 2007) and at i = j the Rotne-Prager-Blake self
/// terms; derived in `docs/rpy-wall/derive.py`.
///
/// `rho` is the distance from sphere j's mirror image to sphere i,
/// `c` = e_z, the wall-normal component of that direction e, `zj` the height
/// of sphere j. The tensor is
/// (f1 I + f2 e e + f3 e z + f4 z e + f5 z z) / (8 pi rho), returned as
/// [f1 .. f5] / (8 pi rho).
#[inline(always)]
pub fn wall(ai: f64, aj: f64, rho: f64, c: f64, zj: f64) -> [f64; 5] {
    let inv = 1.0 / rho;
    let eta = zj * inv;
    let si = ai * ai * inv * inv;
    let sj = aj * aj * inv * inv;
    let sij = si * sj;
    let (c2, ce) = (c * c, c * eta);
    let third = 1.0 / 3.0;
    let f1 = -1.0 - 2.0 * ce
        + 2.0 * eta * eta
        + si * (2.0 * ce - third)
        + sj * (2.0 * c2 - 2.0 * ce - third)
        + sij * (2.0 - 10.0 * c2) * third;
    let f2 = -1.0 + 6.0 * ce - 6.0 * eta * eta
        + si * (1.0 - 10.0 * ce)
        + sj * (1.0 - 10.0 * c2 + 10.0 * ce)
        + sij * (70.0 * c2 - 10.0) * third;
    let f3 = 2.0 * eta * (1.0 - 6.0 * c2 + 6.0 * ce)
        + si * 2.0 * eta * (10.0 * c2 - 1.0)
        + sj * (20.0 * c2 * (c - eta) - 4.0 * c + 2.0 * eta)
        + sij * c * (40.0 - 140.0 * c2) * third;
    let f4 = 2.0 * eta * (1.0 + si - sj) - sij * 20.0 * c * third;
    let f5 = -4.0 * eta * eta - 8.0 * si * ce + sj * (8.0 * ce - 4.0 * c2) + sij * (20.0 * c2 - 8.0 / 3.0);
    let p = inv / (8.0 * PI);
    [p * f1, p * f2, p * f3, p * f4, p * f5]
}
