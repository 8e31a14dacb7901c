//! A contact-implicit run reports at a frame the velocities its last step
//! moved the spheres with, not springs at the overlaps its programme
//! leaves (the programme's residual gap times the stiffness: at the
//! paper's alpha some hundred U0 on a pressed pile, where the pile moves
//! at a few).

use nadare::driver::Simulation;
use nadare::scenes::Scene;
use std::path::Path;

/// `bench-side`'s pile (500 spheres pressed onto the slope, `rpy`) at the
/// side presets' setting, `implicit` at 0.2: over one step of its own
/// length, the frame's velocity is the step's displacement over its
/// length, to the change of the mobility over the step.
#[test]
fn an_implicit_frame_reports_its_step_velocity() {
    let base = Scene::preset("bench-side").unwrap();
    let mut config = base.config.clone();
    config.integrator.tolerance = 0.2;
    let scene = Scene::from_config(config, Path::new("<bench-side>"), Path::new(".")).unwrap();
    let flow = scene.flow_time();
    let mut sim = Simulation::new(&scene);
    // Into the collapse: the pile pressed onto the slope, its contacts closed.
    sim.advance_to(0.5 * flow).unwrap();
    let mut checked = 0;
    // A step the controller lengthened past h would be cut in two: such
    // intervals are skipped, a bounded number of times.
    for _ in 0..50 {
        if checked == 5 {
            break;
        }
        let (before, steps, h) = (sim.coords.clone(), sim.stats().steps, sim.last_dt);
        sim.advance_to(sim.time + h).unwrap();
        if sim.stats().steps != steps + 1 {
            continue;
        }
        let moved: Vec<f64> = sim.coords.iter().zip(&before).map(|(a, b)| (a - b) / h).collect();
        let obs = sim.observe();
        let n = obs.velocity.len();
        let (mut worst, mut fastest) = (0.0f64, 0.0f64);
        for (i, v) in obs.velocity.iter().enumerate() {
            // The side plane keeps y and z, packed by axis.
            let (vy, vz) = (moved[i], moved[n + i]);
            worst = worst.max(((v[1] - vy).powi(2) + (v[2] - vz).powi(2)).sqrt());
            fastest = fastest.max((vy * vy + vz * vz).sqrt());
        }
        assert!(
            worst < 0.1 * fastest,
            "frame velocity off the step's by {worst:e} m/s, fastest sphere {fastest:e} m/s"
        );
        checked += 1;
    }
    assert_eq!(checked, 5, "too few intervals of one step");
}
