//! CSV tables: a configuration (readable again as a particle file) and the
//! one-evaluation velocity table. The per-frame summary is a run output
//! (`rundir::outputs`).

use super::fmt17;
use std::io::Write;

/// `id,x,y,z,radius`, and `vx,vy,vz` with `velocity` (a run with
/// inertia): readable again as a particle file, velocities too.
pub fn write_positions(
    out: &mut impl Write,
    radius: &[f64],
    position: &[[f64; 3]],
    velocity: Option<&[[f64; 3]]>,
) -> std::io::Result<()> {
    writeln!(
        out,
        "id,x,y,z,radius{}",
        if velocity.is_some() { ",vx,vy,vz" } else { "" }
    )?;
    for (i, (p, a)) in position.iter().zip(radius).enumerate() {
        write!(
            out,
            "{},{},{},{},{}",
            i + 1,
            fmt17(p[0]),
            fmt17(p[1]),
            fmt17(p[2]),
            fmt17(*a)
        )?;
        if let Some(v) = velocity {
            write!(out, ",{},{},{}", fmt17(v[i][0]), fmt17(v[i][1]), fmt17(v[i][2]))?;
        }
        writeln!(out)?;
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
