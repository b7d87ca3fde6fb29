//! Checkpoint and resume: a test saved between two steps and continued gives the bits of the
//! uninterrupted test, in consolidation and in shearing; a real SIGINT to the program writes
//! a checkpoint, the curves so far and an interrupted summary, and `resume` then gives the
//! uninterrupted run's files; a sweep killed outright resumes to the uninterrupted cases; a
//! genesis stopped mid-way (in memory, by SIGINT, by SIGKILL, in a run and in a sweep case)
//! resumes to the uninterrupted packing.

use crate::common;
use crate::common::interrupt;
use loess_dem::protocol::genesis::Genesis;
use loess_dem::protocol::observer::Saved;
use loess_dem::protocol::{self, Monitor, Observer, Packings, SpecimenReport, SpecimenState, Task};
use loess_dem::world::World;
use serde_json::Value;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

#[test]
fn a_test_resumed_from_its_checkpoint_gives_the_uninterrupted_bits() {
    let mut scene = common::small_scene();
    scene.protocol.final_strain = 0.0015;
    // A coarse consolidation: this test is about bits, not equilibrium.
    scene.protocol.consolidation_ratio = 1e-2;
    scene.protocol.consolidation_stress_tol = 0.05;
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    interrupt::assert_resumes_to_the_uninterrupted_bits(&world, &params);
}

/// `summary.json` without the wall times, which no two runs share.
fn summary_without_times(dir: &Path) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(map) => {
                map.retain(|k, _| !k.contains("seconds"));
                map.values_mut().for_each(strip);
            }
            Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    strip(&mut v);
    v
}

