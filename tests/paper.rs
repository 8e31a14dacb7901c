//! The paper's model in dimensionless form, and `nadare reproduce` end to
//! end on a shortened plan.

use assert_cmd::Command;

/// alpha = F_g / (k a) is the model's only parameter: spheres twice the
/// size with four times the stiffness move the same in radii and flow
/// times, to rounding.
#[test]
fn runs_with_equal_alpha_collapse_in_reduced_units() {
    let c = nadare::validation::paper::collapse(5.0).unwrap();
    assert!((c.alpha[0] / c.alpha[1] - 1.0).abs() < 1e-12, "{:?}", c.alpha);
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
        "collapse.png",
    ] {
        assert!(report.contains(figure), "{figure} not in the report");
        assert!(out.join(figure).is_file(), "{figure} not written");
    }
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
