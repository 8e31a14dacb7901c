//! One contact-implicit Euler step: the contacts linearised at a
//! configuration, the step's programme, and its solution.

use super::near::Near;
use super::split;
use crate::integrators::qp;
use crate::integrators::{Contact, Contacts};

/// Products one programme may take before the step is shrunk.
const QP_MAX_ITER: usize = 2000;
/// The side of the near field's blocks, in smallest radii, in a plane and
/// in 3D: in a plane tuned on the side view's pile (docs/performance.md,
/// "Inside the side view's programmes"), some 60 spheres a block; in 3D
/// set to hold about as many, not tuned.
const BLOCK: [f64; 2] = [16.0, 8.0];

/// The contacts linearised at a prepared configuration: the candidate set,
/// the diagonal of J M J^T and the external forces. Steps of any length
/// from that configuration share it (the extrapolated variant takes a step
/// and a half step from one).
pub(super) struct Frozen {
    pub contacts: Vec<Contact>,
    diag: Vec<f64>,
    /// F_ext, the forces without contacts.
    external: Vec<f64>,
    /// Whether the system keeps a near field (the programme is then
    /// solved with the far field frozen, [`split`], whose full products
    /// carry the external forces too: no product of its own for them).
    split: bool,
}

/// M F_ext, the velocity without contacts, and J M F_ext, each contact's
/// closing rate under the external forces: the programme's q without the
/// split (one full product).
struct Drift {
    velocity: Vec<f64>,
    closing: Vec<f64>,
}

/// One tried step.
pub(super) struct Tried {
    pub dy: Vec<f64>,
    pub lambda: Vec<f64>,
    /// The gaps the linearisation predicted.
    pub predicted: Vec<f64>,
    pub converged: bool,
}

/// f = J^T l: each contact's force on its spheres.
pub(super) fn spread(contacts: &[Contact], l: &[f64], n: usize, dims: usize, f: &mut [f64]) {
    f.iter_mut().for_each(|x| *x = 0.0);
    for (c, &l) in contacts.iter().zip(l) {
        let i = c.i as usize;
        for d in 0..dims {
            f[d * n + i] += l * c.normal[d];
            if let Some(j) = c.j {
                f[d * n + j as usize] -= l * c.normal[d];
            }
        }
    }
}

/// f += J^T l over the contacts given, into an f that is zero but on the
/// spheres they touch, listed (each once, in first-touched order) in
/// `touched`.
fn spread_into(contacts: &[Contact], l: &[f64], n: usize, dims: usize, f: &mut [f64], touched: &mut Vec<usize>) {
    touched.clear();
    for (c, &l) in contacts.iter().zip(l) {
        let sides = [(c.i as usize, 1.0), (c.j.map_or(usize::MAX, |j| j as usize), -1.0)];
        for (i, sign) in sides.into_iter().filter(|s| s.0 != usize::MAX) {
            if !touched.contains(&i) {
                touched.push(i);
            }
            for d in 0..dims {
                f[d * n + i] += sign * l * c.normal[d];
            }
        }
    }
}

/// out = (h J M J^T + I/k) x, the programme's product, with the mobility
/// product `mobility` (the full one or the near field's) through the
/// buffers `f` and `v`.
fn product(
    contacts: &[Contact],
    (n, dims, h, compliance): (usize, usize, f64, f64),
    x: &[f64],
    out: &mut [f64],
    (f, v): (&mut [f64], &mut [f64]),
    mobility: impl FnOnce(&[f64], &mut [f64]),
) {
    spread(contacts, x, n, dims, f);
    mobility(f, v);
    gather(contacts, v, n, dims, out);
    for (o, x) in out.iter_mut().zip(x) {
        *o = h * *o + compliance * x;
    }
}

/// out = J v: each contact's closing rate.
fn gather(contacts: &[Contact], v: &[f64], n: usize, dims: usize, out: &mut [f64]) {
    for (c, o) in contacts.iter().zip(out.iter_mut()) {
        let i = c.i as usize;
        *o = (0..dims)
            .map(|d| {
                let vj = c.j.map_or(0.0, |j| v[d * n + j as usize]);
                (v[d * n + i] - vj) * c.normal[d]
            })
            .sum();
    }
}

