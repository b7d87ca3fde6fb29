//! The error type: every failure names what went wrong and where.

use std::path::PathBuf;

/// Everything that can stop a run.
#[derive(Debug, thiserror::Error)]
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
    /// Some cases of a sweep failed; the others and the table were written.
    #[error("{failed} of {total} sweep cases failed (see sweep.csv)")]
    CasesFailed {
        /// Failed cases.
        failed: usize,
        /// Cases run.
        total: usize,
    },
}

impl Error {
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
