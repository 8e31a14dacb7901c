//! The side view's pile: its outline, head, tail, stragglers and frontal
//! angle, measured from a density field rather than from single spheres
//! (a lone sphere left high behind the pile must not become the head).
//!
//! The measure, step by step (a = mean radius; y along the slope, downslope
//! is -y; z above the slope):
//! 1. Area fraction phi on square cells of side [`CELL`] a: each sphere's
//!    section (the disk of its radius in the plane of the centres) is
//!    rasterised onto the cells, then averaged over a square window of
//!    half-width [`SMOOTH`] a ([`Grid::area_fraction`]). The window is cut at the
//!    slope: cells below z = 0 are solid ground, not empty space, so a
//!    single layer of touching spheres on the slope reads about 0.5, a
//!    lone sphere on the slope about 0.2 and one above it 0.1.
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

use super::grid::Grid;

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

/// The smoothed area fraction over (y, z), the slope as its ground.
struct Field {
    y0: f64,
    h: f64,
    ny: usize,
    nz: usize,
    phi: Vec<f64>,
}

impl Field {
    fn at(&self, iy: usize, iz: usize) -> f64 {
        self.phi[iz * self.ny + iy]
    }

    fn build(yz: &[(f64, f64)], radius: &[f64], h: f64, window: usize) -> Field {
        let g = Grid::area_fraction(yz, radius, h, window, true);
        Field {
            y0: g.x0,
            h,
            ny: g.nx,
            nz: g.ny,
            phi: g.values,
        }
    }

    /// The outline height of each column: the top of the dense cells
    /// connected (through dense neighbours across a side) to a dense cell
    /// on the slope, where phi falls through `dense` above it; 0 in a
    /// column without such cells. Holes inside the pile do not cut it.
    fn outline(&self, dense: f64) -> Vec<f64> {
        let (ny, nz) = (self.ny, self.nz);
        let mut pile = vec![false; ny * nz];
        let mut stack: Vec<(usize, usize)> = (0..ny)
            .filter(|&iy| self.at(iy, 0) >= dense)
            .map(|iy| (iy, 0))
            .collect();
        while let Some((iy, iz)) = stack.pop() {
            if std::mem::replace(&mut pile[iz * ny + iy], true) {
                continue;
            }
            let near = [
                (iy.wrapping_sub(1), iz),
                (iy + 1, iz),
                (iy, iz.wrapping_sub(1)),
                (iy, iz + 1),
            ];
            for (jy, jz) in near {
                if jy < ny && jz < nz && !pile[jz * ny + jy] && self.at(jy, jz) >= dense {
                    stack.push((jy, jz));
                }
            }
        }
        (0..ny)
            .map(|iy| {
                let Some(top) = (0..nz).rev().find(|&iz| pile[iz * ny + iy]) else {
                    return 0.0;
                };
                let last = self.at(iy, top);
                let next = if top + 1 < nz { self.at(iy, top + 1) } else { 0.0 };
                (top as f64 + 0.5 + (last - dense) / (last - next)) * self.h
            })
            .collect()
    }

    fn centre(&self, iy: usize) -> f64 {
        self.y0 + (iy as f64 + 0.5) * self.h
    }
}

