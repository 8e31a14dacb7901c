//! Cases against closed forms: Stokes' law, the RPY tensor of Zuk et al.,
//! positive definiteness, and dissipation of elastic energy.

use super::{Bound, Case};
use crate::integrators::{Problem, Settings, Spec};
use crate::mobility::{dense, fmm, DefaultFarField, FarField, Mobility, MobilityKind};
use crate::physics::Physics;
use crate::state::{expand, Plane, State};
use crate::system::System;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Stokes' law 2 (rho_p - rho_f) g a^2 / (9 mu) for one sphere, along the
/// slope in `top` and along full gravity in `side` and `3d`, every mobility.
pub fn stokes_law() -> Case {
    let p = Physics::default();
    let th = p.slope_deg.to_radians();
    let a = 1.3e-3;
    let u = 2.0 * (p.particle_density - p.fluid_density) * p.g * a * a / (9.0 * p.viscosity);
    let cases = [
        (Plane::Top, [0.0, 0.0, 0.0], [0.0, -u * th.sin(), 0.0]),
        (Plane::Side, [0.0, 0.2, 0.5], [0.0, -u * th.sin(), -u * th.cos()]),
        (Plane::ThreeD, [0.1, 0.2, 0.5], [0.0, -u * th.sin(), -u * th.cos()]),
    ];
    let mut worst: f64 = 0.0;
    for kind in MobilityKind::ALL.into_iter().filter(|k| !k.needs_wall()) {
        for (plane, pos, want) in cases {
            let state = State::from_positions(plane, &[pos], vec![a]);
            let mut sys = System::new(p, plane, plane != Plane::Top, kind, vec![a]);
            let mut v = vec![0.0; state.coords.len()];
            sys.velocity(&state.coords, &mut v);
            let got = expand(plane, &v, 1, 0);
            for d in 0..3 {
                worst = worst.max((got[d] - want[d]).abs() / u);
            }
        }
    }
    Case {
        id: "analytic/stokes-law".into(),
        checks: "one sphere settles at the Stokes speed in top, side and 3d, for every free-space mobility".into(),
        truth: "Stokes' law 2 (rho_p - rho_f) g a^2 / (9 mu)".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(1e-12),
    }
}

/// The closed-form M_12 of Zuk, Wajnryb, Mizerski & Szymczak (2014) as
/// printed there, with viscosity `mu`: coefficients of I and of rhat rhat.
pub fn zuk(a1: f64, a2: f64, r: f64, mu: f64) -> (f64, f64) {
    if r > a1 + a2 {
        let s = a1 * a1 + a2 * a2;
        let pre = 1.0 / (8.0 * PI * mu * r);
        (pre * (1.0 + s / (3.0 * r * r)), pre * (1.0 - s / (r * r)))
    } else if r > (a1 - a2).abs() {
        let pre = 1.0 / (6.0 * PI * mu * a1 * a2);
        let d2 = (a1 - a2).powi(2);
        let iso = (16.0 * r.powi(3) * (a1 + a2) - (d2 + 3.0 * r * r).powi(2)) / (32.0 * r.powi(3));
        let rr = 3.0 * (d2 - r * r).powi(2) / (32.0 * r.powi(3));
        (pre * iso, pre * rr)
    } else {
        (1.0 / (6.0 * PI * mu * a1.max(a2)), 0.0)
    }
}

fn unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
    let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    v.map(|c| c / n)
}

/// Velocities of two spheres for random forces and orientations, r/a from
/// 0.3 to 10 (all three branches), equal and unequal radii, through the
/// packed product with the default far field, against [`zuk`]. Also
/// reports how many pairs fell in each branch.
pub fn two_sphere_closed_form() -> (Case, [usize; 3]) {
    let far_field = DefaultFarField::accuracy().map_or(FarField::Direct, |accuracy| FarField::Fmm { accuracy });
    two_sphere_closed_form_with(far_field)
}

