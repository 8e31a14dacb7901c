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
    #[error("at t = {time:e} s, step {step}: {cause}{}", last_good.as_ref().map(|p| format!("; the last good state is in {}", p.display())).unwrap_or_default())]
    Stopped {
        time: f64,
        step: u64,
        // Not `source`: thiserror would chain it, and the message would
        // print it twice.
        cause: StepError,
        last_good: Option<PathBuf>,
    },
    /// The fast multipole method missed its accuracy in a run, as measured
    /// on rows summed directly at an output frame.
    #[error("at t = {time:e} s: the fast multipole method's error, measured on {rows} rows summed directly, is {measured:.2e}, above hydrodynamics.accuracy = {accuracy:e}; ask for a smaller accuracy or far_field = \"direct\"")]
    FarField {
        time: f64,
        rows: usize,
        measured: f64,
        accuracy: f64,
    },
    /// A run stopped because its watcher asked it to (Ctrl-C in Python):
    /// the frames so far and the last frame's checkpoint are on disk.
    #[error("interrupted at t = {time:e} s; `nadare resume {}` continues from the last checkpoint", dir.display())]
    Interrupted { time: f64, dir: PathBuf },
    /// A checkpoint that does not fit the run it is to continue.
    #[error("{}: {message}", path.display())]
    Checkpoint { path: PathBuf, message: String },
    /// A file nadare reads back (a trajectory, a reference dump) whose
    /// content is not what the reader needs.
    #[error("{}: {message}", path.display())]
    Data { path: PathBuf, message: String },
    /// A command-line option with a value it cannot take.
    #[error("{option}: {message}")]
    Argument { option: &'static str, message: String },
    /// A figure could not be drawn.
    #[error("{}: drawing failed: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    /// The ranks of an MPI run hold different states, which every rank
    /// running the same steps on the same data rules out.
    #[error("the {ranks} MPI ranks hold different {what}: a bug in nadare (every rank runs the same steps)")]
    Diverged { what: &'static str, ranks: usize },
    /// Something failed that no input can fix (a bug in nadare, or a
    /// benchmark's own reference run).
    #[error("{0}")]
    Runtime(String),
}

/// Why a step could not be taken (the driver adds when: [`Error::Stopped`]); what an
/// integrator's step returns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A fixed step gave an unphysical state (`fault`: the overlap in
    /// radii, infinite for a non-finite state); `safe` is a step expected
    /// to be stable.
    #[error("a step of dt = {h:e} s gave {}: dt is above the stability limit; a safe dt is {safe:.3e} s, or use the adaptive integrator", fault_text(*.fault, *.limit))]
    Unstable { h: f64, fault: f64, limit: f64, safe: f64 },
    /// An adaptive integrator rejected step after step.
    #[error("step rejected {rejections} times in a row, down to dt = {h:e} s: the state is not recoverable")]
    Unrecoverable { rejections: u32, h: f64 },
    /// An iterative solve inside a step did not converge.
    #[error("{what} did not converge in {iterations} iterations{hint}")]
    NotConverged {
        what: &'static str,
        iterations: usize,
        /// What to try (may be empty).
        hint: &'static str,
    },
    /// An inertial integrator given an overdamped problem (scenes refuse
    /// the pairing; a library caller can still make it).
    #[error("this integrator steps spheres with inertia only; the problem is overdamped")]
    NotInertial,
    /// Multiple time stepping: the inner steps shrank to nothing.
    #[error("inner steps stalled at dt = {h:e} s (an outer step of {span:e} s); use a smaller dt or tolerance")]
    Stalled { h: f64, span: f64 },
    /// The problem lacks what the integrator needs.
    #[error("{0}")]
    Unsupported(&'static str),
}

fn fault_text(fault: f64, limit: f64) -> String {
    if fault.is_finite() {
        format!("an overlap of {fault:.3} radii (limit {limit})")
    } else {
        "a non-finite state".to_string()
    }
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn io(path: impl Into<PathBuf>, err: std::io::Error) -> Self {
        Error::Io { path: path.into(), err }
    }
}
