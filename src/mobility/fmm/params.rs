//! The fast far field's parameters per accuracy: expansion order and
//! opening angle from measured tables (free space and `rpy-wall`), and the
//! rungs past them that the frame check tightens to.

use super::{MobilityKind, Newton};

/// Expansion order, opening angle, leaf size, and the Newton steps of the
/// near sums' 1/r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub order: usize,
    pub theta: f64,
    pub leaf: usize,
    pub newton: Newton,
}

/// The least and greatest accuracy the parameter tables cover.
pub const ACCURACY_RANGE: (f64, f64) = (1e-10, 1e-2);

/// Per accuracy (relative 2-norm error of the pair sum): expansion order
/// and opening angle. Each row is the cheapest whose worst error over the
/// random, crowded and mixture configurations of 20000 spheres, with and
/// without a net force (the ignored test `calibrate` in
/// `tests/far_field.rs`, seed 7), was at most a third of the accuracy.
/// Forces without a net part (contact forces) are the hard case: their
/// monopoles cancel, and the same absolute error is a larger relative one.
/// The 3D rows were checked again after the M2L's harmonic reduction
/// (which sends more far boxes through expansions, see `direct_below`):
/// four rows whose worst error had crossed a third of the accuracy, or
/// sat on it, were moved to the next cheapest that holds.
const TABLE_2D: [(f64, usize, f64); 9] = [
    (1e-2, 4, 0.5),
    (1e-3, 7, 0.5),
    (1e-4, 8, 0.4),
    (1e-5, 10, 0.4),
    (1e-6, 9, 0.3),
    (1e-7, 11, 0.3),
    (1e-8, 13, 0.3),
    (1e-9, 14, 0.3),
    (1e-10, 16, 0.3),
];
const TABLE_3D: [(f64, usize, f64); 9] = [
    (1e-2, 7, 0.7),
    (1e-3, 8, 0.6),
    (1e-4, 9, 0.5),
    (1e-5, 8, 0.3),
    (1e-6, 9, 0.25),
    (1e-7, 9, 0.25),
    (1e-8, 10, 0.25),
    (1e-9, 12, 0.25),
    (1e-10, 13, 0.25),
];

/// `rpy-wall`'s rows: each the cheapest whose worst error over a pile
/// pressed onto the wall under its weight and clouds touching it, with and
/// without a net force, of 20000 spheres (the ignored test `calibrate` in
/// `tests/far_field_wall.rs`, seed 7), was at most half the accuracy. The
/// wall's fields cancel far from it (no slip), so the same truncation is a
/// larger relative error than in free space; a pile of contact forces alone
/// misses these rows by up to 5 times at 1e-3 and is met by the frame
/// check's tightening (see `Mobility::tighten`).
const TABLE_WALL_2D: [(f64, usize, f64); 9] = [
    (1e-2, 6, 0.6),
    (1e-3, 6, 0.4),
    (1e-4, 8, 0.4),
    (1e-5, 11, 0.4),
    (1e-6, 10, 0.3),
    (1e-7, 12, 0.3),
    (1e-8, 14, 0.3),
    (1e-9, 14, 0.25),
    (1e-10, 16, 0.25),
];
const TABLE_WALL_3D: [(f64, usize, f64); 9] = [
    (1e-2, 7, 0.6),
    (1e-3, 9, 0.6),
    (1e-4, 11, 0.5),
    (1e-5, 9, 0.3),
    (1e-6, 13, 0.4),
    (1e-7, 12, 0.3),
    (1e-8, 13, 0.25),
    (1e-9, 14, 0.25),
    (1e-10, 15, 0.25),
];

/// Orders past the tables' that tightening may reach.
const MAX_ORDER: usize = 20;

impl Params {
    /// The parameters for `accuracy` in a scene of `dims` packed
    /// coordinates: the tables' row for the largest accuracy at most the
    /// one asked for.
    pub fn for_accuracy(accuracy: f64, dims: usize) -> Params {
        Params::tightened(MobilityKind::Rpy, accuracy, dims, 0).expect("the first rung is a table's row")
    }

    /// The parameters `steps` rungs tighter than the table's row for
    /// `accuracy` (`rpy-wall` has its own tables): the tables' next rows,
    /// then two orders more per rung; `None` past order 20.
    pub fn tightened(kind: MobilityKind, accuracy: f64, dims: usize, steps: usize) -> Option<Params> {
        let table = match (kind, dims) {
            (MobilityKind::RpyWall, 2) => &TABLE_WALL_2D,
            (MobilityKind::RpyWall, _) => &TABLE_WALL_3D,
            (_, 2) => &TABLE_2D,
            _ => &TABLE_3D,
        };
        let first = table
            .iter()
            .position(|row| row.0 <= accuracy * (1.0 + 1e-9))
            .unwrap_or(table.len() - 1);
        let at = first + steps;
        let (_, order, theta) = table[at.min(table.len() - 1)];
        let order = order + 2 * at.saturating_sub(table.len() - 1);
        // One step errs by under 3e-8 per pair, a three-hundredth of 1e-5.
        let newton = if accuracy >= 1e-5 && steps == 0 {
            Newton::One
        } else {
            Newton::Two
        };
        (order <= MAX_ORDER).then_some(Params {
            order,
            theta,
            leaf: 64,
            newton,
        })
    }
}
