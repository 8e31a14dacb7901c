//! Particle files: CSV with a header naming at least `x,y,z,radius` (SI),
//! in any order; other columns (such as `id`) are ignored.

use crate::error::{Error, Result};
use std::path::Path;

const COLUMNS: [&str; 4] = ["x", "y", "z", "radius"];

/// Positions and radii from a particle file. Errors name the file and the
/// row (the header is row 1).
pub fn read(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<f64>)> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    parse(file, path)
}

/// The initial velocities of a particle file, if it has the columns
/// `vx,vy,vz` (all three, or none); in a 2D plane the fixed axis's must be
/// zero. Errors name the file and the row.
pub fn velocities(path: &Path, plane: crate::state::Plane) -> Result<Option<Vec<[f64; 3]>>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let row_err = |row: usize, message: String| Error::Row {
        path: path.into(),
        row,
        message,
    };
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(file);
    let header = reader.headers().map_err(|e| row_err(1, e.to_string()))?.clone();
    let names = ["vx", "vy", "vz"];
    let index: Vec<Option<usize>> = names.iter().map(|n| header.iter().position(|h| h == *n)).collect();
    if index.iter().all(Option::is_none) {
        return Ok(None);
    }
    if index.iter().any(Option::is_none) {
        return Err(row_err(
            1,
            "initial velocities need all three columns `vx,vy,vz`".into(),
        ));
    }
    let mut out = Vec::new();
    for (n, record) in reader.records().enumerate() {
        let row = n + 2;
        let record = record.map_err(|e| row_err(row, e.to_string()))?;
        let mut v = [0.0; 3];
        for (axis, k) in index.iter().enumerate() {
            let name = names[axis];
            let text = record
                .get(k.expect("checked above"))
                .ok_or_else(|| row_err(row, format!("no value for `{name}`")))?;
            v[axis] = text
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| row_err(row, format!("`{name}` = `{text}` is not a finite number")))?;
            if v[axis] != 0.0 && plane.slot(axis).is_none() {
                return Err(row_err(
                    row,
                    format!(
                        "`{name}` = {} moves off the {} plane, which holds that axis fixed",
                        v[axis],
                        plane.name()
                    ),
                ));
            }
        }
        out.push(v);
    }
    Ok(Some(out))
}

/// As [`read`], from any reader; `path` names it in errors.
pub fn parse(input: impl std::io::Read, path: &Path) -> Result<(Vec<[f64; 3]>, Vec<f64>)> {
    let row_err = |row: usize, message: String| Error::Row {
        path: path.into(),
        row,
        message,
    };
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(input);
    let header = reader.headers().map_err(|e| row_err(1, e.to_string()))?.clone();
    let mut index = [0usize; 4];
    for (k, name) in COLUMNS.iter().enumerate() {
        index[k] = header
            .iter()
            .position(|h| h == *name)
            .ok_or_else(|| row_err(1, format!("missing column `{name}` (need {})", COLUMNS.join(","))))?;
    }
    let mut positions = Vec::new();
    let mut radius = Vec::new();
    for (n, record) in reader.records().enumerate() {
        let row = n + 2;
        let record = record.map_err(|e| row_err(row, e.to_string()))?;
        let mut v = [0.0; 4];
        for (k, name) in COLUMNS.iter().enumerate() {
            let text = record
                .get(index[k])
                .ok_or_else(|| row_err(row, format!("no value for `{name}`")))?;
            let x: f64 = text
                .parse()
                .map_err(|_| row_err(row, format!("`{name}` = `{text}` is not a number")))?;
            if !x.is_finite() {
                return Err(row_err(row, format!("`{name}` = {x} is not finite")));
            }
            v[k] = x;
        }
        if v[3] <= 0.0 {
            return Err(row_err(row, format!("radius must be positive, got {}", v[3])));
        }
        positions.push([v[0], v[1], v[2]]);
        radius.push(v[3]);
    }
    if radius.is_empty() {
        return Err(row_err(2, "the file holds no spheres".into()));
    }
    Ok((positions, radius))
}
