//! The run folder: its file names, its record (`run.toml`: one writer, one
//! reader) and the outputs the driver writes each frame (`outputs.rs`).

pub mod outputs;

use crate::error::{Error, Result};
use crate::scenes::SceneConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const RECORD: &str = "run.toml";
pub const TRAJECTORY: &str = "trajectory.lammpstrj";
pub const SUMMARY: &str = "summary.csv";
pub const FINAL: &str = "final.csv";
pub const CHECKPOINT: &str = "checkpoint.bin";
pub const LAST_GOOD: &str = "last_good.csv";
/// The initial and final states as LAMMPS data files (`read_data`).
pub const INITIAL_DATA: &str = "initial.data";
pub const FINAL_DATA: &str = "final.data";

/// How a run is carried out (not part of the physics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOptions {
    /// Run even if the initial spheres overlap by more than
    /// the driver's `INITIAL_OVERLAP_LIMIT`.
    pub allow_overlap: bool,
    /// Write a checkpoint every this many frames (0: never).
    pub checkpoint_every: u64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            allow_overlap: false,
            checkpoint_every: 1,
        }
    }
}

/// `run.toml`: how the output in a folder was made, and what `resume` reads.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    pub nadare: RunInfo,
    pub options: RunOptions,
    /// The scene as parsed, every default filled in.
    pub scene: SceneConfig,
    /// The scales the scene implies (written for the reader; `resume`
    /// recomputes them).
    #[serde(default)]
    pub derived: Derived,
}

/// The scene's derived scales, SI, at the spheres' mean radius a.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// The mean radius a (m) the scales are taken at.
    pub radius: f64,
    /// The contact spring k (N/m), given or from contact.alpha.
    pub stiffness: f64,
    /// alpha = F_g / (k a), the model's one dimensionless group.
    pub alpha: f64,
    /// U0 (m/s): one sphere's Stokes speed under the plane's gravity.
    pub stokes_speed: f64,
    /// a / U0 (s), the time unit of the reduced scenes.
    pub flow_time: f64,
    /// 6 pi mu a / k (s), the stiff scale.
    pub contact_time: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunInfo {
    pub version: String,
    pub threads: usize,
    /// MPI ranks (the `mpi` feature); written only when more than one.
    #[serde(default = "one_rank", skip_serializing_if = "is_one_rank")]
    pub ranks: usize,
    /// The scene file (or the embedded demo's name).
    pub source: PathBuf,
    /// The folder the scene's particle file is relative to.
    pub base: PathBuf,
    /// The random starter's seed (none for a particle file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

fn one_rank() -> usize {
    1
}

fn is_one_rank(ranks: &usize) -> bool {
    *ranks == 1
}

/// Writes `run.toml` in `dir`.
pub fn write_record(dir: &Path, record: &RunRecord) -> Result<()> {
    let path = dir.join(RECORD);
    let text = toml::to_string(record).expect("a run record serialises");
    std::fs::write(
        &path,
        format!("# How this output was made; `nadare resume` reads it.\n{text}"),
    )
    .map_err(|e| Error::io(&path, e))
}

/// The record (`run.toml`) of the run in `dir`.
pub fn read_record(dir: &Path) -> Result<RunRecord> {
    let path = dir.join(RECORD);
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    toml::from_str(&text).map_err(|e| Error::Parse {
        path,
        message: e.to_string().trim_end().to_string(),
    })
}

/// The columns of `summary.csv` in `dir`, by name in the file's order.
/// Errors name the file and the row (the header is row 1).
pub fn read_summary(dir: &Path) -> Result<Vec<(String, Vec<f64>)>> {
    let path = dir.join(SUMMARY);
    let row_err = |row: usize, message: String| Error::Row {
        path: path.clone(),
        row,
        message,
    };
    let mut reader = csv::Reader::from_path(&path).map_err(|e| match e.into_kind() {
        csv::ErrorKind::Io(err) => Error::io(&path, err),
        other => row_err(1, format!("{other:?}")),
    })?;
    let header = reader.headers().map_err(|e| row_err(1, e.to_string()))?.clone();
    let mut columns: Vec<(String, Vec<f64>)> = header.iter().map(|h| (h.to_string(), vec![])).collect();
    for (n, record) in reader.records().enumerate() {
        let row = n + 2;
        let record = record.map_err(|e| row_err(row, e.to_string()))?;
        for ((name, column), text) in columns.iter_mut().zip(record.iter()) {
            let x = text
                .parse()
                .map_err(|_| row_err(row, format!("`{name}` = `{text}` is not a number")))?;
            column.push(x);
        }
    }
    Ok(columns)
}
