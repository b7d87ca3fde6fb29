//! A sweep on Slurm: its unfinished cases as one job array, a job that writes the table
//! after it, the jobs followed to their end, and the tasks that failed reported by case.

use super::{Cluster, Slurm, script, slurm};
use crate::error::{Error, Result};
use crate::output::{self, folders::SweepFolder};
use crate::protocol::Monitor;
use crate::scene::{Particles, Scene};
use crate::sweep::{self, Collected};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A sweep to run on the cluster: what its tasks need to run their cases.
#[derive(Debug, Clone)]
pub struct SweepJob {
    /// The scene, its sweep included, as the tasks read it.
    pub scene: Scene,
    /// Its file, `slurm/scene.ron` in the sweep's folder: the tasks read it, so that a
    /// scene made or changed in code runs there as it is here.
    pub scene_path: PathBuf,
    /// The sweep's folder (absolute).
    pub out: PathBuf,
    /// A packing store shared by the tasks.
    pub packings: Option<PathBuf>,
    /// The `loess-dem` program the tasks run.
    pub program: PathBuf,
}

impl SweepJob {
    /// The sweep of `scene` (read from `path`) into `out` on `cluster`: writes the scene,
    /// its particle file named by an absolute path, into `out/slurm/scene.ron`.
    pub fn new(scene: &Scene, path: &Path, out: &Path, cluster: &Cluster) -> Result<SweepJob> {
        let out = super::absolute(out)?;
        let mut scene = scene.clone();
        if let Particles::FromCsv(file) = &mut scene.specimen.particles {
            *file = super::absolute(&path.parent().unwrap_or(Path::new(".")).join(&*file))?;
        }
        let folder = SweepFolder::new(&out);
        std::fs::create_dir_all(folder.slurm()).map_err(|e| Error::io(folder.slurm(), e))?;
        let scene_path = folder.slurm_scene();
        output::write_text(&scene_path, &scene.to_ron())?;
        Ok(SweepJob {
            scene,
            scene_path,
            out,
            packings: cluster.packings.clone(),
            program: cluster.program.clone(),
        })
    }
}

/// `slurm/submission.json`: what one submission sent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Submission {
    /// Its number in this folder, from 1; its logs are `slurm/r<round>_*.log`.
    pub round: usize,
    /// The job array's id.
    pub array: String,
    /// The id of the job that writes the table after the array.
    pub merge: String,
    /// The cases of each of the array's tasks.
    pub tasks: Vec<Vec<usize>>,
}

/// A task that did not finish its cases.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskFailure {
    /// Its index in the array.
    pub task: usize,
    /// Its cases that have no result, or failed.
    pub cases: Vec<usize>,
    /// Its Slurm state (`FAILED`, `TIMEOUT`, `CANCELLED`, ...; `UNKNOWN` when Slurm has
    /// forgotten it).
    pub state: String,
    /// The last lines of its log.
    pub log_tail: String,
}

/// What a followed submission ended with.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The folder's cases: the table of those with results, as written to `sweep.csv`, and
    /// those without one.
    pub collected: Collected,
    /// The tasks that left cases without a result, or with an error.
    pub failures: Vec<TaskFailure>,
}

/// Lines of a failed task's log in its report.
const LOG_TAIL: usize = 12;

/// What [`submit`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum Submitted {
    /// Every case has completed: nothing was sent.
    Nothing,
    /// The jobs of the folder's last submission are still queued: nothing was sent, and
    /// they are the ones to follow.
    Queued(Submission),
    /// A new job array and its merge job.
    New(Submission),
}

/// Submits the cases of the sweep that have no complete result in its folder (all of them
/// the first time; the unfinished and failed ones when submitted again, which continue from
/// their checkpoints) as one job array, and the job that writes the table after it. While
/// the folder's last submission is still queued, nothing is sent.
pub fn submit(job: &SweepJob, slurm: &Slurm) -> Result<Submitted> {
    let folder = SweepFolder::new(&job.out);
    let earlier = read_submission(&job.out);
    if let Some(e) = &earlier
        && !slurm::queued(&[&e.array, &e.merge])?.is_empty()
    {
        return Ok(Submitted::Queued(e.clone()));
    }
    let todo = sweep::collect(&job.scene, &job.scene_path, &job.out)?.not_complete();
    if todo.is_empty() {
        return Ok(Submitted::Nothing);
    }
    let tasks = share(&todo, slurm.max_tasks);
    let round = earlier.map_or(1, |e| e.round + 1);
    // The folder `slurm/` is the job's own (`SweepJob::new`).
    output::write_text(
        &folder.array_script(),
        &script::array(job, slurm, round, &tasks),
    )?;
    output::write_text(&folder.merge_script(), &script::merge(job, slurm, round))?;
    let array = slurm::sbatch(&folder.array_script(), &[])?;
    let after = [
        format!("--dependency=afterok:{array}"),
        "--kill-on-invalid-dep=yes".into(),
    ];
    let merge = match slurm::sbatch(&folder.merge_script(), &after) {
        Ok(id) => id,
        Err(e) => {
            slurm::cancel(&array).ok();
            return Err(e);
        }
    };
    let submission = Submission {
        round,
        array,
        merge,
        tasks,
    };
    output::write_json(&folder.submission(), &submission)?;
    Ok(Submitted::New(submission))
}