/// Maxima of `height` over [from, to) with their prominence, ends counting
/// as height 0: (column, prominence), downslope first.
fn peaks(height: &[f64], from: usize, to: usize) -> Vec<(usize, f64)> {
    let mut out = vec![];
    let mut j = from;
    while j < to {
        // A plateau [j, e) of equal heights, a maximum if both neighbours
        // are lower (the ends are 0).
        let e = (j..to).take_while(|&k| height[k] == height[j]).last().unwrap() + 1;
        let left = if j > from { height[j - 1] } else { 0.0 };
        let right = if e < to { height[e] } else { 0.0 };
        let hp = height[j];
        if hp > left && hp > right {
            // Lowest point on each side before a higher column (or the end).
            let base = |range: &mut dyn Iterator<Item = usize>| {
                let mut low = hp;
                for k in range {
                    if height[k] > hp {
                        return low;
                    }
                    low = low.min(height[k]);
                }
                0.0f64.min(low)
            };
            let l = base(&mut (from..j).rev());
            let r = base(&mut (e..to));
            out.push(((j + e - 1) / 2, hp - l.max(r)));
        }
        j = e;
    }
    out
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
    let f = Field::build(&yz, radius, c.cell * a, (c.smooth / c.cell).round() as usize);
    let height = f.outline(c.dense);
    let h = f.h;

    // Segments of the dense layer joined across short gaps; keep the one of
    // largest area.
    let gap = (c.gap / c.cell).round() as usize;
    let mut best: Option<(usize, usize, f64)> = None;
    let mut j = 0;
    while j < f.ny {
        if height[j] <= 0.0 {
            j += 1;
            continue;
        }
        let (start, mut end, mut area) = (j, j, 0.0);
        let mut k = j;
        while k < f.ny && k <= end + gap {
            if height[k] > 0.0 {
                end = k;
                area += height[k];
            }
            k += 1;
        }
        if best.is_none_or(|b| area > b.2) {
            best = Some((start, end + 1, area));
        }
        j = end + 1;
    }
    let (from, to, _) = best?;
    let front_y = f.y0 + from as f64 * h;
    let rear_y = f.y0 + to as f64 * h;
    let top = height[from..to].iter().cloned().fold(0.0, f64::max);

    let peaks = peaks(&height, from, to);
    let need = (c.prominence * a).max(c.prominence_share * top);
    let &(peak, prominence) = peaks
        .iter()
        .find(|p| p.1 >= need)
        .or_else(|| peaks.iter().max_by(|p, q| p.1.total_cmp(&q.1)))?;
    let hp = height[peak];
    let level = hp - 0.5 * prominence;
    let rear = (peak..to).find(|&k| height[k] <= level);
    let head_rear_y = match rear {
        // Where H crosses the level between column centres.
        Some(k) => f.centre(k - 1) + (height[k - 1] - level) / (height[k - 1] - height[k]) * h,
        None => rear_y,
    };

    // Which part each sphere is in: its centre's cell under the outline
    // (the pile), split at the head's rear edge.
    let parts: Vec<Part> = yz
        .iter()
        .map(|&(y, z)| {
            let iy = ((y - f.y0) / h).floor();
            let inside = iy >= from as f64 && iy < to as f64 && z <= height[iy as usize];
            match (inside, y < head_rear_y) {
                (false, _) => Part::Straggler,
                (true, true) => Part::Head,
                (true, false) => Part::Tail,
            }
        })
        .collect();
    let count = |p: Part| parts.iter().filter(|&&q| q == p).count();
    let tail_cols: Vec<f64> = (from..to)
        .filter(|&k| f.centre(k) > head_rear_y && height[k] > 0.0)
        .map(|k| height[k])
        .collect();

    // The front contour: for each height in the band, where the outline
    // first reaches it walking upslope from the front.
    let mut contour = vec![];
    let mut z = FIT_LOW * hp;
    while z <= FIT_HIGH * hp {
        if let Some(k) = (from..=peak).find(|&k| height[k] >= z) {
            let below = if k > from { height[k - 1] } else { 0.0 };
            contour.push((z, f.centre(k) - h + (z - below) / (height[k] - below) * h));
        }
        z += 0.5 * h;
    }
    let (fit_y0, fit_slope) = if contour.len() >= 3 {
        line_fit(&contour)
    } else {
        (f64::NAN, f64::NAN)
    };
    let head_y = f.centre(peak);
    Some(SideProfile {
        front_y,
        rear_y,
        head_y,
        head_height: hp,
        head_prominence: prominence,
        head_rear_y,
        head_length: head_rear_y - front_y,
        head_count: count(Part::Head),
        tail_length: rear_y - head_rear_y,
        tail_count: count(Part::Tail),
        tail_thickness: if tail_cols.is_empty() {
            0.0
        } else {
            tail_cols.iter().sum::<f64>() / tail_cols.len() as f64
        },
        stragglers: count(Part::Straggler),
        angle_fit_deg: 1f64.atan2(fit_slope).to_degrees(),
        angle_chord_deg: hp.atan2(head_y - front_y).to_degrees(),
        fit_y0,
        fit_slope,
        fit_z: (FIT_LOW * hp, FIT_HIGH * hp),
        outline: (from..to).map(|k| (f.centre(k), height[k])).collect(),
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