fn loess_dem(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_loess-dem"));
    c.current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// Waits until `done`, failing if `child` ends first or nothing comes within two minutes.
fn wait_until(child: &mut Child, what: &str, done: impl Fn() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < Duration::from_secs(120), "no {what} came");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the program ended before {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The scene fields of the small specimen, slowly sheared so that a signal lands mid-test.
const SMALL: &str = r#"name: "small", specimen: (width_mm: 10.0, height_mm: 20.0),
            generation: (porosity_tolerance: 0.005),
            protocol: (confining_kpa: [100.0], final_strain: 0.004, loading_rate_m_s: 0.005,
                consolidation_ratio: 1e-2, consolidation_stress_tol: 0.05)"#;

#[test]
fn sigint_writes_a_checkpoint_and_resume_gives_the_uninterrupted_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = format!("Scene({SMALL}, output: (vtk: Some((every_strain: 0.0005))))");
    std::fs::write(d.join("s.ron"), scene).unwrap();
    let clean = loess_dem(d, &["run", "s.ron", "--out", "clean", "--quiet"])
        .output()
        .unwrap();
    assert!(
        clean.status.success(),
        "{}",
        String::from_utf8_lossy(&clean.stderr)
    );

    let mut child = loess_dem(
        d,
        &[
            "run",
            "s.ron",
            "--out",
            "cut",
            "--quiet",
            "--checkpoint-every",
            "0.02%",
        ],
    )
    .spawn()
    .unwrap();
    let first = d.join("cut/checkpoint/test_100kpa.bin");
    wait_until(&mut child, "a checkpoint", || first.exists());
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("loess-dem resume"), "{stderr}");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("cut/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "interrupted");
    let partial = std::fs::read_to_string(d.join("cut/curves.csv")).unwrap();
    let full = std::fs::read_to_string(d.join("clean/curves.csv")).unwrap();
    assert!(
        partial.lines().count() < full.lines().count() && full.starts_with(&partial),
        "the curves so far are the start of the full ones"
    );

    // The checkpoints give particle files, loadable as FromCsv.
    let snap = loess_dem(d, &["snapshot", "cut"]).output().unwrap();
    assert!(
        snap.status.success(),
        "{}",
        String::from_utf8_lossy(&snap.stderr)
    );
    let particles = std::fs::read_to_string(d.join("cut/snapshot_100kpa.csv")).unwrap();
    assert!(particles.starts_with("x_m,y_m,radius_m\n"));
    assert_eq!(
        particles.lines().count() - 1,
        summary["particles"].as_u64().unwrap() as usize
    );

    // A new run into the interrupted folder is refused; resume continues it.
    let again = loess_dem(d, &["run", "s.ron", "--out", "cut", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    // A resume killed outright (SIGKILL: no handler runs) after its next checkpoint leaves
    // whole CSV lines and that checkpoint; resuming again continues from it.
    let mut child = loess_dem(
        d,
        &["resume", "cut", "--quiet", "--checkpoint-every", "0.02%"],
    )
    .spawn()
    .unwrap();
    let written = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let before = written(&first);
    wait_until(&mut child, "a new checkpoint", || written(&first) != before);
    child.kill().unwrap();
    child.wait().unwrap();
    let part = std::fs::read_to_string(d.join("cut/parts/curves_100kpa.csv")).unwrap();
    let columns = part.lines().next().unwrap().split(',').count();
    assert!(
        part.ends_with('\n') && part.lines().all(|l| l.split(',').count() == columns),
        "a killed run leaves whole lines"
    );
    resume_run_as_clean(d);
    // The ParaView series too: the same frames at the same strains, no extra one at a resume.
    let series = |run: &str| {
        std::fs::read_to_string(d.join(run).join("vtk/test_100kpa/series.pvd")).unwrap()
    };
    assert_eq!(
        series("cut"),
        series("clean"),
        "series.pvd of the resumed run"
    );
}

/// Resumes the run stopped in `d/cut` and checks that it gives the uninterrupted run's
/// (`d/clean`) curves and summary, and keeps no checkpoint.
fn resume_run_as_clean(d: &Path) {
    let resumed = loess_dem(d, &["resume", "cut", "--quiet"])
        .output()
        .unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let curves = |run: &str| std::fs::read_to_string(d.join(run).join("curves.csv")).unwrap();
    assert_eq!(
        curves("cut"),
        curves("clean"),
        "curves.csv of the resumed run"
    );
    assert_eq!(
        summary_without_times(&d.join("cut")),
        summary_without_times(&d.join("clean"))
    );
    assert!(
        !d.join("cut/checkpoint").exists(),
        "a completed run keeps no checkpoint"
    );
}

/// Writes a sweep of the small specimen at two bond rates into `d` and runs it uninterrupted
/// into `clean`; returns the command of that sweep with more arguments.
fn two_case_sweep(d: &Path) -> impl Fn(&[&str]) -> Command + '_ {
    let scene = format!(
        "Scene({SMALL}, sweep: Some((parameters: [(key: \"bond_rate\", values: [1.0, 0.5])])))"
    );
    std::fs::write(d.join("s.ron"), scene).unwrap();
    let sweep = move |args: &[&str]| {
        let mut all = vec!["sweep", "s.ron", "--quiet", "--threads", "2"];
        all.extend(args);
        loess_dem(d, &all)
    };
    let clean = sweep(&["--out", "clean"]).output().unwrap();
    assert!(
        clean.status.success(),
        "{}",
        String::from_utf8_lossy(&clean.stderr)
    );
    sweep
}

/// Resumes the sweep stopped in `d/cut` and checks that each case gives the uninterrupted
/// sweep's curves and summary.
fn resume_as_clean(d: &Path, sweep: &impl Fn(&[&str]) -> Command) {
    let resumed = sweep(&["--out", "cut", "--resume"]).output().unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    for case in ["case_000", "case_001"] {
        let curves = |run: &str| std::fs::read_to_string(d.join(run).join(case).join("curves.csv"));
        assert_eq!(curves("cut").unwrap(), curves("clean").unwrap(), "{case}");
        let summary = summary_without_times(&d.join("cut").join(case));
        assert_eq!(
            summary,
            summary_without_times(&d.join("clean").join(case)),
            "{case}"
        );
    }
}

#[test]
fn a_sweep_with_checkpoints_killed_outright_resumes_to_the_uninterrupted_cases() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sweep = two_case_sweep(d);
    // Killed outright (no handler runs) once both cases have a test checkpoint.
    let mut child = sweep(&["--out", "cut", "--checkpoint-every", "0.02%"])
        .spawn()
        .unwrap();
    let saved = |k: u32| d.join(format!("cut/case_00{k}/checkpoint/test_100kpa.bin"));
    wait_until(&mut child, "both cases' checkpoints", || {
        saved(0).exists() && saved(1).exists()
    });
    child.kill().unwrap();
    child.wait().unwrap();
    resume_as_clean(d, &sweep);
}

#[test]
fn a_checkpoint_of_another_scene_or_build_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.bin");
    loess_dem::store::write(&path, "Scene(seed: 1)", &42u32).unwrap();
    assert_eq!(
        loess_dem::store::read::<u32>(&path, "Scene(seed: 1)").unwrap(),
        42
    );
    let e = loess_dem::store::read::<u32>(&path, "Scene(seed: 2)")
        .unwrap_err()
        .to_string();
    assert!(e.contains("another scene"), "{e}");
    std::fs::write(&path, b"not a checkpoint").unwrap();
    assert!(loess_dem::store::read::<u32>(&path, "Scene(seed: 1)").is_err());
    // The header of the same version and format from a build of other source code.
    let header = (
        env!("CARGO_PKG_VERSION"),
        loess_dem::store::FORMAT,
        "Scene(seed: 1)",
        "0123456789abcdef",
    );
    let mut bytes = postcard::to_stdvec(&header).unwrap();
    bytes.extend(postcard::to_stdvec(&42u32).unwrap());
    std::fs::write(&path, bytes).unwrap();
    let e = loess_dem::store::read::<u32>(&path, "Scene(seed: 1)")
        .unwrap_err()
        .to_string();
    assert!(e.contains("other code"), "{e}");
}

