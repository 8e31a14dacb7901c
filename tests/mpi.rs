//! The `mpi` feature (docs/mpi.md): `nadare run` under `mpiexec -n 1` and
//! `-n 2` writes the same bytes as a run without mpiexec, with the pair sum,
//! the wall's image sum, the fast far field and the contact springs spread
//! over the ranks.
//! Needs `mpiexec` on the PATH (Debian: mpich), or its path in $MPIEXEC.
#![cfg(feature = "mpi")]

use std::path::Path;
use std::process::Command;

/// The files a run writes whose bytes must not depend on the rank count
/// (`run.toml` records the ranks and threads, so it does).
const OUTPUTS: [&str; 5] = [
    "trajectory.lammpstrj",
    "summary.csv",
    "final.csv",
    "final.data",
    "checkpoint.bin",
];

/// 301 spheres (an odd count: the two ranks' blocks differ) sliding in the
/// top view, RPY, adaptive steps: the springs evaluated at every step, the
/// direct pair sum at every evaluation.
const TOP: &str = r#"
[initial]
kind = "circle"
count = 301
radius = 1.0e-3
seed = 3
disk_radius = 0.03

[run]
t_end = 1.0e-3
output_interval = 1.0e-4
"#;

/// 301 spheres pressed onto the slope in the side view, `rpy-wall` (the
/// image sum), contact-implicit steps.
const SIDE: &str = r#"
[units]
reduced = true

[scene]
plane = "side"

[hydrodynamics]
mobility = "rpy-wall"

[initial]
kind = "triangle"
count = 301
radius = 5.0e-4
seed = 2
triangle_base = 70.0
triangle_height = 70.0

[integrator]
kind = "implicit"
tolerance = 0.1

[run]
t_end = 3.0
output_interval = 0.5
"#;

fn mpiexec() -> String {
    std::env::var("MPIEXEC").unwrap_or_else(|_| "mpiexec".into())
}

/// Runs `scene` in `dir/out`, under `mpiexec -n ranks` when given, and
/// returns its standard error.
fn run(dir: &Path, scene: &Path, ranks: Option<usize>, out: &str) -> String {
    let nadare = env!("CARGO_BIN_EXE_nadare");
    let mut cmd = match ranks {
        Some(n) => {
            let mut c = Command::new(mpiexec());
            // One thread per rank: two ranks fill this project's 2 cores.
            c.args(["-n", &n.to_string(), nadare, "run", "--threads", "1"]);
            c
        }
        None => {
            let mut c = Command::new(nadare);
            c.arg("run");
            c
        }
    };
    let output = cmd
        .arg(scene)
        .arg("--out")
        .arg(dir.join(out))
        .output()
        .expect("mpiexec runs (install mpich, or set MPIEXEC)");
    let err = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{ranks:?} ranks: {err}");
    err
}

fn same_bytes(dir: &Path, a: &str, b: &str) {
    for file in OUTPUTS {
        let (x, y) = (dir.join(a).join(file), dir.join(b).join(file));
        let (x, y) = (std::fs::read(&x).unwrap(), std::fs::read(&y).unwrap());
        assert!(x == y, "{file} differs between {a} and {b}");
    }
}

/// The scene's runs on one process, one rank and two ranks, byte for byte;
/// returns the summary of the plain run.
fn identical_on_any_rank_count(scene: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    run(dir.path(), &path, None, "plain");
    run(dir.path(), &path, Some(1), "one");
    let err = run(dir.path(), &path, Some(2), "two");
    assert!(err.contains("2 MPI ranks"), "{err}");
    same_bytes(dir.path(), "plain", "one");
    same_bytes(dir.path(), "plain", "two");
    let record = std::fs::read_to_string(dir.path().join("two/run.toml")).unwrap();
    assert!(record.contains("ranks = 2"), "{record}");
    std::fs::read_to_string(dir.path().join("plain/summary.csv")).unwrap()
}

/// Nonzero elastic energy in some frame: the springs were exercised.
fn touches(summary: &str) -> bool {
    summary
        .lines()
        .skip(1)
        .any(|row| row.rsplit(',').next().unwrap().parse::<f64>().unwrap() > 0.0)
}

#[test]
fn top_view_rpy_is_identical_on_any_rank_count() {
    let summary = identical_on_any_rank_count(TOP);
    assert!(touches(&summary), "no contacts: the springs went untested\n{summary}");
}

#[test]
fn side_view_rpy_wall_is_identical_on_any_rank_count() {
    let summary = identical_on_any_rank_count(SIDE);
    assert!(touches(&summary), "no contacts: the springs went untested\n{summary}");
}

/// The fast far field spread over the ranks (each its boxes' local
/// expansions and rows): the top view's `rpy` and a 3D pile's `rpy-wall`,
/// 1200 spheres so that boxes are far and every rank owns some.
#[test]
fn fmm_is_identical_on_any_rank_count() {
    let top = TOP
        .replace("count = 301", "count = 1201")
        .replace("disk_radius = 0.03", "disk_radius = 0.06")
        .replace(
            "[run]",
            "[hydrodynamics]\nfar_field = \"fmm\"\naccuracy = 1e-4\n\n[run]",
        );
    identical_on_any_rank_count(&top);
    let pile = r#"
[units]
reduced = true

[scene]
plane = "3d"

[hydrodynamics]
mobility = "rpy-wall"
far_field = "fmm"

[initial]
kind = "wedge"
count = 1201
radius = 5.0e-4
seed = 2
wedge_base = 60.0
wedge_height = 16.0
wedge_width = 40.0

[integrator]
kind = "implicit"
tolerance = 0.1

[run]
t_end = 0.5
output_interval = 0.25
"#;
    let summary = identical_on_any_rank_count(pile);
    assert!(touches(&summary), "no contacts: the springs went untested\n{summary}");
}

/// Commands that run no single simulation would repeat it on every rank.
#[test]
fn other_commands_refuse_several_ranks() {
    let output = Command::new(mpiexec())
        .args(["-n", "2", env!("CARGO_BIN_EXE_nadare"), "presets"])
        .output()
        .expect("mpiexec runs");
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("run this one without mpiexec"), "{err}");
}
