//! `nadare validate`: runs every case, draws the plots and writes
//! `REPORT.md`.

use super::{analytic, cloud, convergence, references, Bound, Case};
use crate::error::{Error, Result};
use crate::integrators::REGISTRY;
use crate::mobility::MobilityKind;
use crate::plots::{self, Axis, Series};
use crate::state::Plane;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// How much to run: `quick` finishes in a few minutes on 2 cores.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub quick: bool,
}

/// The finished report.
pub struct Report {
    pub cases: Vec<(String, Case)>,
    pub markdown: String,
}

impl Report {
    pub fn failures(&self) -> Vec<&Case> {
        self.cases.iter().map(|(_, c)| c).filter(|c| !c.pass()).collect()
    }
}

struct Builder<'a> {
    out: &'a Path,
    md: String,
    cases: Vec<(String, Case)>,
    section: String,
    progress: &'a mut dyn FnMut(&str),
}

impl Builder<'_> {
    fn section(&mut self, title: &str, intro: &str) {
        (self.progress)(title);
        self.section = title.to_string();
        writeln!(self.md, "\n## {title}\n\n{intro}\n").unwrap();
    }

    fn table(&mut self, cases: Vec<Case>) {
        writeln!(
            self.md,
            "| case | checks | truth | measured | bound | result |\n|---|---|---|---|---|---|"
        )
        .unwrap();
        for c in cases {
            writeln!(
                self.md,
                "| `{}` | {} | {} | {:.3e} {} | {} | {} |",
                c.id,
                c.checks,
                c.truth,
                c.measured,
                c.unit,
                c.bound,
                if c.pass() { "pass" } else { "**FAIL**" }
            )
            .unwrap();
            self.cases.push((self.section.clone(), c));
        }
        self.md.push('\n');
    }

    fn figure(&mut self, file: &str, caption: &str) {
        writeln!(self.md, "![{caption}]({file})\n\n*{caption}*\n").unwrap();
    }

    fn path(&self, file: &str) -> std::path::PathBuf {
        self.out.join(file)
    }
}

