//! The fast far field against the direct sum: velocities to the requested
//! accuracy over random and crowded polydisperse configurations, the error
//! estimate's honesty (requested against measured), and the settings it
//! refuses.

use nadare::mobility::fmm::{self, Params};
use nadare::mobility::{FarField, Mobility, MobilityKind};
use nadare::neighbours::CellList;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MU: f64 = 1.82e-5;
const A: f64 = 1e-3;

/// A named configuration: dims, radii, packed coordinates, packed forces.
struct Config {
    name: String,
    dims: usize,
    radius: Vec<f64>,
    coords: Vec<f64>,
    forces: Vec<f64>,
}

fn pack(dims: usize, points: &[[f64; 3]]) -> Vec<f64> {
    let n = points.len();
    let mut c = vec![0.0; dims * n];
    for (i, p) in points.iter().enumerate() {
        for d in 0..dims {
            c[d * n + i] = p[d];
        }
    }
    c
}

/// Spheres of radii A (1 +- 0.3), or a 1:3 mixture, at random in a box at
/// area or volume fraction about 0.1 ("random"); or ("crowded") a pile
/// at fraction about 0.5 in which neighbours overlap by up to a tenth of a
/// radius, with a tenth of the spheres strewn far from it, so that the tree
/// is deep where the pile is and the near sums take overlapping pairs.
///
/// Forces are random, with a net force ("... pulled": gravity's share), or
/// without ("... balanced": contact forces' share), where the monopoles
/// cancel and the same absolute error is a larger relative one.
fn config(kind: &str, dims: usize, n: usize, seed: u64) -> Config {
    let (kind, bias) = match kind.strip_suffix(" balanced") {
        Some(k) => (k, 0.5),
        None => (kind.strip_suffix(" pulled").unwrap_or(kind), 0.8),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius: Vec<f64> = (0..n)
        .map(|i| {
            if kind == "mixture" && i % 5 == 0 {
                3.0 * A
            } else {
                A * (0.7 + 0.6 * rng.random::<f64>())
            }
        })
        .collect();
    let fraction = if kind == "crowded" { 0.5 } else { 0.1 };
    let side = if dims == 2 {
        (n as f64 * std::f64::consts::PI * A * A / fraction).sqrt()
    } else {
        (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * A * A * A / fraction).cbrt()
    };
    let points: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let spread = if kind == "crowded" && i % 10 == 0 { 20.0 } else { 1.0 };
            std::array::from_fn(|d| {
                if d < dims {
                    side * spread * rng.random::<f64>()
                } else {
                    0.0
                }
            })
        })
        .collect();
    let forces: Vec<f64> = (0..dims * n).map(|_| rng.random::<f64>() - bias).collect();
    Config {
        name: format!("{kind} {dims}d N={n} (force bias {bias})"),
        dims,
        radius,
        coords: pack(dims, &points),
        forces,
    }
}

fn velocities(c: &Config, far_field: FarField) -> Vec<f64> {
    let mut v = vec![0.0; c.coords.len()];
    Mobility::new(MobilityKind::Rpy, MU)
        .with_far_field(far_field)
        .unwrap()
        .apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    v
}

/// The pair sum's share of the velocities: v minus the self term.
fn pair_part(c: &Config, v: &[f64]) -> Vec<f64> {
    let n = c.radius.len();
    v.iter()
        .enumerate()
        .map(|(k, vk)| vk - c.forces[k] / (6.0 * std::f64::consts::PI * MU * c.radius[k % n]))
        .collect()
}

fn relative_error(c: &Config, got: &[f64], want: &[f64]) -> f64 {
    let (g, w) = (pair_part(c, got), pair_part(c, want));
    let num: f64 = g.iter().zip(&w).map(|(a, b)| (a - b).powi(2)).sum();
    let den: f64 = w.iter().map(|b| b * b).sum();
    (num / den).sqrt()
}

fn fmm(accuracy: f64) -> FarField {
    FarField::Fmm { accuracy }
}

