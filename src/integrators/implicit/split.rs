//! The step's programme with the far field frozen.
//!
//! A = A_near + A_far: A_near = h J M_near J^T + I/k holds the spheres' own
//! mobility and the pair terms of close pairs (sparse, O(N) a product; in
//! a free-space plane also the blocks' monopoles, a small dense level that
//! carries the pile's collective motion), A_far the rest of the pair sum
//! (smooth, and nearly the same at both spheres of a contact). Each outer iteration takes one full product, at
//! the current forces l: the contact law's residual of the whole programme
//! there, and the far field's closing rates A_far l. Then the programme
//! with those rates frozen, min 1/2 l^T A_near l + (q + A_far l_k)^T l over
//! l >= 0, is solved with near products only, by MPRGP: every change of
//! the contact set (the contacts that open, most of MPRGP's iterations)
//! costs near products, not full ones. Its solution is the map G(l_k),
//! whose fixed point is the whole programme's solution; Anderson mixing
//! of the last iterates (Walker & Ni, SIAM J. Numer. Anal. 49, 2011)
//! converges where the plain iteration would not, on the far field's
//! collective modes (the pile's weight carried down to the slope). The
//! stopping test is the whole programme's residual, from the full
//! product, so the answer is held to the same tolerance as without the
//! split.

use crate::integrators::qp;

/// The frozen programmes' product on grid 0 or 1 of the near field's
/// blocks: `(grid, x, out)` writes A_near x into `out`.
pub(super) type NearProduct<'a> = &'a mut dyn FnMut(usize, &[f64], &mut [f64]);

/// Outer iterations (full products) before the split gives way to MPRGP
/// on the whole programme, from the best forces it reached.
const MAX_OUTER: usize = 16;
/// Iterates Anderson mixing keeps.
const DEPTH: usize = 5;
/// The frozen programmes are solved to this share of the tolerance.
const INNER_SHARE: f64 = 0.5;

/// max_a |min(l_a d_a, w_a)|, as [`qp::solve`] measures it.
fn residual(l: &[f64], w: &[f64], d: &[f64]) -> f64 {
    l.iter()
        .zip(w)
        .zip(d)
        .map(|((l, w), d)| (l * d).min(*w).abs())
        .fold(0.0, f64::max)
}

/// The programme of [`qp::solve`] without its q (the full product's):
/// its diagonal d, the tolerance and the products the frozen programmes
/// may take.
pub(super) type Programme<'a> = (&'a [f64], f64, usize);

/// Solves the programme from the warm start `l`, `full(l, w)` writing
/// its gradient w = q + A l (one full product: q's drift under the
/// external forces is the same product's, M (F_ext + J^T l)), with the
/// frozen programmes' product `near` (and its preconditioner). Returns
/// the outcome, its `iterations` the full products taken; or None, with
/// `l` the best forces reached, when it has not converged in
/// [`MAX_OUTER`] full products.
pub(super) fn solve(
    full: &mut dyn FnMut(&[f64], &mut [f64]),
    near: NearProduct,
    precondition: qp::Preconditioner,
    programme: Programme,
    l: &mut [f64],
) -> Option<qp::Outcome> {
    iterate(full, near, precondition, programme, l, DEPTH)
}

