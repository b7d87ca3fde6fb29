//! The error type: every failure names what went wrong and where.

use std::path::PathBuf;

/// Everything that can stop a run.
#[derive(thiserror::Error)]
pub enum Error {
    /// The scene file could not be parsed (syntax, unknown field, wrong type).
    #[error("{path}:{line}:{column}: {message}")]
    SceneSyntax {
        /// Scene file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the parser expected or found.
        message: String,
    },
    /// A scene field holds a value outside its allowed range or an incompatible combination.
    #[error("{path}: field `{field}`: {reason}")]
    Invalid {
        /// Scene file (or `<scene>` when built in code).
        path: PathBuf,
        /// Dotted path of the offending field, e.g. `contact.bond.bond_rate`.
        field: String,
        /// What is allowed.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// An input file is not one that can be read: empty name, not a regular file, too large,
    /// not UTF-8.
    #[error("{path}: {reason}")]
    Input {
        /// The file concerned.
        path: PathBuf,
        /// Why it is refused.
        reason: String,
    },
    /// A CSV input (a particle list, a run's curves) is malformed.
    #[error("{path}:{line}: {reason}")]
    CsvFile {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The specimen could not be generated as asked.
    #[error("specimen generation: {0}")]
    Generation(String),
    /// The explicit integration became unstable.
    #[error("instability at step {step}: {body}: {cause}")]
    Instability {
        /// Step at which it was detected.
        step: u64,
        /// The body concerned, e.g. `disc 17`.
        body: String,
        /// What was detected, with the values.
        cause: String,
    },
    /// A world whose state contradicts itself (its contact tables name bodies it does not
    /// have), which the step refuses.
    #[error("inconsistent world: {0}")]
    State(String),
    /// SIGINT or SIGTERM stopped the job; its checkpoint lets `loess-dem resume` continue.
    #[error("interrupted at step {step}")]
    Interrupted {
        /// World step at which the test stopped.
        step: u64,
    },
    /// A calibration's search could not go on.
    #[error("calibration: {0}")]
    Calibration(String),
    /// Slurm refused or lost a job: a command failed, or its answer was not understood.
    #[error("slurm: {0}")]
    Cluster(String),
    /// Some cases of a sweep have no result yet (a cluster's tasks stopped, or have not run
    /// them); the table of the others was written.
    #[error("{left} of {total} sweep cases have no result; submit again to continue them")]
    CasesUnfinished {
        /// Cases without a result, or failed.
        left: usize,
        /// Cases of the sweep.
        total: usize,
    },
    /// Some cases of a sweep failed; the others and the table were written.
    #[error("{failed} of {total} sweep cases failed (see sweep.csv)")]
    CasesFailed {
        /// Failed cases.
        failed: usize,
        /// Cases run.
        total: usize,
    },
}

/// The message itself, so that a `main` returning [`Result`] prints what went wrong and
/// where, not the variant's fields.
impl std::fmt::Debug for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

/// Exit status of `loess-dem` for an error in the input (scene, particle file, `--set`,
/// limits): fix the input.
pub const EXIT_BAD_INPUT: u8 = 1;
/// Exit status for a command line clap refuses (its own convention).
pub const EXIT_USAGE: u8 = 2;
/// Exit status for a simulation that failed: an instability, or a genesis that cannot reach
/// its target.
pub const EXIT_SIMULATION: u8 = 3;
/// Exit status when some tests of a run or cases of a sweep failed and the rest was written.
pub const EXIT_PARTIAL: u8 = 4;
/// Exit status for a file that could not be read or written (missing, permissions, disk).
pub const EXIT_IO: u8 = 5;
/// Exit status when Slurm refused or lost a job (`sbatch` missing or failing, a queue that
/// cannot be read).
pub const EXIT_CLUSTER: u8 = 6;
/// Exit status of a job stopped by SIGINT or SIGTERM (128 + SIGINT, the shell's convention).
pub const EXIT_INTERRUPTED: u8 = 130;

impl Error {
    /// The process exit status for this error (documented in the README).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::SceneSyntax { .. }
            | Error::Invalid { .. }
            | Error::Input { .. }
            | Error::CsvFile { .. } => EXIT_BAD_INPUT,
            Error::Generation(_)
            | Error::Instability { .. }
            | Error::State(_)
            | Error::Calibration(_) => EXIT_SIMULATION,
            Error::CasesFailed { .. } | Error::CasesUnfinished { .. } => EXIT_PARTIAL,
            Error::Io { .. } => EXIT_IO,
            Error::Cluster(_) => EXIT_CLUSTER,
            Error::Interrupted { .. } => EXIT_INTERRUPTED,
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
