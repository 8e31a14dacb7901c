//! The paper's model in dimensionless form, and `nadare reproduce` end to
//! end on a shortened plan.

use assert_cmd::Command;

/// alpha = F_g / (k a) is the model's only parameter: one reduced-unit
/// scene at 1 mm and 2 mm (so four times the stiffness) moves the same in
/// radii and flow times, to the bit (a factor of 2 is exact in floating
/// point; a length or time hard-wired anywhere would break it).
#[test]
fn runs_with_equal_alpha_collapse_in_reduced_units() {
    let c = nadare::reproduce::collapse(5.0).unwrap();
    assert!((c.alpha[0] / c.alpha[1] - 1.0).abs() < 1e-12, "{:?}", c.alpha);
    assert!(
        (c.stiffness[1] / c.stiffness[0] - 4.0).abs() < 1e-12,
        "{:?}",
        c.stiffness
    );
    assert!(
        c.deviation < 1e-9,
        "reduced positions differ by {:e} radii",
        c.deviation
    );
    // The fronts did move: the test is not comparing two resting states.
    let (first, last) = (c.fronts[0][0].1, c.fronts[0][10].1);
    assert!(first - last > 1.0, "front moved {} radii", first - last);
}

/// Viscosity, the density difference and g act only through alpha and
/// the flow time a / U0: at one alpha (the spring given as alpha), a scene
/// in reduced units with twice the viscosity, twice both densities, or
/// twice g moves the same in radii and flow times as the paper's, to the
/// bit (factors of 2 are exact in floating point).
#[test]
fn viscosity_density_and_g_act_only_through_alpha_and_the_flow_time() {
    use nadare::scenes::Scene;
    use std::path::Path;
    let p = nadare::physics::Physics::default();
    let a = 1e-3;
    let tau = p.contact_time(a) * p.stokes_speed(nadare::state::Plane::Top, a) / a;
    let run = |extra: &str| {
        let text = format!(
            "{extra}[units]\nreduced = true\n[contact]\nalpha = {:e}\n[initial]\ncount = 100\nradius = {a:e}\ndisk_radius = 18.0\n[integrator]\nkind = \"euler\"\ndt = {tau:e}\n[run]\nt_end = 2.0\noutput_interval = 1.0\n",
            p.alpha(a)
        );
        let scene = Scene::from_toml(&text, Path::new("<alpha>"), Path::new(".")).unwrap();
        let mut sim = nadare::driver::Simulation::new(&scene);
        sim.advance_to(scene.t_end).unwrap();
        (sim.coords, scene.flow_time(), scene.initial.coords)
    };
    let (paper, flow, start) = run("");
    let moved = paper.iter().zip(&start).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(moved > 0.5 * a, "moved only {moved:e} m");
    let variants = [
        (format!("[fluid]\nviscosity = {:e}\n", 2.0 * p.viscosity), 2.0),
        (
            format!(
                "[fluid]\ndensity = {:e}\n[particles]\ndensity = {:e}\n",
                2.0 * p.fluid_density,
                2.0 * p.particle_density
            ),
            0.5,
        ),
        (format!("[gravity]\ng = {:e}\n", 2.0 * p.g), 0.5),
    ];
    for (extra, flow_factor) in variants {
        let (coords, f, _) = run(&extra);
        assert_eq!(f, flow_factor * flow, "{extra}");
        assert!(coords == paper, "{extra}: positions differ");
    }
}