/// The velocities from `fmm` against the direct sum, at every accuracy
/// from 1e-3 to 1e-10, over random, crowded (piled and strewn, with
/// overlaps) and 1:3 mixture configurations in the plane and in space,
/// on seeds and sizes the parameter tables were not chosen on.
#[test]
fn fmm_velocities_meet_the_requested_accuracy() {
    let mut worst_ratio: f64 = 0.0;
    for dims in [2, 3] {
        for (kind, n) in [
            ("random", 6000),
            ("crowded", 5000),
            ("mixture", 4000),
            ("random balanced", 6000),
            ("crowded balanced", 5000),
            ("mixture balanced", 4000),
        ] {
            let c = config(kind, dims, n, 11);
            let want = velocities(&c, FarField::Direct);
            for accuracy in [1e-3, 1e-4, 1e-6, 1e-8, 1e-10] {
                let e = relative_error(&c, &velocities(&c, fmm(accuracy)), &want);
                assert!(e <= accuracy, "{}: asked {accuracy:e}, measured {e:.3e}", c.name);
                worst_ratio = worst_ratio.max(e / accuracy);
            }
        }
    }
    // The tables are not wildly pessimistic either: somewhere the error
    // comes within a factor 30 of what was asked.
    assert!(worst_ratio > 1.0 / 30.0, "worst measured/asked {worst_ratio:.3e}");
}

/// At 30000 spheres (the upper end of the checks) with the default
/// accuracy.
#[test]
fn fmm_holds_its_default_accuracy_at_thirty_thousand_spheres() {
    for dims in [2, 3] {
        let c = config("crowded balanced", dims, 30000, 5);
        let want = velocities(&c, FarField::Direct);
        let e = relative_error(&c, &velocities(&c, fmm(FarField::DEFAULT_ACCURACY)), &want);
        assert!(e <= FarField::DEFAULT_ACCURACY, "{}: measured {e:.3e}", c.name);
    }
}

/// The error estimate a user can ask for (the sampled rows summed
/// directly) is honest: within a factor 3 of the whole error, and so on
/// the same side of the accuracy asked for.
#[test]
fn the_sampled_error_is_the_whole_error() {
    for dims in [2, 3] {
        let c = config("mixture balanced", dims, 10000, 3);
        let n = c.radius.len();
        let want = velocities(&c, FarField::Direct);
        for accuracy in [1e-2, 1e-3] {
            let mut m = Mobility::new(MobilityKind::Rpy, MU)
                .with_far_field(fmm(accuracy))
                .unwrap();
            let mut v = vec![0.0; c.coords.len()];
            m.apply(dims, &c.radius, &c.coords, &c.forces, &mut v);
            let whole = relative_error(&c, &v, &want);
            let rows: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    std::array::from_fn(|d| {
                        if d < dims {
                            let k = d * n + i;
                            MU * (v[k] - c.forces[k] / (6.0 * std::f64::consts::PI * MU * c.radius[i]))
                        } else {
                            0.0
                        }
                    })
                })
                .collect();
            let sampled = fmm::sampled_error(
                MobilityKind::Rpy,
                dims,
                &c.radius,
                &c.coords,
                &c.forces,
                &rows,
                400,
                |_| true,
            );
            assert!(
                sampled < 3.0 * whole && whole < 3.0 * sampled,
                "{} at {accuracy:e}: sampled {sampled:.3e}, whole {whole:.3e}",
                c.name
            );
            let stats = m.fmm_stats().unwrap();
            assert!(stats.translations > 0 && stats.direct_pairs < n * n, "{stats:?}");
        }
    }
}

/// rp-paper (the far-field tensor at every distance, touching pairs
/// included) by the same method.
#[test]
fn fmm_takes_rp_paper() {
    let c = config("crowded balanced", 3, 4000, 9);
    let run = |far_field: FarField| {
        let mut v = vec![0.0; c.coords.len()];
        Mobility::new(MobilityKind::RpPaper, MU)
            .with_far_field(far_field)
            .unwrap()
            .apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
        v
    };
    let e = relative_error(&c, &run(fmm(1e-6)), &run(FarField::Direct));
    assert!(e <= 1e-6, "measured {e:.3e}");
}

