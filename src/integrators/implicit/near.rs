//! The contact-implicit step's preconditioner.

use crate::integrators::{Contact, Contacts};

/// The programme's matrix without the hydrodynamic interaction, P = h J D
/// J^T + I/k with D the spheres' own mobility: sparse (contacts couple
/// only through a shared sphere), it holds the stiffness of the contact
/// network; the interaction adds a few collective modes that conjugate
/// gradients resolve in a few more iterations. Applied as a symmetric
/// Gauss-Seidel sweep, the programme's preconditioner.
pub(super) struct Near {
    /// Off-diagonal entries of each row, by column, row a's at
    /// `entries[starts[a]..starts[a + 1]]` (one array: the sweep runs
    /// between most of the programme's products).
    starts: Vec<usize>,
    /// Where each row's columns pass its own: row a's entries before
    /// `middles[a]` are below the diagonal, the rest above.
    middles: Vec<usize>,
    entries: Vec<(u32, f64)>,
    diag: Vec<f64>,
}

impl Near {
    pub(super) fn new(c: &dyn Contacts, contacts: &[Contact], dims: usize, h: f64, compliance: f64) -> Near {
        let (n, _) = c.shape();
        let mut own = vec![];
        c.self_mobility(&mut own);
        // Each sphere's contacts, with the sign of their normal on it.
        let mut touching: Vec<Vec<(u32, f64)>> = vec![vec![]; n];
        for (k, ct) in contacts.iter().enumerate() {
            touching[ct.i as usize].push((k as u32, 1.0));
            if let Some(j) = ct.j {
                touching[j as usize].push((k as u32, -1.0));
            }
        }
        let m = contacts.len();
        let mut rows: Vec<Vec<(u32, f64)>> = vec![vec![]; m];
        let mut diag = vec![compliance; m];
        for (s, list) in touching.iter().enumerate() {
            for &(a, sa) in list {
                for &(b, sb) in list {
                    let (na, nb) = (&contacts[a as usize].normal, &contacts[b as usize].normal);
                    let dot: f64 = (0..dims).map(|d| na[d] * nb[d]).sum();
                    let v = h * sa * sb * dot * own[s];
                    if a == b {
                        diag[a as usize] += v;
                    } else {
                        rows[a as usize].push((b, v));
                    }
                }
            }
        }
        let (mut starts, mut middles, mut entries) = (vec![0], vec![], vec![]);
        for (a, mut r) in rows.into_iter().enumerate() {
            r.sort_unstable_by_key(|e| e.0);
            r.dedup_by(|later, first| {
                if later.0 == first.0 {
                    first.1 += later.1;
                    true
                } else {
                    false
                }
            });
            middles.push(entries.len() + r.partition_point(|e| (e.0 as usize) < a));
            entries.extend(r);
            starts.push(entries.len());
        }
        Near {
            starts,
            middles,
            entries,
            diag,
        }
    }

    /// z = (D + L)^-1 ... the symmetric Gauss-Seidel sweep on the free rows:
    /// forward (D + L) y = r, backward (D + U) z = D y.
    pub(super) fn sweep(&self, free: &[bool], r: &[f64], z: &mut [f64]) {
        let m = self.diag.len();
        // A row held at zero is zero in z from the forward pass on, so its
        // column adds nothing to the rows after it: no test per entry.
        for a in 0..m {
            if !free[a] {
                z[a] = 0.0;
                continue;
            }
            let lower = &self.entries[self.starts[a]..self.middles[a]];
            let s = lower.iter().fold(r[a], |s, &(b, v)| s - v * z[b as usize]);
            z[a] = s / self.diag[a];
        }
        for a in (0..m).rev() {
            if !free[a] {
                continue;
            }
            let upper = &self.entries[self.middles[a]..self.starts[a + 1]];
            let s = upper.iter().rev().fold(0.0, |s, &(b, v)| s + v * z[b as usize]);
            z[a] -= s / self.diag[a];
        }
    }
}
