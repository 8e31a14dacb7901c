//! Square-cell grids over two coordinates of the spheres: cell means of a
//! value (velocity maps), smoothed area fractions (the head and pile
//! criteria), and finite differences on them (vorticity).

/// Values on cells of side `h`; cell (ix, iy) covers
/// [x0 + ix h, x0 + (ix + 1) h) x [y0 + iy h, y0 + (iy + 1) h). Cells with
/// no data are NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub x0: f64,
    pub y0: f64,
    pub h: f64,
    pub nx: usize,
    pub ny: usize,
    pub values: Vec<f64>,
}

impl Grid {
    /// An empty (all NaN) grid covering `points` with a margin of `margin`.
    pub fn covering(points: &[(f64, f64)], h: f64, margin: f64) -> Grid {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in points {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if points.is_empty() {
            (x0, x1, y0, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (x0, y0) = (x0 - margin, y0 - margin);
        let nx = (((x1 + margin - x0) / h).floor() as usize + 1).max(1);
        let ny = (((y1 + margin - y0) / h).floor() as usize + 1).max(1);
        Grid {
            x0,
            y0,
            h,
            nx,
            ny,
            values: vec![f64::NAN; nx * ny],
        }
    }

    pub fn cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let ix = ((x - self.x0) / self.h).floor();
        let iy = ((y - self.y0) / self.h).floor();
        (ix >= 0.0 && iy >= 0.0 && (ix as usize) < self.nx && (iy as usize) < self.ny)
            .then_some((ix as usize, iy as usize))
    }

    pub fn at(&self, ix: usize, iy: usize) -> f64 {
        self.values[iy * self.nx + ix]
    }

    /// Centre of a cell.
    pub fn centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        (
            self.x0 + (ix as f64 + 0.5) * self.h,
            self.y0 + (iy as f64 + 0.5) * self.h,
        )
    }

    /// The mean of `values` over the points in each cell (NaN where none).
    pub fn mean_of(points: &[(f64, f64)], values: &[f64], h: f64) -> Grid {
        let mut g = Grid::covering(points, h, 0.0);
        let mut sum = vec![0.0; g.values.len()];
        let mut count = vec![0usize; g.values.len()];
        for (&(x, y), v) in points.iter().zip(values) {
            if let Some((ix, iy)) = g.cell(x, y) {
                sum[iy * g.nx + ix] += v;
                count[iy * g.nx + ix] += 1;
            }
        }
        for ((out, s), c) in g.values.iter_mut().zip(&sum).zip(&count) {
            *out = if *c > 0 { s / *c as f64 } else { f64::NAN };
        }
        g
    }

    /// The smoothed area fraction of spheres (section disks of `radius`
    /// centred at `points`): each disk rasterised onto cells of side `h` (4 x
    /// 4 samples per cell), then averaged over the square window of
    /// (2 `window` + 1)^2 cells around each cell. With `ground`, the grid
    /// starts at the second coordinate 0 and the window stops there: below
    /// it is solid ground, not empty space (the side view's slope).
    /// Elsewhere the margin holds empty space and counts as zero.
    pub fn area_fraction(points: &[(f64, f64)], radius: &[f64], h: f64, window: usize, ground: bool) -> Grid {
        const SAMPLES: usize = 4;
        let margin = (window + 2) as f64 * h;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (&(x, y), &a) in points.iter().zip(radius) {
            (x0, x1, y0, y1) = (x0.min(x - a), x1.max(x + a), y0.min(y - a), y1.max(y + a));
        }
        if points.is_empty() {
            (x0, x1, y0, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (x0, y0) = (x0 - margin, if ground { 0.0 } else { y0 - margin });
        let nx = ((x1 + margin - x0) / h).ceil() as usize + 1;
        let ny = ((y1 + margin - y0) / h).ceil() as usize + 1;
        let mut raw = vec![0.0; nx * ny];
        let step = h / SAMPLES as f64;
        let weight = 1.0 / (SAMPLES * SAMPLES) as f64;
        for (&(x, y), &a) in points.iter().zip(radius) {
            let cell = |v: f64, o: f64| ((v - o) / h).floor().max(0.0) as usize;
            for iy in cell(y - a, y0)..=cell(y + a, y0).min(ny - 1) {
                for ix in cell(x - a, x0)..=cell(x + a, x0).min(nx - 1) {
                    let mut hits = 0;
                    for sy in 0..SAMPLES {
                        let py = y0 + iy as f64 * h + (sy as f64 + 0.5) * step - y;
                        for sx in 0..SAMPLES {
                            let px = x0 + ix as f64 * h + (sx as f64 + 0.5) * step - x;
                            hits += usize::from(px * px + py * py <= a * a);
                        }
                    }
                    raw[iy * nx + ix] += hits as f64 * weight;
                }
            }
        }
        // Box average by a summed-area table.
        let mut sum = vec![0.0; (nx + 1) * (ny + 1)];
        for iy in 0..ny {
            for ix in 0..nx {
                sum[(iy + 1) * (nx + 1) + ix + 1] =
                    raw[iy * nx + ix] + sum[iy * (nx + 1) + ix + 1] + sum[(iy + 1) * (nx + 1) + ix]
                        - sum[iy * (nx + 1) + ix];
            }
        }
        let side = (2 * window + 1) as f64;
        let mut values = vec![0.0; nx * ny];
        for iy in 0..ny {
            let (b0, b1) = (iy.saturating_sub(window), (iy + window + 1).min(ny));
            let rows = if ground { (iy + window + 1 - b0) as f64 } else { side };
            for ix in 0..nx {
                let (a0, a1) = (ix.saturating_sub(window), (ix + window + 1).min(nx));
                let s = sum[b1 * (nx + 1) + a1] - sum[b0 * (nx + 1) + a1] - sum[b1 * (nx + 1) + a0]
                    + sum[b0 * (nx + 1) + a0];
                values[iy * nx + ix] = s / (rows * side);
            }
        }
        Grid {
            x0,
            y0,
            h,
            nx,
            ny,
            values,
        }
    }

    /// dv/dx - du/dy of the velocity grids `u`, `v` (same layout) by
    /// central differences; NaN where a neighbour is missing.
    pub fn curl(u: &Grid, v: &Grid) -> Grid {
        let mut w = Grid {
            values: vec![f64::NAN; u.values.len()],
            ..u.clone()
        };
        for iy in 1..u.ny.saturating_sub(1) {
            for ix in 1..u.nx.saturating_sub(1) {
                let dvdx = (v.at(ix + 1, iy) - v.at(ix - 1, iy)) / (2.0 * u.h);
                let dudy = (u.at(ix, iy + 1) - u.at(ix, iy - 1)) / (2.0 * u.h);
                w.values[iy * u.nx + ix] = dvdx - dudy;
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curl_of_a_rigid_rotation_is_twice_its_rate() {
        // u = -omega y, v = omega x on a lattice of points: curl = 2 omega.
        let omega = 3.0;
        let pts: Vec<(f64, f64)> = (0..400)
            .map(|k| ((k % 20) as f64 + 0.5, (k / 20) as f64 + 0.5))
            .collect();
        let u = Grid::mean_of(&pts, &pts.iter().map(|p| -omega * p.1).collect::<Vec<_>>(), 1.0);
        let v = Grid::mean_of(&pts, &pts.iter().map(|p| omega * p.0).collect::<Vec<_>>(), 1.0);
        let w = Grid::curl(&u, &v);
        let inner: Vec<f64> = w.values.iter().cloned().filter(|x| x.is_finite()).collect();
        assert_eq!(inner.len(), 18 * 18);
        assert!(inner.iter().all(|x| (x - 2.0 * omega).abs() < 1e-9), "{inner:?}");
    }

    #[test]
    fn area_fraction_of_a_square_lattice() {
        // Spheres of radius 0.25 on a unit lattice: phi = pi / 16 = 0.196
        // inside (to the rasterisation's few per cent), 0 well outside.
        let pts: Vec<(f64, f64)> = (0..900)
            .map(|k| ((k % 30) as f64 + 0.5, (k / 30) as f64 + 0.5))
            .collect();
        // (A window of 5 cells of 0.2: one lattice period.)
        let g = Grid::area_fraction(&pts, &vec![0.25; 900], 0.2, 2, false);
        let (ix, iy) = g.cell(15.5, 15.5).unwrap();
        assert!(
            (g.at(ix, iy) / (std::f64::consts::PI / 16.0) - 1.0).abs() < 0.03,
            "{}",
            g.at(ix, iy)
        );
        let (ex, ey) = g.cell(-0.5, 15.5).unwrap();
        assert_eq!(g.at(ex, ey), 0.0);
        // On the ground, the window stops at it: a row of touching unit
        // disks resting on it, seen through a window of one period (2.0)
        // and the strip [0, 2], reads pi / 4.
        let row: Vec<(f64, f64)> = (0..60).map(|k| (2.0 * k as f64, 1.0)).collect();
        let g = Grid::area_fraction(&row, &vec![1.0; 60], 0.4, 2, true);
        let (ix, iy) = g.cell(60.0, 1.0).unwrap();
        assert_eq!(iy, 2);
        assert!(
            (g.at(ix, iy) / (std::f64::consts::PI / 4.0) - 1.0).abs() < 0.03,
            "{}",
            g.at(ix, iy)
        );
    }
}