/// The same bits for one thread and two.
#[test]
fn fmm_does_not_depend_on_the_thread_count() {
    let c = config("crowded", 3, 6000, 2);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| velocities(&c, fmm(1e-6)))
    };
    let (one, two) = (run(1), run(2));
    assert!(one.iter().zip(&two).all(|(a, b)| a.to_bits() == b.to_bits()));
}

/// Degenerate inputs: one sphere, two, a sphere inside another, and many
/// spheres at one point (the tree stops splitting at its depth limit).
#[test]
fn fmm_takes_degenerate_configurations() {
    let cases: Vec<(Vec<f64>, Vec<[f64; 3]>)> = vec![
        (vec![A], vec![[0.0; 3]]),
        (vec![A, 2.0 * A], vec![[0.0; 3], [5.0 * A, 0.0, 0.0]]),
        (vec![A, 3.0 * A], vec![[0.0; 3], [0.5 * A, 0.0, 0.0]]),
        (vec![A; 300], vec![[1e-3, 2e-3, 3e-3]; 300]),
    ];
    for (radius, points) in cases {
        let n = radius.len();
        let mut points = points;
        // The crowd at one point, plus a far sphere so that the tree is deep.
        if n == 300 {
            points[0] = [1.0, 1.0, 1.0];
        }
        let c = Config {
            name: format!("{n} spheres"),
            dims: 3,
            radius,
            coords: pack(3, &points),
            forces: (0..3 * n).map(|k| 1.0 + k as f64 * 0.1).collect(),
        };
        let want = velocities(&c, FarField::Direct);
        let got = velocities(&c, fmm(1e-6));
        assert!(got.iter().all(|v| v.is_finite()), "{}", c.name);
        let scale = want.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let diff = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(diff <= 1e-9 * scale, "{}: {diff:e} of {scale:e}", c.name);
    }
}

/// A run checks the fast far field at every frame on rows summed directly:
/// velocities as the method gives them pass, and the same velocities with
/// their pair part off by 1 % do not.
#[test]
fn the_far_field_check_catches_a_missed_accuracy() {
    let c = config("crowded balanced", 3, 3000, 4);
    let m = Mobility::new(MobilityKind::Rpy, MU).with_far_field(fmm(1e-3)).unwrap();
    let mut m = m;
    let mut v = vec![0.0; c.coords.len()];
    m.apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    let (e, asked) = m
        .far_field_error(c.dims, &c.radius, &c.coords, &c.forces, &v, 128)
        .unwrap();
    assert!(e <= asked, "{e:e}");
    let pair = pair_part(&c, &v);
    let off: Vec<f64> = v.iter().zip(&pair).map(|(vk, pk)| vk + 0.01 * pk).collect();
    let (e, asked) = m
        .far_field_error(c.dims, &c.radius, &c.coords, &c.forces, &off, 128)
        .unwrap();
    assert!(e > asked && (e - 0.01).abs() < 1e-3, "{e:e}");
    let direct = Mobility::new(MobilityKind::Rpy, MU);
    assert!(direct
        .far_field_error(c.dims, &c.radius, &c.coords, &c.forces, &v, 128)
        .is_none());
}

