//! The resistance problem: the forces f a set of sphere velocities v
//! exert on the fluid, M f = v, by conjugate gradients on the mobility
//! (symmetric positive definite), for the inertial model's hydrodynamic
//! force -R v = -M^-1 v.

use super::Mobility;
use crate::error::StepError;
use crate::neighbours::Pair;

/// Iterations allowed; the Jacobi-preconditioned mobility of a pile is
/// well conditioned (tests/inertia.rs measures the counts).
const MAX_ITERATIONS: usize = 500;

impl Mobility {
    /// f = M^-1 v at `coords` to a relative residual `rtol` (with `fmm`
    /// at least ten times its accuracy, the products' own), by conjugate
    /// gradients preconditioned with the self drag `drag` (6 pi mu a_i per
    /// sphere), from the guess f = 6 pi mu a v (exact without pair terms),
    /// so that the result depends on the state alone. `near` is the
    /// contact list, as for [`Mobility::apply_with_pairs`]. Returns the
    /// iterations taken.
    #[allow(clippy::too_many_arguments)]
    pub fn resist(
        &mut self,
        dims: usize,
        radius: &[f64],
        drag: &[f64],
        coords: &[f64],
        near: &[Pair],
        v: &[f64],
        f: &mut [f64],
        rtol: f64,
    ) -> Result<usize, StepError> {
        let n = radius.len();
        for (k, (f, v)) in f.iter_mut().zip(v).enumerate() {
            *f = drag[k % n] * v;
        }
        if self.kind == super::MobilityKind::StokesDrag {
            return Ok(0);
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut mf = vec![0.0; f.len()];
        self.apply_with_pairs(dims, radius, coords, f, near, &mut mf);
        let mut r: Vec<f64> = v.iter().zip(&mf).map(|(v, m)| v - m).collect();
        let floor = match self.far_field {
            super::FarField::Fmm { accuracy } => 10.0 * accuracy,
            super::FarField::Direct => 0.0,
        };
        let goal = rtol.max(floor) * dot(v, v).sqrt();
        let mut z: Vec<f64> = r.iter().enumerate().map(|(k, r)| drag[k % n] * r).collect();
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        for it in 0..=MAX_ITERATIONS {
            if dot(&r, &r).sqrt() <= goal {
                return Ok(it);
            }
            if it == MAX_ITERATIONS {
                break;
            }
            self.apply_with_pairs(dims, radius, coords, &p, near, &mut mf);
            let alpha = rz / dot(&p, &mf);
            for k in 0..f.len() {
                f[k] += alpha * p[k];
                r[k] -= alpha * mf[k];
                z[k] = drag[k % n] * r[k];
            }
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for (p, z) in p.iter_mut().zip(&z) {
                *p = z + beta * *p;
            }
        }
        Err(StepError::NotConverged {
            what: "the resistance solve M f = v",
            iterations: MAX_ITERATIONS,
            hint: "",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mobility::MobilityKind;

    /// 27 spheres on a lattice with RPY: the solve meets its tolerance in
    /// few iterations, M f = v to it; asked for a zero residual it reaches
    /// one, by underflow (in 250 when measured), so its failure is not
    /// reached here.
    #[test]
    fn the_solve_meets_its_tolerance() {
        let n = 27;
        let radius = vec![1.0; n];
        let mut coords = vec![0.0; 3 * n];
        for k in 0..n {
            for (d, c) in [k % 3, (k / 3) % 3, k / 9].into_iter().enumerate() {
                coords[d * n + k] = 2.5 * c as f64;
            }
        }
        let drag = vec![6.0 * std::f64::consts::PI; n];
        let v: Vec<f64> = (0..3 * n).map(|k| (0.7 * k as f64).sin()).collect();
        let mut m = Mobility::new(MobilityKind::Rpy, 1.0);
        let mut f = vec![0.0; 3 * n];
        let it = m.resist(3, &radius, &drag, &coords, &[], &v, &mut f, 1e-10).unwrap();
        assert!(it > 2 && it < 100, "{it} iterations");
        let mut back = vec![0.0; 3 * n];
        m.apply_with_pairs(3, &radius, &coords, &f, &[], &mut back);
        let norm = |x: &mut dyn Iterator<Item = f64>| x.map(|x| x * x).sum::<f64>().sqrt();
        let miss = norm(&mut back.iter().zip(&v).map(|(b, v)| b - v)) / norm(&mut v.iter().copied());
        assert!(miss <= 1e-10, "M f = v to {miss:e}");
        let exact = m.resist(3, &radius, &drag, &coords, &[], &v, &mut f, 0.0).unwrap();
        assert!(
            (100..MAX_ITERATIONS).contains(&exact),
            "{exact} iterations to a zero residual"
        );
    }
}
