//! The height field of a 3D avalanche: how thick the layer flowing on the
//! slope is at each place of it.

use super::grid::Grid;

/// The layer's height above the slope (z = 0) on square cells of side `h`
/// over the slope's plane (x, y): the highest sphere top z + a whose
/// centre lies in the cell, NaN where no sphere does.
pub fn height_field(position: &[[f64; 3]], radius: &[f64], h: f64) -> Grid {
    let points: Vec<(f64, f64)> = position.iter().map(|p| (p[0], p[1])).collect();
    let mut g = Grid::covering(&points, h, 0.0);
    for (p, r) in position.iter().zip(radius) {
        if let Some((ix, iy)) = g.cell(p[0], p[1]) {
            let v = &mut g.values[iy * g.nx + ix];
            let top = p[2] + r;
            if v.is_nan() || top > *v {
                *v = top;
            }
        }
    }
    g
}

/// The layer's largest height and where it stands along the slope (y),
/// with the mean height over the cells it covers.
pub fn crest(g: &Grid) -> Option<(f64, f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    let (mut sum, mut n) = (0.0, 0usize);
    for iy in 0..g.ny {
        for ix in 0..g.nx {
            let v = g.at(ix, iy);
            if v.is_finite() {
                sum += v;
                n += 1;
                if best.is_none_or(|b| v > b.0) {
                    best = Some((v, g.centre(ix, iy).1));
                }
            }
        }
    }
    best.map(|(top, y)| (top, y, sum / n as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column of three spheres stacked on the slope stands 6 a high in
    /// its cell; a lone sphere beside it 2 a; empty cells are NaN; the
    /// crest is the column's.
    #[test]
    fn the_height_is_the_highest_sphere_top_in_each_cell() {
        let a = 1e-3;
        let position = [
            [0.0, 0.0, a],
            [0.0, 0.0, 3.0 * a],
            [0.0, 0.0, 5.0 * a],
            [0.0, 10.0 * a, a],
        ];
        let g = height_field(&position, &[a; 4], 4.0 * a);
        let at = |y: f64| {
            let (ix, iy) = g.cell(0.0, y).unwrap();
            g.at(ix, iy)
        };
        assert!((at(0.0) - 6.0 * a).abs() < 1e-15);
        assert!((at(10.0 * a) - 2.0 * a).abs() < 1e-15);
        assert!(g.values.iter().any(|v| v.is_nan()), "the gap between them is empty");
        let (top, y, mean) = crest(&g).unwrap();
        assert!((top - 6.0 * a).abs() < 1e-15 && y.abs() < 4.0 * a);
        assert!((mean - 4.0 * a).abs() < 1e-15, "{mean}");
    }
}