/// Tightened after a product, a mobility's next product is the new
/// rungs' own: the same bits as a fresh mobility set to them (the tables of
/// the order it had are not reused), and closer to the direct sum.
#[test]
fn a_tightened_mobility_computes_at_its_new_order() {
    let c = config("crowded balanced", 3, 3000, 6);
    let want = velocities(&c, FarField::Direct);
    let mut m = Mobility::new(MobilityKind::Rpy, MU).with_far_field(fmm(1e-3)).unwrap();
    let mut v = vec![0.0; c.coords.len()];
    m.apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    let first = relative_error(&c, &v, &want);
    let s = m.fmm_stats().unwrap();
    // One rung: order 8 to 9 (and a smaller opening angle), with boxes
    // still far enough apart for translations.
    assert!(m.tighten(c.dims));
    m.apply(c.dims, &c.radius, &c.coords, &c.forces, &mut v);
    let tight = relative_error(&c, &v, &want);
    assert!(m.fmm_stats().unwrap().translations > 0);
    let mut fresh = Mobility::new(MobilityKind::Rpy, MU).with_far_field(fmm(1e-3)).unwrap();
    fresh.set_tightened(1);
    let mut w = vec![0.0; c.coords.len()];
    fresh.apply(c.dims, &c.radius, &c.coords, &c.forces, &mut w);
    assert!(
        v.iter().zip(&w).all(|(a, b)| a.to_bits() == b.to_bits()),
        "not the fresh mobility's bits"
    );
    assert!(tight < 0.3 * first, "tightened {tight:e}, first {first:e}");
    // The first product's counters count: boxes, translations, direct
    // pairs (fewer than all), and scratch bytes between the by-axis
    // copies (6 f64 a sphere) and 20 kB a sphere (measured: 170 to 1700,
    // docs/scaling.csv).
    let n = c.radius.len();
    assert!(s.boxes > 1 && s.translations > 0, "{s:?}");
    assert!(s.direct_pairs > 0 && s.direct_pairs < n * n, "{s:?}");
    assert!(s.bytes > 48 * n && s.bytes < 20_000 * n, "{s:?}");
}

/// A run with the fast far field goes through its frame checks.
#[test]
fn a_run_with_the_fast_far_field_passes_its_checks() {
    let text = "[hydrodynamics]\nfar_field = \"fmm\"\n[initial]\ncount = 3000\ndisk_radius = 0.1\n[run]\nt_end = 2e-5\noutput_interval = 1e-5\n";
    let scene =
        nadare::scenes::Scene::from_toml(text, std::path::Path::new("fmm.toml"), std::path::Path::new(".")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let report = nadare::driver::run(&scene, dir.path(), Default::default(), ()).unwrap();
    assert_eq!(report.frames, 3);
}

/// `nadare velocities` says what the fast far field's error was, as a
/// run's frame check measures it, and stays within the accuracy.
#[test]
fn velocities_report_the_far_fields_measured_error() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("fmm.toml");
    std::fs::write(
        &scene,
        "[hydrodynamics]\nfar_field = \"fmm\"\naccuracy = 1e-4\n[initial]\ncount = 3000\ndisk_radius = 0.1\n",
    )
    .unwrap();
    let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("nadare"))
        .arg("velocities")
        .arg(&scene)
        .arg("--out")
        .arg(dir.path().join("v.csv"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("fmm: relative 2-norm error"))
        .expect("the error reported");
    assert!(line.ends_with("(hydrodynamics.accuracy = 1e-4)"), "{line}");
    let measured: f64 = line.split_whitespace().nth(8).unwrap().parse().unwrap();
    assert!(measured > 0.0 && measured <= 1e-4, "{line}");
}

/// What `fmm` cannot do, it refuses, naming the key.
#[test]
fn fmm_refuses_what_it_cannot_evaluate() {
    for bad in [0.5, 1e-14, f64::NAN] {
        let e = Mobility::new(MobilityKind::Rpy, MU)
            .with_far_field(fmm(bad))
            .unwrap_err();
        assert!(e.to_string().contains("hydrodynamics.accuracy"), "{e}");
    }
    let scene = |extra: &str| {
        let text = format!("[scene]\nplane = \"side\"\n[integrator]\nkind = \"implicit\"\n[hydrodynamics]\n{extra}\n[initial]\nkind = \"triangle\"\ncount = 20\n");
        nadare::scenes::Scene::from_toml(&text, std::path::Path::new("s.toml"), std::path::Path::new("."))
    };
    let wall = scene("mobility = \"rpy-wall\"\nfar_field = \"fmm\"").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(wall.far_field, fmm(FarField::DEFAULT_ACCURACY));
    let e = scene("accuracy = 1e-6").unwrap_err().to_string();
    assert!(e.contains("hydrodynamics.accuracy"), "{e}");
    let e = scene("far_field = \"fmm\"\naccuracy = 0.5").unwrap_err().to_string();
    assert!(e.contains("hydrodynamics.accuracy"), "{e}");
    let ok = scene("far_field = \"fmm\"").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.far_field, fmm(FarField::DEFAULT_ACCURACY));
}