/// [`two_sphere_closed_form`] with the pair sum by `far_field`.
pub fn two_sphere_closed_form_with(far_field: FarField) -> (Case, [usize; 3]) {
    let mu = Physics::default().viscosity;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let a = 1e-3;
    let mut branches = [0usize; 3];
    let mut worst: f64 = 0.0;
    for (a1, a2) in [(a, a), (a, 0.6 * a), (0.75 * a, 1.25 * a)] {
        for k in 0..=60 {
            let r = a * 0.3 * (10.0f64 / 0.3).powf(k as f64 / 60.0);
            let n = unit(&mut rng);
            let f = [unit(&mut rng), unit(&mut rng)].map(|u| u.map(|c| c * 1e-6));
            let pos = [
                [0.01, -0.02, 0.03],
                [0.01 - r * n[0], -0.02 - r * n[1], 0.03 - r * n[2]],
            ];
            let coords: Vec<f64> = (0..3).flat_map(|d| [pos[0][d], pos[1][d]]).collect();
            let forces: Vec<f64> = (0..3).flat_map(|d| [f[0][d], f[1][d]]).collect();
            let mut v = vec![0.0; 6];
            Mobility::new(MobilityKind::Rpy, mu)
                .with_far_field(far_field)
                .expect("rpy takes both far fields")
                .apply(3, &[a1, a2], &coords, &forces, &mut v);
            let (c_iso, c_rr) = zuk(a1, a2, r, mu);
            branches[if r > a1 + a2 {
                0
            } else if r > (a1 - a2).abs() {
                1
            } else {
                2
            }] += 1;
            let scale = 1e-6 / (6.0 * PI * mu * a1.min(a2));
            for (i, (ai, other)) in [(a1, 1), (a2, 0)].into_iter().enumerate() {
                let fn_dot: f64 = (0..3).map(|d| n[d] * f[other][d]).sum();
                for d in 0..3 {
                    let want = f[i][d] / (6.0 * PI * mu * ai) + c_iso * f[other][d] + c_rr * fn_dot * n[d];
                    worst = worst.max((v[d * 2 + i] - want).abs() / scale);
                }
            }
        }
    }
    // Under `validate --far-field fmm` the separated pair goes through the
    // near sums, whose 1/r takes one Newton step at coarse accuracies.
    let newton = match far_field {
        FarField::Fmm { accuracy } => Some(fmm::Params::for_accuracy(accuracy, 3).newton),
        FarField::Direct => None,
    };
    let case = Case {
        id: "analytic/rpy-two-spheres".into(),
        checks: format!(
            "two-sphere velocities for r/a = 0.3..10, equal and unequal radii, all three RPY branches{}",
            match newton {
                Some(fmm::Newton::One) => ", by fmm's near sum: one Newton step on 1/r".into(),
                Some(fmm::Newton::Two) => ", by fmm's near sum".into(),
                None => String::new(),
            }
        ),
        truth: "closed-form RPY tensor of Zuk, Wajnryb, Mizerski & Szymczak, JFM 741 R5 (2014)".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtMost(newton.map_or(0.0, |n| n.pair_error()).max(1e-12)),
    };
    (case, branches)
}

/// U / U_Stokes of two equal spheres sedimenting, from nadare's RPY
/// kernel, along the line of centres or broadside, at r / a = `x`.
pub fn rpy_pair_speed(x: f64, along: bool) -> f64 {
    let (iso, rr) = crate::mobility::kernels::rpy(1.0, 1.0, x * x);
    1.0 + 6.0 * PI * (iso + if along { rr * x * x } else { 0.0 })
}

/// A random packed configuration: 2..14 spheres of radius 0.5..1.5 mm,
/// crowded into a box so that most overlap and some nest.
pub fn crowded(seed: u64, dims: usize) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(2..=14);
    let radius: Vec<f64> = (0..n).map(|_| rng.random_range(0.5e-3..1.5e-3)).collect();
    let side = rng.random_range(1e-3..6e-3);
    let coords = (0..dims * n).map(|_| rng.random_range(0.0..side)).collect();
    (coords, radius)
}

