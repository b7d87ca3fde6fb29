//! The Slurm commands a submission uses: `sbatch`, `squeue`, `sacct` (or `scontrol` where
//! the cluster keeps no accounting) and `scancel`.

use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Runs `program args`; its standard output, or its failure with what it printed.
fn run(program: &str, args: &[String]) -> Result<String> {
    let shown = || format!("{program} {}", args.join(" "));
    let out = Command::new(program).args(args).output().map_err(|e| {
        Error::Cluster(format!(
            "`{}`: {e} (is Slurm installed and on the PATH?)",
            shown()
        ))
    })?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        return Err(Error::Cluster(format!(
            "`{}` failed ({}): {}",
            shown(),
            out.status,
            stderr.trim()
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Submits `script` with the extra `options`; the job's id.
pub fn sbatch(script: &Path, options: &[String]) -> Result<String> {
    let mut args = vec!["--parsable".to_string()];
    args.extend(options.iter().cloned());
    args.push(script.display().to_string());
    let out = run("sbatch", &args)?;
    // `--parsable` prints `id` or `id;cluster`.
    let id = out.trim().split(';').next().unwrap_or_default();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Error::Cluster(format!(
            "sbatch {} answered {out:?}, not a job id",
            script.display()
        )));
    }
    Ok(id.to_string())
}

/// A job in the queue.
#[derive(Debug, Clone, PartialEq)]
pub struct Queued {
    /// Its id; an array task's is `123_4`.
    pub id: String,
    /// `PENDING`, `RUNNING`, ...
    pub state: String,
    /// Why it waits (`Dependency`, `BeginTime`, `Resources`, ...), or `None` when running.
    pub reason: String,
}

/// The jobs of `ids` (array tasks one by one) still in the queue.
pub fn queued(ids: &[&str]) -> Result<Vec<Queued>> {
    let args = [
        "-h".to_string(),
        "-r".to_string(),
        "-j".to_string(),
        ids.join(","),
        "-o".to_string(),
        "%i|%T|%r".to_string(),
    ];
    match run("squeue", &args) {
        Ok(out) => Ok(out
            .lines()
            .filter_map(|l| {
                let mut cells = l.trim().split('|').map(String::from);
                Some(Queued {
                    id: cells.next()?,
                    state: cells.next()?,
                    reason: cells.next().unwrap_or_default(),
                })
            })
            .collect()),
        // Jobs that have left the controller's memory are not an error: they are done.
        Err(Error::Cluster(m)) if m.contains("Invalid job id") => Ok(Vec::new()),
        Err(e) => Err(e),
    }
}

/// The final state of each task of the job array `id`, by task index: from `sacct`, or
/// from `scontrol` on a cluster without accounting. Tasks neither knows are left out.
pub fn final_states(id: &str) -> BTreeMap<usize, String> {
    let sacct = run(
        "sacct",
        &["-n", "-P", "-X", "-j", id, "-o", "JobID,State"].map(String::from),
    );
    let mut states = BTreeMap::new();
    if let Ok(out) = sacct {
        for (job, state) in out.lines().filter_map(|l| l.trim().split_once('|')) {
            if let Some(task) = task_of(job, id) {
                // `CANCELLED by 1000` is CANCELLED.
                let state = state.split_whitespace().next().unwrap_or_default();
                states.insert(task, state.to_string());
            }
        }
    }
    if states.is_empty()
        && let Ok(out) = run("scontrol", &["-o", "show", "job", id].map(String::from))
    {
        for line in out.lines() {
            let field = |name: &str| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(name).and_then(|v| v.strip_prefix('=')))
            };
            if let (Some(task), Some(state)) = (field("ArrayTaskId"), field("JobState"))
                && let Ok(task) = task.parse()
            {
                states.insert(task, state.to_string());
            }
        }
    }
    states
}

/// The task index of `job` (`123_4`) in the array `id`.
fn task_of(job: &str, id: &str) -> Option<usize> {
    job.strip_prefix(id)?.strip_prefix('_')?.parse().ok()
}

/// Lets the pending job `id` start as soon as it can: a requeued job otherwise waits a
/// while (its `BeginTime`) before it may start again.
pub fn release(id: &str) -> Result<()> {
    let args = ["update", &format!("JobId={id}"), "StartTime=now"].map(String::from);
    run("scontrol", &args).map(|_| ())
}

/// Cancels the job `id` (an array: all its tasks); a job already gone is not an error.
pub fn cancel(id: &str) -> Result<()> {
    match run("scancel", &[id.to_string()]) {
        Err(Error::Cluster(m)) if m.contains("Invalid job id") => Ok(()),
        other => other.map(|_| ()),
    }
}