/// Interrupts the specimen's packing at its `at`-th check, keeping its checkpoint's bytes.
struct InterruptPackingAt {
    at: usize,
    checks: AtomicUsize,
    kept: Mutex<Option<Vec<u8>>>,
}

impl Monitor for InterruptPackingAt {
    fn progress(&self, _: &str, _: &str, _: f64) {}
}

impl Observer for InterruptPackingAt {
    fn checkpoint_due(&self, task: Task, _: f64) -> bool {
        task == Task::Specimen && self.checks.fetch_add(1, Ordering::Relaxed) + 1 >= self.at
    }

    fn checkpoint(&self, _: Task, saved: &Saved) -> loess_dem::Result<()> {
        self.kept
            .lock()
            .unwrap()
            .get_or_insert_with(|| saved.state.encode());
        Ok(())
    }

    fn interrupted(&self) -> bool {
        self.kept.lock().unwrap().is_some()
    }
}

/// The bonded specimen's bytes and its report without the wall times.
fn specimen_bits((world, mut report): (World, SpecimenReport)) -> (Vec<u8>, SpecimenReport) {
    report.seconds = 0.0;
    if let Some(g) = &mut report.genesis {
        g.seconds = 0.0;
    }
    (postcard::to_stdvec(&world).unwrap(), report)
}

#[test]
fn a_genesis_resumed_from_its_checkpoint_gives_the_uninterrupted_packing() {
    let mut scene = common::small_scene();
    scene.seed = 11;
    let params = common::params(&scene);
    let whole = specimen_bits(protocol::prepare(&params, &()).unwrap());
    let checks = (whole.1.steps / protocol::CHECK_EVERY) as usize;
    let genesis = whole.1.genesis.as_ref().unwrap();
    assert!(
        genesis.stages.len() >= 3 && genesis.floater_rounds >= 1,
        "{genesis:?}"
    );
    // In the growth, and late, among the friction stages or the floater rounds.
    for at in [checks / 20, 3 * checks / 4] {
        let observer = InterruptPackingAt {
            at,
            checks: AtomicUsize::new(0),
            kept: Mutex::new(None),
        };
        let stopped = protocol::prepare(&params, &observer);
        assert!(
            matches!(stopped, Err(loess_dem::Error::Interrupted { .. })),
            "{:?}",
            stopped.map(|s| s.1)
        );
        let bytes = observer
            .kept
            .into_inner()
            .unwrap()
            .expect("a checkpoint was written");
        let state: Genesis = postcard::from_bytes(&bytes).unwrap();
        assert!(
            state.steps() > 0 && state.steps() < whole.1.steps,
            "check {at}"
        );
        let packings = Packings::default();
        packings.resume_from(&params, SpecimenState::Genesis(Box::new(state)));
        let resumed =
            specimen_bits(protocol::prepare_shared(&params, &(), Some(&packings)).unwrap());
        assert_eq!(
            resumed.1, whole.1,
            "the report of a genesis resumed at check {at}"
        );
        assert!(
            resumed.0 == whole.0,
            "the packing of a genesis resumed at check {at}"
        );
    }
}