/// Smallest eigenvalue over largest entry of the dense mobility matrix of
/// a crowded configuration; also its largest asymmetry, relative.
pub fn definiteness(kind: MobilityKind, seed: u64, dims: usize) -> (f64, f64) {
    let (coords, radius) = crowded(seed, dims);
    let m = dense::matrix(kind, Physics::default().viscosity, dims, &radius, &coords);
    let scale = m.amax();
    let asym = (&m - m.transpose()).amax() / scale;
    (m.symmetric_eigen().eigenvalues.min() / scale, asym)
}

/// `rpy` over many crowded polydisperse configurations: the smallest
/// normalised eigenvalue found (must be positive).
pub fn rpy_positive_definite(configurations: u64) -> Case {
    let mut worst = f64::INFINITY;
    for seed in 0..configurations {
        for dims in [2, 3] {
            worst = worst.min(definiteness(MobilityKind::Rpy, seed, dims).0);
        }
    }
    Case {
        id: "analytic/rpy-positive-definite".into(),
        checks: format!("smallest eigenvalue / largest entry of the RPY mobility over {configurations} overlapping polydisperse configurations (2D and 3D)"),
        truth: "positive definiteness of the RPY tensor (Zuk et al. 2014)".into(),
        measured: worst,
        unit: "relative",
        bound: Bound::AtLeast(1e-10),
    }
}

/// `rpy-wall` over the same crowded configurations, read with the last
/// coordinate as the height (side view in 2D): heights from 0, so spheres
/// overlap each other and dip into the wall. Smallest normalised
/// eigenvalue and largest asymmetry.
pub fn rpy_wall_positive_definite(configurations: u64) -> [Case; 2] {
    let (mut worst, mut asym) = (f64::INFINITY, 0.0f64);
    for seed in 0..configurations {
        for dims in [2, 3] {
            let (e, a) = definiteness(MobilityKind::RpyWall, seed, dims);
            worst = worst.min(e);
            asym = asym.max(a);
        }
    }
    let truth = "the Faxen-corrected Blake tensor is symmetric (reciprocity) and, damped as Usabiaga et al. (2017), positive definite";
    [
        Case {
            id: "analytic/rpy-wall-positive-definite".into(),
            checks: format!("smallest eigenvalue / largest entry of the rpy-wall mobility over {configurations} overlapping polydisperse configurations above and into the wall (side and 3d)"),
            truth: truth.into(),
            measured: worst,
            unit: "relative",
            bound: Bound::AtLeast(1e-10),
        },
        Case {
            id: "analytic/rpy-wall-symmetric".into(),
            checks: "largest |M - M^T| / largest entry of the rpy-wall mobility, unequal radii, same configurations".into(),
            truth: truth.into(),
            measured: asym,
            unit: "relative",
            bound: Bound::AtMost(1e-14),
        },
    ]
}

/// The paper's tensor for two equal spheres at r = a: its smallest
/// eigenvalue over the self mobility (analytically -1/4).
pub fn rp_paper_indefinite() -> Case {
    let a = 1e-3;
    let mu = Physics::default().viscosity;
    let coords = [0.0, a, 0.0, 0.0, 0.0, 0.0];
    let m = dense::matrix(MobilityKind::RpPaper, mu, 3, &[a, a], &coords);
    let self_mob = 1.0 / (6.0 * PI * mu * a);
    Case {
        id: "analytic/rp-paper-indefinite".into(),
        checks: "smallest eigenvalue of the rp-paper mobility of two equal spheres at r = a, over the self mobility"
            .into(),
        truth: "broadside 1/6 - 1/8 - 1/12 = -1/24 in units of 1/(pi mu a), i.e. -1/4 of the self term".into(),
        measured: m.symmetric_eigen().eigenvalues.min() / self_mob,
        unit: "relative",
        bound: Bound::Within {
            target: -0.25,
            tolerance: 1e-9,
        },
    }
}

/// A jittered cubic (square in 2D) lattice at spacing 1.8 a: every
/// neighbour pair overlaps by about a tenth of a radius.
pub fn overlapping_cluster(plane: Plane) -> (Vec<[f64; 3]>, Vec<f64>) {
    let a = 1e-3;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut pos = vec![];
    let (nx, nz) = if plane == Plane::ThreeD { (3, 3) } else { (5, 1) };
    for i in 0..nx {
        for j in 0..nx {
            for k in 0..nz {
                let mut p = [0.0; 3];
                for (d, c) in plane.free_axes().iter().zip([i, j, k]) {
                    p[*d] = 1.8 * a * c as f64 + rng.random_range(-0.05..0.05) * a;
                }
                pos.push(p);
            }
        }
    }
    let radius = (0..pos.len()).map(|_| a * rng.random_range(0.9..1.1)).collect();
    (pos, radius)
}

