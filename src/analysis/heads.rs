//! Heads at the front of a top-view avalanche, found from the local area
//! fraction (the paper's "dense part").
//!
//! The criterion, step by step:
//! 1. Area fraction phi on square cells of side [`CELL`] mean radii, each
//!    sphere's cross-section spread over the 3 x 3 cells around it
//!    ([`Grid::area_fraction`]). A cell is dense where phi >= [`DENSE`].
//! 2. The front profile: in each column of cells across the slope (fixed
//!    x), the lowest dense cell (most downslope) and, from it upslope, the
//!    unbroken run of dense cells: the dense layer at the front.
//! 3. Columns with a dense layer form runs across the slope; in each run the
//!    profile's tips (local minima of the front's y) that stand out from the
//!    clefts on either side by at least [`PROMINENCE`] mean radii are heads;
//!    a run with no such tip is one head. A cleft is the profile's highest
//!    point between two heads; a head spans the columns around its tip
//!    whose front lies below half the height of the lower cleft beside it
//!    (the whole run for a lone head).
//! 4. A head's width is its columns' extent across the slope, its thickness
//!    the longest dense layer along the slope among its columns, and its
//!    particle count the spheres whose centres lie in those layers.

use super::grid::Grid;

/// Cell side, in mean radii.
pub const CELL: f64 = 4.0;
/// Area fraction from which a cell is dense.
pub const DENSE: f64 = 0.25;
/// How far a tip must stand out downslope from the neighbouring clefts to
/// be a head of its own, in mean radii.
pub const PROMINENCE: f64 = 8.0;

/// One head of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Head {
    /// Across-slope centre and extent (m).
    pub x: f64,
    pub width: f64,
    /// Along-slope position of its tip (the most downslope dense cell's
    /// lower edge) and its thickness (m).
    pub tip_y: f64,
    pub thickness: f64,
    pub count: usize,
}

/// The heads of one top-view frame, ordered across the slope.
pub fn heads(position: &[[f64; 3]], radius: &[f64]) -> Vec<Head> {
    if position.is_empty() {
        return vec![];
    }
    let a = radius.iter().sum::<f64>() / radius.len() as f64;
    let pts: Vec<(f64, f64)> = position.iter().map(|p| (p[0], p[1])).collect();
    let g = Grid::area_fraction(&pts, radius, CELL * a);
    // Dense layer per column: (lowest dense row, rows in the unbroken run).
    let layer: Vec<Option<(usize, usize)>> = (0..g.nx)
        .map(|ix| {
            let lo = (0..g.ny).find(|&iy| g.at(ix, iy) >= DENSE)?;
            let len = (lo..g.ny).take_while(|&iy| g.at(ix, iy) >= DENSE).count();
            Some((lo, len))
        })
        .collect();
    let mut out = vec![];
    let mut ix = 0;
    while ix < g.nx {
        if layer[ix].is_none() {
            ix += 1;
            continue;
        }
        let start = ix;
        while ix < g.nx && layer[ix].is_some() {
            ix += 1;
        }
        let front: Vec<f64> = (start..ix).map(|k| layer[k].unwrap().0 as f64).collect();
        for (from, to) in split_at_clefts(&front, PROMINENCE / CELL) {
            out.push(measure(&g, &layer, &pts, start + from, start + to));
        }
    }
    out
}

