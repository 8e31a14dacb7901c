//! Steps 1 and 2 of the side view's measure: the smoothed area fraction
//! of the spheres' sections over (y, z), and the outline of its dense layer.

use crate::measures::grid::Grid;

/// The smoothed area fraction over (y, z), the slope as its ground.
pub(super) struct Field {
    pub(super) y0: f64,
    pub(super) h: f64,
    ny: usize,
    nz: usize,
    phi: Vec<f64>,
}

impl Field {
    fn at(&self, iy: usize, iz: usize) -> f64 {
        self.phi[iz * self.ny + iy]
    }

    pub(super) fn build(yz: &[(f64, f64)], radius: &[f64], h: f64, window: usize) -> Field {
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
    pub(super) fn outline(&self, dense: f64) -> Vec<f64> {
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

    /// A field of no cells with this origin and cell size, for the tests
    /// of what is built on an outline.
    #[cfg(test)]
    pub(super) fn empty(y0: f64, h: f64) -> Field {
        Field {
            y0,
            h,
            ny: 0,
            nz: 0,
            phi: vec![],
        }
    }

    pub(super) fn centre(&self, iy: usize) -> f64 {
        self.y0 + (iy as f64 + 0.5) * self.h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(ny: usize, columns: &[[f64; 4]]) -> Field {
        // phi is stored row by row in z.
        let phi = (0..4).flat_map(|iz| columns.iter().map(move |c| c[iz])).collect();
        Field {
            y0: 0.0,
            h: 2.0,
            ny,
            nz: 4,
            phi,
        }
    }

    /// The outline is where phi falls through `dense`, interpolated
    /// linearly between the top dense cell's centre and the next one's
    /// (zero above the grid); a dense cell reached only round a hole
    /// counts, one reached by no dense neighbour does not.
    #[test]
    fn the_outline_crosses_dense_between_cell_centres() {
        let close = |got: Vec<f64>, want: &[f64]| {
            assert!(
                got.len() == want.len() && got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12),
                "{got:?} against {want:?}"
            );
        };
        // Centres at 1.5 h (0.8) and 2.5 h (0.4): 0.5 at 2.25 h.
        close(field(1, &[[0.8, 0.8, 0.4, 0.0]]).outline(0.5), &[2.25 * 2.0]);
        close(
            field(1, &[[0.8, 0.8, 0.8, 0.8]]).outline(0.5),
            &[(3.5 + 0.3 / 0.8) * 2.0],
        );
        let cut = (2.5 + 0.3 / 0.7) * 2.0;
        close(
            field(2, &[[0.8, 0.8, 0.8, 0.1], [0.8, 0.2, 0.8, 0.1]]).outline(0.5),
            &[cut, cut],
        );
        close(
            field(1, &[[0.8, 0.2, 0.9, 0.1]]).outline(0.5),
            &[(0.5 + 0.3 / 0.6) * 2.0],
        );
    }
}
