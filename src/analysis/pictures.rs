//! Pictures of a run's frames with what the analysis found drawn on them,
//! so every number can be checked against what it measures.

use super::frames::{Frame, SideFrame};
use crate::error::Result;
use crate::measures::heads::{self, Head};
use crate::measures::side::{Part, SideProfile};
use crate::plots::render::{self, Disk, Line, Panel, Scale};
use std::path::Path;

/// Panels per figure.
const PANELS: usize = 6;
/// Pixels across.
const WIDTH: u32 = 1800;

/// Up to [`PANELS`] entries evenly spaced over `0..len`, first and last
/// included.
fn spaced(len: usize) -> Vec<usize> {
    let k = PANELS.min(len);
    let mut v: Vec<usize> = (0..k).map(|j| j * (len - 1) / (k - 1).max(1)).collect();
    v.dedup();
    v
}

/// The value a sphere's colour shows in the side view: its along-slope
/// velocity relative to the front, in U0 (negative: faster than the front).
fn relative_speed(f: &Frame, s: &SideFrame, i: usize, u0: f64) -> f64 {
    let v_front = if s.front_speed.is_finite() { -s.front_speed } else { 0.0 };
    (f.velocity[i][1] - v_front) / u0
}

/// A symmetric range that holds 98 % of `values`.
fn symmetric(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).map(f64::abs).collect();
    if v.is_empty() {
        return 1.0;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * 0.98) as usize].max(1e-12)
}

/// The side view's pile in the frame moving with its front (x = y -
/// front), at true aspect: `side-pile.png` whole, `side-head.png` around
/// the head, at up to six times. Drawn on the spheres: the outline, the
/// head (orange) and the tail (purple) as bars under the slope, the fitted
/// front line (green).
pub(crate) fn side_piles(out: &Path, frames: &[Frame], piles: &[SideFrame], u0: f64) -> Result<()> {
    if piles.is_empty() {
        return Ok(());
    }
    let chosen = chosen_piles(frames, piles);
    let a = chosen[0].0.radius.iter().sum::<f64>() / chosen[0].0.radius.len() as f64;
    let reach = chosen
        .iter()
        .map(|(f, s)| f.position.iter().map(|p| p[1]).fold(f64::MIN, f64::max) - s.pile.front_y)
        .fold(0.0, f64::max)
        + 5.0 * a;
    let top = chosen
        .iter()
        .flat_map(|(f, _)| f.position.iter().zip(&f.radius).map(|(p, r)| p[2] + r))
        .fold(0.0, f64::max)
        .min(reach / 3.0);
    let later = &chosen[1.min(chosen.len() - 1)..];
    let length = later.iter().map(|(_, s)| s.pile.head_length).fold(0.0, f64::max) + 60.0 * a;
    let height = later.iter().map(|(_, s)| s.pile.head_height).fold(0.0, f64::max) * 1.4;
    let piles: Vec<(Panel, Vec<f64>)> = chosen
        .iter()
        .map(|(f, s)| side_panel(f, s, (-10.0 * a, reach), (-4.0 * a, top), a, u0))
        .collect();
    let heads: Vec<(Panel, Vec<f64>)> = later
        .iter()
        .map(|(f, s)| side_panel(f, s, (-15.0 * a, length), (-4.0 * a, height), a, u0))
        .collect();
    // One colour range for both pictures of the run, so that a colour is
    // one speed in every panel of both; spanning the pile's spheres once
    // the pile flows (not the starter's, the first panel of the pile's
    // picture, nor the stragglers').
    let q = symmetric(piles.iter().skip(1).chain(&heads).flat_map(|p| p.1.iter().cloned()));
    draw_side(
        &out.join("side-pile.png"),
        "Side view in the frame moving with the front, true aspect",
        piles,
        q,
        a,
    )?;
    draw_side(
        &out.join("side-head.png"),
        "The head, in the frame moving with the front, true aspect",
        heads,
        q,
        a,
    )
}

/// Up to [`PANELS`] of the piles, evenly spaced, each with its frame.
fn chosen_piles<'a>(frames: &'a [Frame], piles: &'a [SideFrame]) -> Vec<(&'a Frame, &'a SideFrame)> {
    spaced(piles.len())
        .into_iter()
        .map(|k| {
            let s = &piles[k];
            let f = frames
                .iter()
                .find(|f| f.time == s.time)
                .expect("a pile comes from a frame");
            (f, s)
        })
        .collect()
}

