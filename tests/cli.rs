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

/// `--threads` is an option of the subcommands that run pair sums only,
/// taken after the subcommand's name or before it, as scripts write it.
#[test]
fn threads_is_an_option_only_where_pair_sums_run() {
    let help = |cmd: &[&str]| String::from_utf8(nadare().args(cmd).arg("--help").output().unwrap().stdout).unwrap();
    for cmd in [
        &["run"][..],
        &["resume"],
        &["velocities"],
        &["validate"],
        &["reproduce"],
    ] {
        assert!(help(cmd).contains("--threads"), "{cmd:?}");
    }
    for what in ["mobility", "work-precision", "stability"] {
        assert!(help(&["bench", what]).contains("--threads"), "bench {what}");
    }
    for cmd in [
        &["presets"][..],
        &["integrators"],
        &["analyze", "dir"],
        &["render", "dir"],
    ] {
        assert!(!help(&cmd[..1]).contains("--threads"), "{cmd:?}");
        let o = nadare().args(cmd).args(["--threads", "1"]).output().unwrap();
        assert!(!o.status.success(), "{cmd:?} --threads");
        let o = nadare().args(["--threads", "1"]).args(cmd).output().unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(
            !o.status.success() && err.contains("runs no pair sums"),
            "--threads {cmd:?}: {err}"
        );
    }
    let o = nadare()
        .args(["--threads", "1", "run", "--threads", "2", "missing.toml"])
        .output()
        .unwrap();
    assert!(String::from_utf8(o.stderr).unwrap().contains("given twice"));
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
        (
            "[contact]\nstiffness = 10.0\nalpha = 1e-4\n",
            None,
            &["contact.alpha", "not both"],
        ),
        ("[contact]\nalpha = -1.0\n", None, &["contact.alpha", "positive"]),
        (
            "[contact]\nrigid = true\nalpha = 1e-4\n[integrator]\nkind = \"implicit\"\n",
            None,
            &["contact.rigid", "not both"],
        ),
        (
            "[contact]\nrigid = true\n",
            None,
            &["contact.rigid", "\"implicit\"", "\"adaptive\""],
        ),
        (
            "[scene]\nplane = \"side\"\n[initial]\nkind = \"triangle\"\ncount = 50\n[integrator]\nkind = \"mts\"\n",
            None,
            &["integrator.kind", "unfit", "`implicit`"],
        ),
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
            // The parser's message shows the line, which names the key.
            &[
                "scene.toml",
                "mobility = \"lattice\"",
                "rpy, rpy-wall, rp-paper, stokes-drag",
            ],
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
            &["initial.count", "would cover 50.04", "jams"],
        ),
        // Below the refusal at 0.6, above what the placement reaches.
        (
            "[initial]\ncount = 58\ndisk_radius = 0.01\n",
            None,
            &["initial.count", "could place only"],
        ),
        (
            "[initial]\nkind = \"triangle\"\n",
            None,
            &["initial.kind", "side-view pile", "scene.plane = \"side\""],
        ),
        (
            "[scene]\nplane = \"side\"\n[initial]\nkind = \"line\"\n",
            None,
            &["initial.kind", "band across the slope", "scene.plane = \"top\""],
        ),
        (
            "[initial]\nkind = \"line\"\nband_thickness = 0.0\n",
            None,
            &["initial.band_thickness", "positive"],
        ),
        (
            "[hydrodynamics]\nmobility = \"rpy-wall\"\n",
            None,
            &["hydrodynamics.mobility", "needs the slope"],
        ),
        (
            "[initial]\nkind = \"circle\"\nband_length = 0.3\n",
            None,
            &[
                "scene.toml",
                "initial.band_length belongs to the line starter",
                "initial.kind = \"circle\"",
            ],
        ),
        (
            "[initial]\nkind = \"file\"\n",
            None,
            &["scene.toml", "initial.path is required"],
        ),
        (
            "[initial]\nsize_ratio = 0.5\nlarge_fraction = 0.2\n",
            None,
            &["initial.size_ratio", "must exceed 1"],
        ),
        (
            "[initial]\nsize_ratio = 2.0\nlarge_fraction = 1.5\n",
            None,
            &["initial.large_fraction", "(0, 1)"],
        ),
        (
            "[initial]\nkind = \"spiral\"\n",
            None,
            &["initial.kind", "spiral", "file, circle, line, triangle, wedge, layer"],
        ),
        (
            "[scene]\nplane = \"side\"\n[initial]\nkind = \"wedge\"\n",
            None,
            &["initial.kind", "3D heap", "scene.plane = \"3d\""],
        ),
        (
            "[scene]\nplane = \"3d\"\nwall = false\n[initial]\nkind = \"wedge\"\n",
            None,
            &["scene.wall", "rests on the slope"],
        ),
        (
            "[scene]\nplane = \"3d\"\n[initial]\nkind = \"wedge\"\ncount = 4000\n",
            None,
            &["initial.count", "would fill 0.62", "volume", "0.38"],
        ),
        (
            "[scene]\nplane = \"3d\"\n[initial]\nkind = \"wedge\"\nwedge_width = -0.01\n",
            None,
            &["initial.wedge_width", "positive"],
        ),
        (
            "[initial]\nkind = \"circle\"\nwedge_base = 0.01\n",
            None,
            &["initial.wedge_base belongs to the wedge starter"],
        ),
        (
            "[scene]\nplane = \"side\"\n[initial]\nkind = \"layer\"\n",
            None,
            &["initial.kind", "3D layer", "scene.plane = \"3d\""],
        ),
        (
            "[scene]\nplane = \"3d\"\n[initial]\nkind = \"wedge\"\nlayer_height = 0.01\n",
            None,
            &["initial.layer_height belongs to the layer starter"],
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
    let report = nadare::driver::run(
        &scene,
        dir.path(),
        Default::default(),
        |row: &nadare::measures::Summary| fronts.push(row.front_y),
    )
    .unwrap();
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

/// Every preset `run --preset` offers is listed by `nadare presets`, with
/// its reading; the paper's runs hold 2000 spheres of the paper's size read
/// as a diameter (no suffix) or as a radius (`-radius`), in the plane their
/// starter needs, none touching; the linear starter's band is 10 particles
/// thick under the diameter reading (area fraction 0.45), twice that under
/// the radius reading; every run lasts its stated flow times.
#[test]
fn presets_list_the_papers_runs() {
    let out = String::from_utf8(nadare().arg("presets").output().unwrap().stdout).unwrap();
    for p in nadare::scenes::PRESETS {
        let line = out.lines().find(|l| l.starts_with(&format!("{} ", p.name)));
        let line = line.unwrap_or_else(|| panic!("{} missing from:\n{out}", p.name));
        if let Some(r) = p.reading {
            assert!(line.contains(r.name()), "{line}");
        }
    }
    use nadare::scenes::Reading;
    for (size, s) in [("small", 1.0), ("medium", 2.5), ("large", 5.0)] {
        for (reading, suffix, a, diameters) in [
            (Reading::Diameter, "", 0.5e-3 * s, 10.0),
            (Reading::Radius, "-radius", 1e-3 * s, 20.0),
        ] {
            for (kind, plane, flow_times) in [
                ("circle", nadare::state::Plane::Top, 32.0),
                ("line", nadare::state::Plane::Top, 32.0),
                ("side", nadare::state::Plane::Side, 36.0),
            ] {
                let name = format!("{kind}-{size}{suffix}");
                let p = nadare::scenes::PRESETS.iter().find(|p| p.name == name).unwrap();
                assert_eq!(p.reading, Some(reading), "{name}");
                let scene = nadare::scenes::Scene::preset(&name).unwrap();
                assert_eq!(scene.initial.len(), 2000);
                assert_eq!(scene.plane, plane);
                let mean = scene.initial.radius.iter().sum::<f64>() / 2000.0;
                assert!((mean / a - 1.0).abs() < 0.01, "{name}: mean radius {mean}");
                assert_eq!(scene.initial_overlap(), 0.0, "{name}");
                assert!(
                    (scene.t_end / scene.flow_time() / flow_times - 1.0).abs() < 1e-12,
                    "{name}"
                );
                assert!(
                    (scene.output_interval / scene.flow_time() - 1.0).abs() < 1e-12,
                    "{name}"
                );
                if kind == "line" {
                    let (starter, phi) = scene.starter().unwrap();
                    let shape = scene.config.initial.random().unwrap().shape;
                    let nadare::scenes::Shape::Line { band_thickness, .. } = shape else {
                        panic!("{name}: {shape:?}")
                    };
                    assert_eq!(band_thickness, 2.0 * diameters, "{name}: {starter}");
                    assert!((phi - 0.45).abs() < 0.02, "{name}: area fraction {phi}");
                }
            }
        }
    }
}

/// The 3D presets under both readings are the same ridge in radii: the
/// diameter reading's spheres half as large and its alpha a quarter
/// (alpha = F_g / (k a) goes as a^2). The layer holds the 10^4 ridge's
/// spheres at its volume fraction, within half its height.
#[test]
fn the_3d_readings_and_the_layer_differ_where_they_say() {
    use nadare::scenes::Scene;
    let alpha = |s: &Scene| s.physics.alpha(s.config.initial.radius);
    let in_radii = |s: &Scene| -> Vec<[f64; 3]> {
        let a = s.config.initial.radius;
        (0..s.initial.len())
            .map(|i| s.initial.position(i).map(|c| c / a))
            .collect()
    };
    for (d, r) in [
        ("3d-wedge-narrow-small", "3d-wedge-narrow-small-radius"),
        ("3d-wedge-small", "3d-wedge-small-radius"),
    ] {
        let (d, r) = (Scene::preset(d).unwrap(), Scene::preset(r).unwrap());
        assert_eq!(d.config.initial.radius, 0.5 * r.config.initial.radius);
        assert!(
            (alpha(&d) / alpha(&r) - 0.25).abs() < 1e-12,
            "{} {}",
            alpha(&d),
            alpha(&r)
        );
        // The same seed and sizes in radii: the same placement, to round-off.
        let (pd, pr) = (in_radii(&d), in_radii(&r));
        assert_eq!(pd.len(), pr.len());
        let worst = pd
            .iter()
            .zip(&pr)
            .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs()))
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "placements differ by {worst} radii");
    }
    let (layer, ridge) = (
        Scene::preset("3d-layer-small-radius").unwrap(),
        Scene::preset("3d-wedge-small-radius").unwrap(),
    );
    let ((_, phi_l), (_, phi_r)) = (layer.starter().unwrap(), ridge.starter().unwrap());
    assert_eq!(layer.initial.len(), ridge.initial.len());
    assert!((phi_l / phi_r - 1.0).abs() < 0.01, "volume fractions {phi_l} {phi_r}");
    let top = |s: &Scene| in_radii(s).iter().map(|p| p[2]).fold(0.0, f64::max);
    assert!(
        top(&layer) < 6.0 && top(&ridge) > 9.0,
        "tops {} {}",
        top(&layer),
        top(&ridge)
    );
}

