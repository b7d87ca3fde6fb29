//! How a study's tasks are asked of Slurm: partition, time limit, CPUs, account, extra
//! `#SBATCH` lines; from a small RON file (`--slurm-file`), each field replaceable by a flag.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The Slurm settings of a submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Slurm {
    /// Partition of every job (`--partition`) [default: the cluster's default].
    pub partition: Option<String>,
    /// Time limit of each task, in Slurm's forms: `MM`, `HH:MM:SS`, `D-HH[:MM[:SS]]`
    /// [default: the partition's].
    pub time: Option<String>,
    /// CPUs of each task, its worker threads [default 2].
    pub cpus_per_task: usize,
    /// Account charged (`--account`) [default: the user's].
    pub account: Option<String>,
    /// Further `#SBATCH` options, each `--name[=value]`, e.g. `--mem=4G` or `--qos=short`.
    pub sbatch: Vec<String>,
    /// Most tasks in one job array; more cases than that share tasks [default 1000].
    pub max_tasks: usize,
    /// How often each task checkpoints its cases, as `--checkpoint-every` (the first due
    /// wins) [default `["10m"]`].
    pub checkpoint_every: Vec<String>,
    /// Seconds before its time limit at which a task checkpoints and requeues itself
    /// (`--signal`; Slurm may send it up to a minute earlier) [default 180].
    pub requeue_before_s: u32,
    /// Seconds between two looks at the queue while `--wait` follows the jobs [default 10].
    pub poll_s: f64,
}

impl Default for Slurm {
    fn default() -> Self {
        Slurm {
            partition: None,
            time: None,
            cpus_per_task: 2,
            account: None,
            sbatch: Vec::new(),
            max_tasks: 1000,
            checkpoint_every: vec!["10m".into()],
            requeue_before_s: 180,
            poll_s: 10.0,
        }
    }
}

impl Slurm {
    /// Reads a settings file (RON, every field optional).
    pub fn load(path: &Path) -> Result<Slurm> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let slurm: Slurm = ron::from_str(&text).map_err(|e| Error::SceneSyntax {
            path: path.to_path_buf(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })?;
        slurm.validate(path)?;
        Ok(slurm)
    }

    /// The settings of `file`, or the defaults without one.
    pub fn load_or_default(file: Option<&Path>) -> Result<Slurm> {
        file.map_or_else(|| Ok(Slurm::default()), Slurm::load)
    }

    /// Checks every field; `path` names the file (or the command line) in the errors.
    pub fn validate(&self, path: &Path) -> Result<()> {
        let invalid = |field: &str, reason: String| {
            Err(Error::Invalid {
                path: path.to_path_buf(),
                field: field.into(),
                reason,
            })
        };
        let word = |s: &str| {
            !s.is_empty() && !s.contains(|c: char| c.is_whitespace() || "'\"\\$`;".contains(c))
        };
        for (field, value) in [("partition", &self.partition), ("account", &self.account)] {
            if let Some(v) = value.as_deref().filter(|v| !word(v)) {
                return invalid(
                    field,
                    format!("{v:?}: one word, without spaces, quotes or shell characters"),
                );
            }
        }
        if let Some(t) = self.time.as_deref().filter(|t| !time_limit(t)) {
            return invalid(
                "time",
                format!("{t:?}: Slurm's MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS"),
            );
        }
        if !(1..=1024).contains(&self.cpus_per_task) {
            return invalid(
                "cpus_per_task",
                format!("{}: 1 to 1024", self.cpus_per_task),
            );
        }
        if let Some(line) = self
            .sbatch
            .iter()
            .find(|l| !l.starts_with("--") || l.contains(['\n', '\r']))
        {
            return invalid(
                "sbatch",
                format!("{line:?}: each an option `--name[=value]` on one line"),
            );
        }
        if !(1..=100_000).contains(&self.max_tasks) {
            return invalid("max_tasks", format!("{}: 1 to 100000", self.max_tasks));
        }
        if self.requeue_before_s < 30 {
            return invalid(
                "requeue_before_s",
                format!(
                    "{}: at least 30 s, for the checkpoints to be written",
                    self.requeue_before_s
                ),
            );
        }
        if !(self.poll_s.is_finite() && (0.1..=3600.0).contains(&self.poll_s)) {
            return invalid("poll_s", format!("{}: 0.1 to 3600 s", self.poll_s));
        }
        match crate::job::checkpoint::Every::from_args(&self.checkpoint_every, path) {
            Err(Error::Invalid { reason, .. }) => invalid("checkpoint_every", reason),
            other => other.map(|_| ()),
        }
    }
}

/// Whether `t` is one of Slurm's forms of a time limit.
fn time_limit(t: &str) -> bool {
    let numbers = |s: &str, most: usize| {
        let parts: Vec<&str> = s.split(':').collect();
        parts.len() <= most
            && parts
                .iter()
                .all(|p| !p.is_empty() && p.len() <= 4 && p.bytes().all(|b| b.is_ascii_digit()))
    };
    match t.split_once('-') {
        Some((days, rest)) => numbers(days, 1) && numbers(rest, 3),
        None => numbers(t, 3),
    }
}
