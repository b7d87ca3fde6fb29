//! Studies on a Slurm cluster: a sweep's cases as a job array ([`sweep`]), written as batch
//! scripts ([`script`]) and followed with Slurm's own commands ([`slurm`]), as the
//! [`Slurm`] settings ask.

pub mod script;
pub mod settings;
pub mod slurm;
pub mod sweep;

pub use settings::Slurm;

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// `path`, absolute: a cluster's tasks may start in another folder than this process.
pub fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path).map_err(|e| Error::io(path, e))
}

/// A cluster to send simulations to: its settings, the `loess-dem` program its tasks run,
/// and the packing store they share.
#[derive(Debug, Clone)]
pub struct Cluster {
    /// How the jobs are asked for.
    pub slurm: Slurm,
    /// The `loess-dem` program (absolute).
    pub program: PathBuf,
    /// A packing store shared by the tasks (absolute) [default: none].
    pub packings: Option<PathBuf>,
}
