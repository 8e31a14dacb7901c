//! Heads at the front of a top-view avalanche, found from the local area
//! fraction (the paper's "dense part").
//!
//! The criterion, step by step (a = mean radius):
//! 1. Area fraction phi on square cells of side [`CELL`] a: each sphere's
//!    section rasterised onto the cells and averaged over a square window
//!    of half-width [`SMOOTH`] a ([`Grid::area_fraction`]), the same field
//!    as the side view's pile. A cell is dense where phi >= [`DENSE`]: a
//!    cluster of touching spheres is, a loose stream of spheres a few radii
//!    apart is not.
//! 2. The front profile: in each column of cells across the slope (fixed
//!    x), the lowest dense cell (most downslope) and, from it upslope, the
//!    unbroken run of dense cells: the dense layer at the front.
//! 3. Columns with a dense layer form runs across the slope; in each run the
//!    profile's tips (local minima of the front's y) that stand out from the
//!    clefts on either side by at least [`PROMINENCE`] mean radii are heads;
//!    a run with no such tip is one head. A cleft is the profile's highest
//!    point between two heads; a head spans the columns around its tip
//!    whose front lies below half the height of the lower cleft beside it
//!    (towards a run's end, where there is no cleft, up to the first step
//!    back of more than the prominence between neighbouring columns: the
//!    columns beyond are a finger's stem or the band's edge).
//! 4. A head's width is its columns' extent across the slope, its thickness
//!    the median of its columns' dense layers along the slope (a median, so
//!    that a stem or a rim one column wide does not set it), and its
//!    particle count the spheres whose centres lie in those layers. A head
//!    needs at least [`MIN_SPHERES`] spheres: a sliver of a few spheres that
//!    happen to touch is not a head, and its tip is dropped before the
//!    heads are spanned, so that it bounds no neighbour as a cleft.

use super::grid::Grid;

/// Cell side, in mean radii.
pub const CELL: f64 = 0.5;
/// Half-width of the smoothing window, in mean radii.
pub const SMOOTH: f64 = 2.5;
/// Area fraction from which a cell is dense.
pub const DENSE: f64 = 0.3;
/// How far a tip must stand out downslope from the neighbouring clefts to
/// be a head of its own, in mean radii.
pub const PROMINENCE: f64 = 8.0;
/// The fewest spheres a head holds.
pub const MIN_SPHERES: usize = 8;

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
    /// What was measured, column by column: the column's centre across the
    /// slope, and the front and back of its dense layer along it.
    pub columns: Vec<(f64, f64, f64)>,
}

/// The heads of one top-view frame, ordered across the slope.
pub fn heads(position: &[[f64; 3]], radius: &[f64]) -> Vec<Head> {
    if position.is_empty() {
        return vec![];
    }
    let a = radius.iter().sum::<f64>() / radius.len() as f64;
    let pts: Vec<(f64, f64)> = position.iter().map(|p| (p[0], p[1])).collect();
    let g = Grid::area_fraction(&pts, radius, CELL * a, (SMOOTH / CELL).round() as usize, false);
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
        let head = |from: usize, to: usize| measure(&g, &layer, &pts, start + from, start + to);
        out.extend(split_counted(&front, PROMINENCE / CELL, head, |h| h.count));
    }
    out
}

/// The heads of [`split_at_clefts`] (`head(from, to)` measures one) that
/// hold at least [`MIN_SPHERES`] spheres (`count`): a tip too small to be
/// a head is dropped before the heads are spanned, so that it bounds no
/// neighbour as a cleft would (its neighbour then ends by the open end's
/// rule).
fn split_counted<T>(
    front: &[f64],
    prominence: f64,
    head: impl Fn(usize, usize) -> T,
    count: impl Fn(&T) -> usize,
) -> Vec<T> {
    let mut tips = prominent_tips(front, prominence);
    loop {
        let mut heads: Vec<T> = spans(front, &tips, prominence)
            .into_iter()
            .map(|(from, to)| head(from, to))
            .collect();
        let smallest = (0..heads.len())
            .filter(|&k| count(&heads[k]) < MIN_SPHERES)
            .min_by_key(|&k| count(&heads[k]));
        match smallest {
            Some(k) if tips.len() > 1 => {
                tips.remove(k);
            }
            _ => {
                heads.retain(|h| count(h) >= MIN_SPHERES);
                return heads;
            }
        }
    }
}

