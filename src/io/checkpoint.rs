//! Checkpoints: everything a run needs to continue bit for bit, written
//! atomically (a temporary file, synced, then renamed over the old one).
//!
//! Binary, little-endian: magic, format version, then the fields of
//! [`Checkpoint`] in order; f64 values are stored as their bits.

use crate::error::{Error, Result};
use crate::integrators::{Snapshot, Stats};
use std::io::Write;
use std::path::Path;

const MAGIC: &[u8; 8] = b"NADARECK";
const VERSION: u32 = 4;
/// Version 3 lacks `far_field_rungs` (read as 0).
const VERSION_3: u32 = 3;

/// A run's state after a completed output frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Index of the last frame written.
    pub frame: u64,
    pub time: f64,
    pub last_dt: f64,
    pub coords: Vec<f64>,
    pub integrator: Snapshot,
    /// Lengths of the trajectory and summary files after that frame; a
    /// resume cuts the files back to them.
    pub trajectory_len: u64,
    pub summary_len: u64,
    /// `fmm`: rungs the far field was tightened past its table's row.
    pub far_field_rungs: u64,
}

fn put_u64(b: &mut Vec<u8>, x: u64) {
    b.extend_from_slice(&x.to_le_bytes());
}

fn put_f64s(b: &mut Vec<u8>, xs: &[f64]) {
    put_u64(b, xs.len() as u64);
    for x in xs {
        put_u64(b, x.to_bits());
    }
}

impl Checkpoint {
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(64 + 8 * self.coords.len());
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&VERSION.to_le_bytes());
        put_u64(&mut b, self.frame);
        put_u64(&mut b, self.time.to_bits());
        put_u64(&mut b, self.last_dt.to_bits());
        put_u64(&mut b, self.trajectory_len);
        put_u64(&mut b, self.summary_len);
        put_u64(&mut b, self.far_field_rungs);
        let s = self.integrator.stats;
        for x in [s.steps, s.rejected, s.evaluations, s.substeps] {
            put_u64(&mut b, x);
        }
        put_f64s(&mut b, &self.coords);
        put_u64(&mut b, self.integrator.state.len() as u64);
        b.extend_from_slice(&self.integrator.state);
        b
    }

    /// Parses a checkpoint; `path` names it in errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Checkpoint> {
        let bad = |what: &str| Error::Parse {
            path: path.into(),
            message: format!("not a nadare checkpoint: {what}"),
        };
        let mut r = Reader { bytes, at: 0 };
        if r.take(8).ok_or_else(|| bad("too short"))? != MAGIC {
            return Err(bad("wrong magic"));
        }
        let version = u32::from_le_bytes(r.take(4).ok_or_else(|| bad("too short"))?.try_into().unwrap());
        if version != VERSION && version != VERSION_3 {
            return Err(bad(&format!("format version {version}, this nadare reads {VERSION}")));
        }
        let mut read = || -> Option<Checkpoint> {
            let frame = r.u64()?;
            let time = f64::from_bits(r.u64()?);
            let last_dt = f64::from_bits(r.u64()?);
            let trajectory_len = r.u64()?;
            let summary_len = r.u64()?;
            let far_field_rungs = if version == VERSION_3 { 0 } else { r.u64()? };
            let stats = Stats {
                steps: r.u64()?,
                rejected: r.u64()?,
                evaluations: r.u64()?,
                substeps: r.u64()?,
            };
            let coords = r.f64s()?;
            let len = usize::try_from(r.u64()?).ok()?;
            let state = r.take(len)?.to_vec();
            (r.at == r.bytes.len()).then_some(Checkpoint {
                frame,
                time,
                last_dt,
                coords,
                integrator: Snapshot { stats, state },
                trajectory_len,
                summary_len,
                far_field_rungs,
            })
        };
        read().ok_or_else(|| bad("truncated or malformed"))
    }

    /// Writes `path` atomically: a reader (or a crash) sees the old
    /// checkpoint or the new one, never a mix.
    pub fn write_atomic(&self, path: &Path) -> Result<()> {
        let tmp = path.with_extension("tmp");
        let io = |e| Error::io(&tmp, e);
        let mut f = std::fs::File::create(&tmp).map_err(io)?;
        f.write_all(&self.to_bytes()).map_err(io)?;
        f.sync_all().map_err(io)?;
        std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
    }

    pub fn read(path: &Path) -> Result<Checkpoint> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Checkpoint::from_bytes(&bytes, path)
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let s = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = usize::try_from(self.u64()?).ok()?;
        // Refuse lengths the file cannot hold before allocating for them.
        if n > (self.bytes.len() - self.at) / 8 {
            return None;
        }
        (0..n).map(|_| self.u64().map(f64::from_bits)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_bit_for_bit_and_refuses_damage() {
        let c = Checkpoint {
            frame: 7,
            time: 1.0 / 3.0,
            last_dt: f64::MIN_POSITIVE,
            coords: vec![0.1, -0.0, 1e300],
            integrator: Snapshot {
                stats: Stats {
                    steps: 5,
                    rejected: 1,
                    evaluations: 17,
                    substeps: 40,
                },
                state: vec![1, 2, 3],
            },
            trajectory_len: 1234,
            summary_len: 99,
            far_field_rungs: 2,
        };
        let bytes = c.to_bytes();
        let back = Checkpoint::from_bytes(&bytes, Path::new("c")).unwrap();
        assert_eq!(back, c);
        // Version 3, without the rungs, reads as none tightened.
        let mut old = bytes.clone();
        old[8..12].copy_from_slice(&3u32.to_le_bytes());
        old.drain(52..60);
        let back = Checkpoint::from_bytes(&old, Path::new("c")).unwrap();
        assert_eq!(
            back,
            Checkpoint {
                far_field_rungs: 0,
                ..c.clone()
            }
        );
        assert!(back.coords[1].is_sign_negative());
        for cut in [0, 7, 12, bytes.len() - 1] {
            assert!(
                Checkpoint::from_bytes(&bytes[..cut], Path::new("c")).is_err(),
                "cut at {cut}"
            );
        }
        let mut long = bytes.clone();
        long.push(0);
        assert!(Checkpoint::from_bytes(&long, Path::new("c")).is_err());
    }
}
