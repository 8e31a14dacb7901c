//! CSV tables: a configuration (readable again as a particle file) and the
//! one-evaluation velocity table. The per-frame summary is a run output
//! (`rundir::outputs`).

use super::fmt17;
use std::io::Write;

/// `id,x,y,z,radius`: readable again as a particle file.
pub fn write_positions(out: &mut impl Write, radius: &[f64], position: &[[f64; 3]]) -> std::io::Result<()> {
    writeln!(out, "id,x,y,z,radius")?;
    for (i, (p, a)) in position.iter().zip(radius).enumerate() {
        writeln!(
            out,
            "{},{},{},{},{}",
            i + 1,
            fmt17(p[0]),
            fmt17(p[1]),
            fmt17(p[2]),
            fmt17(*a)
        )?;
    }
    Ok(())
}

/// `id,x,y,z,radius,fx,fy,fz,vx,vy,vz`.
pub fn write_velocities(
    out: &mut impl Write,
    radius: &[f64],
    position: &[[f64; 3]],
    force: &[[f64; 3]],
    velocity: &[[f64; 3]],
) -> std::io::Result<()> {
    writeln!(out, "id,x,y,z,radius,fx,fy,fz,vx,vy,vz")?;
    for i in 0..radius.len() {
        write!(out, "{}", i + 1)?;
        for x in position[i]
            .iter()
            .chain([&radius[i]])
            .chain(&force[i])
            .chain(&velocity[i])
        {
            write!(out, ",{}", fmt17(*x))?;
        }
        writeln!(out)?;
    }
    Ok(())
}
