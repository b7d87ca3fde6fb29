//! The batch scripts of a submission: the job array whose task `k` runs its share of the
//! unfinished cases, and the job that writes the table once the array is done.

use super::Slurm;
use super::sweep::SweepJob;
use crate::output::folders::SweepFolder;

/// Quotes `s` for the shell: `'...'`, each `'` written `'\''`.
pub fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The `#SBATCH` lines every job of a submission shares.
fn common_options(slurm: &Slurm) -> Vec<String> {
    let mut lines = Vec::new();
    if let Some(p) = &slurm.partition {
        lines.push(format!("--partition={p}"));
    }
    if let Some(a) = &slurm.account {
        lines.push(format!("--account={a}"));
    }
    lines.extend(slurm.sbatch.iter().cloned());
    lines
}

/// `loess-dem sweep SCENE --out OUT`, quoted, and then `extra`.
fn sweep_command(job: &SweepJob, extra: &[String]) -> String {
    let mut words = vec![
        quote(&job.program.display().to_string()),
        "sweep".into(),
        quote(&job.scene_path.display().to_string()),
        "--out".into(),
        quote(&job.out.display().to_string()),
    ];
    words.extend(extra.iter().cloned());
    words.join(" ")
}

/// The job array of submission `round`: task `k` runs the cases `tasks[k]` with `sweep
/// --cases --resume`, checkpointing as the settings ask. On `USR1`, which Slurm sends
/// `requeue_before_s` before the time limit, the task interrupts its cases (they write
/// their checkpoints) and requeues itself, to continue from them.
pub fn array(job: &SweepJob, slurm: &Slurm, round: usize, tasks: &[Vec<usize>]) -> String {
    let folder = SweepFolder::new(&job.out);
    let log = folder.task_logs(round);
    let mut options = vec![
        format!("--job-name=loess-dem:{}", job.scene.name),
        format!("--array=0-{}", tasks.len() - 1),
        format!("--cpus-per-task={}", slurm.cpus_per_task),
        format!("--output={}", log.display()),
        "--open-mode=append".into(),
        "--requeue".into(),
        format!("--signal=B:USR1@{}", slurm.requeue_before_s),
    ];
    if let Some(t) = &slurm.time {
        options.push(format!("--time={t}"));
    }
    options.extend(common_options(slurm));
    let lists: Vec<String> = tasks
        .iter()
        .map(|t| {
            let list: Vec<String> = t.iter().map(usize::to_string).collect();
            quote(&list.join(","))
        })
        .collect();
    let mut extra: Vec<String> = [
        "--cases",
        "\"$cases\"",
        "--resume",
        "--quiet",
        "--threads",
        "\"$SLURM_CPUS_PER_TASK\"",
    ]
    .map(String::from)
    .into();
    for every in &slurm.checkpoint_every {
        extra.extend(["--checkpoint-every".into(), quote(every)]);
    }
    if let Some(p) = &job.packings {
        extra.extend(["--packings".into(), quote(&p.display().to_string())]);
    }
    let command = sweep_command(job, &extra);
    format!(
        r#"#!/bin/bash
{sbatch}
# Written by loess-dem for submission {round} of {out}: task k runs the cases of line k.
set -u
tasks=({lists})
cases=${{tasks[$SLURM_ARRAY_TASK_ID]}}
echo "== task $SLURM_ARRAY_TASK_ID on $(hostname), start ${{SLURM_RESTART_COUNT:-0}}: cases $cases"
requeue=0
trap 'requeue=1; kill -INT "$child" 2>/dev/null' USR1
{command} &
child=$!
wait "$child"
status=$?
if [ "$requeue" = 1 ]; then
    # Near the time limit: the cases write their checkpoints, then the task goes back to
    # the queue and continues from them.
    wait "$child"
    echo "== task $SLURM_ARRAY_TASK_ID: time limit near, checkpointed; requeued"
    scontrol requeue "${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}"
    exit 0
fi
exit "$status"
"#,
        sbatch = sbatch_lines(&options),
        out = job.out.display(),
        lists = lists.join(" "),
    )
}

/// The job of submission `round` that writes `sweep.csv` from the case folders once the
/// array has finished (`sbatch --dependency=afterok`).
pub fn merge(job: &SweepJob, slurm: &Slurm, round: usize) -> String {
    let folder = SweepFolder::new(&job.out);
    let mut options = vec![
        format!("--job-name=loess-dem:{}:merge", job.scene.name),
        "--cpus-per-task=1".into(),
        format!("--output={}", folder.slurm_log(round, None).display()),
        "--time=10".into(),
    ];
    options.extend(common_options(slurm));
    format!(
        "#!/bin/bash\n{}\n# Written by loess-dem: the table of submission {round} of {}.\n{}\n",
        sbatch_lines(&options),
        job.out.display(),
        sweep_command(job, &["--collect".into(), "--quiet".into()]),
    )
}

/// `#SBATCH` lines, one per option.
fn sbatch_lines(options: &[String]) -> String {
    let lines: Vec<String> = options.iter().map(|o| format!("#SBATCH {o}")).collect();
    lines.join("\n")
}
