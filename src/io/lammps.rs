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
    writeln!(
        out,
        "ITEM: TIMESTEP\n{}\nITEM: TIME\n{}\nITEM: NUMBER OF ATOMS\n{n}",
        f.step,
        fmt17(f.time)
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