/// `cases` shared among at most `most` tasks, in order, the first tasks taking one more
/// where they do not divide evenly.
fn share(cases: &[usize], most: usize) -> Vec<Vec<usize>> {
    let n = cases.len().min(most).max(1);
    let (each, extra) = (cases.len() / n, cases.len() % n);
    let mut rest = cases;
    (0..n)
        .map(|k| {
            let (mine, others) = rest.split_at(each + usize::from(k < extra));
            rest = others;
            mine.to_vec()
        })
        .collect()
}

/// Runs the sweep's unfinished cases on the cluster to their end: [`submit`], then
/// [`follow`] (the submission still queued, if there is one).
pub fn run(job: &SweepJob, slurm: &Slurm, monitor: &dyn Monitor) -> Result<Outcome> {
    match submit(job, slurm)? {
        Submitted::Nothing => Ok(Outcome {
            collected: table(job)?,
            failures: Vec::new(),
        }),
        Submitted::Queued(s) | Submitted::New(s) => follow(job, slurm, &s, monitor),
    }
}

/// Writes the table of the cases with results in the sweep's folder; returns what the
/// folder holds.
pub fn table(job: &SweepJob) -> Result<Collected> {
    let collected = sweep::collect(&job.scene, &job.scene_path, &job.out)?;
    sweep::write(&collected.report, &job.out)?;
    Ok(collected)
}

/// The last submission recorded in the sweep folder `out`.
pub fn read_submission(out: &Path) -> Option<Submission> {
    let text = std::fs::read_to_string(SweepFolder::new(out).submission()).ok()?;
    serde_json::from_str(&text).ok()
}

/// How long a requeued task is left waiting before it is let start. Its node revokes the
/// credential of the run that the requeue killed, and fails for good a start whose
/// credential is as old, to the second ("Job credential revoked"): let start at once, a
/// task could be started within that second.
const REQUEUE_SETTLE: Duration = Duration::from_secs(3);

/// Follows `submission` until its jobs have left the queue (progress through `monitor`),
/// then writes the table of the folder's results and reports each task that left a case
/// unfinished or failed.
pub fn follow(
    job: &SweepJob,
    slurm: &Slurm,
    submission: &Submission,
    monitor: &dyn Monitor,
) -> Result<Outcome> {
    let tasks = submission.tasks.len();
    let array = format!("{}_", submission.array);
    // The requeued tasks waiting out their BeginTime, with when each was first seen so.
    let mut settling: BTreeMap<String, Instant> = BTreeMap::new();
    loop {
        let queued = slurm::queued(&[&submission.array, &submission.merge])?;
        let mine: Vec<&slurm::Queued> = (queued.iter())
            .filter(|q| q.id.starts_with(&array))
            .collect();
        // A task that requeued itself at its time limit waits minutes before it may start
        // again; it is let start once the node has let go of its last run.
        let requeued: Vec<&str> = (mine.iter())
            .filter(|q| q.reason == "BeginTime")
            .map(|q| q.id.as_str())
            .collect();
        settling.retain(|id, _| requeued.contains(&id.as_str()));
        for id in requeued {
            let since = *settling.entry(id.to_string()).or_insert_with(Instant::now);
            if since.elapsed() >= REQUEUE_SETTLE {
                slurm::release(id)?;
                settling.remove(id);
            }
        }
        let running = mine.iter().filter(|q| q.state == "RUNNING").count();
        let waiting = mine.len();
        let stage = format!("{running} running, {} queued", waiting - running);
        let done = (tasks - waiting.min(tasks)) as f64 / tasks as f64;
        monitor.progress("slurm tasks", &stage, done);
        if queued.is_empty() {
            break;
        }
        let mut pause = Duration::from_secs_f64(slurm.poll_s);
        if !settling.is_empty() {
            pause = pause.min(REQUEUE_SETTLE);
        }
        std::thread::sleep(pause);
    }
    let collected = table(job)?;
    let states = slurm::final_states(&submission.array);
    let folder = SweepFolder::new(&job.out);
    let missing = collected.not_complete();
    let failures = (submission.tasks.iter().enumerate())
        .filter_map(|(task, cases)| {
            let cases: Vec<usize> = cases
                .iter()
                .copied()
                .filter(|c| missing.contains(c))
                .collect();
            let state = states
                .get(&task)
                .cloned()
                .unwrap_or_else(|| "UNKNOWN".into());
            (!cases.is_empty() || state != "COMPLETED").then(|| TaskFailure {
                task,
                cases,
                state,
                log_tail: tail(&folder.slurm_log(submission.round, Some(task)), LOG_TAIL),
            })
        })
        .collect();
    Ok(Outcome {
        collected,
        failures,
    })
}

/// The last `n` lines of the file at `path`, or what kept it from being read.
fn tail(path: &Path, n: usize) -> String {
    match std::fs::read_to_string(path) {
        Ok(text) => {
            let lines: Vec<&str> = text.lines().collect();
            lines[lines.len().saturating_sub(n)..].join("\n")
        }
        Err(e) => format!("({}: {e})", path.display()),
    }
}

#[cfg(test)]
mod tests {
    use super::share;

    #[test]
    fn cases_are_shared_in_order_the_first_tasks_taking_the_rest() {
        let cases: Vec<usize> = (0..7).collect();
        assert_eq!(
            share(&cases, 3),
            vec![vec![0, 1, 2], vec![3, 4], vec![5, 6]]
        );
        assert_eq!(share(&cases, 10).len(), 7);
        assert_eq!(share(&[4], 1000), vec![vec![4]]);
    }
}