/// Runs every case, writes `out/REPORT.md` and its PNG figures.
pub fn validate(opts: Options, out: &Path, reference: &Path, progress: &mut dyn FnMut(&str)) -> Result<Report> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let started = Instant::now();
    let mut b = Builder {
        out,
        md: String::new(),
        cases: vec![],
        section: String::new(),
        progress,
    };
    let mode = if opts.quick { "validate --quick" } else { "validate" };

    b.section(
        "Analytic laws",
        "Closed forms that nadare's kernels must reproduce to rounding.",
    );
    let (zuk, branches) = analytic::two_sphere_closed_form();
    let configurations = if opts.quick { 100 } else { 1000 };
    let mut laws = vec![
        analytic::stokes_law(),
        zuk,
        analytic::rpy_positive_definite(configurations),
    ];
    laws.extend(analytic::rpy_wall_positive_definite(configurations));
    laws.push(analytic::rp_paper_indefinite());
    b.table(laws);
    writeln!(
        b.md,
        "Pairs per RPY branch (separated, overlapping, nested): {branches:?}.\n"
    )
    .unwrap();

    b.section(
        "Energy-free relaxation",
        "No gravity, an overlapping polydisperse cluster (jittered lattice at spacing 1.8 a, radii 0.9-1.1 mm): the elastic energy may only fall, and must fall by 12 orders in 400 contact times. Rises are counted while E > 1e-18 E0 (below that, overlaps of ~1e-9 a, rounding moves spheres as much as the springs do).",
    );
    let mut cases = vec![];
    let mut curves = vec![];
    for plane in [Plane::Top, Plane::ThreeD] {
        for kind in [MobilityKind::Rpy, MobilityKind::StokesDrag] {
            for spec in REGISTRY {
                let r = analytic::relaxation(spec, kind, plane);
                cases.extend(analytic::relaxation_cases(spec, kind, plane, &r));
                if plane == Plane::ThreeD && kind == MobilityKind::Rpy {
                    let tau = crate::physics::Physics::default().contact_time(1e-3);
                    let points = r
                        .time
                        .iter()
                        .zip(&r.energy)
                        .map(|(t, e)| (t / tau, e.max(1e-30)))
                        .collect();
                    curves.push(Series {
                        label: spec.name.into(),
                        points,
                        markers: false,
                        errors: vec![],
                    });
                }
            }
        }
    }
    b.table(cases);
    plots::chart(
        &b.path("relaxation.png"),
        "Energy-free relaxation, 3D cluster, RPY",
        Axis {
            label: "t / tau_c",
            log: false,
        },
        Axis {
            label: "E / E0",
            log: true,
        },
        &curves,
    )?;
    b.figure(
        "relaxation.png",
        "Elastic energy against time for every integrator (3D, RPY): monotone, 12+ orders down.",
    );

    b.section(
        "Integrator convergence",
        "Error at t_end in sphere radii against the step, on two problems with closed-form solutions: two overlapping spheres separating (Stokes drag, overlap ~ exp(-lambda t)) and one sphere sliding on the slope while its height relaxes. Every step is capped at dt; the adaptive integrator then runs its 3rd-order method at that step. The order is fitted between the two finest steps.",
    );
    // Fitted between the two finest steps: ROS2 reaches its asymptotic
    // order only below lambda dt ~ 0.01.
    let steps: Vec<f64> = if opts.quick {
        vec![16.0, 32.0, 64.0, 128.0, 256.0]
    } else {
        vec![8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 512.0, 1024.0]
    };
    let mut cases = vec![];
    for problem in convergence::PROBLEMS {
        let mut series = vec![];
        let mut name = "";
        for spec in REGISTRY {
            let study = convergence::order_study(spec, problem, &steps);
            name = study.problem;
            cases.push(convergence::order_case(&study, spec.order));
            series.push(Series {
                label: format!("{} (order {:.2})", spec.name, study.order),
                points: study.dt.iter().cloned().zip(study.error.iter().cloned()).collect(),
                markers: false,
                errors: vec![],
            });
        }
        let file = format!("convergence-{}.png", name.replace(' ', "-"));
        plots::chart(
            &b.path(&file),
            &format!("Convergence: {name}"),
            Axis {
                label: "dt (s)",
                log: true,
            },
            Axis {
                label: "error (radii)",
                log: true,
            },
            &series,
        )?;
        b.figure(
            &file,
            &format!("Error against dt, {name}, log-log, with the fitted orders."),
        );
    }
    let tolerances = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7];
    let mut tol_series = vec![];
    for (spec, p) in REGISTRY.iter().filter_map(|s| s.tolerance_exponent.map(|p| (s, p))) {
        let errors = convergence::tolerance_study(spec, &tolerances);
        let slope = convergence::tolerance_slope(&tolerances, &errors);
        cases.push(Case {
            id: format!("tolerance/{}", spec.name),
            checks: format!(
                "slope of log(error) against log(tolerance) for `{}`, free steps, separating pair",
                spec.name
            ),
            truth: "closed-form solution; the declared error ~ tolerance^p".into(),
            measured: slope,
            unit: "",
            bound: Bound::Within {
                target: p,
                tolerance: 0.4 * p,
            },
        });
        tol_series.push(Series {
            label: spec.name.into(),
            points: tolerances.iter().cloned().zip(errors).collect(),
            markers: false,
            errors: vec![],
        });
    }
    tol_series.push(Series {
        label: "error = tolerance".into(),
        points: tolerances.iter().map(|t| (*t, *t)).collect(),
        markers: false,
        errors: vec![],
    });
    b.table(cases);
    plots::chart(
        &b.path("tolerance.png"),
        "Adaptive: error against tolerance",
        Axis {
            label: "tolerance (radii)",
            log: true,
        },
        Axis {
            label: "error (radii)",
            log: true,
        },
        &tol_series,
    )?;
    b.figure(
        "tolerance.png",
        "Error at t_end against the requested tolerance (separating pair).",
    );

    b.section(
        "Reference tools",
        "Data from tools nobody here wrote, committed in `reference/` with the scripts that regenerate them. LAMMPS runs the same model (overdamped Euler, linear springs, slope spring); nadare runs `euler` with `stokes-drag` at the same dt and is compared at every dumped frame.",
    );
    let mut cases = vec![];
    let mut series = vec![];
    for case in references::LAMMPS_CASES {
        let c = references::compare_lammps(reference, case)?;
        cases.push(references::lammps_case(&c));
        if case == "pair" {
            cases.extend(references::lammps_pair_closed_form(&c));
        }
        // A difference of exactly zero has no logarithm: such frames are
        // drawn at the floor FLOOR and the legend says so.
        const FLOOR: f64 = 1e-18;
        let zeros = c.error.iter().filter(|&&e| e == 0.0).count();
        let label = match zeros {
            0 => case.to_string(),
            z if z == c.error.len() => format!("{case}: identical in every frame (drawn at {FLOOR:e})"),
            z => format!(
                "{case}: identical in {z} of {} frames (drawn at {FLOOR:e})",
                c.error.len()
            ),
        };
        series.push(Series {
            label,
            points: c
                .steps
                .iter()
                .zip(&c.error)
                .map(|(s, e)| (*s as f64, e.max(FLOOR)))
                .collect(),
            markers: true,
            errors: vec![],
        });
    }
    for name in references::PYSTOKES_FILES {
        cases.push(references::pystokes_case(reference, name)?);
    }
    for name in references::PYSTOKES_WALL_FILES {
        cases.extend(references::pystokes_wall_cases(reference, name)?);
    }
    for name in references::SWAN_BRADY_FILES {
        cases.push(references::swan_brady_case(reference, name)?);
    }
    cases.extend(references::wall_self_cases(reference)?);
    let rows = references::exact_table(reference)?;
    cases.extend(references::exact_cases(&rows));
    b.table(cases);
    plots::chart(
        &b.path("lammps.png"),
        "nadare against LAMMPS, every dumped frame",
        Axis {
            label: "step",
            log: false,
        },
        Axis {
            label: "max |x - x_LAMMPS| / a",
            log: true,
        },
        &series,
    )?;
    b.figure(
        "lammps.png",
        "Largest position difference from LAMMPS over the radius, per frame (1e-18 stands for exact agreement).",
    );
    let xs: Vec<f64> = (0..=300).map(|k| 2.0 + 3.0 * k as f64 / 300.0).collect();
    let curve = |along: bool| xs.iter().map(|&x| (x, analytic::rpy_pair_speed(x, along))).collect();
    plots::chart(
        &b.path("two-spheres.png"),
        "Two sedimenting spheres: RPY against exact hydrodynamics",
        Axis {
            label: "r / a",
            log: false,
        },
        Axis {
            label: "U / U0",
            log: false,
        },
        &[
            Series {
                label: "RPY along".into(),
                points: curve(true),
                markers: false,
                errors: vec![],
            },
            Series {
                label: "exact along".into(),
                points: rows.iter().map(|r| (r.x, r.exact_along)).collect(),
                markers: true,
                errors: vec![],
            },
            Series {
                label: "RPY broadside".into(),
                points: curve(false),
                markers: false,
                errors: vec![],
            },
            Series {
                label: "exact broadside".into(),
                points: rows.iter().map(|r| (r.x, r.exact_broadside)).collect(),
                markers: true,
                errors: vec![],
            },
        ],
    )?;
    b.figure("two-spheres.png", "Speed of a sedimenting pair over the Stokes speed: nadare's RPY kernel (lines) and exact twin-multipole values (markers).");

    b.section(
        "Sedimenting cloud",
        "A random spherical cloud of equal 1 mm spheres at volume fraction 0.01 (RPY, no wall) falls like a drop of equal viscosity: U/U0 = 1 + (6/5) N a/R in the dilute limit (Nitsche & Batchelor 1997).",
    );
    let sizes: &[usize] = if opts.quick {
        &[250, 500, 1000]
    } else {
        &[250, 500, 1000, 2000, 4000]
    };
    let mut cases = vec![];
    let (mut got, mut theory) = (vec![], vec![]);
    for &n in sizes {
        let (g, t) = cloud::mean_speed(n, 0.01, 5);
        got.push((n as f64, g));
        theory.push((n as f64, t));
        cases.push(cloud::mean_speed_case(n, 0.01, 5));
    }
    b.table(cases);
    plots::chart(
        &b.path("cloud-speed.png"),
        "Sedimenting cloud: mean speed",
        Axis { label: "N", log: true },
        Axis {
            label: "U / U0",
            log: false,
        },
        &[
            Series {
                label: "nadare (RPY)".into(),
                points: got,
                markers: true,
                errors: vec![],
            },
            Series {
                label: "1 + 6/5 N a / R".into(),
                points: theory,
                markers: false,
                errors: vec![],
            },
        ],
    )?;
    b.figure(
        "cloud-speed.png",
        "Mean settling speed of the cloud over the single-sphere speed, against the dilute drop law.",
    );
    let (n, falls) = if opts.quick { (300usize, 6.0) } else { (1000, 16.0) };
    let (u, r) = {
        let (g, _) = cloud::mean_speed(n, 0.01, 5);
        let p = crate::physics::Physics::default();
        (g * p.stokes_speed(Plane::ThreeD, 1e-3), 1e-3 * (n as f64 / 0.01).cbrt())
    };
    let t_end = falls * r / u;
    let tic = Instant::now();
    let frames = cloud::evolution(n, 0.01, 5, t_end, 5);
    let th = crate::physics::Physics::default().slope_deg.to_radians();
    let (g, e) = ([0.0, -th.sin(), -th.cos()], [0.0, th.cos(), -th.sin()]);
    let dot = |p: &[f64; 3], d: &[f64; 3]| p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
    let mut side = vec![];
    let mut below = vec![];
    for (t, pos) in &frames {
        let label = format!("fallen {:.1} R", t * u / r);
        side.push((label.clone(), pos.iter().map(|p| (p[0], -dot(p, &g))).collect()));
        below.push((label, pos.iter().map(|p| (p[0], dot(p, &e))).collect()));
    }
    plots::panels(
        &b.path("cloud-side.png"),
        &format!("Cloud of {n} seen across gravity (up = against gravity), in cloud radii"),
        3,
        2.5,
        ("x / R", "-g / R"),
        &side,
    )?;
    plots::panels(
        &b.path("cloud-below.png"),
        &format!("Cloud of {n} seen along gravity, in cloud radii"),
        3,
        2.5,
        ("x / R", "e / R"),
        &below,
    )?;
    writeln!(
        b.md,
        "Evolution of a cloud of {n} over {falls} of its radii of fall ({} frames, {:.1} s wall): positions relative to the centroid. Metzger, Nicolas & Guazzelli (JFM 580, 2007) report that such a cloud leaks a tail, flattens into a torus and breaks up.\n",
        frames.len(),
        tic.elapsed().as_secs_f64()
    )
    .unwrap();
    b.figure(
        "cloud-side.png",
        "The cloud seen across gravity, in the frame of its centroid: spheres leak from its rear into a vertical tail.",
    );
    b.figure(
        "cloud-below.png",
        "The cloud seen along gravity: a torus would show as a ring with an empty centre.",
    );
    writeln!(
        b.md,
        "What the figures show is all that is claimed: over this distance the tail forms; whether the cloud goes on to flatten into a torus needs a longer run than this report makes.\n"
    )
    .unwrap();

    let failures = b.cases.iter().filter(|(_, c)| !c.pass()).count();
    let mut head = String::new();
    writeln!(
        head,
        "# nadare validation report\n\nGenerated by `nadare {mode}` (nadare {}), {} cases, {} failed, {:.0} s wall on {} threads. Each case measures one number against a truth nadare did not produce and a bound it can fail.\n",
        env!("CARGO_PKG_VERSION"),
        b.cases.len(),
        failures,
        started.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    )
    .unwrap();
    let markdown = head + &b.md;
    let path = out.join("REPORT.md");
    std::fs::write(&path, &markdown).map_err(|e| Error::io(&path, e))?;
    Ok(Report {
        cases: b.cases,
        markdown,
    })
}
