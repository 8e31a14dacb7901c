//! `nadare analyze` on a synthetic side-view run built to break a naive
//! measure: a wedge head at the front, a thin tail behind it, and a line of
//! lone spheres rising far above the head behind the tail (as the
//! starter's tall upslope face leaves them). The head must be found at the
//! front with its true height, the tail with its true length, the front
//! with its true angle, and the stragglers counted apart.

use assert_cmd::Command;
use nadare::rundir::{RunInfo, RunOptions, RunRecord, RECORD, TRAJECTORY};
use nadare::scenes::SceneConfig;
use nadare::state::Plane;

const A: f64 = 1e-3;
const ANGLE: f64 = 50.0;
const HEAD: f64 = 30.0;
const TOP: f64 = 40.0;
const TAIL: f64 = 500.0;
const STRAGGLERS: usize = 25;

/// Touching spheres on a hexagonal lattice under the profile `top(y)`.
fn pile(y1: f64, top: impl Fn(f64) -> f64) -> Vec<[f64; 3]> {
    let mut pos = vec![];
    for row in 0..100 {
        let z = A + row as f64 * 3f64.sqrt() * A;
        let mut y = if row % 2 == 1 { A } else { 0.0 };
        while y <= y1 {
            if z + A <= top(y) + 1e-12 {
                pos.push([0.0, y, z]);
            }
            y += 2.0 * A;
        }
    }
    pos
}

/// The frame, and where its head ends and its tail does.
fn frame() -> (Vec<[f64; 3]>, f64, f64) {
    let rise = HEAD * A / ANGLE.to_radians().tan();
    let head_end = rise + TOP * A;
    let tail_end = head_end + TAIL * A;
    let mut pos = pile(tail_end, |y| {
        if y < rise {
            y * ANGLE.to_radians().tan()
        } else if y < head_end {
            HEAD * A
        } else {
            // One or two layers.
            if (y / A) as usize % 50 < 25 {
                2.0 * A
            } else {
                2.0 * A + 3f64.sqrt() * A
            }
        }
    });
    for k in 1..=STRAGGLERS {
        pos.push([0.0, tail_end + 4.0 * k as f64 * A, 4.0 * k as f64 * A]);
    }
    (pos, head_end, tail_end)
}

#[test]
fn analyze_finds_the_head_at_the_front_despite_stragglers() {
    let dir = tempfile::tempdir().unwrap();
    let (pos, head_end, tail_end) = frame();
    let n = pos.len();
    let mut config = SceneConfig::default();
    config.scene.plane = Plane::Side;
    config.initial.set_random(n, nadare::scenes::initial::DEFAULTS[2]);
    let record = RunRecord {
        nadare: RunInfo {
            version: "synthetic".into(),
            threads: 1,
            ranks: 1,
            source: "synthetic".into(),
            base: ".".into(),
            seed: Some(1),
        },
        options: RunOptions::default(),
        scene: config,
        derived: Default::default(),
    };
    std::fs::write(dir.path().join(RECORD), toml::to_string(&record).unwrap()).unwrap();
    // Two frames, the second moved 10 radii downslope.
    let radius = vec![A; n];
    let zero = vec![[0.0; 3]; n];
    let mut text = Vec::new();
    for (k, shift) in [0.0, -10.0 * A].into_iter().enumerate() {
        let moved: Vec<[f64; 3]> = pos.iter().map(|p| [p[0], p[1] + shift, p[2]]).collect();
        let f = nadare::io::lammps::Frame {
            step: k as u64,
            time: k as f64 * 1e-3,
            radius: &radius,
            position: &moved,
            velocity: &zero,
            force: &zero,
        };
        nadare::io::lammps::write_frame(&mut text, &f).unwrap();
    }
    std::fs::write(dir.path().join(TRAJECTORY), text).unwrap();

    let done = Command::cargo_bin("nadare")
        .unwrap()
        .arg("analyze")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let table = std::fs::read_to_string(dir.path().join("analysis/side.csv")).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = table
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let get = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    let front = get("pile_front_y");
    assert!((front + 10.0 * A).abs() < 2.0 * A, "front at {} a", front / A);
    assert!(
        (get("head_height") / A - HEAD).abs() < 2.0,
        "head {} a high",
        get("head_height") / A
    );
    assert!(
        get("head_y") - front < head_end,
        "head top at {} a",
        (get("head_y") - front) / A
    );
    assert!(
        (get("tail_length") / (tail_end - head_end) - 1.0).abs() < 0.2,
        "tail {} a",
        get("tail_length") / A
    );
    assert!(
        (get("angle_fit_deg") - ANGLE).abs() < 3.0,
        "front at {} degrees",
        get("angle_fit_deg")
    );
    assert!(
        (get("stragglers") as usize).abs_diff(STRAGGLERS) <= 2,
        "{} stragglers",
        get("stragglers")
    );
    // The front moved 10 radii in 1 ms.
    assert!(
        (get("front_speed") / (10.0 * A / 1e-3) - 1.0).abs() < 0.05,
        "{}",
        get("front_speed")
    );
    for f in ["side.png", "frontal_angle.png", "side-pile.png", "side-head.png"] {
        assert!(dir.path().join("analysis").join(f).is_file(), "{f}");
    }
}