/// The closed-form two-sphere case of `nadare validate` holds under fmm
/// at the default accuracy (the separated pair through the near sum, one
/// Newton step on 1/r, each term to 3e-8, on AVX-512) and, exact to
/// rounding, under the direct sum; the one-step error is there to be
/// bounded where it exists.
#[test]
fn the_two_sphere_case_holds_under_fmm() {
    use nadare::validation::analytic::two_sphere_closed_form_with;
    let (fast, branches) = two_sphere_closed_form_with(fmm(FarField::DEFAULT_ACCURACY));
    assert!(branches.iter().all(|&b| b > 0), "{branches:?}");
    assert!(fast.pass(), "{}: {:e}", fast.id, fast.measured);
    // The one-step error is AVX-512's (its 14-bit reciprocal square root);
    // the portable lanes elsewhere divide, exactly to rounding.
    if nadare::mobility::fast::avx512() {
        assert!(
            fast.measured > 1e-12,
            "one Newton step left no error: {:e}",
            fast.measured
        );
    } else {
        assert!(
            fast.measured <= 1e-12,
            "the portable lanes erred by {:e}",
            fast.measured
        );
    }
    let (direct, _) = two_sphere_closed_form_with(FarField::Direct);
    assert!(direct.pass() && direct.measured <= 1e-12, "{:e}", direct.measured);
}

/// Prints error and time over orders and opening angles as CSV (how the
/// table in `Params::for_accuracy` was chosen): `cargo test --release
/// --test far_field calibrate -- --ignored --nocapture`.
#[test]
#[ignore]
fn calibrate() {
    println!("dims,config,theta,order,error,seconds");
    for dims in [2, 3] {
        for kind in [
            "random",
            "crowded",
            "mixture",
            "random balanced",
            "crowded balanced",
            "mixture balanced",
        ] {
            let c = config(kind, dims, 20000, 7);
            let want = velocities(&c, FarField::Direct);
            let mut near = Vec::new();
            CellList::default().contacts(c.dims, &c.coords, &c.radius, 0.0, &mut near);
            for theta in [0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8] {
                for order in 3usize..=16 {
                    if theta > 0.35 && order > 14 || theta < 0.35 && order < 8 {
                        continue;
                    }
                    let params = Params {
                        order,
                        theta,
                        leaf: 64,
                        newton: fmm::Newton::Two,
                    };
                    let mut rows = vec![[0.0; 3]; c.radius.len()];
                    let input = fmm::Input {
                        kind: MobilityKind::Rpy,
                        params,
                        dims,
                        radius: &c.radius,
                        coords: &c.coords,
                        forces: &c.forces,
                        near: &near,
                    };
                    let t = std::time::Instant::now();
                    fmm::Fmm::default().pair_sum(&input, &mut rows);
                    let secs = t.elapsed().as_secs_f64();
                    let n = c.radius.len();
                    let mut got = vec![0.0; c.coords.len()];
                    for i in 0..n {
                        for d in 0..dims {
                            got[d * n + i] =
                                rows[i][d] / MU + c.forces[d * n + i] / (6.0 * std::f64::consts::PI * MU * c.radius[i]);
                        }
                    }
                    println!(
                        "{dims},{kind},{theta},{order},{:.3e},{secs:.4}",
                        relative_error(&c, &got, &want)
                    );
                }
            }
        }
    }
}