/// The velocity at y with the springs as they are: the first step's
/// reference, and its candidate search's.
pub(super) fn explicit_velocity(c: &mut dyn Contacts, y: &[f64]) -> Vec<f64> {
    let (n, dims) = c.shape();
    c.prepare(y);
    let mut contacts = vec![];
    c.candidates(&vec![0.0; n * dims], 0.0, 0.0, &mut contacts);
    // Springs as they are (hard spheres: none yet).
    let k = if c.compliance() > 0.0 {
        1.0 / c.compliance()
    } else {
        0.0
    };
    let l: Vec<f64> = contacts.iter().map(|ct| k * (-ct.gap).max(0.0)).collect();
    let mut f = vec![0.0; n * dims];
    spread(&contacts, &l, n, dims, &mut f);
    let mut ext = vec![0.0; n * dims];
    c.external_force(&mut ext);
    f.iter_mut().zip(&ext).for_each(|(a, b)| *a += b);
    let mut v = vec![0.0; n * dims];
    c.mobility(&f, &mut v);
    v
}

/// The warm start of `contacts` from forces kept by contact key (sorted).
pub(super) fn warm_start(contacts: &[Contact], warm: &[((u32, u32), f64)]) -> Vec<f64> {
    contacts
        .iter()
        .map(|ct| warm.binary_search_by_key(&ct.key(), |w| w.0).map_or(0.0, |k| warm[k].1))
        .collect()
}

/// Forces by contact key, for a later warm start.
pub(super) fn keyed(contacts: &[Contact], lambda: &[f64]) -> Vec<((u32, u32), f64)> {
    contacts.iter().zip(lambda).map(|(c, &l)| (c.key(), l)).collect()
}

impl Frozen {
    /// Prepares `y` and linearises the contacts whose gap could close
    /// within `h` at velocity `u`, plus `skin` (a length).
    pub(super) fn at(c: &mut dyn Contacts, y: &[f64], u: &[f64], h: f64, skin: f64) -> Frozen {
        let (n, dims) = c.shape();
        c.prepare(y);
        let mut contacts = vec![];
        c.candidates(u, h, skin, &mut contacts);
        let mut diag = vec![];
        c.diagonal(&contacts, &mut diag);
        let mut external = vec![0.0; n * dims];
        c.external_force(&mut external);
        let split = c.near_field(BLOCK[dims - 2] * c.length_scale());
        Frozen {
            split,
            contacts,
            diag,
            external,
        }
    }

    /// One full product: M F_ext and its closing rates.
    fn drift(&self, c: &mut dyn Contacts) -> Drift {
        let (n, dims) = c.shape();
        let mut velocity = vec![0.0; n * dims];
        c.mobility(&self.external, &mut velocity);
        let mut closing = vec![0.0; self.contacts.len()];
        gather(&self.contacts, &velocity, n, dims, &mut closing);
        Drift { velocity, closing }
    }

    /// The diagonal of the programme's matrix h J M J^T + I/k, for a step
    /// of `h`.
    fn diagonal(&self, h: f64, compliance: f64) -> Vec<f64> {
        self.diag.iter().map(|x| h * x.max(0.0) + compliance).collect()
    }

    /// Backward Euler over `h` from the configuration `c` holds prepared
    /// (this one's), from the warm start `lambda`, the programme solved to
    /// `tol` (a gap).
    pub(super) fn step(&self, c: &mut dyn Contacts, h: f64, mut lambda: Vec<f64>, tol: f64) -> Tried {
        let (n, dims) = c.shape();
        let m = self.contacts.len();
        let compliance = c.compliance();
        let near = Near::new(c, &self.contacts, dims, h, compliance);
        let split = if m > 0 && self.split {
            self.split(c, (h, tol, compliance), &near, &mut lambda)
        } else {
            None
        };
        let (dy, converged) = match split {
            Some(done) => done,
            None => self.whole(c, (h, tol, compliance), &near, &mut lambda),
        };
        let mut predicted = vec![0.0; m];
        gather(&self.contacts, &dy, n, dims, &mut predicted);
        for (p, ct) in predicted.iter_mut().zip(&self.contacts) {
            *p += ct.gap;
        }
        Tried {
            dy,
            lambda,
            predicted,
            converged,
        }
    }