/// The slope angle acts in the top view through the along-slope weight:
/// at one F_g sin(theta) / (k a) (the spring scaled with sin(theta)) a
/// scene at 30 degrees moves as one at 45 in radii and flow times, to
/// rounding (measured 1e-11 radii over 2 flow times); at one alpha =
/// F_g / (k a), as nadare defines it, it does not, though at the paper's
/// alpha (7.7e-5, near the rigid limit) only by 3.5e-5 radii.
#[test]
fn the_slope_angle_acts_through_the_along_slope_weight() {
    use nadare::scenes::Scene;
    use std::path::Path;
    let p = nadare::physics::Physics::default();
    let a = 1e-3;
    let tau = p.contact_time(a) * p.stokes_speed(nadare::state::Plane::Top, a) / a;
    let run = |deg: f64, stiffness: f64| {
        let text = format!(
            "[gravity]\nslope_deg = {deg:e}\n[units]\nreduced = true\n[contact]\nstiffness = {stiffness:e}\n[initial]\ncount = 100\nradius = {a:e}\ndisk_radius = 18.0\n[integrator]\nkind = \"euler\"\ndt = {tau:e}\n[run]\nt_end = 2.0\noutput_interval = 1.0\n"
        );
        let scene = Scene::from_toml(&text, Path::new("<angle>"), Path::new(".")).unwrap();
        let mut sim = nadare::driver::Simulation::new(&scene);
        sim.advance_to(scene.t_end).unwrap();
        sim.coords.iter().map(|x| x / a).collect::<Vec<f64>>()
    };
    let k = p.stiffness;
    let ratio = 30f64.to_radians().sin() / 45f64.to_radians().sin();
    let paper = run(45.0, k);
    let gap = |other: &[f64]| paper.iter().zip(other).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let same_driving = gap(&run(30.0, k * ratio));
    let same_alpha = gap(&run(30.0, k));
    assert!(
        same_driving < 1e-6,
        "{same_driving:e} radii apart at one along-slope alpha"
    );
    assert!(
        same_alpha > 1e3 * same_driving.max(1e-12),
        "{same_alpha:e} radii apart at one alpha"
    );
    println!("along-slope alpha held: {same_driving:e} radii; alpha held: {same_alpha:e} radii");
}

