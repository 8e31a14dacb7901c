//! Reliability through the real binary: bad input, runtime faults, crash
//! and resume, reproducibility, numerical stress.

use assert_cmd::Command;
use nadare::io::particles;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

fn nadare() -> Command {
    Command::cargo_bin("nadare").unwrap()
}

/// A scene folder: scene.toml (+ particles.csv when given).
fn scene_dir(scene: &str, particles: Option<&str>) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    if let Some(p) = particles {
        std::fs::write(dir.path().join("particles.csv"), p).unwrap();
    }
    (dir, path)
}

fn run(args: &[&str], scene: &Path, out: &Path) -> Output {
    nadare()
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const FILE_SCENE: &str = "[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[run]\nt_end = 1e-5\n";

/// Two 1 mm spheres overlapping by `d` radii.
fn overlapping_pair(d: f64) -> String {
    format!("x,y,z,radius\n0,0,0,1e-3\n{},0,0,1e-3\n", (2.0 - d) * 1e-3)
}

#[test]
fn initial_overlaps_need_allow_overlap_for_run_and_only_warn_for_velocities() {
    let (dir, scene) = scene_dir(FILE_SCENE, Some(&overlapping_pair(0.1)));
    let out = dir.path().join("out");
    let o = run(&[], &scene, &out);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("--allow-overlap") && stderr(&o).contains("0.100 radii"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "an input error left output behind");
    let o = run(&["--allow-overlap"], &scene, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = nadare().arg("velocities").arg(&scene).output().unwrap();
    assert!(v.status.success());
    assert!(stderr(&v).contains("warning") && stderr(&v).contains("overlap"));
    // A touch below the threshold runs without the flag.
    let (dir, scene) = scene_dir(FILE_SCENE, Some(&overlapping_pair(0.005)));
    assert!(run(&[], &scene, &dir.path().join("out")).status.success());
}

#[test]
fn spheres_lighter_than_the_fluid_are_a_warning() {
    let (dir, scene) = scene_dir(
        &format!("[particles]\ndensity = 1.0\n{FILE_SCENE}"),
        Some(&overlapping_pair(-1.0)),
    );
    let o = run(&[], &scene, &dir.path().join("out"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning") && stderr(&o).contains("rise") && stderr(&o).contains("scene.toml"));
    let fin = particles::read(&dir.path().join("out/final.csv")).unwrap().0;
    assert!(fin[0][1] > 0.0, "the spheres rose upslope");
}

#[test]
fn an_unwritable_output_folder_is_named() {
    let (dir, scene) = scene_dir(FILE_SCENE, Some(&overlapping_pair(-1.0)));
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "").unwrap();
    let o = run(&[], &scene, &blocker.join("out"));
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("file/out") && !stderr(&o).contains("panicked"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_readers_never_panic_on_arbitrary_bytes() {
    fn prop(bytes: Vec<u8>, text: String) -> bool {
        let here = Path::new(".");
        let _ = particles::parse(&bytes[..], Path::new("fuzz.csv"));
        let _ = particles::parse(text.as_bytes(), Path::new("fuzz.csv"));
        let _ = nadare::scenes::Scene::from_toml(&text, Path::new("fuzz.toml"), here);
        let _ = nadare::scenes::Scene::from_toml(&String::from_utf8_lossy(&bytes), Path::new("fuzz.toml"), here);
        true
    }
    quickcheck::QuickCheck::new()
        .tests(2000)
        .quickcheck(prop as fn(Vec<u8>, String) -> bool);
    // Near-valid input: every prefix and every one-byte corruption.
    let scene = "[scene]\nplane = \"3d\"\n[initial]\nkind = \"circle\"\ncount = 3\n[integrator]\ndt = 1e-9\n";
    let csv = "x,y,z,radius\n0,0,0,1e-3\n1,2,3,4e-3\n";
    for (i, c) in [b'"', b'[', b'=', b',', b'\n', b'-', b'e', 0xff].iter().enumerate() {
        for k in 0..scene.len() {
            let mut s = scene.as_bytes().to_vec();
            s[k] = *c;
            let _ = nadare::scenes::Scene::from_toml(&String::from_utf8_lossy(&s), Path::new("f"), Path::new("."));
            let _ = nadare::scenes::Scene::from_toml(&scene[..k], Path::new("f"), Path::new("."));
        }
        for k in 0..csv.len() {
            let mut s = csv.as_bytes().to_vec();
            s[(k + i) % csv.len()] = *c;
            let _ = particles::parse(&s[..], Path::new("f"));
            let _ = particles::parse(&csv.as_bytes()[..k], Path::new("f"));
        }
    }
}

/// The golden 3D pile, with its particle file.
fn pile(integrator: &str, extra: &str) -> (tempfile::TempDir, PathBuf) {
    let particles = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/pile-3d/particles.csv"
    ))
    .unwrap();
    scene_dir(
        &format!("[scene]\nplane = \"3d\"\n[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[integrator]\nkind = \"{integrator}\"\n{extra}"),
        Some(&particles),
    )
}

/// A fixed step far past the stability limit stops with a message naming
/// the step, the time and a safe dt, saves the last good state, and writes
/// no NaN; the adaptive integrator gets through the same scene.
#[test]
fn a_runaway_fixed_step_stops_cleanly_and_adaptive_recovers() {
    let (dir, scene) = pile("euler", "dt = 2e-4\n[run]\nt_end = 4e-3\n");
    let out = dir.path().join("out");
    let o = run(&[], &scene, &out);
    assert!(!o.status.success());
    let err = stderr(&o);
    for needle in ["at t = ", "step ", "safe dt", "last good state", "last_good.csv"] {
        assert!(err.contains(needle), "message lacks `{needle}`: {err}");
    }
    assert!(!err.contains("panicked"));
    let (good, _) = particles::read(&out.join("last_good.csv")).unwrap();
    assert!(good.iter().flatten().all(|c| c.is_finite()));
    let traj = std::fs::read_to_string(out.join("trajectory.lammpstrj")).unwrap();
    assert!(!traj.to_lowercase().contains("nan") && !traj.contains("inf"));

    let (dir, scene) = pile("adaptive", "dt = 2e-4\n[run]\nt_end = 4e-3\n");
    let o = run(&[], &scene, &dir.path().join("out"));
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.csv")).unwrap();
    let last: Vec<&str> = summary.lines().last().unwrap().split(',').collect();
    assert!(
        last[3].parse::<u64>().unwrap() > 0,
        "the adaptive integrator rejected steps"
    );
    assert!(last[8].parse::<f64>().unwrap() < 0.25);
}

/// The largest overlap ratio of every frame of a finished run.
fn overlaps(out: &Path) -> Vec<f64> {
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    summary
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(8).unwrap().parse::<f64>().unwrap())
        .collect()
}

/// Largest overlap ratio over all frames of a finished run.
fn worst_overlap(out: &Path) -> f64 {
    overlaps(out).into_iter().fold(0.0, f64::max)
}

/// Either the run finishes with bounded overlaps and finite numbers, or it
/// stops with the clear message. Returns whether it finished.
fn ends_correctly_or_clearly(o: &Output, out: &Path) -> bool {
    let traj = std::fs::read_to_string(out.join("trajectory.lammpstrj")).unwrap_or_default();
    assert!(!traj.to_lowercase().contains("nan"), "NaN written");
    if o.status.success() {
        assert!(worst_overlap(out) <= 0.25);
        true
    } else {
        let err = stderr(o);
        assert!(
            err.contains("safe dt") && err.contains("last_good.csv") && !err.contains("panicked"),
            "{err}"
        );
        false
    }
}

/// One sphere pressed onto the slope: its spring never lets go, so forward
/// Euler is stable exactly for dt < 2 tau_c (tau_c = 6 pi mu a / k).
#[test]
fn euler_just_below_and_just_above_its_stability_limit() {
    let tau = nadare::physics::Physics::default().contact_time(1e-3);
    for (factor, converges) in [(1.9, true), (2.1, false)] {
        let (dir, scene) = scene_dir(
            &format!("[scene]\nplane = \"3d\"\n[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[integrator]\nkind = \"euler\"\ndt = {}\n[run]\nt_end = {}\noutput_interval = {}\n", factor * tau, 400.0 * factor * tau, 400.0 * factor * tau),
            Some("x,y,z,radius\n0,0,0.9995e-3,1e-3\n"),
        );
        let out = dir.path().join("out");
        let o = run(&[], &scene, &out);
        assert!(ends_correctly_or_clearly(&o, &out));
        let (fin, _) = particles::read(&out.join("final.csv")).unwrap();
        let p = nadare::physics::Physics::default();
        let z_eq = 1e-3 - p.buoyant_weight(1e-3) * p.slope_deg.to_radians().cos() / p.stiffness;
        let off = (fin[0][2] - z_eq).abs() / 1e-3;
        if converges {
            assert!(off < 1e-9, "dt = {factor} tau_c: z is {off:e} radii from equilibrium");
        } else {
            // Above the limit the oscillation grows until the sphere lifts
            // off; the one-sided spring keeps it bounded but not settled.
            assert!(off > 1e-6, "dt = {factor} tau_c settled ({off:e})");
        }
    }
}

#[test]
fn stiffness_times_100_and_five_percent_initial_overlaps() {
    // 5 % of 100 spheres start overlapping by 0.2 radii.
    let mut rows = String::from("x,y,z,radius\n");
    for i in 0..100 {
        let x = (i % 10) as f64 * 3e-3 + if i % 20 == 0 { 1.2e-3 } else { 0.0 };
        rows.push_str(&format!("{x},{},0,1e-3\n", (i / 10) as f64 * 3e-3));
    }
    for integrator in ["euler", "adaptive"] {
        let (dir, scene) = scene_dir(
            &format!("[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[integrator]\nkind = \"{integrator}\"\n[run]\nt_end = 1e-5\n"),
            Some(&rows),
        );
        let out = dir.path().join("out");
        assert!(
            !run(&[], &scene, &out).status.success(),
            "refused without --allow-overlap"
        );
        let o = run(&["--allow-overlap"], &scene, &out);
        assert!(ends_correctly_or_clearly(&o, &out), "{integrator}: {}", stderr(&o));
        let first = overlaps(&out)[0];
        assert!(first > 0.19, "the overlaps were there: {first}");
        assert!(worst_overlap(&out) <= first, "{integrator}: overlaps grew");
    }

    // The same overlapping spheres with k x 100 (contact time 3.4e-10 s)
    // and the default step, a tenth of the new contact time: they push
    // apart. (A step beyond the stability limit is held by
    // euler_just_below_and_just_above_its_stability_limit, on a sphere
    // pressed onto the slope: free overlapping pairs overshoot apart in
    // one step and never oscillate.)
    let (dir, scene) = scene_dir(
        "[initial]\nkind = \"file\"\npath = \"particles.csv\"\n[integrator]\nkind = \"heun\"\n[contact]\nstiffness = 1000.0\n[run]\nt_end = 2e-8\n",
        Some(&rows),
    );
    let out = dir.path().join("out");
    let o = run(&["--allow-overlap"], &scene, &out);
    assert!(ends_correctly_or_clearly(&o, &out), "{}", stderr(&o));
    let last = *overlaps(&out).last().unwrap();
    assert!(last < 0.01, "k x 100: the overlaps stayed ({last} radii at the end)");
}

const LONG_RUN: &str =
    "[initial]\nkind = \"circle\"\ncount = 300\ndisk_radius = 0.03\n[run]\nt_end = 3e-3\noutput_interval = 3e-5\n";

#[test]
fn the_same_scene_gives_the_same_bytes_on_one_and_two_threads_and_records_how() {
    let (dir, scene) = scene_dir(
        "[initial]\nkind = \"circle\"\ncount = 150\ndisk_radius = 0.02\nseed = 8\n[run]\nt_end = 2e-4\n",
        None,
    );
    let mut outputs = vec![];
    for threads in ["1", "2", "2"] {
        let out = dir.path().join(format!("out{}", outputs.len()));
        let o = nadare()
            .args(["--threads", threads, "run"])
            .arg(&scene)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success());
        let record = std::fs::read_to_string(out.join("run.toml")).unwrap();
        assert!(record.contains(&format!("threads = {threads}")), "{record}");
        assert!(record.contains(&format!("version = \"{}\"", env!("CARGO_PKG_VERSION"))));
        assert!(
            record.contains("seed = 8")
                && record.contains("viscosity = 0.0000182")
                && record.contains("[scene.initial]")
        );
        outputs.push(["trajectory.lammpstrj", "summary.csv", "final.csv"].map(|f| std::fs::read(out.join(f)).unwrap()));
    }
    assert!(outputs[0] == outputs[1], "1 and 2 threads differ");
    assert!(outputs[1] == outputs[2], "repeated runs differ");
}

/// Kill a run with SIGKILL at a random moment after its first checkpoint,
/// resume it, and compare with a run that was never stopped.
#[test]
fn a_killed_run_resumes_to_the_same_bytes() {
    let (dir, scene) = scene_dir(LONG_RUN, None);
    let whole = dir.path().join("whole");
    assert!(run(&[], &scene, &whole).status.success());

    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let killed = dir.path().join("killed");
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("nadare"))
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&killed)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !killed.join("checkpoint.bin").exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint appeared");
        std::thread::sleep(Duration::from_millis(2));
    }
    let delay = Duration::from_millis((nanos % 500) as u64);
    eprintln!("killing {delay:?} after the first checkpoint");
    std::thread::sleep(delay);
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run finished before it could be killed"
    );
    child.kill().unwrap();
    child.wait().unwrap();

    // The trajectory holds whole frames only.
    let traj = std::fs::read_to_string(killed.join("trajectory.lammpstrj")).unwrap();
    let frames = traj.matches("ITEM: TIMESTEP\n").count();
    assert!(frames >= 1);
    assert_eq!(traj.lines().count(), frames * (11 + 300), "a half-written frame");

    let o = nadare().arg("resume").arg(&killed).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["trajectory.lammpstrj", "summary.csv", "final.csv"] {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(killed.join(f)).unwrap(),
            "{f} differs after resume"
        );
    }
    // Resuming a finished run changes nothing.
    let o = nadare().arg("resume").arg(&killed).output().unwrap();
    assert!(o.status.success());
    assert!(
        std::fs::read(whole.join("trajectory.lammpstrj")).unwrap()
            == std::fs::read(killed.join("trajectory.lammpstrj")).unwrap()
    );
}