/// [`solve`] with Anderson mixing over `depth` differences (none: the
/// plain iteration l = G(l)).
fn iterate(
    full: &mut dyn FnMut(&[f64], &mut [f64]),
    near: NearProduct,
    precondition: qp::Preconditioner,
    (d, tol, max_iter): Programme,
    l: &mut [f64],
    depth: usize,
) -> Option<qp::Outcome> {
    let m = d.len();
    l.iter_mut().for_each(|x| *x = x.max(0.0));
    let (mut nl, mut frozen, mut w) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    // Anderson's history: the map's values G and residuals G - l.
    let (mut gs, mut fs): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (vec![], vec![]);
    let mut best = (f64::INFINITY, l.to_vec());
    for outer in 1..=MAX_OUTER {
        full(l, &mut w);
        let r = residual(l, &w, d);
        if !r.is_finite() {
            break;
        }
        if r < best.0 {
            best = (r, l.to_vec());
        }
        if r <= tol {
            return Some(qp::Outcome {
                iterations: outer,
                residual: r,
                converged: true,
            });
        }
        // The two grids of blocks take turns, so that a contact across
        // one's block faces is inside the other's.
        let grid = outer % 2;
        near(grid, l, &mut nl);
        for k in 0..m {
            frozen[k] = w[k] - nl[k];
        }
        let mut g = l.to_vec();
        let inner = qp::solve(
            &mut |x: &[f64], o: &mut [f64]| near(grid, x, o),
            Some(&mut *precondition),
            None,
            &frozen,
            d,
            &mut g,
            INNER_SHARE * tol,
            max_iter,
        );
        if !inner.converged {
            break;
        }
        let f: Vec<f64> = g.iter().zip(l.iter()).map(|(g, l)| g - l).collect();
        gs.push(g);
        fs.push(f);
        if gs.len() > depth + 1 {
            gs.remove(0);
            fs.remove(0);
        }
        mix(&gs, &fs, l);
    }
    l.copy_from_slice(&best.1);
    None
}

/// l = max(0, G_k - sum_j gamma_j (G_j+1 - G_j)), gamma minimising
/// |F_k - sum_j gamma_j (F_j+1 - F_j)| (least squares on the differences
/// of the kept iterates; with one iterate, l = G_k).
fn mix(gs: &[Vec<f64>], fs: &[Vec<f64>], l: &mut [f64]) {
    let last = gs.len() - 1;
    let (gk, fk) = (&gs[last], &fs[last]);
    let p = last;
    let df: Vec<Vec<f64>> = (0..p).map(|j| diff(&fs[j + 1], &fs[j])).collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    // Normal equations, lightly regularised: the differences may be nearly
    // dependent once the iteration has converged in some directions.
    let mut a: Vec<Vec<f64>> = (0..p).map(|i| (0..p).map(|j| dot(&df[i], &df[j])).collect()).collect();
    let mut b: Vec<f64> = (0..p).map(|i| dot(&df[i], fk)).collect();
    let scale = (0..p).map(|i| a[i][i]).fold(0.0, f64::max);
    (0..p).for_each(|i| a[i][i] += 1e-10 * scale);
    let gamma = gauss(&mut a, &mut b).unwrap_or_else(|| vec![0.0; p]);
    for k in 0..l.len() {
        let shift: f64 = (0..p).map(|j| gamma[j] * (gs[j + 1][k] - gs[j][k])).sum();
        l[k] = (gk[k] - shift).max(0.0);
    }
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a - b).collect()
}