/// `reproduce` on a short plan (the large spheres, one sample, three in the
/// side view, 2 % of each run, the side view's cross-check): every figure the report links is
/// written, every row of results.csv is a row of the report's tables, and a
/// second call reuses the runs instead of running them again.
#[test]
fn reproduce_writes_a_report_whose_tables_are_its_results() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let reproduce = || {
        Command::cargo_bin("nadare")
            .unwrap()
            .args([
                "reproduce",
                "--sizes",
                "large",
                "--cross-check",
                "side-large-radius",
                "--samples",
                "1",
                "--side-samples",
                "3",
                "--time-factor",
                "0.02",
                "--work",
            ])
            .arg(dir.path().join("runs"))
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    let done = reproduce();
    let log = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{log}");
    // Every run the sections read is made in the one queue before them
    // (the cross-check's `adaptive` runs apart): a section whose ensembles
    // are not in the plan would make its runs here, one ensemble at a time.
    for line in log.lines().filter(|l| l.contains(" runs done")) {
        assert!(
            line.contains("the report's runs:") || line.contains("-adaptive:"),
            "made outside the queue: {line}"
        );
    }
    assert!(log.contains("the report's runs: 1 of "), "{log}");
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    // Runs the queue made are this reproduce's, not reused ones.
    assert!(
        report.contains(" runs and reused 0 ("),
        "the runs made counted as reused"
    );
    let mut figures = 0;
    for link in report.split("](").skip(1) {
        let name = &link[..link.find(')').unwrap()];
        assert!(out.join(name).is_file(), "{name} is linked but not written");
        figures += 1;
    }
    assert!(figures >= 20, "{figures} figures");
    let mut rows = csv::Reader::from_path(out.join("results.csv")).unwrap();
    assert_eq!(
        rows.headers().unwrap().iter().collect::<Vec<_>>(),
        ["figure", "quantity", "size", "reading", "paper", "ours", "spread", "samples"]
    );
    let mut n = 0;
    let mut figs = std::collections::BTreeSet::new();
    for r in rows.records() {
        let r = r.unwrap();
        let line = format!("| {} |", r.iter().skip(1).collect::<Vec<_>>().join(" | "));
        assert!(report.contains(&line), "results.csv row {line} is not in the report");
        figs.insert(r[0].to_string());
        n += 1;
    }
    assert!(n >= 40, "{n} rows");
    for f in [
        "fig3",
        "fig4b",
        "fig5",
        "fig6a",
        "fig7",
        "scaling",
        "side-hydrodynamics",
    ] {
        assert!(figs.contains(f), "no {f} rows");
    }
    // Again, over a results.csv that also holds a row of BEYOND.md (an
    // earlier --beyond's): every run is reused, the report's rows are
    // written once more, and BEYOND.md's row stays.
    let csv = out.join("results.csv");
    let first = std::fs::read_to_string(&csv).unwrap();
    let planted = "beyond-3d,fingers across the slope,small,\"rpy-wall, N = 10000\",,5.1,0.3,5";
    std::fs::write(&csv, format!("{first}{planted}\n")).unwrap();
    let again = reproduce();
    assert!(again.status.success());
    let log = String::from_utf8_lossy(&again.stderr);
    assert!(!log.contains(" s)") && log.contains("(reused)"), "{log}");
    let second = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        second,
        format!("{first}{planted}\n"),
        "results.csv after the second call"
    );
    let bad = Command::cargo_bin("nadare")
        .unwrap()
        .args(["reproduce", "--time-factor", "2"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--time-factor"));
    let bad = Command::cargo_bin("nadare")
        .unwrap()
        .args(["reproduce", "--sizes", "huge"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown size `huge`"));
}

/// A scene in reduced units (sizes in radii, times in flow times a / U0,
/// the spring as alpha) means the paper's SI values at 1 mm; the motion it
/// gives at any radius is the collapse above.
#[test]
fn reduced_units_convert_to_si() {
    let text = "[units]\nreduced = true\n[contact]\nalpha = 7.7253e-5\n[initial]\ncount = 200\nradius = 1e-3\ndisk_radius = 30.0\n[integrator]\nkind = \"euler\"\ndt = 5e-5\n[run]\nt_end = 0.25\n";
    let scene =
        nadare::scenes::Scene::from_toml(text, std::path::Path::new("reduced"), std::path::Path::new(".")).unwrap();
    let a = 1e-3;
    let flow = a / scene.physics.stokes_speed(scene.plane, a);
    assert!((scene.t_end / (0.25 * flow) - 1.0).abs() < 1e-12);
    assert!((scene.settings.dt / (5e-5 * flow) - 1.0).abs() < 1e-12);
    assert!((scene.physics.alpha(a) / 7.7253e-5 - 1.0).abs() < 1e-12);
    assert!(
        (scene.physics.stiffness / 10.0 - 1.0).abs() < 1e-3,
        "{}",
        scene.physics.stiffness
    );
    let reach = scene.initial.coords.iter().map(|c| c.abs()).fold(0.0, f64::max);
    assert!(reach <= 30.0 * a && reach > 25.0 * a, "the disk is 30 radii: {reach}");
}

/// Hard spheres are the spring model's limit as alpha = F_g / (k a) falls:
/// an 80-sphere pile settling onto the slope and sliding (side view, RPY,
/// every integrator that takes hard spheres, 2 flow times) with alpha = 1e-2, 1e-3, 1e-4 comes closer to
/// the same pile with `contact.rigid` by a factor of at least 4 per decade
/// (measured: `implicit` 0.073, 0.0082, 0.0011 radii, `implicit-x2`
/// 0.072, 0.0076, 0.00076), and the hard spheres never overlap beyond what the step
/// allows: a first-order step's programme is solved to 0.3 of the
/// tolerance in gap, so no more than that; an extrapolated step's result
/// 2 y_h/2 - y_h moves the half steps' by its error estimate, which the
/// controller holds to the tolerance, so no more than the tolerance.
#[test]
fn the_spring_model_converges_to_hard_spheres_as_alpha_falls() {
    for spec in nadare::integrators::REGISTRY.iter().filter(|s| s.hard_spheres) {
        converges_to_hard_spheres(spec.name, spec.order);
    }
}

fn converges_to_hard_spheres(integrator: &str, order: u32) {
    use nadare::driver::Simulation;
    let run = |contact: &str| {
        let text = format!(
            "[units]\nreduced = true\n[scene]\nplane = \"side\"\n[contact]\n{contact}\n[initial]\nkind = \"triangle\"\ncount = 80\nradius = 1e-3\nseed = 2\ntriangle_base = 40.0\ntriangle_height = 40.0\n[integrator]\nkind = \"{integrator}\"\ntolerance = 1e-2\n[run]\nt_end = 2.0\noutput_interval = 0.2\n"
        );
        let scene =
            nadare::scenes::Scene::from_toml(&text, std::path::Path::new("pile"), std::path::Path::new(".")).unwrap();
        let mut sim = Simulation::new(&scene);
        let (n, a) = (scene.initial.len(), 1e-3);
        let mut marks = vec![];
        let mut overlap: f64 = 0.0;
        for k in 1..=10 {
            sim.advance_to(k as f64 * scene.output_interval).unwrap();
            let obs = sim.observe();
            overlap = overlap.max(obs.contacts.max_overlap_ratio);
            let (c, _) = nadare::measures::centroid_and_front(&obs.position);
            let front = nadare::measures::front_mean(&obs.position, 4.0 / n as f64);
            marks.push([c[1] / a, c[2] / a, front / a]);
        }
        (marks, overlap)
    };
    let (hard, overlap) = run("rigid = true");
    let tolerance = 1e-2;
    let allowed = if order == 1 { 0.3 * tolerance } else { tolerance };
    eprintln!("{integrator}: hard spheres overlap by {overlap:e} radii");
    assert!(
        overlap < allowed,
        "{integrator}: hard spheres overlap by {overlap:e} radii, beyond {allowed:e}"
    );
    let distance = |alpha: f64| {
        let (soft, _) = run(&format!("alpha = {alpha:e}"));
        soft.iter()
            .zip(&hard)
            .map(|(s, h)| s.iter().zip(h).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    };
    let d: Vec<f64> = [1e-2, 1e-3, 1e-4].iter().map(|&alpha| distance(alpha)).collect();
    eprintln!("{integrator}: distance to hard spheres at alpha = 1e-2, 1e-3, 1e-4: {d:?} radii");
    assert!(
        d[0] > 0.05,
        "{integrator}: alpha = 1e-2 should differ from hard spheres: {d:?}"
    );
    assert!(
        d[0] > 4.0 * d[1] && d[1] > 4.0 * d[2],
        "{integrator}: no convergence to hard spheres: {d:?}"
    );
}

/// `reproduce --beyond` on a short plan (2 % of each run): every figure
/// BEYOND.md links is written, its numbers are rows of results.csv shown
/// in its tables, and each of its questions has its answer. Ignored by
/// default (some 35 minutes on 2 cores, measured beside a CI run: every
/// part's ensembles, the 150-flow-time ones at 3 flow times);
/// `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn reproduce_beyond_writes_its_document() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let done = Command::cargo_bin("nadare")
        .unwrap()
        .args([
            "reproduce",
            "--sizes",
            "large",
            "--samples",
            "1",
            "--time-factor",
            "0.02",
            "--beyond",
            "--work",
        ])
        .arg(dir.path().join("runs"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let beyond = std::fs::read_to_string(out.join("BEYOND.md")).unwrap();
    let mut figures = 0;
    for link in beyond.split("](").skip(1) {
        let name = &link[..link.find(')').unwrap()];
        assert!(out.join(name).is_file(), "{name} is linked but not written");
        figures += 1;
    }
    assert!(figures >= 15, "{figures} figures");
    let mut rows = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let mut figs = std::collections::BTreeSet::new();
    for r in rows.records() {
        let r = r.unwrap();
        if &r[0] == "beyond-mixture" {
            // The mixtures' tables give each mean with its standard error
            // (the row's spread is the samples' standard deviation).
            let cell = format!("| {} +- ", &r[5]);
            assert!(
                beyond.contains(&cell),
                "results.csv row {r:?}: no cell {cell} in BEYOND.md"
            );
            figs.insert(r[0].to_string());
        } else if r[0].starts_with("beyond") || &r[0] == "frontal-angle-long" {
            let line = format!("| {} |", r.iter().skip(1).collect::<Vec<_>>().join(" | "));
            assert!(beyond.contains(&line), "results.csv row {line} is not in BEYOND.md");
            figs.insert(r[0].to_string());
        }
    }
    let expected = [
        "beyond-law",
        "beyond-mixture",
        "beyond-3d",
        "beyond-inertia",
        "beyond-inertia-top",
        "beyond-inertia-law",
        "frontal-angle-long",
    ];
    assert_eq!(figs, expected.iter().map(|s| s.to_string()).collect(), "{figs:?}");
    let heads = [
        "## 1.",
        "## 2.",
        "## 3.",
        "## 4.",
        "### The top view with inertia",
        "### The line's law with inertia",
        "### The frontal angle over ",
        "### The frontal angle at finite St",
    ];
    for (k, q) in heads.iter().enumerate() {
        let at = beyond.find(q).unwrap_or_else(|| panic!("no section {q}"));
        let end = heads[k + 1..]
            .iter()
            .find_map(|n| beyond.find(n))
            .unwrap_or(beyond.find("\n## Runs").unwrap());
        assert!(beyond[at..end].contains("**Answer.**"), "{q} has no answer");
    }
    // The frontal parts' rows, each in its own part.
    let finite = &beyond[beyond.find("### The frontal angle at finite St").unwrap()..];
    assert!(finite.contains("St = 1.000, 90 deg front") && !finite.contains("| overdamped, 45 deg front |"));
}
