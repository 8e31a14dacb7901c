//! `nadare bench mobility --scaling`: the cost of one product v = M F as N
//! grows, for the direct sum and the fast multipole method at several
//! accuracies, with the fast method's error measured on sampled rows and
//! the memory each holds per sphere.

use super::time_per_call;
use crate::error::{Error, Result};
use crate::mobility::{fast, FarField, Mobility, MobilityKind};
use crate::neighbours::CellList;
use crate::plots::{chart, Axis, Series};
use crate::scenes::starters;
use crate::state::{Plane, State};
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// Above this N the direct sum is timed on a sample of its rows (each row
/// costs the same: N pairs), then scaled to all N.
const DIRECT_FULL_MAX: usize = 30_000;
const DIRECT_SAMPLE_ROWS: usize = 2048;
/// Rows summed directly to measure the fast method's error.
const ERROR_SAMPLE_ROWS: usize = 100;

/// One measured row.
pub struct Point {
    pub plane: Plane,
    pub n: usize,
    /// `direct`, or `fmm` with its accuracy.
    pub far_field: FarField,
    pub seconds: f64,
    /// Whether `seconds` was scaled from a sample of rows.
    pub sampled: bool,
    /// Relative 2-norm error of the pair sum on sampled rows (fmm).
    pub error: Option<f64>,
    pub bytes_per_sphere: f64,
}

/// `n` spheres of 1 mm at volume fraction 0.1 (3d) or area fraction 0.3
/// (top, side), random forces: as `nadare bench mobility`. With a wall the
/// lowest rests one radius above it.
fn spheres(plane: Plane, n: usize, wall: bool) -> Result<(State, Vec<f64>)> {
    let a = 1e-3;
    let (pos, radius) = match plane {
        Plane::ThreeD => starters::ball(n, a, 0.05, a * (n as f64 / 0.1).cbrt(), [0.0; 3], 1),
        _ => starters::disk(n, a, 0.05, None, a * (n as f64 / 0.3).sqrt(), 1),
    }
    .map_err(Error::Runtime)?;
    // The disk lies in the plane of the first two axes, whatever the view.
    let mut state = State::from_positions(if plane == Plane::ThreeD { plane } else { Plane::Top }, &pos, radius);
    state.plane = plane;
    if wall {
        let n = state.len();
        let z = &mut state.coords[(plane.dims() - 1) * n..];
        let lowest = z.iter().copied().fold(f64::INFINITY, f64::min);
        let top = state.radius.iter().copied().fold(0.0, f64::max);
        z.iter_mut().for_each(|h| *h += top - lowest);
    }
    let f = (0..state.coords.len())
        .map(|k| ((k * 7919) % 1000) as f64 * 1e-9 - 5e-7)
        .collect();
    Ok((state, f))
}