/// Energies below this fraction of E0 are rounding, not dynamics: overlaps
/// of ~1e-9 a, where the pair sums' rounding (a few 1e-16 of terms that
/// nearly cancel) moves spheres as much as the springs do.
pub const ENERGY_FLOOR: f64 = 1e-18;

/// An energy-free relaxation run: E/E0 at each accepted step, the largest
/// rise between steps above [`ENERGY_FLOOR`] (over E0), and E_end / E0.
pub struct Relaxation {
    pub time: Vec<f64>,
    pub energy: Vec<f64>,
    pub worst_rise: f64,
    pub final_ratio: f64,
}

/// Relaxes [`overlapping_cluster`] without gravity for 400 contact times.
/// Steps a relaxation run may take: about five times the most any
/// integrator takes (`rosenbrock` in 3D with RPY, 213481).
const RELAXATION_MAX_STEPS: usize = 1_000_000;

pub fn relaxation(spec: &Spec, kind: MobilityKind, plane: Plane) -> Relaxation {
    let physics = Physics {
        g: 0.0,
        ..Physics::default()
    };
    let (pos, radius) = overlapping_cluster(plane);
    let state = State::from_positions(plane, &pos, radius.clone());
    let mut sys = System::new(physics, plane, false, kind, radius).with_overlap_limit(1.0);
    let mut y = state.coords;
    let mut f = vec![0.0; y.len()];
    let tau = physics.contact_time(1e-3);
    let e0 = sys.forces(&y, &mut f).elastic_energy;
    let mut integ = (spec.build)(&Settings {
        dt: 0.1 * tau,
        tolerance: 1e-9,
    });
    let (mut t, t_end) = (0.0, 400.0 * tau);
    let mut out = Relaxation {
        time: vec![0.0],
        energy: vec![1.0],
        worst_rise: 0.0,
        final_ratio: 1.0,
    };
    while t_end - t > 1e-12 * t_end {
        // A broken mobility can shrink the steps without end: a cap turns
        // that hang into a failure.
        if out.time.len() > RELAXATION_MAX_STEPS {
            out.worst_rise = f64::INFINITY;
            break;
        }
        match integ.advance(&mut sys, &mut y, t_end - t) {
            Ok(h) => t += h,
            Err(_) => {
                out.worst_rise = f64::INFINITY;
                break;
            }
        }
        let e = sys.forces(&y, &mut f).elastic_energy / e0;
        let last = *out.energy.last().unwrap();
        if last > ENERGY_FLOOR {
            out.worst_rise = out.worst_rise.max(e - last);
        }
        out.time.push(t);
        out.energy.push(e);
    }
    out.final_ratio = *out.energy.last().unwrap();
    out
}

/// The two cases of one relaxation run.
pub fn relaxation_cases(spec: &Spec, kind: MobilityKind, plane: Plane, r: &Relaxation) -> [Case; 2] {
    let label = format!("{}/{}/{}", spec.name, kind.name(), plane.name());
    [
        Case {
            id: format!("relaxation/{label}/monotone"),
            checks: format!("largest rise of the elastic energy between steps, over E0 ({label}, no gravity)"),
            truth: "dE/dt = -F.MF <= 0 for a positive definite mobility".into(),
            measured: r.worst_rise,
            unit: "of E0",
            bound: Bound::AtMost(0.0),
        },
        Case {
            id: format!("relaxation/{label}/decay"),
            checks: format!("elastic energy after 400 contact times, over E0 ({label})"),
            truth: "an unconfined overdamped cluster relaxes to zero overlap".into(),
            measured: r.final_ratio,
            unit: "of E0",
            bound: Bound::AtMost(1e-12),
        },
    ]
}
