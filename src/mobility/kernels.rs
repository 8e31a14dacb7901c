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
