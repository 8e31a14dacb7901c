//! The extension points of docs/design.md, each tried with a throwaway
//! one (the integrator's is in tests/conformance.rs): an output with a
//! per-frame measure of its own, plugged into the driver; a reference
//! comparison from a tool's table; and every starter the scene reader
//! knows (a closed enum), placed in its plane without contact.

use nadare::driver;
use nadare::error::Result;
use nadare::rundir::outputs::{Frame, Lengths, Output};
use nadare::rundir::SUMMARY;
use nadare::scenes::{initial::DEFAULTS, Scene};
use std::path::Path;
use std::sync::{Arc, Mutex};

/// A throwaway output: a per-frame measure of its own (the spread of the
/// centres along the slope, and the front) for every frame, and the end.
struct Spread {
    seen: Arc<Mutex<Vec<(u64, f64, f64)>>>,
    finished: Arc<Mutex<u32>>,
}

impl Output for Spread {
    fn frame(&mut self, f: &Frame, _: &Lengths) -> Result<()> {
        let y: Vec<f64> = f.observation.position.iter().map(|p| p[1]).collect();
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        let spread = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / y.len() as f64).sqrt();
        let front = y.iter().cloned().fold(f64::INFINITY, f64::min);
        self.seen.lock().unwrap().push((f.index, spread, front));
        Ok(())
    }
    fn finish(&mut self, _: &Frame) -> Result<()> {
        *self.finished.lock().unwrap() += 1;
        Ok(())
    }
}

#[test]
fn a_throwaway_output_sees_every_frame_and_the_end() {
    let text = "[initial]\ncount = 40\ndisk_radius = 0.01\n[run]\nt_end = 2e-4\noutput_interval = 5e-5\n";
    let scene = Scene::from_toml(text, Path::new("spread.toml"), Path::new(".")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let seen = Arc::new(Mutex::new(vec![]));
    let finished = Arc::new(Mutex::new(0));
    let spread = Spread {
        seen: seen.clone(),
        finished: finished.clone(),
    };
    let report = driver::run_with(&scene, dir.path(), Default::default(), vec![Box::new(spread)], ()).unwrap();
    let seen = seen.lock().unwrap();
    assert_eq!(seen.len(), report.frames, "{seen:?}");
    assert_eq!(*finished.lock().unwrap(), 1);
    assert!(seen.iter().enumerate().all(|(k, s)| s.0 == k as u64), "{seen:?}");
    // Its front is the one summary.csv records, frame by frame.
    let summary = std::fs::read_to_string(dir.path().join(SUMMARY)).unwrap();
    for (line, s) in summary.lines().skip(1).zip(seen.iter()) {
        let front: f64 = line.split(',').nth(7).unwrap().parse().unwrap();
        assert_eq!(front, s.2, "frame {}", s.0);
        assert!(s.1 > 0.0 && s.1 < 0.01, "spread {} m", s.1);
    }
}

/// Every starter the scene reader knows (a new one is a `Shape` with its
/// defaults in `DEFAULTS`) places its spheres in its plane without
/// contact, and refuses the other plane.
#[test]
fn every_starter_places_its_spheres_in_its_plane() {
    for shape in DEFAULTS {
        let (plane, what) = shape.plane();
        let text = format!(
            "[scene]\nplane = \"{}\"\n[initial]\nkind = \"{}\"\ncount = 100\n",
            plane.name(),
            shape.name()
        );
        let scene = Scene::from_toml(&text, Path::new("starter.toml"), Path::new(".")).unwrap();
        assert_eq!(scene.initial.len(), 100, "{}", shape.name());
        assert_eq!(scene.initial_overlap(), 0.0, "{}", shape.name());
        let (described, fraction) = scene.starter().unwrap();
        assert!(fraction > 0.0 && fraction < 0.6, "{described}: {fraction}");
        let other = if plane.name() == "top" { "side" } else { "top" };
        let wrong = text.replace(
            &format!("plane = \"{}\"", plane.name()),
            &format!("plane = \"{other}\""),
        );
        let e = Scene::from_toml(&wrong, Path::new("starter.toml"), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("initial.kind") && e.contains(what), "{e}");
    }
}

/// A throwaway reference, as `src/validation/references/TOOL.rs` holds
/// one: a tool's table (here the closed-form Stokes speed of one sphere,
/// U = 2 (rho_p - rho_f) g a^2 / (9 mu), written as a tool would write it)
/// read back and compared with nadare, as a `Case` with a bound it can
/// fail; a table 1 % off fails it.
fn stokes_table_case(table: &str) -> nadare::validation::Case {
    use nadare::integrators::Problem;
    let p = nadare::physics::Physics::default();
    let mut worst: f64 = 0.0;
    for line in table.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (a, speed) = (v[0], v[1]);
        let (mut sys, y) = nadare::system::System::at(
            p,
            nadare::state::Plane::ThreeD,
            false,
            nadare::mobility::MobilityKind::Rpy,
            &[[0.0, 0.0, 0.0]],
            &[a],
        );
        let mut vel = vec![0.0; 3];
        sys.velocity(&y, &mut vel);
        let u = vel.iter().map(|x| x * x).sum::<f64>().sqrt();
        worst = worst.max((u / speed - 1.0).abs());
    }
    nadare::validation::Case {
        id: "toy/stokes".into(),
        checks: "one sphere's speed against the tool's table".into(),
        truth: "a table written by the test".into(),
        measured: worst,
        unit: "relative",
        bound: nadare::validation::Bound::AtMost(1e-12),
    }
}

#[test]
fn a_throwaway_reference_compares_and_can_fail() {
    let p = nadare::physics::Physics::default();
    let table = |factor: f64| {
        let mut t = String::from("radius,speed\n");
        for a in [5e-4, 1e-3, 2e-3] {
            let u = 2.0 * (p.particle_density - p.fluid_density) * p.g * a * a / (9.0 * p.viscosity);
            t.push_str(&format!("{a:e},{:e}\n", factor * u));
        }
        t
    };
    let good = stokes_table_case(&table(1.0));
    assert!(good.pass(), "{good:?}");
    let bad = stokes_table_case(&table(1.01));
    assert!(!bad.pass(), "{bad:?}");
}

/// A two-size mixture (scene keys `size_ratio`, `large_fraction`) places
/// its spheres without contact, the stated share of them large.
#[test]
fn a_mixture_starter_places_both_sizes() {
    let text = "[initial]\ncount = 200\ndisk_radius = 0.03\nsize_ratio = 2.0\nlarge_fraction = 0.25\n";
    let scene = Scene::from_toml(text, Path::new("mixture.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.initial_overlap(), 0.0);
    let large = scene.initial.radius.iter().filter(|r| **r > 1.5e-3).count();
    assert_eq!(large, 50);
    let (_, fraction) = scene.starter().unwrap();
    assert!(
        (fraction - 200.0 * 1.75 * 1e-6 / 9e-4).abs() < 0.02,
        "area fraction {fraction}"
    );
}
