//! The library as an embedder (the Python package) uses it: spheres handed
//! over in memory, a run stopped by its watch and resumed, and a run's
//! output read back. Each holds what the command line does to the bit.

use nadare::analysis::frames::read_frames;
use nadare::driver::{self, Simulation, Watch};
use nadare::io::particles;
use nadare::measures::Summary;
use nadare::rundir::{self, RunOptions, SUMMARY, TRAJECTORY};
use nadare::scenes::Scene;
use nadare::Error;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// A 3D pile on the slope with RPY and its images, and a top-view disk.
const PILE: &str = "[scene]\nplane = \"3d\"\n[hydrodynamics]\nmobility = \"rpy-wall\"\n";
const TOP: &str = "[initial]\nkind = \"circle\"\ncount = 40\ndisk_radius = 0.012\nseed = 3\n[run]\nt_end = 2e-4\noutput_interval = 2e-5\n";

/// Random spheres that may touch, above the slope (z >= radius) in 3D or
/// on the plane z = 0.
fn spheres(n: usize, seed: u64, plane_z: bool) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius: Vec<f64> = (0..n).map(|_| 1e-3 * rng.random_range(0.8..1.25)).collect();
    let positions = radius
        .iter()
        .map(|a| {
            let z = if plane_z { 0.0 } else { a + rng.random_range(0.0..0.01) };
            [rng.random_range(-0.01..0.01), rng.random_range(-0.01..0.01), z]
        })
        .collect();
    (positions, radius)
}

/// Forces and velocities of a scene's initial state.
fn evaluate(scene: &Scene) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let obs = Simulation::new(scene).observe();
    (obs.force, obs.velocity)
}

#[test]
fn spheres_given_in_memory_evaluate_to_the_bits_of_the_same_particle_file() {
    let dir = tempfile::tempdir().unwrap();
    for (text, flat, seed) in [(PILE, false, 11), ("", true, 12)] {
        let (positions, radius) = spheres(64, seed, flat);
        let path = dir.path().join("p.csv");
        let mut csv = Vec::new();
        nadare::io::tables::write_positions(&mut csv, &radius, &positions, None).unwrap();
        std::fs::write(&path, csv).unwrap();
        // The file holds exactly the bits handed over (17 digits).
        assert_eq!(particles::read(&path).unwrap(), (positions.clone(), radius.clone()));
        let from_file = Scene::from_toml(
            &format!("{text}[initial]\nkind = \"file\"\npath = \"p.csv\"\n"),
            Path::new("s.toml"),
            dir.path(),
        )
        .unwrap();
        let given = Scene::with_particles(text, Path::new("<scene>"), positions, radius).unwrap();
        let (a, b) = (evaluate(&from_file), evaluate(&given));
        assert!(
            a.0.iter().any(|f| f[2] != 0.0) || flat,
            "contacts and gravity act in 3D"
        );
        assert!(a == b, "forces or velocities differ in a bit");
    }
}

#[test]
fn bad_spheres_in_memory_name_the_key_and_the_sphere() {
    let (mut positions, radius) = spheres(5, 1, false);
    let err = |p: Vec<[f64; 3]>, r: Vec<f64>| Scene::with_particles(PILE, Path::new("<scene>"), p, r).unwrap_err();
    let text = err(positions.clone(), radius[..4].to_vec()).to_string();
    assert!(
        text.contains("key `radii`") && text.contains("4 radii for 5 positions"),
        "{text}"
    );
    let mut bad = radius.clone();
    bad[3] = -1e-3;
    let text = err(positions.clone(), bad).to_string();
    assert!(text.contains("key `radii`") && text.contains("sphere 3"), "{text}");
    positions[2][2] = -1e-4;
    let text = err(positions.clone(), radius.clone()).to_string();
    assert!(
        text.contains("key `positions`") && text.contains("sphere 2") && text.contains("below the slope"),
        "{text}"
    );
    positions[2] = [f64::NAN, 0.0, 1e-3];
    let text = err(positions, radius.clone()).to_string();
    assert!(
        text.contains("key `positions`") && text.contains("not finite"),
        "{text}"
    );
    // The top view holds z = 0; and an unknown key stays an error.
    let (p, r) = spheres(3, 2, false);
    let text = Scene::with_particles("", Path::new("<scene>"), p, r)
        .unwrap_err()
        .to_string();
    assert!(text.contains("key `positions`") && text.contains("sphere 0"), "{text}");
    let text = Scene::with_particles("[scene]\nplanee = \"3d\"\n", Path::new("<scene>"), vec![], vec![])
        .unwrap_err()
        .to_string();
    assert!(text.contains("<scene>") && text.contains("planee"), "{text}");
}