/// Splits a front profile (row index per column; smaller is further
/// downslope) into heads: [from, to) column ranges. Tips are kept while the
/// clefts on both sides rise at least `prominence` rows above them.
fn split_at_clefts(front: &[f64], prominence: f64) -> Vec<(usize, usize)> {
    let n = front.len();
    // Candidate tips: the lowest column of each plateau that is a local minimum.
    let mut tips: Vec<usize> = (0..n)
        .filter(|&k| {
            (k == 0 || front[k - 1] > front[k]) && {
                let end = (k..n).take_while(|&j| front[j] == front[k]).last().unwrap();
                end + 1 == n || front[end + 1] > front[k]
            }
        })
        .collect();
    // Drop the least prominent tip until every tip stands out from the
    // highest point between it and each neighbouring tip.
    loop {
        let prom = |t: usize, tips: &[usize]| -> f64 {
            let pos = tips.iter().position(|&x| x == t).unwrap();
            let left = (pos > 0).then(|| front[tips[pos - 1]..=t].iter().cloned().fold(f64::MIN, f64::max));
            let right = tips
                .get(pos + 1)
                .map(|&u| front[t..=u].iter().cloned().fold(f64::MIN, f64::max));
            let cleft = match (left, right) {
                (Some(l), Some(r)) => l.min(r),
                (Some(c), None) | (None, Some(c)) => c,
                (None, None) => f64::INFINITY,
            };
            cleft - front[t]
        };
        let weakest = tips
            .iter()
            .map(|&t| (prom(t, &tips), t))
            .min_by(|p, q| p.0.total_cmp(&q.0).then(front[q.1].total_cmp(&front[p.1])));
        match weakest {
            Some((p, t)) if p < prominence && tips.len() > 1 => tips.retain(|&x| x != t),
            _ => break,
        }
    }
    // Each head: the columns around its tip whose front lies below half the
    // height of the lower cleft beside it (all of its run if it has none).
    let clefts: Vec<f64> = tips
        .windows(2)
        .map(|w| front[w[0]..=w[1]].iter().cloned().fold(f64::MIN, f64::max))
        .collect();
    tips.iter()
        .enumerate()
        .map(|(k, &t)| {
            let left = k.checked_sub(1).map(|j| clefts[j]);
            let right = clefts.get(k).copied();
            let cleft = left.into_iter().chain(right).fold(f64::INFINITY, f64::min);
            let level = front[t] + 0.5 * (cleft - front[t]);
            let from = (0..t).rev().take_while(|&j| front[j] <= level).last().unwrap_or(t);
            let to = (t..n).take_while(|&j| front[j] <= level).last().unwrap() + 1;
            (from, to)
        })
        .collect()
}

fn measure(g: &Grid, layer: &[Option<(usize, usize)>], pts: &[(f64, f64)], from: usize, to: usize) -> Head {
    let (mut tip, mut thick) = (usize::MAX, 0);
    for l in layer[from..to].iter().flatten() {
        tip = tip.min(l.0);
        thick = thick.max(l.1);
    }
    let count = pts
        .iter()
        .filter(|&&(x, y)| {
            g.cell(x, y).is_some_and(|(ix, iy)| {
                (from..to).contains(&ix) && layer[ix].is_some_and(|(lo, len)| (lo..lo + len).contains(&iy))
            })
        })
        .count();
    Head {
        x: g.x0 + 0.5 * (from + to) as f64 * g.h,
        width: (to - from) as f64 * g.h,
        tip_y: g.y0 + tip as f64 * g.h,
        thickness: thick as f64 * g.h,
        count,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clefts_split_prominent_tips_only() {
        // Two deep tips and a shallow dimple in the second.
        let front = [5.0, 3.0, 0.0, 3.0, 6.0, 2.0, 1.0, 1.5, 1.0, 4.0];
        assert_eq!(split_at_clefts(&front, 2.0), vec![(1, 4), (5, 9)]);
        assert_eq!(split_at_clefts(&front, 5.5), vec![(0, 10)]);
        assert_eq!(split_at_clefts(&[1.0, 1.0], 1.0), vec![(0, 2)]);
    }

    /// Spheres on a lattice forming two dense fingers joined upslope by a
    /// dense band: two heads, with the widths, thicknesses and counts the
    /// lattice implies.
    #[test]
    fn two_fingers_are_two_heads() {
        let a = 1e-3;
        let d = 2.2 * a;
        let mut pos = vec![];
        for ix in 0..60 {
            for iy in 0..40 {
                let (x, y) = (ix as f64 * d, iy as f64 * d);
                let finger = (5..20).contains(&ix) || (35..50).contains(&ix);
                if iy >= 20 || finger {
                    pos.push([x, y, 0.0]);
                }
            }
        }
        let heads = heads(&pos, &vec![a; pos.len()]);
        assert_eq!(heads.len(), 2, "{heads:?}");
        for h in &heads {
            // 15 lattice columns of 2.2 a, give or take the cells at the edge.
            assert!((h.width / (15.0 * d) - 1.0).abs() < 0.4, "{h:?}");
            assert!(h.thickness > 20.0 * d, "{h:?}");
            assert!(h.count > 15 * 20, "{h:?}");
        }
        assert!(heads[0].x < heads[1].x);
    }
}
