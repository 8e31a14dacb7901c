//! Golden runs: a small 2D and a small 3D scene through `driver::run`.
//! Integer counts and rounded summaries are insta snapshots; the full
//! trajectories are CSV files compared with a relative tolerance.
//! `NADARE_BLESS=1 cargo test --test golden` rewrites the trajectory CSVs;
//! `cargo insta review` (or INSTA_UPDATE=always) the snapshots.
//!
//! A scene with pair hydrodynamics has a golden per pair-sum kernel: the
//! AVX-512 kernel's reciprocal square root and Newton steps round
//! differently from the portable lanes' division (both within 1e-15 of
//! the plain sum per pair), and the differences grow along a run, so its
//! bits depend on the CPU. The machine's own kernel's golden is checked.

use nadare::driver;
use nadare::scenes::Scene;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Relative tolerance on positions and velocities, of the value or, when
/// larger, of one radius (positions) or of the Stokes speed (velocities:
/// a resting sphere's velocity is a small difference of large terms).
const RTOL: f64 = 1e-9;

fn golden_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(name)
}

/// Frames of a dump as (time, rows of the 11 numeric columns after id and type).
fn read_dump(path: &Path) -> Vec<(f64, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let frames = nadare::io::lammps::read_dump(&text, path).unwrap();
    frames
        .into_iter()
        .map(|f| {
            assert_eq!(f.columns.join(" "), "id type radius x y z vx vy vz fx fy fz");
            (f.time.unwrap(), f.rows.into_iter().map(|r| r[2..].to_vec()).collect())
        })
        .collect()
}

fn trajectory_csv(frames: &[(f64, Vec<Vec<f64>>)]) -> String {
    let mut s = String::from("time,id,radius,x,y,z,vx,vy,vz\n");
    for (t, rows) in frames {
        for (i, r) in rows.iter().enumerate() {
            write!(s, "{t:e},{}", i + 1).unwrap();
            for v in &r[..7] {
                write!(s, ",{v:e}").unwrap();
            }
            s.push('\n');
        }
    }
    s
}

fn sig6(x: f64) -> String {
    format!("{x:.5e}")
}

/// The pair-sum kernel this machine runs: the suffix of its goldens.
fn kernel() -> &'static str {
    if nadare::mobility::fast::avx512() {
        ""
    } else {
        "-portable"
    }
}

/// Checks the golden `name` (in `tests/golden/name`); with `per_kernel`,
/// the snapshot and trajectory of this machine's pair-sum kernel.
fn golden(name: &str, per_kernel: bool) {
    let dir = golden_dir(name);
    let suffix = if per_kernel { kernel() } else { "" };
    let scene = Scene::from_file(&dir.join("scene.toml")).unwrap();
    let out = tempfile::tempdir().unwrap();
    let report = driver::run(&scene, out.path(), Default::default(), ()).unwrap();
    let frames = read_dump(&out.path().join("trajectory.lammpstrj"));
    assert_eq!(frames.len(), report.frames);

    let last = report.last;
    let summary = format!(
        "frames: {}\nsteps: {}\nrejected: {}\nevaluations: {}\ncentroid: [{}, {}, {}]\nfront_y: {}\nmax_overlap_ratio: {}\nelastic_energy: {}\n",
        report.frames,
        report.stats.steps,
        report.stats.rejected,
        report.stats.evaluations,
        sig6(last.centroid[0]),
        sig6(last.centroid[1]),
        sig6(last.centroid[2]),
        sig6(last.front_y),
        sig6(last.max_overlap_ratio),
        sig6(last.elastic_energy),
    );
    insta::with_settings!({ snapshot_path => dir.clone(), prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!(format!("{name}{suffix}"), summary);
    });

    let golden_csv = dir.join(format!("trajectory{suffix}.csv"));
    let got = trajectory_csv(&frames);
    if std::env::var_os("NADARE_BLESS").is_some() {
        std::fs::write(&golden_csv, &got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&golden_csv).unwrap();
    let (got, want): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    assert_eq!(got.len(), want.len(), "{name}: rows");
    let mut worst: f64 = 0.0;
    for (row, (g, w)) in got.iter().zip(&want).enumerate().skip(1) {
        let g: Vec<f64> = g.split(',').map(|v| v.parse().unwrap()).collect();
        let w: Vec<f64> = w.split(',').map(|v| v.parse().unwrap()).collect();
        let radius = w[2];
        let stokes = scene.physics.stokes_speed(nadare::state::Plane::ThreeD, radius);
        for c in 0..g.len() {
            let floor = match c {
                3..6 => radius,
                6..9 => stokes,
                _ => 0.0,
            };
            let err = (g[c] - w[c]).abs() / (w[c].abs().max(floor).max(f64::MIN_POSITIVE));
            worst = worst.max(err);
            assert!(
                err <= RTOL,
                "{name}: row {} column {c}: {} vs golden {}",
                row + 1,
                g[c],
                w[c]
            );
        }
    }
    eprintln!("{name}: worst relative deviation {worst:e}");
}

#[test]
fn golden_top_view_disk() {
    golden("top-disk", true);
}

/// One golden: its pair sum's rounding stays far inside the tolerance over
/// this short run (7.8e-12 off the AVX-512 golden with the portable
/// lanes, measured).
#[test]
fn golden_3d_pile_on_the_slope() {
    golden("pile-3d", false);
}