/// Splits a front profile (row index per column; smaller is further
/// downslope) into heads: [from, to) column ranges. Tips are kept while the
/// clefts on both sides rise at least `prominence` rows above them.
#[cfg(test)]
fn split_at_clefts(front: &[f64], prominence: f64) -> Vec<(usize, usize)> {
    spans(front, &prominent_tips(front, prominence), prominence)
}

/// The profile's tips that stand out at least `prominence` rows from the
/// clefts beside them.
fn prominent_tips(front: &[f64], prominence: f64) -> Vec<usize> {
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
    tips
}

/// Each head of `tips`: the columns around its tip whose front lies below
/// half the height of the lower cleft beside it.
fn spans(front: &[f64], tips: &[usize], prominence: f64) -> Vec<(usize, usize)> {
    let n = front.len();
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
            // Towards a side with no cleft (the run's end) the head goes on
            // until the front jumps back by more than the prominence from
            // one column to the next: beyond such a step the run is the
            // stem of a finger or the band's edge, not the head's rounded
            // side.
            let step_ok = |j: usize, k: usize, open: bool| !open || (front[j] - front[k]).abs() <= prominence;
            let mut from = t;
            while from > 0 && front[from - 1] <= level && step_ok(from - 1, from, left.is_none()) {
                from -= 1;
            }
            let mut to = t + 1;
            while to < n && front[to] <= level && step_ok(to, to - 1, right.is_none()) {
                to += 1;
            }
            (from, to)
        })
        .collect()
}

