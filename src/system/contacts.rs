//! The system as contact-implicit integrators see it: spheres with linear
//! springs under a mobility (see [`Contacts`]).

use super::near::{NearField, COARSE_RADIUS};
use super::System;
use crate::integrators::{Contact, Contacts};
use crate::mobility::MobilityKind;
use crate::state::separation;

impl System {
    /// The pairs inside one block of side `block`, the grid shifted by
    /// `shift` blocks, with their tensors (the pair sum's kernel without
    /// the slope's images: free-space blocks are principal submatrices of
    /// the free-space M, positive semi-definite as it is).
    fn blocks(&self, block: f64, shift: f64, out: &mut NearField) {
        let (n, dims) = (self.radius.len(), self.plane.dims());
        let y = &self.step_y;
        let inv_mu = 1.0 / self.physics.viscosity;
        let lo: Vec<f64> = (0..dims)
            .map(|d| y[d * n..(d + 1) * n].iter().cloned().fold(f64::INFINITY, f64::min))
            .collect();
        let cell = |i: usize| -> [i64; 3] {
            let mut c = [0; 3];
            (0..dims).for_each(|d| c[d] = ((y[d * n + i] - lo[d]) / block + shift) as i64);
            c
        };
        let mut order: Vec<([i64; 3], u32)> = (0..n).map(|i| (cell(i), i as u32)).collect();
        order.sort_unstable();
        out.reset(dims, &self.drag);
        // The coarse level measured to pay in the plane in free space
        // (docs/performance.md); on 3D wedges of 3000 spheres it took more
        // full products, with the slope's images (404 against 335) and
        // without (633 against 543).
        let coarse = self.mobility.kind == MobilityKind::Rpy && dims == 2;
        let (mut block_of, mut centres) = (vec![0; if coarse { n } else { 0 }], vec![]);
        for (g, group) in order.chunk_by(|a, b| a.0 == b.0).enumerate() {
            if coarse {
                let mut centre = [0.0; 3];
                for a in group {
                    block_of[a.1 as usize] = g as u32;
                    (0..dims).for_each(|d| centre[d] += y[d * n + a.1 as usize] / group.len() as f64);
                }
                centres.push(centre);
            }
            out.block(group.iter().map(|a| a.1));
            for (k, a) in group.iter().enumerate() {
                for b in &group[k + 1..] {
                    let (i, j) = (a.1 as usize, b.1 as usize);
                    let (r, r2) = separation(dims, y, n, i, j);
                    // A pair without a term (none of the kinds that keep a
                    // near field has one) keeps its place, as zeros.
                    let (pa, pb) = self
                        .mobility
                        .kind
                        .pair(self.radius[i], self.radius[j], r2)
                        .unwrap_or((0.0, 0.0));
                    out.push(&r, (pa * inv_mu, pb * inv_mu));
                }
            }
        }
        if coarse {
            out.coarsen(block_of, &centres, COARSE_RADIUS * block, inv_mu);
        }
    }
}

impl Contacts for System {
    fn shape(&self) -> (usize, usize) {
        (self.radius.len(), self.plane.dims())
    }

    fn compliance(&self) -> f64 {
        if self.rigid {
            0.0
        } else {
            1.0 / self.physics.stiffness
        }
    }

    fn record(&mut self, contact_force: &[f64]) {
        self.contact_force.clear();
        self.contact_force.extend_from_slice(contact_force);
    }

    fn prepare(&mut self, y: &[f64]) {
        self.step_y.clear();
        self.step_y.extend_from_slice(y);
        // The touching pairs of y, for the mobility's near field.
        let pairs = self.neighbours.touching(&self.radius, y);
        self.step_pairs.clear();
        self.step_pairs.extend_from_slice(pairs);
    }

    fn external_force(&self, f: &mut [f64]) {
        f.copy_from_slice(self.forces.gravity());
    }

    fn mobility(&mut self, f: &[f64], v: &mut [f64]) {
        self.evaluations += 1;
        self.mobility
            .apply_with_pairs(self.plane.dims(), &self.radius, &self.step_y, f, &self.step_pairs, v);
    }

    fn mobility_sparse(&mut self, sources: &[usize], f: &[f64], v: &mut [f64]) {
        self.mobility
            .apply_sparse(self.plane.dims(), &self.radius, &self.step_y, sources, f, v);
    }

    fn near_field(&mut self, block: f64) -> bool {
        // Stokes drag has no pair terms; the paper's far-field tensor is
        // not positive definite once spheres overlap, nor are its blocks.
        if matches!(self.mobility.kind, MobilityKind::StokesDrag | MobilityKind::RpPaper) {
            return false;
        }
        for (grid, shift) in [0.0, 0.5].into_iter().enumerate() {
            let mut near = std::mem::take(&mut self.step_near[grid]);
            self.blocks(block, shift, &mut near);
            self.step_near[grid] = near;
        }
        true
    }

    fn mobility_near(&mut self, grid: usize, f: &[f64], v: &mut [f64]) {
        self.step_near[grid].apply(f, v);
    }

