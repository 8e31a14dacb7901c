//! LAMMPS `dump custom` text trajectories with `ITEM: TIME`, the columns
//! `id type radius x y z vx vy vz fx fy fz`. OVITO and the LAMMPS tools
//! read these directly.

use super::fmt17;
use std::io::Write;

/// One frame of full 3D vectors.
pub struct Frame<'a> {
    pub step: u64,
    pub time: f64,
    pub radius: &'a [f64],
    pub position: &'a [[f64; 3]],
    pub velocity: &'a [[f64; 3]],
    pub force: &'a [[f64; 3]],
}

/// Writes one frame; the box is the bounding box of the spheres.
pub fn write_frame(out: &mut impl Write, f: &Frame) -> std::io::Result<()> {
    let n = f.radius.len();
    let a_max = f.radius.iter().cloned().fold(0.0, f64::max);
    // The order LAMMPS itself writes with `dump_modify time yes`.
    writeln!(
        out,
        "ITEM: TIME\n{}\nITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{n}",
        fmt17(f.time),
        f.step
    )?;
    writeln!(out, "ITEM: BOX BOUNDS ff ff ff")?;
    for d in 0..3 {
        let lo = f.position.iter().map(|p| p[d]).fold(f64::INFINITY, f64::min) - a_max;
        let hi = f.position.iter().map(|p| p[d]).fold(f64::NEG_INFINITY, f64::max) + a_max;
        writeln!(out, "{} {}", fmt17(lo), fmt17(hi))?;
    }
    writeln!(out, "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz")?;
    for i in 0..n {
        let (p, v, fo) = (f.position[i], f.velocity[i], f.force[i]);
        write!(out, "{} 1 {}", i + 1, fmt17(f.radius[i]))?;
        for x in p.iter().chain(&v).chain(&fo) {
            write!(out, " {}", fmt17(*x))?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// Writes spheres as a LAMMPS data file for `atom_style sphere` (`read_data`
/// gets the radii, which a dump cannot give it): one atom type, each atom's
/// diameter and mass density, and a box around the spheres with a margin
/// of the largest radius; with `velocity` (a run with inertia), the
/// `Velocities` section too (`atom_style sphere` reads `vx vy vz wx wy wz`:
/// the spheres do not spin).
pub fn write_data(
    out: &mut impl Write,
    title: &str,
    radius: &[f64],
    position: &[[f64; 3]],
    density: f64,
    velocity: Option<&[[f64; 3]]>,
) -> std::io::Result<()> {
    let n = radius.len();
    let a_max = radius.iter().cloned().fold(0.0, f64::max);
    writeln!(out, "{title}\n\n{n} atoms\n1 atom types\n")?;
    for (d, axis) in ["x", "y", "z"].iter().enumerate() {
        let lo = position.iter().map(|p| p[d]).fold(f64::INFINITY, f64::min) - a_max;
        let hi = position.iter().map(|p| p[d]).fold(f64::NEG_INFINITY, f64::max) + a_max;
        writeln!(out, "{} {} {axis}lo {axis}hi", fmt17(lo), fmt17(hi))?;
    }
    writeln!(out, "\nAtoms # sphere\n")?;
    for (i, (a, p)) in radius.iter().zip(position).enumerate() {
        writeln!(
            out,
            "{} 1 {} {} {} {} {}",
            i + 1,
            fmt17(2.0 * a),
            fmt17(density),
            fmt17(p[0]),
            fmt17(p[1]),
            fmt17(p[2])
        )?;
    }
    if let Some(v) = velocity {
        writeln!(out, "\nVelocities\n")?;
        for (i, v) in v.iter().enumerate() {
            writeln!(out, "{} {} {} {} 0 0 0", i + 1, fmt17(v[0]), fmt17(v[1]), fmt17(v[2]))?;
        }
    }
    Ok(())
}

/// One frame read back from a dump: its step, its time (when the dump has
/// `ITEM: TIME`), the column names and the rows, sorted by id.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpFrame {
    pub step: u64,
    pub time: Option<f64>,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl DumpFrame {
    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// Reads every frame of a LAMMPS `dump custom` text file (ours or LAMMPS's).
pub fn read_dump(text: &str, path: &std::path::Path) -> crate::Result<Vec<DumpFrame>> {
    let mut frames = vec![];
    let mut lines = text.lines().enumerate().peekable();
    let bad = |line: usize, message: String| crate::Error::Row {
        path: path.into(),
        row: line + 1,
        message,
    };
    let mut step = None;
    let mut time = None;
    while let Some((ln, item)) = lines.next() {
        let mut value = |what: &str| -> crate::Result<String> {
            lines
                .next()
                .map(|(_, v)| v.trim().to_string())
                .ok_or_else(|| bad(ln, format!("no value after {what}")))
        };
        match item.trim() {
            "ITEM: TIMESTEP" => step = Some(value("TIMESTEP")?.parse().map_err(|_| bad(ln + 1, "bad step".into()))?),
            "ITEM: TIME" => time = Some(value("TIME")?.parse().map_err(|_| bad(ln + 1, "bad time".into()))?),
            "ITEM: NUMBER OF ATOMS" => {
                let n: usize = value("NUMBER OF ATOMS")?
                    .parse()
                    .map_err(|_| bad(ln + 1, "bad count".into()))?;
                let (bl, bounds) = lines.next().ok_or_else(|| bad(ln, "no box".into()))?;
                if !bounds.starts_with("ITEM: BOX BOUNDS") {
                    return Err(bad(bl, "expected ITEM: BOX BOUNDS".into()));
                }
                for _ in 0..3 {
                    lines.next();
                }
                let (al, atoms) = lines.next().ok_or_else(|| bad(ln, "no ATOMS line".into()))?;
                let columns: Vec<String> = atoms
                    .strip_prefix("ITEM: ATOMS")
                    .ok_or_else(|| bad(al, "expected ITEM: ATOMS".into()))?
                    .split_whitespace()
                    .map(String::from)
                    .collect();
                let mut rows = Vec::with_capacity(n);
                for _ in 0..n {
                    let (rl, row) = lines
                        .next()
                        .ok_or_else(|| bad(al, format!("frame ends before {n} atoms")))?;
                    let row: Vec<f64> = row
                        .split_whitespace()
                        .map(|v| v.parse().map_err(|_| bad(rl, format!("`{v}` is not a number"))))
                        .collect::<crate::Result<_>>()?;
                    if row.len() != columns.len() {
                        return Err(bad(rl, format!("{} values for {} columns", row.len(), columns.len())));
                    }
                    rows.push(row);
                }
                if let Some(id) = columns.iter().position(|c| c == "id") {
                    rows.sort_by(|a, b| a[id].total_cmp(&b[id]));
                }
                let step = step
                    .take()
                    .ok_or_else(|| bad(ln, "frame without ITEM: TIMESTEP".into()))?;
                frames.push(DumpFrame {
                    step,
                    time: time.take(),
                    columns,
                    rows,
                });
            }
            "" => {}
            other => return Err(bad(ln, format!("unexpected `{other}`"))),
        }
    }
    Ok(frames)
}

/// As [`read_dump`], but a last frame cut short (a run killed while
/// writing, a copy still under way) is left out instead of failing the
/// whole file: the complete frames, and a note of what was left out. A
/// fault in any earlier frame is still an error.
pub fn read_dump_complete(text: &str, path: &std::path::Path) -> crate::Result<(Vec<DumpFrame>, Option<String>)> {
    let error = match read_dump(text, path) {
        Ok(frames) => return Ok((frames, None)),
        Err(e) => e,
    };
    // Our frames begin with ITEM: TIME, LAMMPS's with ITEM: TIMESTEP.
    let start = text
        .rfind("ITEM: TIME\n")
        .or_else(|| text.rfind("ITEM: TIMESTEP"))
        .filter(|&k| k > 0);
    let Some(start) = start else { return Err(error) };
    match read_dump(&text[..start], path) {
        Ok(frames) if !frames.is_empty() => {
            let line = text[..start].lines().count() + 1;
            Ok((
                frames,
                Some(format!(
                    "{}: the last frame (from line {line}) is incomplete ({error}); it is left out",
                    path.display()
                )),
            ))
        }
        _ => Err(error),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_frame_reads_back() {
        let radius = [1e-3, 2e-3];
        let position = [[0.1, -0.2, 0.0], [1.0 / 3.0, 0.0, 5e-4]];
        let zero = [[0.0; 3]; 2];
        let mut text = Vec::new();
        for step in [0, 7] {
            let f = Frame {
                step,
                time: step as f64 * 1e-9,
                radius: &radius,
                position: &position,
                velocity: &zero,
                force: &zero,
            };
            write_frame(&mut text, &f).unwrap();
        }
        let frames = read_dump(std::str::from_utf8(&text).unwrap(), std::path::Path::new("t")).unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!((frames[1].step, frames[1].time), (7, Some(7.0 * 1e-9)));
        let x = frames[1].column("x").unwrap();
        assert_eq!(frames[1].rows[1][x], 1.0 / 3.0, "17 digits round-trip");
        assert!(read_dump(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n",
            std::path::Path::new("t")
        )
        .is_err());

        // Cut in the last frame: the first is kept and the cut is named;
        // a fault in the first frame stays an error.
        let whole = std::str::from_utf8(&text).unwrap();
        let p = std::path::Path::new("t");
        let (kept, note) = read_dump_complete(&whole[..whole.len() - 30], p).unwrap();
        assert_eq!(kept.len(), 1);
        assert!(note.unwrap().contains("incomplete"));
        assert_eq!(read_dump_complete(whole, p).unwrap().1, None);
        let broken = whole.replacen("1.0000000000000000e-3", "x", 1);
        assert!(read_dump_complete(&broken, p).is_err());
    }
}