/// A panel of frame `f`'s pile `s` over the window `x` by `y` (mean radius
/// `a`), and the values of the pile's spheres in the window.
fn side_panel(f: &Frame, s: &SideFrame, x: (f64, f64), y: (f64, f64), a: f64, u0: f64) -> (Panel, Vec<f64>) {
    let p = &s.pile;
    let fy = p.front_y;
    let all = (0..f.position.len()).map(|i| {
        let d = Disk {
            x: f.position[i][1] - fy,
            y: f.position[i][2],
            r: f.radius[i],
            value: relative_speed(f, s, i, u0),
        };
        (d, p.parts[i] != Part::Straggler)
    });
    let (inside, out): (Vec<(Disk, bool)>, Vec<_>) =
        all.partition(|(d, _)| (x.0..=x.1).contains(&d.x) && (y.0..=y.1).contains(&d.y));
    let values = inside.iter().filter(|(_, pile)| *pile).map(|(d, _)| d.value).collect();
    let disks = inside.into_iter().map(|(d, _)| d).collect();
    let panel = Panel {
        title: side_title(f, p, a, u0, out.len()),
        x,
        y,
        disks,
        lines: side_lines(p, a),
    };
    (panel, values)
}

/// What a side panel's title says of the pile `p`; `outside` spheres
/// fell outside its window.
fn side_title(f: &Frame, p: &SideProfile, a: f64, u0: f64, outside: usize) -> String {
    let flow = a / u0;
    let n = f.position.len() as f64;
    format!(
        "t = {:.1} a/U0: head {:.1} a high, {:.0} a long; tail {:.0} a ({:.0} % of spheres, {:.1} a thick); front {:.0} deg (fit), {:.0} deg (chord); {} stragglers{}",
        f.time / flow,
        p.head_height / a,
        p.head_length / a,
        p.tail_length / a,
        100.0 * p.tail_count as f64 / n,
        p.tail_thickness / a,
        p.angle_fit_deg,
        p.angle_chord_deg,
        p.stragglers,
        if outside > 0 {
            format!(" ({outside} outside the window)")
        } else {
            String::new()
        }
    )
}

/// The lines drawn over the pile `p`, in the frame moving with its front:
/// the outline, the head and the tail as bars under the slope, the chord
/// from the front to the head's top, the fitted front if there is one
/// (the two frontal angles the titles give).
fn side_lines(p: &SideProfile, a: f64) -> Vec<Line> {
    let fy = p.front_y;
    let bar = -2.0 * a;
    let mut lines = vec![
        Line {
            label: format!("outline (area fraction {})", crate::measures::side::DENSE),
            points: p.outline.iter().map(|&(yy, h)| (yy - fy, h)).collect(),
            colour: render::BLACK_LINE,
            width: 1,
        },
        Line {
            label: "head".into(),
            points: vec![(0.0, bar), (p.head_rear_y - fy, bar)],
            colour: render::ORANGE_LINE,
            width: 5,
        },
        Line {
            label: "tail".into(),
            points: vec![(p.head_rear_y - fy, bar), (p.rear_y - fy, bar)],
            colour: render::PURPLE_LINE,
            width: 5,
        },
    ];
    lines.push(Line {
        label: "front, chord to the head's top".into(),
        points: vec![(0.0, 0.0), (p.head_y - fy, p.head_height)],
        colour: render::GREY_LINE,
        width: 3,
    });
    if p.fit_slope.is_finite() {
        lines.push(Line {
            label: "front, line fit".into(),
            points: [p.fit_z.0, p.fit_z.1]
                .iter()
                .map(|&z| (p.fit_y0 + p.fit_slope * z - fy, z))
                .collect(),
            colour: render::GREEN_LINE,
            width: 3,
        });
    }
    lines
}

/// One figure of side panels, its colours spanning -q..q, its window cut
/// to the spheres it shows.
fn draw_side(path: &Path, title: &str, panels: Vec<(Panel, Vec<f64>)>, q: f64, a: f64) -> Result<()> {
    let scale = Scale {
        label: format!(
            "(v_y - v_front) / U0: blue ahead of the front's speed, red falling behind; the colours span \u{b1}{}, \
             98 % of the pile's spheres in this run's two pictures (side-pile and side-head), the rest in the end colours",
            significant(q)
        ),
        lo: -q,
        hi: q,
        diverging: true,
    };
    let mut panels: Vec<Panel> = panels.into_iter().map(|p| p.0).collect();
    fit_to_spheres(&mut panels, 3.0 * a);
    let labels = ("y - y_front (m), along the slope", "z (m)");
    render::spheres(path, title, WIDTH, &panels, &scale, labels)
}

