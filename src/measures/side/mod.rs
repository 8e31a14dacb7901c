//! The side view's pile: its outline, head, tail, stragglers and frontal
//! angle, measured from a density field rather than from single spheres
//! (a lone sphere left high behind the pile must not become the head).
//!
//! The measure, step by step (a = mean radius; y along the slope, downslope
//! is -y; z above the slope):
//! 1. Area fraction phi on square cells of side [`CELL`] a: each sphere's
//!    section (the disk of its radius in the plane of the centres) is
//!    rasterised onto the cells, then averaged over a square window of
//!    half-width [`SMOOTH`] a
//!    ([`Grid::area_fraction`](super::grid::Grid::area_fraction)). The
//!    window is cut at the slope: cells below z = 0 are solid ground, not
//!    empty space, so a single layer of touching spheres on the slope reads
//!    about 0.5, a lone sphere on the slope about 0.2 and one above it 0.1.
//! 2. The dense layer: the cells with phi >= [`DENSE`] connected, through
//!    dense cells that share a side, to a dense cell on the slope; the
//!    outline H(y) is where phi falls through [`DENSE`] above the highest
//!    of them in each column (interpolated between cell centres), 0 where a
//!    column has none. Columns with H > 0
//!    joined across gaps of at most [`GAP`] a form segments; the pile is
//!    the segment of largest area (the integral of H).
//! 3. The head: the most downslope maximum of H whose topographic
//!    prominence (its height above the higher of the lowest points between
//!    it and the nearest higher maximum, or the pile's end, on each side) is
//!    at least [`PROMINENCE`] a and at least [`PROMINENCE_SHARE`] of the
//!    pile's greatest height. It runs from the pile's front to its rear
//!    edge, the first point upslope of its top where H has fallen by half
//!    its prominence.
//! 4. The tail: from the head's rear edge to the pile's rear end (length,
//!    spheres, mean thickness). Spheres whose centres lie outside the pile
//!    (above the outline, or in other segments) are stragglers.
//! 5. The frontal angle against the slope, two definitions: `fit`, a
//!    least-squares line y(z) through the front contour (where the outline
//!    first reaches each height, walking upslope from the front) between
//!    [`FIT_LOW`] and [`FIT_HIGH`] of the head height; `chord`, the line from
//!    the pile's front on the slope to the head's top.

mod field;
mod pile;

use field::Field;
use pile::Pile;

/// Cell side, in mean radii.
pub const CELL: f64 = 0.5;
/// Half-width of the smoothing window, in mean radii.
pub const SMOOTH: f64 = 2.5;
/// Area fraction from which a cell belongs to the pile.
pub const DENSE: f64 = 0.3;
/// Longest gap in the dense layer that still joins two parts of the pile,
/// in mean radii.
pub const GAP: f64 = 8.0;
/// Least prominence of the head, in mean radii...
pub const PROMINENCE: f64 = 4.0;
/// ...and as a share of the pile's greatest height.
pub const PROMINENCE_SHARE: f64 = 0.25;
/// The band of the front contour the `fit` angle uses, as shares of the
/// head height.
pub const FIT_LOW: f64 = 0.15;
pub const FIT_HIGH: f64 = 0.6;

/// Where a sphere is, after [`profile`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Head,
    Tail,
    Straggler,
}

/// The pile of one side-view frame. Lengths in m, along-slope positions as
/// y, angles in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct SideProfile {
    /// The pile's downslope end (its front, on the slope) and upslope end.
    pub front_y: f64,
    pub rear_y: f64,
    /// The head's top: where along the slope, its height and prominence.
    pub head_y: f64,
    pub head_height: f64,
    pub head_prominence: f64,
    /// The head's rear edge, and its length from the front.
    pub head_rear_y: f64,
    pub head_length: f64,
    pub head_count: usize,
    /// From the head's rear edge to the pile's rear end.
    pub tail_length: f64,
    pub tail_count: usize,
    /// Mean outline height over the tail's columns (0 without a tail).
    pub tail_thickness: f64,
    pub stragglers: usize,
    /// Frontal angle by the line fit (NaN if the front contour has fewer
    /// than 3 points in the band) and by the chord.
    pub angle_fit_deg: f64,
    pub angle_chord_deg: f64,
    /// The fitted front line y = fit_y0 + fit_slope z, over z in fit_z.
    pub fit_y0: f64,
    pub fit_slope: f64,
    pub fit_z: (f64, f64),
    /// The outline: column centre and H, over the pile.
    pub outline: Vec<(f64, f64)>,
    /// Each sphere's part.
    pub parts: Vec<Part>,
}

/// The settings of the measure (the constants above by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criterion {
    pub cell: f64,
    pub smooth: f64,
    pub dense: f64,
    pub gap: f64,
    pub prominence: f64,
    pub prominence_share: f64,
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion {
            cell: CELL,
            smooth: SMOOTH,
            dense: DENSE,
            gap: GAP,
            prominence: PROMINENCE,
            prominence_share: PROMINENCE_SHARE,
        }
    }
}

/// The pile, head, tail and frontal angle of one side-view frame (`None`
/// if no part of it is dense).
pub fn profile(position: &[[f64; 3]], radius: &[f64]) -> Option<SideProfile> {
    profile_with(&Criterion::default(), position, radius)
}

/// [`profile`] with other settings.
pub fn profile_with(c: &Criterion, position: &[[f64; 3]], radius: &[f64]) -> Option<SideProfile> {
    if position.is_empty() {
        return None;
    }
    let a = radius.iter().sum::<f64>() / radius.len() as f64;
    let yz: Vec<(f64, f64)> = position.iter().map(|p| (p[1], p[2])).collect();
    let field = Field::build(&yz, radius, c.cell * a, (c.smooth / c.cell).round() as usize);
    let pile = Pile::largest(&field, c.dense, (c.gap / c.cell).round() as usize)?;
    let head = pile.head(c, a)?;
    let parts = pile.parts(&yz, head.rear_y);
    let count = |p: Part| parts.iter().filter(|&&q| q == p).count();
    let (fit_y0, fit_slope) = pile.front_fit(head.peak, head.height);
    let (front_y, rear_y, head_y) = (pile.front_y(), pile.rear_y(), field.centre(head.peak));
    Some(SideProfile {
        front_y,
        rear_y,
        head_y,
        head_height: head.height,
        head_prominence: head.prominence,
        head_rear_y: head.rear_y,
        head_length: head.rear_y - front_y,
        head_count: count(Part::Head),
        tail_length: rear_y - head.rear_y,
        tail_count: count(Part::Tail),
        tail_thickness: pile.tail_thickness(head.rear_y),
        stragglers: count(Part::Straggler),
        angle_fit_deg: 1f64.atan2(fit_slope).to_degrees(),
        angle_chord_deg: head.height.atan2(head_y - front_y).to_degrees(),
        fit_y0,
        fit_slope,
        fit_z: (FIT_LOW * head.height, FIT_HIGH * head.height),
        outline: pile.outline(),
        parts,
    })
}

/// Least-squares y = c + m x through (x, y) points: (c, m).
pub fn line_fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let m = sxy / sxx;
    (my - m * mx, m)
}

#[cfg(test)]
mod tests;