fn measure(g: &Grid, layer: &[Option<(usize, usize)>], pts: &[(f64, f64)], from: usize, to: usize) -> Head {
    let tip = layer[from..to].iter().flatten().map(|l| l.0).min().unwrap_or(0);
    let mut lengths: Vec<usize> = layer[from..to].iter().flatten().map(|l| l.1).collect();
    lengths.sort_unstable();
    let thick = lengths.get(lengths.len() / 2).copied().unwrap_or(0);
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
        columns: (from..to)
            .filter_map(|ix| {
                let (lo, len) = layer[ix]?;
                Some((
                    g.x0 + (ix as f64 + 0.5) * g.h,
                    g.y0 + lo as f64 * g.h,
                    g.y0 + (lo + len) as f64 * g.h,
                ))
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 1e-3;

    /// A tip too small to be a head (no spheres) bounds no neighbour: the
    /// head beside it ends at the step back the open end's rule stops at
    /// (column 4, a step of 4 rows), not at half the height of the cleft
    /// to the small tip (15 rows, which takes column 4 in).
    #[test]
    fn a_tip_too_small_to_be_a_head_bounds_no_neighbour() {
        let front = [0.0, 0.0, 0.0, 2.0, 6.0, 30.0, 30.0, 30.0, 5.0, 30.0];
        let span = |from: usize, to: usize| (from, to);
        assert_eq!(split_counted(&front, 3.0, span, |_| 100), vec![(0, 5), (8, 9)]);
        let empty_tip = |&(from, to): &(usize, usize)| if (from..to).contains(&8) { 0 } else { 100 };
        assert_eq!(split_counted(&front, 3.0, span, empty_tip), vec![(0, 4)]);
        // A lone tip too small is no head.
        assert!(split_counted(&[0.0, 5.0], 3.0, span, |_| 0).is_empty());
    }

    #[test]
    fn clefts_split_prominent_tips_only() {
        // Two deep tips and a shallow dimple in the second.
        let front = [5.0, 3.0, 0.0, 3.0, 6.0, 2.0, 1.0, 1.5, 1.0, 4.0];
        // The first head's open side stops at a step back of more than the
        // prominence (0 -> 3 is 3: beyond 2, within 3).
        assert_eq!(split_at_clefts(&front, 2.0), vec![(2, 4), (5, 9)]);
        assert_eq!(split_at_clefts(&front, 3.0), vec![(1, 4), (5, 9)]);
        assert_eq!(split_at_clefts(&front, 5.5), vec![(0, 10)]);
        // A lone head whose run goes on up a finger's stem: the stem's
        // columns, 27 rows behind their neighbour, are not the head; a
        // rounded side that rises by smaller steps is.
        assert_eq!(split_at_clefts(&[2.0, 0.0, 1.0, 3.0, 30.0, 31.0], 4.0), vec![(0, 4)]);
        assert_eq!(
            split_at_clefts(&[12.0, 9.0, 5.0, 2.0, 0.0, 1.0, 3.0, 6.0, 9.0, 12.0], 4.0),
            vec![(0, 10)]
        );
        assert_eq!(split_at_clefts(&[1.0, 1.0], 1.0), vec![(0, 2)]);
    }

    /// Touching spheres on a hexagonal lattice (2 A apart across the slope,
    /// sqrt(3) A along it) wherever `inside(x, y)` holds, x and y in radii.
    fn lattice(nx: i32, ny: i32, inside: impl Fn(f64, f64) -> bool) -> Vec<[f64; 3]> {
        let mut pos = vec![];
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (2.0 * i as f64 + (j % 2) as f64, 3f64.sqrt() * j as f64);
                if inside(x, y) {
                    pos.push([x * A, y * A, 0.0]);
                }
            }
        }
        pos
    }

    fn find(pos: &[[f64; 3]]) -> Vec<Head> {
        heads(pos, &vec![A; pos.len()])
    }

    /// Spheres on a lattice forming two dense fingers joined upslope by a
    /// dense band: two heads, with the widths, thicknesses and counts the
    /// lattice implies.
    #[test]
    fn two_fingers_are_two_heads() {
        let d = 2.2 * A;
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
        let heads = find(&pos);
        assert_eq!(heads.len(), 2, "{heads:?}");
        for h in &heads {
            // 15 lattice columns of 2.2 a, give or take the smoothing at
            // the edges.
            assert!((h.width / (15.0 * d) - 1.0).abs() < 0.25, "{h:?}");
            assert!(h.thickness > 20.0 * d, "{h:?}");
            assert!(h.count > 15 * 20, "{h:?}");
        }
        assert!(heads[0].x < heads[1].x);
    }

    /// The diameter reading's fingers: compact blobs 10 A across (about 20
    /// touching spheres), 30 A apart, at the ends of loose streams of single
    /// spheres 4 A apart: one head per blob, 10 A wide; the streams are not
    /// dense.
    #[test]
    fn separate_fingers_ten_radii_wide() {
        let mut pos = vec![];
        for k in 0..6 {
            let cx = 15.0 + 30.0 * k as f64;
            let tip = 5.0 * (k % 3) as f64;
            pos.extend(lattice(120, 12, |x, y| {
                (x - cx).powi(2) + (y - tip - 5.0).powi(2) <= 16.0
            }));
            for s in 0..12 {
                pos.push([cx * A, (tip + 12.0 + 4.0 * s as f64) * A, 0.0]);
            }
        }
        let heads = find(&pos);
        assert_eq!(heads.len(), 6, "{heads:?}");
        for (k, h) in heads.iter().enumerate() {
            assert!((h.x / A - (15.0 + 30.0 * k as f64)).abs() < 1.0, "{h:?}");
            assert!((h.width / A - 10.0).abs() < 3.0, "width {} a", h.width / A);
            // The blob's lowest spheres sit 1 A above its tip row, their
            // edge at the tip: the dense front lies within a radius of it
            // (measured 0.27 to 0.73 A).
            let tip = 5.0 * (k % 3) as f64;
            assert!(
                (h.tip_y / A - tip).abs() < 1.0,
                "tip at {} a, blob's edge at {tip} a",
                h.tip_y / A
            );
            assert!((12..=24).contains(&h.count), "{} spheres", h.count);
        }
    }

    /// A blob 16 A across and 8 A along the slope with a stem of touching
    /// spheres 4 A wide running 40 A upslope from its middle: the head's
    /// thickness is the blob's, not the stem's.
    #[test]
    fn a_stem_does_not_set_the_thickness() {
        let pos = lattice(40, 60, |x, y| {
            let blob = (x - 20.0).abs() <= 8.0 && y <= 8.0;
            let stem = (x - 20.0).abs() <= 2.0 && y <= 48.0;
            blob || stem
        });
        let heads = find(&pos);
        assert_eq!(heads.len(), 1, "{heads:?}");
        let t = heads[0].thickness / A;
        assert!((6.0..14.0).contains(&t), "thickness {t} a");
    }

    /// A band whose lagging end has frayed into a sliver of 3 touching
    /// spheres off to the side: the band is a head, the sliver is not.
    #[test]
    fn a_sliver_of_three_spheres_is_not_a_head() {
        let mut pos = lattice(60, 20, |x, _| x < 100.0);
        let heads = find(&pos);
        assert_eq!(heads.len(), 1, "{heads:?}");
        for k in 0..3 {
            pos.push([(120.0 + 2.0 * k as f64) * A, 10.0 * A, 0.0]);
        }
        let with = find(&pos);
        assert_eq!(with.len(), 1, "{with:?}");
        assert_eq!(with[0].count, heads[0].count);
        assert!((with[0].width - heads[0].width).abs() < 1e-12);
        // A tight clump of five touching spheres is dense but too small.
        let mut five = pos.clone();
        five.extend(lattice(80, 2, |x, _| (140.0..145.0).contains(&x)));
        assert_eq!(five.len(), pos.len() + 5);
        assert_eq!(find(&five).len(), 1, "five spheres made a head");
        // A clump of a dozen is a head of its own.
        pos.extend(lattice(80, 8, |x, y| (140.0..148.0).contains(&x) && y > 0.5 && y < 6.0));
        let n = pos.len() - heads[0].count - 3;
        assert!(n >= MIN_SPHERES, "{n}");
        assert_eq!(find(&pos).len(), 2);
    }

    /// Two fingers that touch at the root (a V whose cleft is 20 A deep) are
    /// two heads; the same V with a cleft of 11 A (just more than the 8 A
    /// prominence) is two, one of 5 A is one. Literal depths, so that a
    /// changed prominence fails here.
    #[test]
    fn fingers_touching_at_the_root() {
        let v = |depth: f64| {
            // Tips at x = 25 and 75 A, the cleft between them at 50 A.
            lattice(50, 60, move |x, y| {
                let front = depth * ((x - 50.0).abs() - 25.0).abs() / 25.0;
                y >= front && (x - 50.0).abs() < 40.0
            })
        };
        assert_eq!(find(&v(20.0)).len(), 2);
        assert_eq!(find(&v(11.0)).len(), 2, "a cleft 11 a deep");
        assert_eq!(find(&v(5.0)).len(), 1, "a cleft 5 a deep");
    }

    /// The dense threshold: a square lattice of spheres 2.75 A apart (two
    /// periods to the smoothing window, so its field is uniform) reads
    /// area fraction 0.415 and is dense; the same lattice with every other
    /// sphere removed (a checkerboard) reads 0.208 and is not.
    #[test]
    fn dense_between_a_lattice_and_its_checkerboard() {
        let block = |keep: &dyn Fn(usize, usize) -> bool| -> Vec<[f64; 3]> {
            let d = 2.75 * A;
            (0..40)
                .flat_map(|i| (0..40).map(move |j| (i, j)))
                .filter(|&(i, j)| keep(i, j))
                .map(|(i, j)| [i as f64 * d, j as f64 * d, 0.0])
                .collect()
        };
        assert_eq!(find(&block(&|_, _| true)).len(), 1);
        assert!(find(&block(&|i, j| (i + j) % 2 == 0)).is_empty());
    }
}
