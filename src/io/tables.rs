//! CSV tables: the per-frame summary, the final configuration, and the
//! one-evaluation velocity table.

use super::fmt17;
use crate::analysis::Summary;
use std::io::Write;

pub const SUMMARY_HEADER: &str =
    "time,step,dt,rejected,centroid_x,centroid_y,centroid_z,front_y,max_overlap_ratio,elastic_energy,evaluations";

pub fn write_summary_row(out: &mut impl Write, s: &Summary) -> std::io::Result<()> {
    writeln!(
        out,
        "{},{},{},{},{},{},{},{},{},{},{}",
        fmt17(s.time),
        s.step,
        fmt17(s.dt),
        s.rejected,
        fmt17(s.centroid[0]),
        fmt17(s.centroid[1]),
        fmt17(s.centroid[2]),
        fmt17(s.front_y),
        fmt17(s.max_overlap_ratio),
        fmt17(s.elastic_energy),
        s.evaluations
    )
}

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