#[test]
fn resume_without_a_checkpoint_says_so() {
    let (dir, scene) = scene_dir(FILE_SCENE, Some(&overlapping_pair(-1.0)));
    let out = dir.path().join("out");
    assert!(run(&["--checkpoint-every", "0"], &scene, &out).status.success());
    let o = nadare().arg("resume").arg(&out).output().unwrap();
    assert!(!o.status.success());
    assert!(stderr(&o).contains("no checkpoint"), "{}", stderr(&o));
    let o = nadare().arg("resume").arg(dir.path().join("nowhere")).output().unwrap();
    assert!(!o.status.success() && stderr(&o).contains("run.toml"));
}

#[test]
fn an_unknown_preset_lists_the_valid_ones_and_presets_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = nadare()
        .args(["run", "--preset", "avalanche-xl", "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("avalanche-xl") && err.contains("demo") && err.contains("bench-circle-small"),
        "{err}"
    );
    assert!(!dir.path().join("out").exists());
    let list = String::from_utf8(nadare().arg("presets").output().unwrap().stdout).unwrap();
    for nadare::scenes::Preset { name, .. } in nadare::scenes::PRESETS {
        assert!(list.contains(name));
        let scene = nadare::scenes::Scene::preset(name).unwrap();
        assert!(scene.warnings.is_empty(), "{name}: {:?}", scene.warnings);
    }
}

