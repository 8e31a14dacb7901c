//! The `nadare` binary: what it writes, and its errors on bad input.

use assert_cmd::Command;
use std::path::Path;

fn nadare() -> Command {
    Command::cargo_bin("nadare").unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const PAIR: &str = "x,y,z,radius\n0,0,0,1e-3\n3e-3,0,0,1e-3\n";

/// Runs the binary on a scene and returns (success, stderr).
fn run_scene(scene: &str, particles: Option<&str>) -> (bool, String, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "scene.toml", scene);
    if let Some(p) = particles {
        write(dir.path(), "particles.csv", p);
    }
    let out = nadare()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    (out.status.success(), String::from_utf8(out.stderr).unwrap(), dir)
}

#[test]
fn run_writes_trajectory_summary_and_final_state() {
    let scene = "[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[run]\nt_end = 1e-5\noutput_interval = 5e-6\n";
    let (ok, err, dir) = run_scene(scene, Some(PAIR));
    assert!(ok, "{err}");
    let out = dir.path().join("out");
    let traj = std::fs::read_to_string(out.join("trajectory.lammpstrj")).unwrap();
    assert_eq!(traj.matches("ITEM: TIME\n").count(), 3);
    assert!(traj.contains("ITEM: ATOMS id type radius x y z vx vy vz fx fy fz\n"));
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 4);
    assert!(summary.starts_with(
        "time,step,dt,rejected,centroid_x,centroid_y,centroid_z,front_y,max_overlap_ratio,elastic_energy"
    ));
    let fin = std::fs::read_to_string(out.join("final.csv")).unwrap();
    assert!(fin.starts_with("id,x,y,z,radius\n"));
    // final.csv is itself a particle file.
    let (p, r) = nadare::io::particles::read(&out.join("final.csv")).unwrap();
    assert_eq!((p.len(), r.len()), (2, 2));
    assert!(p[0][1] < 0.0, "the pair slid downslope");
}

#[test]
fn velocities_prints_one_evaluation_with_17_digits() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "particles.csv", PAIR);
    let scene = write(
        dir.path(),
        "scene.toml",
        "[initial]\nkind = \"file\"\npath = \"particles.csv\"\n",
    );
    let out = nadare().arg("velocities").arg(&scene).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("id,x,y,z,radius,fx,fy,fz,vx,vy,vz"));
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(row.len(), 11);
    let vy: f64 = row[9].parse().unwrap();
    assert!(vy < 0.0);
    assert_eq!(
        row[9]
            .trim_start_matches('-')
            .split('e')
            .next()
            .unwrap()
            .replace('.', "")
            .len(),
        17
    );
}

#[test]
fn help_explains_every_command() {
    for cmd in [&["--help"][..], &["run", "--help"], &["velocities", "--help"]] {
        let out = nadare().args(cmd).output().unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("Usage"), "{cmd:?}");
    }
    let run = String::from_utf8(nadare().args(["run", "--help"]).output().unwrap().stdout).unwrap();
    assert!(run.contains("--out") && run.contains("embedded demo"));
}

#[test]
fn integrators_lists_the_registry() {
    let out = String::from_utf8(nadare().arg("integrators").output().unwrap().stdout).unwrap();
    for spec in nadare::integrators::REGISTRY {
        assert!(out.contains(spec.name));
    }
}