/// Stops the run after `after` steps.
struct StopAfter {
    after: u64,
    steps: u64,
}

impl Watch for StopAfter {
    fn frame(&mut self, _row: &Summary) {}
    fn step(&mut self, _time: f64, _dt: f64) {
        self.steps += 1;
    }
    fn stop(&mut self) -> bool {
        self.steps >= self.after
    }
}

#[test]
fn a_run_stopped_by_its_watch_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::from_toml(TOP, Path::new("top.toml"), dir.path()).unwrap();
    let whole = dir.path().join("whole");
    let report = driver::run(&scene, &whole, RunOptions::default(), ()).unwrap();
    assert!(
        report.stats.steps > 50,
        "{} steps: too few to stop in the middle",
        report.stats.steps
    );
    // Mid-frame, at a step count no frame lands on by design.
    for after in [1, 37, report.stats.steps / 2 + 3] {
        let stopped = dir.path().join(format!("stopped-{after}"));
        let e = driver::run(&scene, &stopped, RunOptions::default(), StopAfter { after, steps: 0 }).unwrap_err();
        match &e {
            Error::Interrupted { dir, time } => assert!(dir == &stopped && *time > 0.0, "{e}"),
            other => panic!("not an interruption: {other}"),
        }
        assert!(e.to_string().contains("nadare resume"), "{e}");
        driver::resume(&stopped, ()).unwrap();
        for f in [TRAJECTORY, SUMMARY, "final.csv"] {
            assert!(
                std::fs::read(whole.join(f)).unwrap() == std::fs::read(stopped.join(f)).unwrap(),
                "{f} differs after stopping at step {after} and resuming"
            );
        }
    }
}

#[test]
fn a_runs_frames_and_summary_read_back_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::from_toml(TOP, Path::new("top.toml"), dir.path()).unwrap();
    let out = dir.path().join("out");
    let report = driver::run(&scene, &out, RunOptions::default(), ()).unwrap();
    let (frames, skipped) = read_frames(&out.join(TRAJECTORY)).unwrap();
    assert!(skipped.is_none());
    assert_eq!(frames.len(), report.frames);
    let last = frames.last().unwrap();
    assert!(last.id.iter().copied().eq(1..=40));
    let (position, radius) = particles::read(&out.join("final.csv")).unwrap();
    assert!(
        last.position == position && last.radius == radius,
        "the last frame is not final.csv"
    );
    // The force column is the model's force at that state: gravity and contacts.
    let mut at_end = scene.clone();
    at_end.initial = nadare::state::State::from_positions(scene.plane, &position, radius);
    assert!(evaluate(&at_end).0 == last.force);

    let columns = rundir::read_summary(&out).unwrap();
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names.join(","), nadare::rundir::outputs::SUMMARY_HEADER);
    assert!(columns.iter().all(|(_, c)| c.len() == report.frames));
    let time = &columns[0].1;
    assert!(time[0] == 0.0 && *time.last().unwrap() == last.time);

    // A damaged row is named.
    let path = out.join(SUMMARY);
    let text = std::fs::read_to_string(&path).unwrap().replacen("0.0", "zero", 1);
    std::fs::write(&path, text).unwrap();
    let e = rundir::read_summary(&out).unwrap_err().to_string();
    assert!(e.contains("summary.csv: row 2") && e.contains("zero"), "{e}");
}

/// The refusal of overlapping spheres says what running them takes: the
/// keyword, and the overlap limit where they are past it.
#[test]
fn deep_initial_overlaps_name_the_limit_a_run_would_stop_at() {
    let dir = tempfile::tempdir().unwrap();
    for (gap, limit) in [(1.9e-3, false), (1.5e-3, true)] {
        let scene =
            Scene::with_particles("", Path::new("<scene>"), vec![[0.0; 3], [0.0, gap, 0.0]], vec![1e-3; 2]).unwrap();
        let e = driver::run(&scene, &dir.path().join("x"), RunOptions::default(), ())
            .unwrap_err()
            .to_string();
        assert!(e.contains("allow_overlap = True"), "{e}");
        assert_eq!(e.contains("run.max_overlap raised above them (now 0.25)"), limit, "{e}");
    }
}