/// Impossible input is refused before any work, naming the key: a count
/// the disk cannot hold (it took 28 s and 7.8 GB to fail in the
/// placement), a fixed step that would need 1e297 steps; a fixed step
/// longer than the output interval runs, with a warning that it is cut.
#[test]
fn impossible_input_is_refused_at_once() {
    for (text, key) in [
        ("[initial]\ncount = 1000000000\n", "initial.count"),
        ("[integrator]\nkind = \"euler\"\ndt = 1e-300\n", "integrator.dt"),
    ] {
        let (dir, scene) = scene_dir(text, None);
        let started = std::time::Instant::now();
        let o = run(&[], &scene, &dir.path().join("out"));
        let err = stderr(&o);
        assert!(!o.status.success(), "{text}: ran");
        assert!(
            err.contains(key) && err.contains("scene.toml") && !err.contains("panicked"),
            "{err}"
        );
        assert!(
            started.elapsed().as_secs_f64() < 5.0,
            "{text}: refused only after {:?}",
            started.elapsed()
        );
    }
    let (dir, scene) = scene_dir(
        "[initial]\ncount = 20\ndisk_radius = 0.01\n[integrator]\nkind = \"euler\"\ndt = 2e-8\n[run]\nt_end = 1e-7\noutput_interval = 1e-8\n",
        None,
    );
    let o = run(&[], &scene, &dir.path().join("out"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("integrator.dt") && stderr(&o).contains("cut"),
        "{}",
        stderr(&o)
    );
}