/// Waits for `path`'s first (or next) write, or for the bonded specimen's checkpoint in `run`,
/// which replaces it when the genesis ends first.
fn wait_for_packing(child: &mut Child, run: &Path, path: &Path) {
    let written = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let before = written(path);
    wait_until(child, "a packing checkpoint", || {
        written(path).is_some_and(|t| Some(t) != before)
            || run.join("checkpoint/specimen.bin").exists()
    });
}

#[test]
fn a_run_stopped_in_its_genesis_resumes_to_the_uninterrupted_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.ron"), format!("Scene({SMALL})")).unwrap();
    let clean = loess_dem(d, &["run", "s.ron", "--out", "clean", "--quiet"])
        .output()
        .unwrap();
    assert!(
        clean.status.success(),
        "{}",
        String::from_utf8_lossy(&clean.stderr)
    );
    // A checkpoint every 0.6 s of a genesis of about ten; SIGINT after the first.
    let every = ["--quiet", "--checkpoint-every", "0.01m"];
    let mut child = loess_dem(d, &[&["run", "s.ron", "--out", "cut"][..], &every].concat())
        .spawn()
        .unwrap();
    let (cut, packing) = (d.join("cut"), d.join("cut/checkpoint/packing.bin"));
    wait_for_packing(&mut child, &cut, &packing);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("loess-dem resume"), "{stderr}");
    // A resume killed outright (SIGKILL: no handler runs) after its next checkpoint; resuming
    // again continues from that one.
    let mut child = loess_dem(d, &[&["resume", "cut"][..], &every].concat())
        .spawn()
        .unwrap();
    wait_for_packing(&mut child, &cut, &packing);
    child.kill().unwrap();
    child.wait().unwrap();
    resume_run_as_clean(d);
}

#[test]
fn a_sweep_killed_in_its_genesis_resumes_to_the_uninterrupted_cases() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sweep = two_case_sweep(d);
    // The cases share one genesis: whichever makes it checkpoints it in its folder.
    let mut child = sweep(&["--out", "cut", "--checkpoint-every", "0.01m"])
        .spawn()
        .unwrap();
    let packing = |k: u32| d.join(format!("cut/case_00{k}/checkpoint/packing.bin"));
    wait_until(&mut child, "a packing checkpoint", || {
        packing(0).exists() || packing(1).exists()
    });
    child.kill().unwrap();
    child.wait().unwrap();
    resume_as_clean(d, &sweep);
}

/// A writer killed between its write and its rename leaves a temporary file; a packing store
/// shared by many runs (a cluster's) would gather them. Opening the store removes those
/// older than `STALE_WRITE`, and leaves a fresh one (a writer at work) and the packings.
#[test]
fn a_packing_store_removes_what_killed_writers_left() {
    use loess_dem::store::STALE_WRITE;
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("stale_store");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old = std::time::SystemTime::now() - 2 * STALE_WRITE;
    let file = |name: &str, modified: Option<std::time::SystemTime>| {
        let f = std::fs::File::create(dir.join(name)).unwrap();
        if let Some(t) = modified {
            f.set_modified(t).unwrap();
        }
    };
    file("0123.bin.4242.0.tmp", Some(old));
    file("0123.bin.4243.0.tmp", None);
    file("0123.bin", Some(old));
    protocol::Packings::stored(&dir).unwrap();
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["0123.bin", "0123.bin.4243.0.tmp"]);
}