    /// The programme with the far field frozen ([`split`]): the step's
    /// displacement and whether it converged; None if it did not, `lambda`
    /// then the best forces it reached.
    fn split(
        &self,
        c: &mut dyn Contacts,
        (h, tol, compliance): (f64, f64, f64),
        near: &Near,
        lambda: &mut [f64],
    ) -> Option<(Vec<f64>, bool)> {
        let (n, dims) = c.shape();
        let contacts = &self.contacts;
        let cell = std::cell::RefCell::new(&mut *c);
        let (mut f, mut v) = (vec![0.0; n * dims], vec![0.0; n * dims]);
        // v = M (F_ext + J^T x) and the gradient g + h J v + x/k.
        let mut gradient = |x: &[f64], out: &mut [f64]| {
            spread(contacts, x, n, dims, &mut f);
            f.iter_mut().zip(&self.external).for_each(|(f, e)| *f += e);
            cell.borrow_mut().mobility(&f, &mut v);
            gather(contacts, &v, n, dims, out);
            for ((o, x), ct) in out.iter_mut().zip(x).zip(contacts) {
                *o = ct.gap + h * *o + compliance * x;
            }
        };
        let (mut fn_, mut vn) = (vec![0.0; n * dims], vec![0.0; n * dims]);
        let mut apply_near = |grid: usize, x: &[f64], out: &mut [f64]| {
            let mobility = |f: &[f64], v: &mut [f64]| cell.borrow_mut().mobility_near(grid, f, v);
            product(
                contacts,
                (n, dims, h, compliance),
                x,
                out,
                (&mut fn_, &mut vn),
                mobility,
            );
        };
        let mut precondition = |free: &[bool], r: &[f64], z: &mut [f64]| near.sweep(free, r, z);
        let d = self.diagonal(h, compliance);
        let programme = (&d[..], tol, QP_MAX_ITER);
        let outcome = split::solve(&mut gradient, &mut apply_near, &mut precondition, programme, lambda)?;
        // The last full product was at the forces returned.
        Some((v.iter().map(|x| h * x).collect(), outcome.converged))
    }

    /// The whole programme by MPRGP on full products: the step's
    /// displacement and whether it converged.
    fn whole(
        &self,
        c: &mut dyn Contacts,
        (h, tol, compliance): (f64, f64, f64),
        near: &Near,
        lambda: &mut [f64],
    ) -> (Vec<f64>, bool) {
        let (n, dims) = c.shape();
        let m = self.contacts.len();
        let drift = self.drift(c);
        if m == 0 {
            return (drift.velocity.iter().map(|x| h * x).collect(), true);
        }
        let q: Vec<f64> = self
            .contacts
            .iter()
            .zip(&drift.closing)
            .map(|(ct, r)| ct.gap + h * r)
            .collect();
        let d = self.diagonal(h, compliance);
        let contacts = &self.contacts;
        let cell = std::cell::RefCell::new(&mut *c);
        let mut f = vec![0.0; n * dims];
        let mut v = vec![0.0; n * dims];
        let mut apply = |x: &[f64], out: &mut [f64]| {
            let mobility = |f: &[f64], v: &mut [f64]| cell.borrow_mut().mobility(f, v);
            product(contacts, (n, dims, h, compliance), x, out, (&mut f, &mut v), mobility);
        };
        // The same for the few contacts an expansion's projection opens:
        // their spheres' forces only (zeroed again after).
        let (mut fs, mut vs, mut sources) = (vec![0.0; n * dims], vec![0.0; n * dims], vec![]);
        let mut sparse = |at: &[usize], values: &[f64], out: &mut [f64]| {
            let picked: Vec<Contact> = at.iter().map(|&k| contacts[k]).collect();
            spread_into(&picked, values, n, dims, &mut fs, &mut sources);
            cell.borrow_mut().mobility_sparse(&sources, &fs, &mut vs);
            for &i in &sources {
                (0..dims).for_each(|d| fs[d * n + i] = 0.0);
            }
            gather(contacts, &vs, n, dims, out);
            out.iter_mut().for_each(|o| *o *= h);
            for (&k, &x) in at.iter().zip(values) {
                out[k] += compliance * x;
            }
        };
        let mut precondition = |free: &[bool], r: &[f64], z: &mut [f64]| near.sweep(free, r, z);
        let outcome = qp::solve(
            &mut apply,
            Some(&mut precondition),
            Some(&mut sparse),
            &q,
            &d,
            lambda,
            tol,
            QP_MAX_ITER,
        );
        // dy = h (M F_ext + M J^T l).
        spread(&self.contacts, lambda, n, dims, &mut f);
        cell.borrow_mut().mobility(&f, &mut v);
        let dy = v.iter().zip(&drift.velocity).map(|(x, d)| h * (x + d)).collect();
        (dy, outcome.converged)
    }

    /// How far the gaps at `y` (this step's result) departed from their
    /// linearisation, over `a`; and the deepest overlap at `y` outside
    /// the candidate set, in radii.
    pub(super) fn check(&self, c: &mut dyn Contacts, y: &[f64], tried: &Tried, a: f64) -> (f64, f64) {
        let mut gaps = vec![];
        c.gaps(y, &self.contacts, &mut gaps);
        let linearisation = gaps
            .iter()
            .zip(&tried.predicted)
            .map(|(g, p)| (g - p).abs())
            .fold(0.0, f64::max)
            / a;
        (linearisation, c.missed(y, &self.contacts))
    }
}
