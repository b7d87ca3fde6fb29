//! A calibration whose batches of points go out as job arrays gives the single machine's
//! answer, bit for bit, and keeps one log.

use crate::common;
use loess_dem::calibrate::lab;
use std::path::Path;
use std::process::{Command, Output};

/// `loess-dem calibrate FILE --out OUT` with `extra` options.
fn calibrate(file: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_loess-dem"))
        .args([
            "calibrate",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .args(extra)
        .output()
        .expect("the program runs")
}

/// The fields of `calibration.json` that are the answer (all but the wall time).
fn answer(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("calibration.json")).unwrap();
    let mut report: serde_json::Value = serde_json::from_str(&text).unwrap();
    report.as_object_mut().unwrap().remove("wall_seconds");
    report
}

#[test]
#[ignore = "needs a Slurm: tests/slurm/start.sh, then --ignored"]
fn a_calibration_on_the_cluster_gives_the_local_answer() {
    let dir = tempfile::tempdir().unwrap();
    // Lab curves made by the model at BR 0.7 on another specimen (seed 7).
    let mut base = common::small_scene();
    base.name = "slurm_calibration".into();
    let mut truth = base.clone();
    truth.seed = 7;
    truth.contact.bond.bond_rate = 0.7;
    let curves = lab::synthetic(&truth, Path::new("<test>"), None).unwrap();
    std::fs::write(dir.path().join("lab.csv"), lab::to_csv(&curves)).unwrap();
    std::fs::write(dir.path().join("base.ron"), base.to_ron()).unwrap();
    let file = dir.path().join("cal.ron");
    std::fs::write(
        &file,
        r#"Calibration(
    scene: "base.ron",
    lab: "lab.csv",
    parameters: [(key: "bond_rate", min: 0.2, max: 1.0)],
    seeds: [1],
    stand_in_seeds: [2, 3],
    start_points: Some(3),
    posterior_points: Some(2),
    budget: 8,
    resolution: 0.01,
)"#,
    )
    .unwrap();
    let settings = dir.path().join("slurm.ron");
    std::fs::write(&settings, "(poll_s: 1.0, cpus_per_task: 1)").unwrap();
    let (here, there) = (dir.path().join("here"), dir.path().join("cluster"));
    let t0 = std::time::Instant::now();
    let local = calibrate(&file, &here, &[]);
    let t1 = std::time::Instant::now();
    let slurm = ["--slurm", "--slurm-file", settings.to_str().unwrap()];
    let cluster = calibrate(&file, &there, &slurm);
    eprintln!(
        "calibration here {:.1} s, on the cluster {:.1} s",
        (t1 - t0).as_secs_f64(),
        t1.elapsed().as_secs_f64()
    );
    for run in [&local, &cluster] {
        assert!(
            run.status.success(),
            "{}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
    }
    assert_eq!(
        answer(&here),
        answer(&there),
        "the same answer, bit for bit"
    );
    // Every batch went out as a sweep of its own, and every point is in the one log.
    let batches = std::fs::read_dir(there.join("cluster")).unwrap().count();
    assert!(batches >= 4, "{batches} files and folders of batches");
    let log = |out: &Path| std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    // The log's rows, the wall time left out, in order.
    let sorted = |text: String| {
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let wall = header.iter().position(|h| *h == "wall_seconds").unwrap();
        let mut rows: Vec<String> = (text.lines())
            .map(|l| {
                let mut cells: Vec<&str> = l.split(',').collect();
                cells.remove(wall);
                cells.join(",")
            })
            .collect();
        rows.sort();
        rows
    };
    assert_eq!(sorted(log(&here)), sorted(log(&there)));
    // Run again on this machine, it continues from the cluster's log: nothing is simulated.
    let before = log(&there);
    let again = calibrate(&file, &there, &[]);
    assert!(again.status.success());
    assert_eq!(log(&there), before, "no point simulated again");
    assert_eq!(answer(&there), answer(&here));
}