/// Each bad input: non-zero exit, one message naming the file and the key
/// or row, no panic.
#[test]
fn bad_input_gets_a_clear_error() {
    let file = "[initial]\nkind = \"file\"\npath = \"particles.csv\"\n";
    let cases: &[(&str, Option<&str>, &[&str])] = &[
        ("[fluid\nviscosity = 1", None, &["scene.toml", "line 1"]),
        ("[fluid]\nviscosty = 1.0\n", None, &["scene.toml", "viscosty"]),
        ("[fluid]\nviscosity = \"thick\"\n", None, &["scene.toml", "viscosity"]),
        (
            "[fluid]\nviscosity = -1.0\n",
            None,
            &["scene.toml", "fluid.viscosity", "positive"],
        ),
        ("[contact]\nstiffness = 0.0\n", None, &["contact.stiffness"]),
        ("[gravity]\nslope_deg = 90.0\n", None, &["gravity.slope_deg", "[0, 90)"]),
        ("[fluid]\nviscosity = nan\n", None, &["fluid.viscosity", "finite"]),
        ("[run]\nt_end = -1.0\n", None, &["run.t_end"]),
        ("[integrator]\ndt = 0.0\n", None, &["integrator.dt"]),
        (
            "[integrator]\nkind = \"rk99\"\n",
            None,
            &["integrator.kind", "rk99", "euler, heun, adaptive"],
        ),
        (
            "[hydrodynamics]\nmobility = \"lattice\"\n",
            None,
            &["hydrodynamics.mobility", "rpy, rp-paper, stokes-drag"],
        ),
        ("[scene]\nplane = \"top\"\nwall = true\n", None, &["scene.wall"]),
        (
            "[scene]\nplane = \"diagonal\"\n",
            None,
            &["scene.toml", "top", "side", "3d"],
        ),
        (file, None, &["particles.csv"]),
        (file, Some("x,y,radius\n0,0,1e-3\n"), &["particles.csv", "row 1", "`z`"]),
        (
            file,
            Some("x,y,z,radius\n0,0,0,1e-3\n0,zero,0,1e-3\n"),
            &["particles.csv", "row 3", "`y`"],
        ),
        (
            file,
            Some("x,y,z,radius\n0,0,0,-1e-3\n"),
            &["particles.csv", "row 2", "radius"],
        ),
        (
            file,
            Some("x,y,z,radius\n0,0,0,inf\n"),
            &["particles.csv", "row 2", "finite"],
        ),
        (file, Some("x,y,z,radius\n"), &["particles.csv", "no spheres"]),
        (
            file,
            Some("x,y,z,radius\n0,0,1e-3,1e-3\n"),
            &["particles.csv", "row 2", "plane `top` holds z = 0"],
        ),
        (
            "[scene]\nplane = \"3d\"\n[initial]\nkind = \"file\"\npath = \"particles.csv\"\n",
            Some("x,y,z,radius\n0,0,-1e-3,1e-3\n"),
            &["particles.csv", "row 2", "below the slope"],
        ),
        (
            "[initial]\ncount = 5000\ndisk_radius = 0.01\n",
            None,
            &["initial.count", "could place only"],
        ),
    ];
    for (scene, particles, needles) in cases {
        let (ok, err, _dir) = run_scene(scene, *particles);
        assert!(!ok, "accepted: {scene}");
        assert!(!err.contains("panicked"), "{scene}: {err}");
        for needle in *needles {
            assert!(err.contains(needle), "for\n{scene}\nmessage lacks `{needle}`:\n{err}");
        }
    }
}

#[test]
fn the_embedded_demo_is_valid_and_its_front_moves_downslope() {
    let mut scene = nadare::scenes::Scene::demo();
    assert_eq!(scene.initial.len(), 300);
    scene.t_end = 2e-4;
    scene.output_interval = 1e-4;
    let dir = tempfile::tempdir().unwrap();
    let mut fronts = vec![];
    let report = nadare::driver::run(&scene, dir.path(), Default::default(), |row| fronts.push(row.front_y)).unwrap();
    assert_eq!(report.frames, 3);
    assert!(fronts[2] < fronts[0] - 1e-3, "front {fronts:?}");
}

#[test]
fn validate_quick_writes_a_passing_report_with_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = nadare()
        .args(["validate", "--quick", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.path().join("REPORT.md")).unwrap();
    assert!(report.contains(", 0 failed,"), "{report}");
    assert!(!report.contains("**FAIL**"));
    for png in [
        "convergence-separating-pair.png",
        "two-spheres.png",
        "cloud-side.png",
        "lammps.png",
        "relaxation.png",
    ] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000, "{png}");
        assert!(report.contains(&format!("]({png})")), "{png} not in the report");
    }
}
