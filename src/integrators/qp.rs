//! The convex quadratic programme of a contact-implicit step:
//!
//! ```text
//! minimise 1/2 l^T A l + q^T l  over  l >= 0,
//! ```
//!
//! A symmetric positive semi-definite and known only through its product.
//! Its optimality conditions are the contact law: l >= 0, w = A l + q >= 0,
//! l w = 0 (a contact pushes only while it closes, w its gap after the
//! step plus its spring's give).
//!
//! MPRGP, modified proportioning with reduced gradient projections
//! (Dostal & Schoberl, Comput. Optim. Appl. 30, 2005): conjugate gradients
//! on the free contacts while the free part of the gradient dominates,
//! proportioning steps that free contacts held at zero when it does not,
//! and projected expansion steps when a conjugate step would leave the
//! feasible set. It converges at the rate of conjugate gradients on the
//! active set, where projected gradient methods converge at the rate of
//! steepest descent. It runs in the variables scaled by the diagonal d of A
//! (a diagonal scaling keeps the bound a bound), one product per iteration
//! and one more per expansion; the conjugate gradients may be
//! preconditioned on the free set ("preconditioning in face", Dostal's
//! book, Optimal Quadratic Programming Algorithms, 2009, 5.11).

use crate::state::lane_sum;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Products of A taken.
    pub iterations: usize,
    /// max_a |min(l_a d_a, w_a)|: how far the contact law is from holding,
    /// in the units of w (a gap).
    pub residual: f64,
    pub converged: bool,
}

/// The proportioning threshold Gamma: a proportioning step is taken when
/// the chopped gradient exceeds Gamma times the reduced free gradient.
const GAMMA: f64 = 1.0;

/// An approximate inverse of A on a face: `(free, r, z)` writes into `z`
/// an approximation of (A restricted to the free entries)^-1 r, zero on
/// the others. It must be symmetric and positive definite on the face.
pub type Preconditioner<'a> = &'a mut dyn FnMut(&[bool], &[f64], &mut [f64]);

/// A x for an x that is `values` at the entries `at` and zero elsewhere,
/// written into `out` (every entry).
pub type SparseProduct<'a> = &'a mut dyn FnMut(&[usize], &[f64], &mut [f64]);

/// The gradient at an expansion's trial point t = max(0, x - a p), from
/// the gradient `g` at x and `ap` = A~ p: g - a ap + A~ (t - (x - a p)),
/// the last a product of the few entries the projection clipped, through
/// `sparse` (in the unscaled variables, hence `s`). False, `out` unset,
/// where there is no `sparse` or the clipped are not few.
fn trial_gradient(
    sparse: &mut Option<SparseProduct>,
    (x, p, a): (&[f64], &[f64], f64),
    g: &[f64],
    ap: &[f64],
    s: &[f64],
    out: &mut [f64],
) -> bool {
    let Some(product) = sparse.as_mut() else { return false };
    let at: Vec<usize> = (0..x.len()).filter(|&k| x[k] - a * p[k] < 0.0).collect();
    // A product of c entries costs about c / N of a full one.
    if at.len() > x.len() / 64 + 1 {
        return false;
    }
    let values: Vec<f64> = at.iter().map(|&k| -(x[k] - a * p[k]) / s[k]).collect();
    product(&at, &values, out);
    for k in 0..x.len() {
        out[k] = g[k] - a * ap[k] + out[k] / s[k];
    }
    true
}

