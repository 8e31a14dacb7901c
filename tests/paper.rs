//! The paper's model in dimensionless form, and `nadare reproduce` end to
//! end on a shortened plan.

use assert_cmd::Command;

/// alpha = F_g / (k a) is the model's only parameter: one reduced-unit
/// scene at 1 mm and 2 mm (so four times the stiffness) moves the same in
/// radii and flow times, to the bit (a factor of 2 is exact in floating
/// point; a length or time hard-wired anywhere would break it).
#[test]
fn runs_with_equal_alpha_collapse_in_reduced_units() {
    let c = nadare::validation::paper::collapse(5.0).unwrap();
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

#[test]
fn reproduce_writes_a_report_with_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let done = Command::cargo_bin("nadare")
        .unwrap()
        .args(["reproduce", "--samples", "1", "--time-factor", "0.02", "--work"])
        .arg(dir.path().join("runs"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for figure in [
        "fig3-map_vx.png",
        "fig3-map_vy.png",
        "fig3-vorticity.png",
        "fig4b.png",
        "fig5.png",
        "fig6a.png",
        "fig6b.png",
        "fig7b.png",
        "frontal-angle.png",
        "heads-thickness.png",
        "side-wall-front.png",
        "side-wall-rpy-map_vy.png",
        "side-wall-rpy-wall-map_vy.png",
        "collapse.png",
    ] {
        assert!(report.contains(figure), "{figure} not in the report");
        assert!(out.join(figure).is_file(), "{figure} not written");
    }
    assert!(
        report.contains("| rpy-wall |"),
        "no rpy-wall row in the wall comparison"
    );
    for paper in ["17.6", "14.4", "14.6", "60 degrees", "one head"] {
        assert!(report.contains(paper), "the paper's `{paper}` is not beside ours");
    }
    let bad = Command::cargo_bin("nadare")
        .unwrap()
        .args(["reproduce", "--time-factor", "2"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--time-factor"));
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
