//! `--slurm`: a sweep's cases as a Slurm job array instead of here.

use super::print_sweep;
use loess_dem::cluster::sweep::{self as on_slurm, Submitted};
use loess_dem::cluster::{self, Cluster, Slurm};
use loess_dem::error::{Error, Result};
use loess_dem::output::folders::SweepFolder;
use loess_dem::output::progress::Bars;
use loess_dem::scene::Scene;
use std::path::{Path, PathBuf};

/// The options of a submission to Slurm; each flag replaces the field of `--slurm-file`.
#[derive(Debug, Clone, clap::Args)]
pub struct ClusterArgs {
    /// Submit the cases to Slurm as a job array (with a job that writes the table after
    /// it) instead of running them here; submitting again sends only the unfinished ones.
    #[arg(long)]
    pub slurm: bool,
    /// Slurm settings (RON; every field optional, docs/cluster.md).
    #[arg(long, value_name = "FILE", requires = "slurm")]
    pub slurm_file: Option<PathBuf>,
    /// Partition of the jobs.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Time limit of each task (`HH:MM:SS`, minutes, `D-HH`); a task near it checkpoints
    /// and requeues itself.
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// CPUs (worker threads) of each task [default 2].
    #[arg(long, requires = "slurm")]
    pub cpus_per_task: Option<usize>,
    /// Account charged for the jobs.
    #[arg(long, requires = "slurm")]
    pub account: Option<String>,
    /// A further `#SBATCH` option, e.g. `--sbatch=--mem=4G` (repeatable).
    #[arg(
        long,
        value_name = "OPTION",
        requires = "slurm",
        allow_hyphen_values = true
    )]
    pub sbatch: Vec<String>,
    /// Most tasks in the array; more cases than that share tasks [default 1000].
    #[arg(long, requires = "slurm")]
    pub max_tasks: Option<usize>,
    /// Follow the jobs to their end, then print the table and any task that failed.
    #[arg(long, requires = "slurm")]
    pub wait: bool,
}

impl ClusterArgs {
    /// The settings these flags ask for, or `None` without `--slurm`; `checkpoint_every`,
    /// when given, replaces the settings' own.
    pub fn settings(&self, checkpoint_every: &[String]) -> Result<Option<Slurm>> {
        if !self.slurm {
            return Ok(None);
        }
        let mut s = Slurm::load_or_default(self.slurm_file.as_deref())?;
        let replace = |field: &mut Option<String>, flag: &Option<String>| {
            if flag.is_some() {
                field.clone_from(flag);
            }
        };
        replace(&mut s.partition, &self.partition);
        replace(&mut s.time, &self.time);
        replace(&mut s.account, &self.account);
        s.cpus_per_task = self.cpus_per_task.unwrap_or(s.cpus_per_task);
        s.max_tasks = self.max_tasks.unwrap_or(s.max_tasks);
        s.sbatch.extend(self.sbatch.iter().cloned());
        if !checkpoint_every.is_empty() {
            s.checkpoint_every = checkpoint_every.to_vec();
        }
        let source = self
            .slurm_file
            .clone()
            .unwrap_or_else(|| "<command line>".into());
        s.validate(&source)?;
        Ok(Some(s))
    }

    /// The cluster these flags ask for, its tasks running this program and sharing the
    /// packing store `packings`; `None` without `--slurm`.
    pub fn cluster(
        &self,
        checkpoint_every: &[String],
        packings: Option<&Path>,
    ) -> Result<Option<Cluster>> {
        let Some(slurm) = self.settings(checkpoint_every)? else {
            return Ok(None);
        };
        Ok(Some(Cluster {
            slurm,
            program: std::env::current_exe().map_err(|e| Error::io("loess-dem", e))?,
            packings: packings.map(cluster::absolute).transpose()?,
        }))
    }
}

/// Submits the unfinished cases of the sweep of `scene` (read from `path`) into `out`;
/// with `wait`, follows them and prints the table.
pub fn sweep(
    wait: bool,
    quiet: bool,
    cluster: &Cluster,
    scene: &Scene,
    path: &Path,
    out: &Path,
) -> Result<()> {
    let slurm = &cluster.slurm;
    let job = on_slurm::SweepJob::new(scene, path, out, cluster)?;
    let out = job.out.clone();
    let folder = SweepFolder::new(&out);
    let submission = match on_slurm::submit(&job, slurm)? {
        Submitted::Nothing => {
            println!("every case has completed: nothing to submit");
            return print_sweep(&on_slurm::table(&job)?.report, &out);
        }
        Submitted::Queued(s) => {
            println!(
                "jobs {} and {} of submission {} here are still queued: nothing sent",
                s.array, s.merge, s.round
            );
            s
        }
        Submitted::New(s) => {
            let cases: usize = s.tasks.iter().map(Vec::len).sum();
            println!(
                "submitted job array {} ({} tasks, {cases} cases) and job {}, which writes {} after it; scripts and logs in {}",
                s.array,
                s.tasks.len(),
                s.merge,
                folder.table().display(),
                folder.slurm().display()
            );
            s
        }
    };
    if !wait {
        println!(
            "follow them with `squeue -j {},{}`; the same command again sends only the cases left unfinished",
            submission.array, submission.merge
        );
        return Ok(());
    }
    let bars = Bars::new(quiet);
    let outcome = on_slurm::follow(&job, slurm, &submission, &bars);
    bars.clear();
    let outcome = outcome?;
    for f in &outcome.failures {
        println!(
            "task {} ({}), cases {:?} left without a result; the end of {}:\n{}",
            f.task,
            f.state,
            f.cases,
            folder.slurm_log(submission.round, Some(f.task)).display(),
            f.log_tail
        );
    }
    let report = &outcome.collected.report;
    let printed = print_sweep(report, &out);
    let left: usize = outcome.failures.iter().map(|f| f.cases.len()).sum();
    if left > 0 {
        return Err(Error::CasesUnfinished {
            left,
            total: report.total_cases,
        });
    }
    printed
}
