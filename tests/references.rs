//! nadare against reference data from tools nobody here wrote (committed
//! in reference/; only the regenerate scripts need LAMMPS or Python).

use nadare::validation::references::{self, LAMMPS_CASES, PYSTOKES_FILES, PYSTOKES_WALL_FILES, SWAN_BRADY_FILES};
use std::path::Path;

#[test]
fn euler_with_stokes_drag_reproduces_every_lammps_frame() {
    let dir = references::default_dir();
    for case in LAMMPS_CASES {
        let c = references::compare_lammps(&dir, case).unwrap();
        assert!(c.steps.len() >= 6, "{case}: {} frames", c.steps.len());
        references::lammps_case(&c).assert();
        if case == "pair" {
            for closed in references::lammps_pair_closed_form(&c) {
                closed.assert();
            }
        }
    }
}

#[test]
fn the_lammps_scenes_exercise_contacts_and_the_slope() {
    // The cases would be weak if nothing touched: check the dumps move the
    // spheres apart from a rigid translation.
    let dir = references::default_dir();
    let c = references::compare_lammps(&dir, "side-cluster").unwrap();
    let (first, last) = (&c.lammps_x[0], c.lammps_x.last().unwrap());
    let dz: Vec<f64> = first.iter().zip(last).map(|(a, b)| b[2] - a[2]).collect();
    let spread =
        dz.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - dz.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread > 1e-5, "the side cluster fell rigidly (spread {spread:e} m)");
    assert!(last.iter().any(|p| p[2] < 1.1e-3), "nothing rests on the slope");
}

/// The pressed pile holds the springs for the whole run: in every LAMMPS
/// frame at least 90 % of its spheres touch another sphere (the other
/// cases barely touch: 2 of side-cluster's 240 leave free fall, 22 of
/// top-disk's 2000 ever touch).
#[test]
fn the_pressed_lammps_pile_stays_in_contact() {
    let dir = references::default_dir();
    let c = references::compare_lammps(&dir, "side-pile").unwrap();
    let a: f64 = 1e-3;
    for (step, xs) in c.steps.iter().zip(&c.lammps_x) {
        let touching = (0..xs.len())
            .filter(|&i| {
                (0..xs.len()).any(|j| {
                    let d2: f64 = (0..3).map(|d| (xs[i][d] - xs[j][d]).powi(2)).sum();
                    j != i && d2 < (2.0 * a).powi(2)
                })
            })
            .count();
        assert!(
            touching as f64 >= 0.9 * xs.len() as f64,
            "step {step}: {touching} of {} spheres in contact",
            xs.len()
        );
    }
    // The springs carry the pile's weight: it is squeezed (by 0.035 radii
    // in LAMMPS's last frame) while it slides (0.26 radii).
    let (first, last) = (&c.lammps_x[0], c.lammps_x.last().unwrap());
    let height = |xs: &[[f64; 3]]| {
        xs.iter().map(|p| p[2]).fold(f64::MIN, f64::max) - xs.iter().map(|p| p[2]).fold(f64::MAX, f64::min)
    };
    let squeezed = (height(first) - height(last)) / a;
    assert!(squeezed > 0.01, "the pile was not squeezed ({squeezed} radii)");
    assert!((first[0][1] - last[0][1]) / a > 0.1, "the pile did not slide");
}

#[test]
fn rpy_matches_pystokes_to_1e_10() {
    let dir = references::default_dir();
    for name in PYSTOKES_FILES {
        references::pystokes_case(&dir, name).unwrap().assert();
    }
}

#[test]
fn rpy_wall_shares_the_blake_part_with_pystokes() {
    let dir = references::default_dir();
    for name in PYSTOKES_WALL_FILES {
        for case in references::pystokes_wall_cases(&dir, name).unwrap() {
            case.assert();
        }
    }
}

#[test]
fn rpy_deviates_from_exact_two_sphere_hydrodynamics_as_known() {
    let rows = references::exact_table(&references::default_dir()).unwrap();
    assert!(rows.len() >= 7);
    for case in references::exact_cases(&rows) {
        case.assert();
    }
}

#[test]
fn rpy_wall_matches_swan_and_brady_to_1e_12() {
    let dir = references::default_dir();
    for name in SWAN_BRADY_FILES {
        references::swan_brady_case(&dir, name).unwrap().assert();
    }
}