    fn candidates(&mut self, u: &[f64], h: f64, skin: f64, out: &mut Vec<Contact>) {
        out.clear();
        let (n, dims) = (self.radius.len(), self.plane.dims());
        let y = &self.step_y;
        let speed = |i: usize, j: usize| -> f64 {
            (0..dims)
                .map(|d| (u[d * n + i] - u[d * n + j]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        // Any pair's relative speed is at most twice the largest departure
        // from the mean velocity.
        let mean: Vec<f64> = (0..dims)
            .map(|d| u[d * n..(d + 1) * n].iter().sum::<f64>() / n as f64)
            .collect();
        let spread = (0..n)
            .map(|i| (0..dims).map(|d| (u[d * n + i] - mean[d]).powi(2)).sum::<f64>())
            .fold(0.0, f64::max)
            .sqrt();
        let margin = skin + 2.0 * h * spread;
        self.step_cells
            .contacts(dims, y, &self.radius, margin, &mut self.step_found);
        self.step_found.sort_unstable_by_key(|p| (p.i, p.j));
        for p in &self.step_found {
            let (i, j) = (p.i as usize, p.j as usize);
            let (dx, r2) = separation(dims, y, n, i, j);
            let r = r2.sqrt();
            let gap = r - self.radius[i] - self.radius[j];
            if r > 0.0 && gap < skin + h * speed(i, j) {
                out.push(Contact {
                    i: p.i,
                    j: Some(p.j),
                    normal: [dx[0] / r, dx[1] / r, dx[2] / r],
                    gap,
                });
            }
        }
        if let Some(zs) = self.forces.wall_slot() {
            for i in 0..n {
                let gap = y[zs * n + i] - self.radius[i];
                if gap < skin + h * u[zs * n + i].abs() {
                    let mut normal = [0.0; 3];
                    normal[zs] = 1.0;
                    out.push(Contact {
                        i: i as u32,
                        j: None,
                        normal,
                        gap,
                    });
                }
            }
        }
        out.sort_by_key(Contact::key);
    }

    fn diagonal(&mut self, contacts: &[Contact], out: &mut Vec<f64>) {
        out.clear();
        let (n, dims) = (self.radius.len(), self.plane.dims());
        let mu = self.physics.viscosity;
        let own = |a: f64| 1.0 / (6.0 * std::f64::consts::PI * mu * a);
        let kind = match self.mobility.kind {
            MobilityKind::RpyWall => MobilityKind::Rpy,
            k => k,
        };
        for c in contacts {
            let i = c.i as usize;
            out.push(match c.j {
                None => own(self.radius[i]),
                Some(j) => {
                    let j = j as usize;
                    let (ai, aj) = (self.radius[i], self.radius[j]);
                    let (_, r2) = separation(dims, &self.step_y, n, i, j);
                    let pair = kind.pair(ai, aj, r2).map_or(0.0, |(a, b)| (a + b * r2) / mu);
                    own(ai) + own(aj) - 2.0 * pair
                }
            });
        }
    }

    fn self_mobility(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.drag.iter().map(|d| 1.0 / d));
    }

    fn gaps(&self, y: &[f64], contacts: &[Contact], out: &mut Vec<f64>) {
        out.clear();
        let (n, dims) = (self.radius.len(), self.plane.dims());
        for c in contacts {
            let i = c.i as usize;
            out.push(match c.j {
                None => y[self.forces.wall_slot().expect("a slope contact needs the slope") * n + i] - self.radius[i],
                Some(j) => {
                    let j = j as usize;
                    separation(dims, y, n, i, j).1.sqrt() - self.radius[i] - self.radius[j]
                }
            });
        }
    }

    fn missed(&mut self, y: &[f64], contacts: &[Contact]) -> f64 {
        let (n, dims) = (self.radius.len(), self.plane.dims());
        let mut worst: f64 = 0.0;
        self.step_cells
            .contacts(dims, y, &self.radius, 0.0, &mut self.step_found);
        for p in &self.step_found {
            let key = (p.i.min(p.j), p.i.max(p.j));
            if contacts.binary_search_by_key(&key, Contact::key).is_err() {
                let (i, j) = (p.i as usize, p.j as usize);
                let r = separation(dims, y, n, i, j).1.sqrt();
                worst = worst.max((self.radius[i] + self.radius[j] - r) / self.radius[i].min(self.radius[j]));
            }
        }
        if let Some(zs) = self.forces.wall_slot() {
            for i in 0..n {
                let overlap = self.radius[i] - y[zs * n + i];
                if overlap > 0.0
                    && contacts
                        .binary_search_by_key(&(i as u32, u32::MAX), Contact::key)
                        .is_err()
                {
                    worst = worst.max(overlap / self.radius[i]);
                }
            }
        }
        worst
    }

    fn length_scale(&self) -> f64 {
        self.radius.iter().cloned().fold(f64::INFINITY, f64::min)
    }
}