/// Measures every size up to `max_n` in both planes (3d and top; 3d and
/// side for `rpy-wall`), writes `scaling.csv` and `scaling.png` in `out`.
pub fn write(
    out: &Path,
    kind: MobilityKind,
    max_n: usize,
    accuracies: &[f64],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Point>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let sizes: Vec<usize> = [1_000, 3_000, 10_000, 30_000, 100_000, 300_000, 1_000_000]
        .into_iter()
        .filter(|&n| n <= max_n)
        .collect();
    let mut points = Vec::new();
    let wall = kind.needs_wall();
    for plane in planes(kind) {
        for &n in &sizes {
            let (state, f) = spheres(plane, n, wall)?;
            let dims = plane.dims();
            let mut near = vec![];
            CellList::default().contacts(dims, &state.coords, &state.radius, 0.0, &mut near);
            let mut v = vec![0.0; f.len()];
            let (seconds, sampled) = if n <= DIRECT_FULL_MAX {
                let mut m = Mobility::new(kind, 1.82e-5);
                let t = time_per_call(Duration::from_millis(300), || {
                    m.apply_with_pairs(dims, &state.radius, &state.coords, &f, &near, &mut v)
                });
                (t, false)
            } else {
                let mut rows = vec![[0.0; 3]; DIRECT_SAMPLE_ROWS];
                let start = Instant::now();
                fast::sample_rows(dims, &state.radius, &state.coords, &f, 0, &mut rows);
                if wall {
                    crate::mobility::wall::sample_rows(dims, &state.radius, &state.coords, &f, 0, &mut rows);
                }
                (
                    start.elapsed().as_secs_f64() * n as f64 / DIRECT_SAMPLE_ROWS as f64,
                    true,
                )
            };
            points.push(Point {
                plane,
                n,
                far_field: FarField::Direct,
                seconds,
                sampled,
                error: None,
                // Padded coordinates, forces and radii, and the rows.
                bytes_per_sphere: ((2 * dims + 1) * 8 + 24) as f64,
            });
            progress(&format!(
                "{} N={n}: direct {seconds:.3e} s{}",
                plane.name(),
                if sampled { " (sampled rows)" } else { "" }
            ));
            for &accuracy in accuracies {
                let far_field = FarField::Fmm { accuracy };
                let mut m = Mobility::new(kind, 1.82e-5).with_far_field(far_field)?;
                let least = Duration::from_millis(if n >= 300_000 { 0 } else { 300 });
                let seconds = time_per_call(least, || {
                    m.apply_with_pairs(dims, &state.radius, &state.coords, &f, &near, &mut v)
                });
                let stats = m.fmm_stats().expect("an fmm mobility");
                let (error, _) = m
                    .far_field_error(dims, &state.radius, &state.coords, &f, &v, ERROR_SAMPLE_ROWS)
                    .expect("an fmm mobility");
                progress(&format!(
                    "{} N={n}: fmm {accuracy:e}: {seconds:.3e} s, sampled error {error:.2e}, {} translations, {:.2e} direct pairs",
                    plane.name(),
                    stats.translations,
                    stats.direct_pairs as f64
                ));
                points.push(Point {
                    plane,
                    n,
                    far_field,
                    seconds,
                    sampled: false,
                    error: Some(error),
                    bytes_per_sphere: stats.bytes as f64 / n as f64,
                });
            }
        }
    }
    write_csv(out, &points)?;
    plot(out, kind, &points, accuracies)?;
    Ok(points)
}

fn planes(kind: MobilityKind) -> [Plane; 2] {
    if kind.needs_wall() {
        [Plane::ThreeD, Plane::Side]
    } else {
        [Plane::ThreeD, Plane::Top]
    }
}

fn label(f: FarField) -> String {
    match f {
        FarField::Direct => "direct".into(),
        FarField::Fmm { accuracy } => format!("fmm {accuracy:.0e}"),
    }
}

fn write_csv(out: &Path, points: &[Point]) -> Result<()> {
    let mut csv =
        String::from("plane,n,far_field,accuracy,seconds,direct_rows_sampled,sampled_error,bytes_per_sphere\n");
    for p in points {
        let accuracy = match p.far_field {
            FarField::Fmm { accuracy } => format!("{accuracy:e}"),
            FarField::Direct => String::new(),
        };
        writeln!(
            csv,
            "{},{},{},{accuracy},{:.4e},{},{},{:.0}",
            p.plane.name(),
            p.n,
            p.far_field.name(),
            p.seconds,
            p.sampled,
            p.error.map(|e| format!("{e:.3e}")).unwrap_or_default(),
            p.bytes_per_sphere
        )
        .unwrap();
    }
    let path = out.join("scaling.csv");
    std::fs::write(&path, csv).map_err(|e| Error::io(&path, e))
}

fn plot(out: &Path, kind: MobilityKind, points: &[Point], accuracies: &[f64]) -> Result<()> {
    let mut series = Vec::new();
    for plane in planes(kind) {
        let kinds =
            std::iter::once(FarField::Direct).chain(accuracies.iter().map(|&accuracy| FarField::Fmm { accuracy }));
        for far_field in kinds {
            let pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.plane == plane && p.far_field == far_field)
                .map(|p| (p.n as f64, p.seconds))
                .collect();
            if !pts.is_empty() {
                series.push(Series::line(format!("{} {}", plane.name(), label(far_field)), pts));
            }
        }
    }
    let y = format!("seconds per product ({} threads)", rayon::current_num_threads());
    chart(
        &out.join("scaling.png"),
        &format!(
            "One product v = M F, {}: direct (rows sampled above N = {DIRECT_FULL_MAX}) and fmm",
            kind.name()
        ),
        Axis {
            label: "spheres N",
            log: true,
            integer: false,
        },
        Axis {
            label: &y,
            log: true,
            integer: false,
        },
        &series,
    )
}