/// `v` to three significant digits.
fn significant(v: f64) -> String {
    let decimals = (2.0 - v.abs().log10().floor()).max(0.0);
    if decimals.is_finite() {
        format!("{v:.*}", decimals as usize)
    } else {
        format!("{v}")
    }
}

/// The panels' common window cut at its far ends (along the slope behind
/// the front, and up) to `margin` past the spheres any panel holds, so
/// that a window chosen wider than the pile draws no empty band.
fn fit_to_spheres(panels: &mut [Panel], margin: f64) {
    let disks = panels.iter().flat_map(|p| &p.disks);
    let far = disks.fold((f64::MIN, f64::MIN), |m, d| (m.0.max(d.x + d.r), m.1.max(d.y + d.r)));
    if far.0 == f64::MIN {
        return;
    }
    for p in panels {
        p.x.1 = p.x.1.min(far.0 + margin).max(p.x.0 + margin);
        p.y.1 = p.y.1.min(far.1 + margin).max(p.y.0 + margin);
    }
}

/// A top-view frame's front region at true aspect (from the front to 30
/// radii behind the deepest head's dense layer), spheres coloured by their
/// downslope speed, and each detected head's measured dense layer outlined
/// cell by cell (each column's front and back along the slope, over the
/// column's width).
pub(crate) fn top_heads(path: &Path, f: &Frame, heads: &[Head], u0: f64) -> Result<()> {
    let a = f.radius.iter().sum::<f64>() / f.radius.len() as f64;
    let (mut x0, mut x1, mut y0) = (f64::MAX, f64::MIN, f64::MAX);
    for p in &f.position {
        (x0, x1, y0) = (x0.min(p[0]), x1.max(p[0]), y0.min(p[1]));
    }
    let deepest = heads
        .iter()
        .flat_map(|h| h.columns.iter().map(|c| c.2))
        .fold(y0 + 30.0 * a, f64::max);
    let y1 = deepest + 30.0 * a;
    let inside: Vec<usize> = (0..f.position.len()).filter(|&i| f.position[i][1] <= y1).collect();
    let speed: Vec<f64> = inside.iter().map(|&i| -f.velocity[i][1] / u0).collect();
    let (lo, hi) = speed
        .iter()
        .fold((f64::MAX, f64::MIN), |m, &v| (m.0.min(v), m.1.max(v)));
    let cell = heads::CELL * a;
    let label = format!("the heads' dense layers as measured, cell by cell ({})", heads.len());
    let lines = heads
        .iter()
        .flat_map(|h| cell_outline(&h.columns, cell))
        .map(|[p, q]| Line {
            label: label.clone(),
            points: vec![p, q],
            colour: render::BLACK_LINE,
            width: 2,
        })
        .collect();
    let apart: usize = heads.iter().map(|h| columns_apart(&h.columns)).sum();
    let outside = f.position.len() - inside.len();
    let panel = Panel {
        title: format!(
            "t = {:.1} a/U0, {} head{}; the front region, {} spheres further upslope not drawn{}",
            f.time * u0 / a,
            heads.len(),
            if heads.len() == 1 { "" } else { "s" },
            outside,
            if apart > 0 {
                format!(
                    "; {apart} of the heads' columns have a dense layer not joined to their head's tip (the cells \
                     drawn apart upslope: those columns' lowest dense cells, counted in their head)"
                )
            } else {
                String::new()
            }
        ),
        x: (x0 - 5.0 * a, x1 + 5.0 * a),
        y: (y0 - 5.0 * a, y1),
        disks: inside
            .iter()
            .zip(&speed)
            .map(|(&i, &v)| Disk {
                x: f.position[i][0],
                y: f.position[i][1],
                r: f.radius[i],
                value: v,
            })
            .collect(),
        lines,
    };
    render::spheres(
        path,
        "Top view, true aspect: the heads found",
        WIDTH,
        &[panel],
        &Scale {
            label: "downslope speed -v_y / U0".into(),
            lo,
            hi: if hi > lo { hi } else { lo + 1.0 },
            diverging: false,
        },
        ("x (m), across the slope", "y (m), downslope is down"),
    )
}

