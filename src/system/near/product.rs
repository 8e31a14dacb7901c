//! The near field's product inside one block, in vector lanes.

use super::entries;

/// Lanes of the pair loop's sums: a fixed count, so the sums' order and
/// bits are the same with every instruction set.
const LANES: usize = 4;

/// v += M f over one block's pairs: `m` spheres, forces and velocities
/// axis by axis, `tensors` its rows as [`super::NearField`] stores them.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
pub(super) fn block_product<const D: usize>(m: usize, tensors: &[f64], f: &[f64], v: &mut [f64]) {
    let s = entries(D);
    let mut start = 0;
    for p in 0..m.saturating_sub(1) {
        let len = m - 1 - p;
        let row = &tensors[start..start + s * len];
        start += s * len;
        // From sphere p on: index 0 is p, index 1 + q the row's pair q.
        let fj: [&[f64]; D] = std::array::from_fn(|k| &f[k * m + p..(k + 1) * m]);
        let fi: [f64; D] = std::array::from_fn(|k| fj[k][0]);
        let mut axes = v.chunks_exact_mut(m);
        let mut vj: [&mut [f64]; D] = std::array::from_fn(|_| &mut axes.next().expect("one slice per axis")[p..]);
        let mut t: [&[f64]; 6] = [&[]; 6];
        for (e, t) in t.iter_mut().take(s).enumerate() {
            *t = &row[e * len..(e + 1) * len];
        }
        // Sphere p's velocity, summed lane by lane.
        let mut acc = [[0.0f64; LANES]; D];
        let whole = len / LANES * LANES;
        for c in (0..whole).step_by(LANES) {
            for lane in 0..LANES {
                pair(&t, &fj, fi, &mut vj, &mut acc, c + lane, lane);
            }
        }
        for q in whole..len {
            pair(&t, &fj, fi, &mut vj, &mut acc, q, q - whole);
        }
        for (vj, a) in vj.iter_mut().zip(&acc) {
            vj[0] += a.iter().sum::<f64>();
        }
    }
}

/// [`block_product`] in the plane, its lanes written out so that they
/// vectorise: the same sums in the same order.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq", "x86_64+avx2+fma"))]
pub(super) fn plane_product(m: usize, tensors: &[f64], f: &[f64], v: &mut [f64]) {
    let (fx, fy) = f.split_at(m);
    let (vx, vy) = v.split_at_mut(m);
    let mut start = 0;
    for p in 0..m.saturating_sub(1) {
        let len = m - 1 - p;
        let (txx, rest) = tensors[start..start + 3 * len].split_at(len);
        let (txy, tyy) = rest.split_at(len);
        start += 3 * len;
        let (fi, fj) = ([fx[p], fy[p]], (&fx[p + 1..], &fy[p + 1..]));
        let (vix, vjx) = vx[p..].split_first_mut().expect("p < m");
        let (viy, vjy) = vy[p..].split_first_mut().expect("p < m");
        let (mut ax, mut ay) = ([0.0f64; LANES], [0.0f64; LANES]);
        let whole = len / LANES * LANES;
        for c in (0..whole).step_by(LANES) {
            let lane = |x: &[f64]| -> [f64; LANES] { x[c..c + LANES].try_into().expect("LANES") };
            let (a, b, t) = (lane(txx), lane(txy), lane(tyy));
            let (gx, gy) = (lane(fj.0), lane(fj.1));
            let (mut ux, mut uy) = (lane(vjx), lane(vjy));
            for l in 0..LANES {
                ax[l] += a[l] * gx[l];
                ax[l] += b[l] * gy[l];
                ay[l] += b[l] * gx[l];
                ay[l] += t[l] * gy[l];
                ux[l] += a[l] * fi[0];
                ux[l] += b[l] * fi[1];
                uy[l] += b[l] * fi[0];
                uy[l] += t[l] * fi[1];
            }
            vjx[c..c + LANES].copy_from_slice(&ux);
            vjy[c..c + LANES].copy_from_slice(&uy);
        }
        let mut acc = [ax, ay];
        for q in whole..len {
            let (l, (a, b, c)) = (q - whole, (txx[q], txy[q], tyy[q]));
            acc[0][l] += a * fj.0[q];
            vjx[q] += a * fi[0];
            acc[0][l] += b * fj.1[q];
            vjx[q] += b * fi[1];
            acc[1][l] += b * fj.0[q];
            vjy[q] += b * fi[0];
            acc[1][l] += c * fj.1[q];
            vjy[q] += c * fi[1];
        }
        *vix += acc[0].iter().sum::<f64>();
        *viy += acc[1].iter().sum::<f64>();
    }
}

/// Pair q of a row (sphere 1 + q of the row's slices): its velocity from
/// sphere p's force, and p's from its own, into lane `lane`.
#[inline(always)]
fn pair<const D: usize>(
    t: &[&[f64]; 6],
    fj: &[&[f64]; D],
    fi: [f64; D],
    vj: &mut [&mut [f64]; D],
    acc: &mut [[f64; LANES]; D],
    q: usize,
    lane: usize,
) {
    let mut e = 0;
    for k in 0..D {
        for l in k..D {
            let t = t[e][q];
            e += 1;
            acc[k][lane] += t * fj[l][q + 1];
            vj[k][q + 1] += t * fi[l];
            if l != k {
                acc[l][lane] += t * fj[k][q + 1];
                vj[l][q + 1] += t * fi[k];
            }
        }
    }
}
