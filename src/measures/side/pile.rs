//! Steps 2 to 5 of the side view's measure, on the outline: the pile's
//! segment, its head, which part each sphere is in, the tail's thickness
//! and the front contour's line.

use super::field::Field;
use super::{line_fit, Criterion, Part, FIT_HIGH, FIT_LOW};

/// The pile: the outline H of every column of the field, and the segment
/// [from, to) of columns it spans.
pub(super) struct Pile<'a> {
    field: &'a Field,
    height: Vec<f64>,
    from: usize,
    to: usize,
}

/// The head on a pile's outline: its top's column, height and
/// prominence, and its rear edge (y).
pub(super) struct Head {
    pub peak: usize,
    pub height: f64,
    pub prominence: f64,
    pub rear_y: f64,
}

impl<'a> Pile<'a> {
    /// The field's segment of largest area (the integral of H), columns
    /// with H > 0 joined across gaps of at most `gap` columns (`None` if no
    /// column is dense).
    pub fn largest(field: &'a Field, dense: f64, gap: usize) -> Option<Pile<'a>> {
        let height = field.outline(dense);
        let mut best: Option<(usize, usize, f64)> = None;
        let mut j = 0;
        while j < height.len() {
            if height[j] <= 0.0 {
                j += 1;
                continue;
            }
            let (start, mut end, mut area) = (j, j, 0.0);
            let mut k = j;
            while k < height.len() && k <= end + gap {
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
        Some(Pile {
            field,
            height,
            from,
            to,
        })
    }

    /// The pile's downslope end (its front, on the slope).
    pub fn front_y(&self) -> f64 {
        self.field.y0 + self.from as f64 * self.field.h
    }

    /// The pile's upslope end.
    pub fn rear_y(&self) -> f64 {
        self.field.y0 + self.to as f64 * self.field.h
    }

    /// The outline: column centre and H, over the pile.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        (self.from..self.to)
            .map(|k| (self.field.centre(k), self.height[k]))
            .collect()
    }

    /// The most downslope maximum prominent enough for `c` (mean radius
    /// `a`), else the most prominent one; its rear edge where H has fallen
    /// by half its prominence.
    pub fn head(&self, c: &Criterion, a: f64) -> Option<Head> {
        let (height, h, to) = (&self.height, self.field.h, self.to);
        let top = height[self.from..to].iter().cloned().fold(0.0, f64::max);
        let peaks = peaks(height, self.from, to);
        let need = (c.prominence * a).max(c.prominence_share * top);
        let &(peak, prominence) = peaks
            .iter()
            .find(|p| p.1 >= need)
            .or_else(|| peaks.iter().max_by(|p, q| p.1.total_cmp(&q.1)))?;
        let hp = height[peak];
        let level = hp - 0.5 * prominence;
        let rear = (peak..to).find(|&k| height[k] <= level);
        let rear_y = match rear {
            // Where H crosses the level between column centres.
            Some(k) => self.field.centre(k - 1) + (height[k - 1] - level) / (height[k - 1] - height[k]) * h,
            None => self.rear_y(),
        };
        Some(Head {
            peak,
            height: hp,
            prominence,
            rear_y,
        })
    }

    /// Which part each sphere (centre at `yz`) is in: its centre's cell
    /// under the outline (the pile), split at the head's rear edge.
    pub fn parts(&self, yz: &[(f64, f64)], head_rear_y: f64) -> Vec<Part> {
        let (f, height) = (self.field, &self.height);
        yz.iter()
            .map(|&(y, z)| {
                let iy = ((y - f.y0) / f.h).floor();
                let inside = iy >= self.from as f64 && iy < self.to as f64 && z <= height[iy as usize];
                match (inside, y < head_rear_y) {
                    (false, _) => Part::Straggler,
                    (true, true) => Part::Head,
                    (true, false) => Part::Tail,
                }
            })
            .collect()
    }

    /// Mean H over the columns upslope of the head's rear edge (0 without
    /// a tail).
    pub fn tail_thickness(&self, head_rear_y: f64) -> f64 {
        let tail_cols: Vec<f64> = (self.from..self.to)
            .filter(|&k| self.field.centre(k) > head_rear_y && self.height[k] > 0.0)
            .map(|k| self.height[k])
            .collect();
        if tail_cols.is_empty() {
            0.0
        } else {
            tail_cols.iter().sum::<f64>() / tail_cols.len() as f64
        }
    }

    /// The front line y = y0 + slope z, (y0, slope), fitted to the front
    /// contour between [`FIT_LOW`] and [`FIT_HIGH`] of the head (top at
    /// column `peak`, `hp` high); NaN with fewer than 3 contour points.
    pub fn front_fit(&self, peak: usize, hp: f64) -> (f64, f64) {
        let (height, h, from) = (&self.height, self.field.h, self.from);
        // For each height in the band, where the outline first reaches it
        // walking upslope from the front.
        let mut contour = vec![];
        let mut z = FIT_LOW * hp;
        while z <= FIT_HIGH * hp {
            if let Some(k) = (from..=peak).find(|&k| height[k] >= z) {
                let below = if k > from { height[k - 1] } else { 0.0 };
                contour.push((z, self.field.centre(k) - h + (z - below) / (height[k] - below) * h));
            }
            z += 0.5 * h;
        }
        if contour.len() >= 3 {
            line_fit(&contour)
        } else {
            (f64::NAN, f64::NAN)
        }
    }
}

/// Maxima of `height` over [from, to) with their prominence, ends counting
/// as height 0: (column, prominence), downslope first.
pub(super) fn peaks(height: &[f64], from: usize, to: usize) -> Vec<(usize, f64)> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// On a given outline: the outline is each column's centre and height
    /// over the segment, and the head's rear edge is where H, linear
    /// between column centres, has fallen by half the head's prominence.
    #[test]
    fn the_heads_rear_edge_on_a_given_outline() {
        let field = Field::empty(0.0, 1.0);
        let pile = Pile {
            field: &field,
            height: vec![0.0, 2.0, 4.0, 3.5, 1.5, 1.0, 1.0, 1.0, 1.0, 0.0],
            from: 1,
            to: 9,
        };
        let outline = pile.outline();
        assert_eq!(outline.len(), 8);
        assert_eq!((outline[0], outline[7]), ((1.5, 2.0), (8.5, 1.0)));
        let c = Criterion {
            prominence: 0.0,
            prominence_share: 0.0,
            ..Criterion::default()
        };
        let head = pile.head(&c, 1.0).unwrap();
        assert_eq!((head.peak, head.height, head.prominence), (2, 4.0, 4.0));
        // H = 2 between (3.5, 3.5) and (4.5, 1.5): at y = 4.25.
        assert!((head.rear_y - 4.25).abs() < 1e-12, "{}", head.rear_y);
    }
}