/// `analyze` on a short top-view run of a 300-sphere disk: one row per
/// frame, one head in every frame as wide as the disk, the maps and the
/// figures; on a folder that is not a run, an error naming the missing
/// file.
/// A 3D heap on the slope is analysed by its projections, both ways, by
/// the height of its layer and by its slices: the heads across the slope,
/// the head and tail along it, a height field whose crest stands at the
/// front, the slices' frontal angles; and rendered from above, from the side
/// and obliquely.
#[test]
fn analyze_sees_a_3d_avalanche_from_above_and_from_the_side() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "scene.toml",
        "[units]\nreduced = true\n[scene]\nplane = \"3d\"\n[initial]\nkind = \"wedge\"\ncount = 200\nwedge_base = 30.0\nwedge_height = 15.0\nwedge_width = 15.0\n[integrator]\nkind = \"implicit\"\ntolerance = 0.1\n[run]\nt_end = 3.0\noutput_interval = 1.0\n",
    );
    let out = dir.path().join("out");
    let ran = nadare().arg("run").arg(&scene).arg("--out").arg(&out).output().unwrap();
    assert!(ran.status.success(), "{}", String::from_utf8_lossy(&ran.stderr));
    let done = nadare().arg("analyze").arg(&out).output().unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let an = out.join("analysis");
    for f in [
        "heads.csv",
        "heads-last.png",
        "side.csv",
        "side-pile.png",
        "height.csv",
        "height.png",
        "slices.csv",
        "frontal-across.png",
        "head-profile.csv",
        "head-profile.png",
    ] {
        assert!(an.join(f).is_file(), "{f} missing");
    }
    // Slices 4 a thick across the 15 a heap: up to 5 a frame, each standing
    // across the heap (it spreads by a few radii).
    let slices = std::fs::read_to_string(an.join("slices.csv")).unwrap();
    let xs: Vec<f64> = slices
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(xs.len() >= 4 && xs.len() <= 4 * 6, "{} slices", xs.len());
    assert!(xs.iter().all(|x| x.abs() < 15e-3), "{xs:?}");
    let drawn = nadare()
        .args(["render", "--frames", "-1", "--relative"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(drawn.status.success(), "{}", String::from_utf8_lossy(&drawn.stderr));
    for f in ["frame-0003.png", "side-frame-0003.png", "oblique-frame-0003.png"] {
        assert!(out.join("render").join(f).is_file(), "render/{f} missing");
    }
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(an.join("height.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    let a = 1e-3;
    // The heap starts 15 a high at its upslope side and collapses.
    assert!((rows[0][1] / a - 15.0).abs() < 2.0, "start crest {} a", rows[0][1] / a);
    assert!(rows[3][1] < 0.8 * rows[0][1], "no collapse: {rows:?}");
    let front = std::fs::read_to_string(an.join("front.csv")).unwrap();
    let last_front: f64 = front
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (rows[3][2] - last_front).abs() < 0.5 * (rows[0][2] - last_front).abs().max(10.0 * a),
        "the crest should travel with the front: crest at {} m, front at {last_front} m",
        rows[3][2]
    );
}

#[test]
fn analyze_writes_tables_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "scene.toml",
        "[initial]\ncount = 300\ndisk_radius = 0.03\n[integrator]\nkind = \"mts\"\ndt = 5e-5\ntolerance = 0.1\n[run]\nt_end = 5e-4\noutput_interval = 1e-4\n",
    );
    let out = dir.path().join("out");
    let ran = nadare().arg("run").arg(&scene).arg("--out").arg(&out).output().unwrap();
    assert!(ran.status.success(), "{}", String::from_utf8_lossy(&ran.stderr));
    let done = nadare().arg("analyze").arg(&out).output().unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let an = out.join("analysis");
    for f in [
        "front.csv",
        "front.png",
        "heads.csv",
        "heads.png",
        "map_vx.png",
        "map_vy.png",
        "vorticity.png",
        "fields.csv",
        "vortices.csv",
        "segregation.csv",
        "heads-last.png",
    ] {
        assert!(an.join(f).is_file(), "{f} missing");
    }
    let front = std::fs::read_to_string(an.join("front.csv")).unwrap();
    assert_eq!(front.lines().skip(1).count(), 6);
    let heads = std::fs::read_to_string(an.join("heads.csv")).unwrap();
    let rows: Vec<Vec<f64>> = heads
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // One head (index 0) per frame, as wide as the 60-radius disk.
    assert_eq!(rows.len(), 6, "{heads}");
    for r in &rows {
        assert_eq!(r[1], 0.0, "{heads}");
        assert!((r[3] / 0.06 - 1.0).abs() < 0.15, "width {} m", r[3]);
    }
    let vortices = std::fs::read_to_string(an.join("vortices.csv")).unwrap();
    assert_eq!(vortices.lines().count(), 3, "{vortices}");

    // Pictures of the run: two snapshots and the animation of all frames.
    let drawn = nadare()
        .args(["render", "--frames", "0,-1", "--animate", "--moving"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(drawn.status.success(), "{}", String::from_utf8_lossy(&drawn.stderr));
    let r = out.join("render");
    for f in ["moving-frame-0000.png", "moving-frame-0005.png"] {
        let png = std::fs::read(r.join(f)).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{f}");
    }
    let gif = std::fs::read(r.join("moving-animation.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    // Decoded, not searched for a byte pattern (the image data can hold it): all 6 frames are in it.
    let mut decoder = gif::DecodeOptions::new().read_info(&gif[..]).unwrap();
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 6);
    let beyond = nadare().args(["render", "--frames", "9"]).arg(&out).output().unwrap();
    assert!(!beyond.status.success());
    let err = String::from_utf8_lossy(&beyond.stderr);
    assert!(err.contains("frame 9") && !err.contains("panicked"), "{err}");

    // A trajectory cut in the middle of its last frame: the complete
    // frames are analysed and the cut one is named.
    let traj = out.join("trajectory.lammpstrj");
    let text = std::fs::read_to_string(&traj).unwrap();
    std::fs::write(&traj, &text[..text.len() - 500]).unwrap();
    let cut = nadare().arg("analyze").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&cut.stderr);
    assert!(cut.status.success(), "{err}");
    assert!(
        err.contains("incomplete") && err.contains("trajectory.lammpstrj"),
        "{err}"
    );
    let heads = std::fs::read_to_string(an.join("heads.csv")).unwrap();
    assert_eq!(heads.lines().skip(1).count(), 5, "{heads}");

    let bad = nadare().arg("analyze").arg(dir.path()).output().unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8(bad.stderr).unwrap();
    assert!(err.contains("run.toml") && !err.contains("panicked"), "{err}");
}

/// A watch sees every step (for progress between frames), in order, landing
/// on each frame's time.
#[test]
fn a_run_reports_every_step_to_its_watch() {
    struct Count {
        steps: Vec<(f64, f64)>,
        frames: Vec<f64>,
    }
    impl nadare::driver::Watch for &mut Count {
        fn frame(&mut self, row: &nadare::measures::Summary) {
            self.frames.push(row.time);
        }
        fn step(&mut self, time: f64, dt: f64) {
            self.steps.push((time, dt));
        }
    }
    let mut scene = nadare::scenes::Scene::demo();
    scene.t_end = 1e-4;
    scene.output_interval = 5e-5;
    let dir = tempfile::tempdir().unwrap();
    let mut count = Count {
        steps: vec![],
        frames: vec![],
    };
    let report = nadare::driver::run(&scene, dir.path(), Default::default(), &mut count).unwrap();
    assert_eq!(count.steps.len() as u64, report.stats.steps, "{:?}", report.stats);
    assert!(count.steps.len() > 2);
    assert!(count.steps.windows(2).all(|w| w[1].0 > w[0].0 && w[1].1 > 0.0));
    assert_eq!(count.frames.len(), 3);
    for &t in &count.frames[1..] {
        assert!(count.steps.iter().any(|s| s.0 == t), "no step lands on frame {t}");
    }
}

/// `--question` answers questions again in an existing BEYOND.md: without
/// `--beyond-only` it is refused, an unknown one is named with the valid
/// ones, and without a document in OUT the error names the file; none of
/// them runs anything.
#[test]
fn reproduce_question_is_checked_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let (out, work) = (dir.path().join("out"), dir.path().join("work"));
    let err = |args: &[&str]| {
        let o = nadare()
            .arg("reproduce")
            .args(args)
            .arg("--out")
            .arg(&out)
            .arg("--work")
            .arg(&work)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?}");
        String::from_utf8(o.stderr).unwrap()
    };
    let e = err(&["--question", "law"]);
    assert!(e.contains("--beyond-only"), "{e}");
    let e = err(&["--beyond-only", "--question", "inertial"]);
    assert!(
        e.contains("`inertial`")
            && e.contains("law, mixtures, 3d, inertia, inertia-top, inertia-law, frontal, frontal-inertia"),
        "{e}"
    );
    let e = err(&["--beyond-only", "--question", "3d"]);
    assert!(e.contains("BEYOND.md"), "{e}");
    assert!(!work.exists() || std::fs::read_dir(&work).unwrap().next().is_none());
}