/// The outline of a head's measured dense layer: the boundary of its
/// columns' cells, each column `cell` wide from the front to the back of
/// its layer, as segments. Where a column's layer does not meet its
/// neighbour's, the two are outlined apart, so that a column whose lowest
/// dense cells lie far upslope shows as what it is, not as a spike joined
/// to the head.
fn cell_outline(columns: &[(f64, f64, f64)], cell: f64) -> Vec<[(f64, f64); 2]> {
    let half = 0.5 * cell;
    let mut out = vec![];
    for &(x, front, back) in columns {
        out.push([(x - half, front), (x + half, front)]);
        out.push([(x - half, back), (x + half, back)]);
    }
    // Up each column edge, where the cells on one side only are the
    // layer's: the outer edges whole, between columns what the two layers
    // do not share.
    let (Some(first), Some(last)) = (columns.first(), columns.last()) else {
        return out;
    };
    out.push([(first.0 - half, first.1), (first.0 - half, first.2)]);
    out.push([(last.0 + half, last.1), (last.0 + half, last.2)]);
    for w in columns.windows(2) {
        let (x, (f0, b0), (f1, b1)) = (w[0].0 + half, (w[0].1, w[0].2), (w[1].1, w[1].2));
        let parts = if b0 < f1 || b1 < f0 {
            [(f0, b0), (f1, b1)]
        } else {
            [(f0.min(f1), f0.max(f1)), (b0.min(b1), b0.max(b1))]
        };
        for (lo, hi) in parts {
            if hi > lo {
                out.push([(x, lo), (x, hi)]);
            }
        }
    }
    out
}

/// How many of a head's columns hold a dense layer not joined to its
/// tip's: beyond the first column, going out from the tip either way,
/// whose layer does not meet its neighbour's.
fn columns_apart(columns: &[(f64, f64, f64)]) -> usize {
    let meet = |a: &(f64, f64, f64), b: &(f64, f64, f64)| a.1 <= b.2 && b.1 <= a.2;
    let Some(tip) = (0..columns.len()).min_by(|&i, &j| columns[i].1.total_cmp(&columns[j].1)) else {
        return 0;
    };
    let mut from = tip;
    while from > 0 && meet(&columns[from - 1], &columns[from]) {
        from -= 1;
    }
    let mut to = tip + 1;
    while to < columns.len() && meet(&columns[to - 1], &columns[to]) {
        to += 1;
    }
    columns.len() - (to - from)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two columns whose layers meet and a third far upslope: the first
    /// two outlined as one staircase, the third as a box of its own, no
    /// segment across the gap between them.
    #[test]
    fn a_column_apart_is_outlined_apart() {
        let columns = [(0.5, 0.0, 4.0), (1.5, 1.0, 5.0), (2.5, 10.0, 11.0)];
        let segments = cell_outline(&columns, 1.0);
        // Three fronts and backs, the outer edges, two steps between the
        // first columns, both layers whole between the second and third.
        assert_eq!(segments.len(), 6 + 2 + 2 + 2);
        for [p, q] in &segments {
            let (lo, hi) = (p.1.min(q.1), p.1.max(q.1));
            assert!(hi <= 5.0 || lo >= 10.0, "{p:?} - {q:?} crosses the gap");
        }
        assert_eq!(columns_apart(&columns), 1);
        // Apart from the tip's: the second, though it meets the third.
        assert_eq!(columns_apart(&[(0.5, 0.0, 1.0), (1.5, 5.0, 6.0), (2.5, 5.5, 7.0)]), 2);
        assert_eq!(columns_apart(&columns[..2]), 0);
        assert_eq!(columns_apart(&[]), 0);
    }

    #[test]
    fn windows_fit_the_spheres() {
        let disk = |x, y| Disk {
            x,
            y,
            r: 1.0,
            value: 0.0,
        };
        let mut panels = vec![
            Panel {
                title: String::new(),
                x: (-10.0, 100.0),
                y: (-4.0, 80.0),
                disks: vec![disk(0.0, 1.0), disk(40.0, 20.0)],
                lines: vec![],
            },
            Panel {
                title: String::new(),
                x: (-10.0, 100.0),
                y: (-4.0, 80.0),
                disks: vec![disk(60.0, 5.0)],
                lines: vec![],
            },
        ];
        fit_to_spheres(&mut panels, 3.0);
        for p in &panels {
            assert_eq!((p.x, p.y), ((-10.0, 64.0), (-4.0, 24.0)));
        }
        assert_eq!(significant(19.2512), "19.3");
        assert_eq!(significant(0.04123), "0.0412");
        assert_eq!(significant(412.3), "412");
    }
}