/// Solves from the warm start `l` (made feasible), stopping when the
/// residual is at most `tol` or after `max_iter` products. `apply(x, out)`
/// writes A x; `sparse`, if given, the same for an x of few nonzero entries
/// (an expansion's trial then costs no full product: `iterations` counts
/// the full ones).
///
/// One function, over 100 lines, on purpose: it is Dostal's Algorithm
/// (MPRGP) in the order the paper gives it, its three branches (conjugate
/// step, expansion, proportioning) updating one iterate, gradient and step
/// length; split up, each part would take most of that state as arguments.
#[allow(clippy::too_many_arguments)]
pub fn solve(
    apply: &mut dyn FnMut(&[f64], &mut [f64]),
    mut precondition: Option<Preconditioner>,
    mut sparse: Option<SparseProduct>,
    q: &[f64],
    d: &[f64],
    l: &mut [f64],
    tol: f64,
    max_iter: usize,
) -> Outcome {
    let m = q.len();
    let s: Vec<f64> = d.iter().map(|d| d.sqrt()).collect();
    let (inv, qs): (Vec<f64>, Vec<f64>) = s.iter().zip(q).map(|(s, q)| (1.0 / s, q / s)).unzip();
    // Scaled: x = s l, A~ = S^-1 A S^-1, q~ = q / s; gradient g = w / s.
    let mut x: Vec<f64> = l.iter().zip(&s).map(|(l, s)| l.max(0.0) * s).collect();
    let (mut ws, mut out) = (vec![0.0; m], vec![0.0; m]);
    let mut products = 0;
    let mut scaled = |v: &[f64], av: &mut [f64], products: &mut usize| {
        for k in 0..m {
            ws[k] = v[k] * inv[k];
        }
        apply(&ws, &mut out);
        for k in 0..m {
            av[k] = out[k] * inv[k];
        }
        *products += 1;
    };
    let mut g = vec![0.0; m];
    scaled(&x, &mut g, &mut products);
    for k in 0..m {
        g[k] += qs[k];
    }
    let residual = |x: &[f64], g: &[f64]| {
        x.iter()
            .zip(g)
            .zip(&s)
            .map(|((x, g), s)| (x * s).min(g * s).abs())
            .fold(0.0, f64::max)
    };
    let objective = |x: &[f64], g: &[f64]| -> f64 { lane_sum(m, |k| 0.5 * x[k] * (g[k] + qs[k])) };
    let free = |x: &[f64], g: &[f64], out: &mut [f64]| {
        for k in 0..m {
            out[k] = if x[k] > 0.0 { g[k] } else { 0.0 };
        }
    };
    let dot = |a: &[f64], b: &[f64]| lane_sum(m, |k| a[k] * b[k]);
    // The expansion step length: at most 2 / |A~|; A~ has a unit diagonal,
    // so |A~| >= 1. Halved whenever an expansion would raise the objective.
    let mut alpha = 1.0;
    let (mut phi, mut beta, mut p, mut ap, mut trial) =
        (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let (mut mask, mut unscaled, mut z, mut gt) = (vec![false; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    // The preconditioned free gradient: in the scaled variables S P^-1 S of
    // the unscaled preconditioner P; without one, the free gradient.
    let mut direction = |x: &[f64], g: &[f64], z: &mut [f64]| {
        free(x, g, z);
        if let Some(pc) = precondition.as_mut() {
            for k in 0..m {
                mask[k] = x[k] > 0.0;
                unscaled[k] = z[k] * s[k];
            }
            pc(&mask, &unscaled, z);
            for k in 0..m {
                z[k] *= s[k];
            }
        }
    };
    direction(&x, &g, &mut p);
    loop {
        let r = residual(&x, &g);
        if r <= tol || products >= max_iter || !r.is_finite() {
            for k in 0..m {
                l[k] = x[k] / s[k];
            }
            return Outcome {
                iterations: products,
                residual: r,
                converged: r <= tol,
            };
        }
        free(&x, &g, &mut phi);
        for k in 0..m {
            beta[k] = if x[k] > 0.0 { 0.0 } else { g[k].min(0.0) };
        }
        let reduced = lane_sum(m, |k| {
            if x[k] > 0.0 {
                (x[k] / alpha).min(g[k]) * g[k]
            } else {
                0.0
            }
        });
        if dot(&beta, &beta) <= GAMMA * GAMMA * reduced {
            // Proportional: a conjugate gradient step on the free set.
            scaled(&p, &mut ap, &mut products);
            let pap = dot(&p, &ap);
            if pap <= 0.0 {
                direction(&x, &g, &mut p);
                continue;
            }
            let a_cg = dot(&g, &p) / pap;
            let a_f = (0..m)
                .filter(|&k| p[k] > 0.0)
                .map(|k| x[k] / p[k])
                .fold(f64::INFINITY, f64::min);
            if a_cg <= a_f {
                for k in 0..m {
                    x[k] -= a_cg * p[k];
                    g[k] -= a_cg * ap[k];
                }
                direction(&x, &g, &mut z);
                let gamma = dot(&z, &ap) / pap;
                for k in 0..m {
                    p[k] = z[k] - gamma * p[k];
                }
            } else {
                // Expansion. First the whole conjugate step, projected: it
                // may drop many contacts at once; kept if it descends below
                // the boundary point.
                let cheap = trial_gradient(&mut sparse, (&x, &p, a_cg), &g, &ap, &s, &mut gt);
                for k in 0..m {
                    trial[k] = (x[k] - a_cg * p[k]).max(0.0);
                    x[k] = (x[k] - a_f * p[k]).max(0.0);
                    g[k] -= a_f * ap[k];
                }
                let before = objective(&x, &g);
                if !cheap {
                    scaled(&trial, &mut gt, &mut products);
                    for k in 0..m {
                        gt[k] += qs[k];
                    }
                }
                if objective(&trial, &gt) <= before {
                    x.copy_from_slice(&trial);
                    g.copy_from_slice(&gt);
                    direction(&x, &g, &mut p);
                    continue;
                }
                // Else from the boundary, a projected step of the free
                // gradient; shorter while it would not descend.
                free(&x, &g, &mut phi);
                loop {
                    for k in 0..m {
                        trial[k] = (x[k] - alpha * phi[k]).max(0.0);
                    }
                    scaled(&trial, &mut ap, &mut products);
                    for k in 0..m {
                        ap[k] += qs[k];
                    }
                    if objective(&trial, &ap) <= before || alpha < 1e-12 || products >= max_iter {
                        break;
                    }
                    alpha *= 0.5;
                }
                x.copy_from_slice(&trial);
                g.copy_from_slice(&ap);
                direction(&x, &g, &mut p);
            }
        } else {
            // Proportioning: free the contacts held at zero that want to
            // push, along the chopped gradient.
            scaled(&beta, &mut ap, &mut products);
            let bab = dot(&beta, &ap);
            let a_cg = if bab > 0.0 { dot(&g, &beta) / bab } else { alpha };
            for k in 0..m {
                x[k] = (x[k] - a_cg * beta[k]).max(0.0);
                g[k] -= a_cg * ap[k];
            }
            direction(&x, &g, &mut p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 x 3 problem whose solution has one active bound: the contact
    /// law holds at the solution to the tolerance.
    #[test]
    fn solves_a_small_problem_with_an_active_bound() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let mut apply = |x: &[f64], out: &mut [f64]| {
            for i in 0..3 {
                out[i] = (0..3).map(|j| a[i][j] * x[j]).sum();
            }
        };
        // Unconstrained minimum of the first two at l = A^-1 (-q); the
        // third is pushed to its bound by a positive q.
        let q = [-5.0, -4.0, 3.0];
        let d = [4.0, 3.0, 2.0];
        let mut l = [0.0; 3];
        let out = solve(&mut apply, None, None, &q, &d, &mut l, 1e-12, 200);
        assert!(out.converged, "{out:?}");
        // The 2 x 2 system 4 l0 + l1 = 5, l0 + 3 l1 = 4.
        assert!(
            (l[0] - 1.0).abs() < 1e-10 && (l[1] - 1.0).abs() < 1e-10 && l[2] == 0.0,
            "{l:?}"
        );
    }

    /// A badly scaled chain (the contacts of a pressed column, light ones
    /// at the top and heavy ones at the bottom): A = S^1/2 T S^1/2 with T
    /// tridiagonal (2, -0.9) and S spanning five decades. Scaled by its
    /// diagonal the problem is T's (condition number 19) and converges in
    /// a few hundred products; unscaled (condition number ~2e6) it takes
    /// many more.
    #[test]
    fn a_badly_scaled_chain() {
        let n = 50;
        let s: Vec<f64> = (0..n).map(|k| 10f64.powf(k as f64 / 10.0)).collect();
        let mut apply = |x: &[f64], out: &mut [f64]| {
            for i in 0..n {
                let mut v = 2.0 * s[i] * x[i];
                if i > 0 {
                    v -= 0.9 * (s[i] * s[i - 1]).sqrt() * x[i - 1];
                }
                if i + 1 < n {
                    v -= 0.9 * (s[i] * s[i + 1]).sqrt() * x[i + 1];
                }
                out[i] = v;
            }
        };
        let q: Vec<f64> = (0..n).map(|k| -s[k]).collect();
        let d: Vec<f64> = (0..n).map(|k| 2.0 * s[k]).collect();
        let mut l = vec![0.0; n];
        let out = solve(&mut apply, None, None, &q, &d, &mut l, 1e-9, 5000);
        assert!(out.converged && out.iterations < 400, "{out:?}");
        let mut raw = vec![0.0; n];
        let unscaled = solve(&mut apply, None, None, &q, &vec![1.0; n], &mut raw, 1e-9, 5000);
        assert!(unscaled.iterations > 3 * out.iterations, "{unscaled:?}");
    }

    /// Random coupled problems (A = B B^T + I / 100, B's rows a shared
    /// row plus noise, so the contacts push on each other; q of mixed
    /// sign), whose expansions often fall back to the projected
    /// free-gradient step (98 times in these 60, counted when the test was
    /// written): each answer obeys the contact law, checked on a fresh
    /// product A l + q.
    #[test]
    fn coupled_problems_obey_the_contact_law() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for case in 0..60 {
            let m = 6 + case % 10;
            let shared: Vec<f64> = (0..m).map(|_| rng.random::<f64>()).collect();
            let b: Vec<Vec<f64>> = (0..m)
                .map(|_| shared.iter().map(|s| s + 0.3 * rng.random::<f64>()).collect())
                .collect();
            let a: Vec<Vec<f64>> = (0..m)
                .map(|i| {
                    (0..m)
                        .map(|j| (0..m).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { 0.01 } else { 0.0 })
                        .collect()
                })
                .collect();
            let product = |x: &[f64], out: &mut [f64]| {
                for i in 0..m {
                    out[i] = (0..m).map(|j| a[i][j] * x[j]).sum();
                }
            };
            let mut apply = product;
            let q: Vec<f64> = (0..m).map(|_| 4.0 * rng.random::<f64>() - 2.0).collect();
            let d: Vec<f64> = (0..m).map(|i| a[i][i]).collect();
            let mut l = vec![0.0; m];
            let out = solve(&mut apply, None, None, &q, &d, &mut l, 1e-10, 20_000);
            let mut w = vec![0.0; m];
            product(&l, &mut w);
            let law = (0..m).map(|k| (l[k] * d[k]).min(w[k] + q[k]).abs()).fold(0.0, f64::max);
            assert!(out.converged && out.iterations < 100, "case {case}: {out:?}");
            assert!(
                law < 1e-9 && l.iter().all(|&l| l >= 0.0),
                "case {case}: law {law:e}, {l:?}"
            );
        }
    }

    /// A banded problem of 400 contacts, each pressing on its neighbours
    /// (A = pentadiagonal, diagonally dominant; q of mixed sign), solved
    /// with and without the few-entries product: the same answer, its
    /// expansions' trials taken by that product and fewer full products.
    #[test]
    fn the_few_entries_product_saves_full_ones() {
        use rand::{Rng, SeedableRng};
        let m = 400;
        let band = [(1, -0.6), (2, -0.3)];
        let product = |x: &[f64], out: &mut [f64]| {
            for i in 0..m {
                let mut v = 2.0 * x[i];
                for (o, a) in band {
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
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let q: Vec<f64> = (0..m).map(|_| 2.0 * rng.random::<f64>() - 1.3).collect();
        let d = vec![2.0; m];
        let mut full = product;
        let mut plain = vec![0.0; m];
        let without = solve(&mut full, None, None, &q, &d, &mut plain, 1e-10, 20_000);
        let (mut taken, mut x) = (0, vec![0.0; m]);
        let mut few = |at: &[usize], values: &[f64], out: &mut [f64]| {
            x.iter_mut().for_each(|v| *v = 0.0);
            at.iter().zip(values).for_each(|(&k, &v)| x[k] = v);
            product(&x, out);
            taken += 1;
        };
        let mut full = product;
        let mut l = vec![0.0; m];
        let with = solve(&mut full, None, Some(&mut few), &q, &d, &mut l, 1e-10, 20_000);
        assert!(without.converged && with.converged, "{without:?} {with:?}");
        let apart = l.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(apart < 1e-8, "{apart:e}");
        assert!(
            taken > 0 && with.iterations + taken <= without.iterations + 2,
            "{taken} trials, {with:?} against {without:?}"
        );
        assert!(with.iterations < without.iterations, "{with:?} against {without:?}");
    }
}
