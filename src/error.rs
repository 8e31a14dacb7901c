//! The library's error type. Every variant names what the user has to fix:
//! the file, the key or the row.

use std::path::PathBuf;

/// Errors from reading scenes and particle files, and from running them.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {err}", path.display())]
    Io { path: PathBuf, err: std::io::Error },
    /// A scene file is not valid TOML or does not match the schema
    /// (unknown key, wrong type); the message carries line and column.
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    /// A key has a value outside its allowed range.
    #[error("{}: key `{key}`: {message}", path.display())]
    Invalid {
        path: PathBuf,
        key: String,
        message: String,
    },
    /// A row of a particle file is malformed or not allowed.
    #[error("{}: row {row}: {message}", path.display())]
    Row { path: PathBuf, row: usize, message: String },
    /// A name (integrator, mobility, ...) that nadare does not know.
    #[error("unknown {what} `{name}`; valid: {valid}")]
    Unknown {
        what: &'static str,
        name: String,
        valid: String,
    },
    /// A run stopped: its integrator could not take a step at `time`
    /// (`step` counts from 1). The last good state is in `last_good` when
    /// it could be written.
    #[error("at t = {time:e} s, step {step}: {source}{}", last_good.as_ref().map(|p| format!("; the last good state is in {}", p.display())).unwrap_or_default())]
    Stopped {
        time: f64,
        step: u64,
        source: crate::integrators::StepError,
        last_good: Option<PathBuf>,
    },
    /// A checkpoint that does not fit the run it is to continue.
    #[error("{}: {message}", path.display())]
    Checkpoint { path: PathBuf, message: String },
    /// A file nadare reads back (a trajectory, a reference dump) whose
    /// content is not what the reader needs.
    #[error("{}: {message}", path.display())]
    Data { path: PathBuf, message: String },
    /// A command-line option with a value it cannot take.
    #[error("{option}: {message}")]
    Option { option: &'static str, message: String },
    /// A figure could not be drawn.
    #[error("{}: drawing failed: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    /// Something failed that no input can fix (a bug in nadare, or a
    /// benchmark's own reference run).
    #[error("{0}")]
    Runtime(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn io(path: impl Into<PathBuf>, err: std::io::Error) -> Self {
        Error::Io { path: path.into(), err }
    }
}