/// Solves a x = b by Gaussian elimination with partial pivoting (a small
/// dense system); None if singular.
fn gauss(a: &mut [Vec<f64>], b: &mut [f64]) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let pivot = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[pivot][c] == 0.0 || !a[pivot][c].is_finite() {
            return None;
        }
        a.swap(c, pivot);
        b.swap(c, pivot);
        let top = a[c].clone();
        for r in c + 1..n {
            let factor = a[r][c] / top[c];
            for (x, t) in a[r][c..].iter_mut().zip(&top[c..]) {
                *x -= factor * t;
            }
            b[r] -= factor * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A programme of 300 contacts like a pile's: a banded near part
    /// (each contact pressing on its neighbours) and a far part that is a
    /// strong collective mode (all contacts pushed together, as the
    /// pile's weight is carried down to the slope) plus a weak smooth one;
    /// q of mixed sign, so contacts open and close.
    type Product = Box<dyn Fn(&[f64], &mut [f64])>;

    fn pile(seed: u64, strength: f64) -> (Product, Product, Vec<f64>) {
        let m = 300;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let u: Vec<f64> = (0..m).map(|_| 1.0 + 0.2 * rng.random::<f64>()).collect();
        let w: Vec<f64> = (0..m).map(|k| (k as f64 / m as f64 * 3.0).sin()).collect();
        let near = move |x: &[f64], out: &mut [f64]| {
            for i in 0..m {
                let mut v = 2.0 * x[i];
                for (o, a) in [(1, -0.6), (2, -0.3)] {
                    if i >= o {
                        v += a * x[i - o];
                    }
                    if i + o < m {
                        v += a * x[i + o];
                    }
                }
                out[i] = v;
            }
        };
        let full = move |x: &[f64], out: &mut [f64]| {
            near(x, out);
            let (cu, cw) = (
                u.iter().zip(x).map(|(a, b)| a * b).sum::<f64>(),
                w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>(),
            );
            for i in 0..m {
                out[i] += strength / m as f64 * (cu * u[i] + 0.5 * cw * w[i]);
            }
        };
        let q: Vec<f64> = (0..m).map(|_| 2.0 * rng.random::<f64>() - 1.3).collect();
        (Box::new(full), Box::new(near), q)
    }

    /// The split's answer is the whole programme's (MPRGP on full
    /// products), in fewer full products, from the warm start a step
    /// gives (the answer of a programme whose q is a few per cent off),
    /// with the collective mode 2 to 20 times the near diagonal; the plain
    /// iteration, without Anderson's mixing, does not converge there.
    #[test]
    fn the_split_answers_the_whole_programme() {
        for (strength, seed) in [(2.0, 1), (5.0, 2), (20.0, 3)] {
            let (full, near, q) = pile(seed, strength);
            let m = q.len();
            let (mut e, mut out) = (vec![0.0; m], vec![0.0; m]);
            let d: Vec<f64> = (0..m)
                .map(|k| {
                    e[k] = 1.0;
                    full(&e, &mut out);
                    e[k] = 0.0;
                    out[k]
                })
                .collect();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 100);
            let before: Vec<f64> = q.iter().map(|q| q + 0.05 * (rng.random::<f64>() - 0.5)).collect();
            let mut warm = vec![0.0; m];
            let products = std::cell::Cell::new(0);
            let mut apply = |x: &[f64], o: &mut [f64]| {
                products.set(products.get() + 1);
                full(x, o)
            };
            qp::solve(&mut apply, None, None, &before, &d, &mut warm, 1e-11, 20_000);
            let mut whole = warm.clone();
            let reference = qp::solve(&mut apply, None, None, &q, &d, &mut whole, 1e-9, 20_000);
            let mut part = |_: usize, x: &[f64], o: &mut [f64]| near(x, o);
            let mut halve = |free: &[bool], r: &[f64], z: &mut [f64]| {
                (0..r.len()).for_each(|k| z[k] = if free[k] { r[k] / 2.0 } else { 0.0 })
            };
            let mut gradient = |x: &[f64], o: &mut [f64]| {
                apply(x, o);
                o.iter_mut().zip(&q).for_each(|(o, q)| *o += q);
            };
            let mut plain = warm.clone();
            let none = iterate(&mut gradient, &mut part, &mut halve, (&d, 1e-9, 20_000), &mut plain, 0);
            products.set(0);
            let mut l = warm.clone();
            let split = solve(&mut gradient, &mut part, &mut halve, (&d, 1e-9, 20_000), &mut l);
            let out = split.expect("the split converges");
            let apart = l.iter().zip(&whole).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(
                reference.converged && out.residual <= 1e-9 && apart < 1e-7,
                "{strength}: {out:?}, apart {apart:e}"
            );
            assert!(
                products.get() == out.iterations && out.iterations < reference.iterations,
                "{strength}: {} full products, {out:?} against {reference:?}",
                products.get()
            );
            assert!(none.is_none(), "{strength}: the plain iteration converged: {none:?}");
        }
    }
}
