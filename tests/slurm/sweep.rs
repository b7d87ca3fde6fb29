//! A sweep through a job array: the table of a single machine, byte for byte; a task
//! cancelled mid-run, reported and finished on resubmission; a task past its time limit,
//! requeued and resumed from its checkpoints.

use crate::common;
use loess_dem::scene::{Scene, Sweep, SweepMode, SweepParameter};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The four-case reduced sweep: BR 1, 0.6, 0.2 and 0 on a 10 × 20 mm box, sheared to
/// `final_strain`, its box scaled by `scale`.
fn scene(name: &str, scale: f64, final_strain: f64) -> Scene {
    let mut s = common::small_scene();
    s.name = name.into();
    s.specimen.width_mm *= scale;
    s.specimen.height_mm *= scale;
    s.protocol.final_strain = final_strain;
    s.sweep = Some(Sweep {
        mode: SweepMode::Grid,
        parameters: vec![SweepParameter {
            key: "bond_rate".into(),
            values: vec![1.0, 0.6, 0.2, 0.0],
        }],
    });
    s
}

/// `loess-dem` with `args`.
fn loess(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_loess-dem"))
        .args(args)
        .output()
        .expect("the program runs")
}

/// What a command printed, for an assertion's message.
fn printed(out: &Output) -> String {
    format!(
        "status {}\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// A folder for one test, with the scene file and a Slurm settings file (`settings`, RON
/// fields) in it; the scene's path and the settings' path.
fn setup(dir: &Path, scene: &Scene, settings: &str) -> (PathBuf, PathBuf) {
    let (path, slurm) = (dir.join("scene.ron"), dir.join("slurm.ron"));
    std::fs::write(&path, scene.to_ron()).unwrap();
    std::fs::write(&slurm, format!("(poll_s: 1.0, {settings})")).unwrap();
    (path, slurm)
}

/// `sweep.csv` of the sweep of `scene` run here, once per scene name.
fn local_table(scene: &Scene) -> String {
    static TABLES: OnceLock<std::sync::Mutex<Vec<(String, String)>>> = OnceLock::new();
    let tables = TABLES.get_or_init(Default::default);
    let mut tables = tables.lock().unwrap();
    if let Some((_, t)) = tables.iter().find(|(n, _)| *n == scene.name) {
        return t.clone();
    }
    let dir = tempfile::tempdir().unwrap();
    let (path, out) = (dir.path().join("scene.ron"), dir.path().join("local"));
    std::fs::write(&path, scene.to_ron()).unwrap();
    let run = loess(&[
        "sweep",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(run.status.success(), "{}", printed(&run));
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    tables.push((scene.name.clone(), table.clone()));
    table
}

/// `loess-dem sweep SCENE --out OUT --slurm --slurm-file SETTINGS --wait --quiet`.
fn submit(path: &Path, out: &Path, settings: &Path) -> Output {
    let p = |p: &Path| p.to_str().unwrap().to_string();
    let (path, out, settings) = (p(path), p(out), p(settings));
    loess(&[
        "sweep",
        &path,
        "--out",
        &out,
        "--slurm",
        "--slurm-file",
        &settings,
        "--wait",
        "--quiet",
    ])
}

#[test]
#[ignore = "needs a Slurm: tests/slurm/start.sh, then --ignored"]
fn a_sweep_through_a_job_array_writes_the_single_machine_table() {
    let s = scene("slurm_array", 1.0, 0.01);
    let dir = tempfile::tempdir().unwrap();
    let (path, settings) = setup(dir.path(), &s, "cpus_per_task: 1, max_tasks: 3");
    let out = dir.path().join("out");
    let t0 = Instant::now();
    let run = submit(&path, &out, &settings);
    eprintln!("array of 3 tasks: {:.1} s", t0.elapsed().as_secs_f64());
    assert!(run.status.success(), "{}", printed(&run));
    let text = printed(&run);
    assert!(text.contains("3 tasks, 4 cases"), "{text}");
    // The merge job wrote the table too, and its log says so.
    let merge = std::fs::read_to_string(out.join("slurm/r1_merge.log")).unwrap();
    assert!(merge.contains("4 of 4 cases, 0 failed"), "{merge}");
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(
        table,
        local_table(&s),
        "the cluster's table is the local one"
    );
    // Everything has completed: a second submission sends nothing.
    let again = submit(&path, &out, &settings);
    assert!(again.status.success(), "{}", printed(&again));
    assert!(
        printed(&again).contains("nothing to submit"),
        "{}",
        printed(&again)
    );
}

/// The states of the array tasks of the job named `name` still queued, by task.
fn queued_tasks(name: &str) -> Vec<(String, String)> {
    let out = Command::new("squeue")
        .args(["-h", "-r", "-n", name, "-o", "%i|%T"])
        .output()
        .expect("squeue runs");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_once('|'))
        .map(|(id, state)| (id.to_string(), state.to_string()))
        .collect()
}

#[test]
#[ignore = "needs a Slurm: tests/slurm/start.sh, then --ignored"]
fn a_cancelled_task_is_reported_and_finishes_on_resubmission_from_its_checkpoint() {
    // Sheared to 3 %, so that case 2 is still shearing when the cancel lands: to 1 % it
    // could finish in the second between the test seeing it start and Slurm's signal.
    let s = scene("slurm_cancel", 1.0, 0.03);
    let dir = tempfile::tempdir().unwrap();
    let (path, settings) = setup(dir.path(), &s, "cpus_per_task: 1, max_tasks: 2");
    let out = dir.path().join("out");
    let follower = {
        let (path, out, settings) = (path.clone(), out.clone(), settings.clone());
        std::thread::spawn(move || submit(&path, &out, &settings))
    };
    // Task 1 (cases 2 and 3, one after the other on its one CPU) is cancelled once case 2
    // has begun shearing.
    let started = out.join("case_002/parts");
    let t0 = Instant::now();
    while !started.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "task 1 never started"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let task = queued_tasks("loess-dem:slurm_cancel")
        .into_iter()
        .find(|(id, _)| id.ends_with("_1"))
        .expect("task 1 is running");
    let cancel = Command::new("scancel").arg(&task.0).output().unwrap();
    assert!(cancel.status.success(), "{}", printed(&cancel));
    let first = follower.join().unwrap();
    let text = printed(&first);
    assert_eq!(first.status.code(), Some(4), "{text}");
    assert!(
        text.contains("task 1 (CANCELLED), cases [2, 3]"),
        "the task and its cases are named: {text}"
    );
    assert!(
        out.join("case_002/checkpoint").exists(),
        "the cancelled case wrote its checkpoint"
    );
    // Submitted again, only the unfinished cases go, and continue from their checkpoints.
    let second = submit(&path, &out, &settings);
    let text = printed(&second);
    assert!(second.status.success(), "{text}");
    assert!(text.contains("2 tasks, 2 cases"), "{text}");
    let log = std::fs::read_to_string(out.join("slurm/r2_task_1.log")).unwrap();
    assert!(log.contains("cases 3"), "{log}");
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(table, local_table(&s));
}

#[test]
#[ignore = "needs a Slurm: tests/slurm/start.sh, then --ignored"]
fn a_task_past_its_time_limit_requeues_and_resumes_from_its_checkpoints() {
    // One task of four cases of four times the discs, about a minute of work on one CPU,
    // against a limit of one minute: Slurm signals it 30 s (up to a minute) before.
    let s = scene("slurm_limit", 2.0, 0.02);
    let dir = tempfile::tempdir().unwrap();
    let settings = r#"cpus_per_task: 1, max_tasks: 1, time: Some("1"), requeue_before_s: 30"#;
    let (path, settings) = setup(dir.path(), &s, settings);
    let out = dir.path().join("out");
    let t0 = Instant::now();
    let run = submit(&path, &out, &settings);
    eprintln!("time-limited task: {:.1} s", t0.elapsed().as_secs_f64());
    assert!(run.status.success(), "{}", printed(&run));
    let log = std::fs::read_to_string(out.join("slurm/r1_task_0.log")).unwrap();
    assert!(log.contains("requeued"), "the task was requeued:\n{log}");
    assert!(log.contains("start 1"), "and started again:\n{log}");
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(
        table,
        local_table(&s),
        "the requeued cases give the local table"
    );
}