#[test]
fn rpy_wall_self_terms_are_rotne_prager_blake_and_deviate_from_exact_as_known() {
    for case in references::wall_self_cases(&references::default_dir()).unwrap() {
        case.assert();
    }
}

/// Our writer reproduces the committed data file `data` that LAMMPS read,
/// and what LAMMPS dumped back (`dump`) is the spheres exactly: radii,
/// positions and (when given) velocities to the bit, masses from the
/// diameter and the particles' density.
fn lammps_reads_back(data: &Path, dump: &Path, (pos, radius, vel): (&[[f64; 3]], &[f64], Option<&[[f64; 3]]>)) {
    let density = nadare::physics::Physics::default().particle_density;
    let committed = std::fs::read_to_string(data).unwrap();
    let title = committed.lines().next().unwrap();
    let mut ours = Vec::new();
    nadare::io::lammps::write_data(&mut ours, title, radius, pos, density, vel).unwrap();
    assert_eq!(String::from_utf8(ours).unwrap(), committed, "the writer changed");

    let frames = nadare::io::lammps::read_dump(&std::fs::read_to_string(dump).unwrap(), dump).unwrap();
    let f = &frames[0];
    let col = |name: &str| f.column(name).unwrap();
    assert_eq!(f.rows.len(), radius.len());
    for (i, row) in f.rows.iter().enumerate() {
        assert_eq!(row[col("radius")], radius[i], "sphere {}", i + 1);
        for (d, axis) in ["x", "y", "z"].iter().enumerate() {
            assert_eq!(row[col(axis)], pos[i][d], "sphere {} {axis}", i + 1);
        }
        if let Some(vel) = vel {
            for (d, axis) in ["vx", "vy", "vz"].iter().enumerate() {
                assert_eq!(row[col(axis)], vel[i][d], "sphere {} {axis}", i + 1);
            }
        }
        let mass = 4.0 / 3.0 * std::f64::consts::PI * radius[i].powi(3) * density;
        assert!((row[col("mass")] / mass - 1.0).abs() < 1e-14, "sphere {} mass", i + 1);
    }
}

/// The LAMMPS data file nadare writes for every run (`initial.data`,
/// `final.data`), read back by LAMMPS (reference/lammps/read-data).
#[test]
fn lammps_reads_the_data_file_nadare_writes() {
    let dir = references::default_dir().join("lammps");
    let (pos, radius) = nadare::io::particles::read(&dir.join("side-cluster/particles.csv")).unwrap();
    lammps_reads_back(
        &dir.join("read-data/nadare.data"),
        &dir.join("read-data/dump.lammpstrj"),
        (&pos, &radius, None),
    );
}

/// With inertia the data file carries the velocities: the moving spheres'
/// file (read-data/moving.toml), with the moving mass's density (here the
/// particles').
#[test]
fn lammps_reads_the_velocities_nadare_writes() {
    let dir = references::default_dir().join("lammps/read-data");
    let file = dir.join("moving.csv");
    let (pos, radius) = nadare::io::particles::read(&file).unwrap();
    let vel = nadare::io::particles::velocities(&file, nadare::state::Plane::Side)
        .unwrap()
        .expect("moving.csv has velocities");
    assert!(vel.iter().any(|v| v[1] != 0.0) && vel.iter().any(|v| v[2] != 0.0));
    lammps_reads_back(
        &dir.join("nadare-moving.data"),
        &dir.join("dump-moving.lammpstrj"),
        (&pos, &radius, Some(&vel)),
    );
}

/// nadare's `velocity-verlet` with inertia against LAMMPS's `fix nve/sphere`
/// on the three inertia cases (INERTIA.md): the settling sphere and the
/// head-on collision frame by frame, the pile sphere by sphere until
/// round-off makes any two codes part, then by its aggregates.
#[test]
fn inertia_reproduces_lammps() {
    let dir = references::default_dir();
    for case in references::INERTIA_CASES {
        let c = references::compare_inertia(&dir, case).unwrap();
        for check in references::inertia_cases(&c) {
            eprintln!("{}: {:e} (bound {:?})", check.id, check.measured, check.bound);
            check.assert();
        }
    }
}
