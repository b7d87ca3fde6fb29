//! Sweeps: grid and zip cases, shards merged into the single-machine table, failures kept.

use crate::common;
use loess_dem::scene::{Sweep, SweepMode, SweepParameter};
use loess_dem::sweep::{self, Shard, SweepOptions};
use std::path::Path;

fn scene() -> loess_dem::scene::Scene {
    let mut s = common::small_scene();
    s.protocol.final_strain = 0.003;
    s.sweep = Some(Sweep {
        mode: SweepMode::Grid,
        parameters: vec![
            SweepParameter {
                key: "bond_rate".into(),
                values: vec![1.0, 0.0],
            },
            // A fixed step of 1e-5 s is some 50 critical steps: an instability at run time.
            SweepParameter {
                key: "dt_s".into(),
                values: vec![1.5e-7, 1e-5],
            },
        ],
    });
    s
}

/// Options that only set the thread count.
fn threads(n: usize) -> SweepOptions {
    SweepOptions {
        threads: Some(n),
        ..Default::default()
    }
}

/// `sweep.csv`, whose every byte is the scene's.
fn table(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("sweep.csv")).unwrap()
}

#[test]
fn grid_and_zip_enumerate_cases_in_order() {
    let s = scene();
    let cases = sweep::cases(&s, Path::new("s.ron")).unwrap();
    let values: Vec<Vec<f64>> = cases.iter().map(|c| c.values.clone()).collect();
    assert_eq!(
        values,
        vec![
            vec![1.0, 1.5e-7],
            vec![1.0, 1e-5],
            vec![0.0, 1.5e-7],
            vec![0.0, 1e-5]
        ]
    );
    let mut z = s.clone();
    z.sweep.as_mut().unwrap().mode = SweepMode::Zip;
    let values: Vec<Vec<f64>> = sweep::cases(&z, Path::new("s.ron"))
        .unwrap()
        .into_iter()
        .map(|c| c.values)
        .collect();
    assert_eq!(values, vec![vec![1.0, 1.5e-7], vec![0.0, 1e-5]]);
    let case = sweep::case_scene(
        &s,
        &sweep::cases(&s, Path::new("s.ron")).unwrap()[2],
        Path::new("s.ron"),
    )
    .unwrap();
    assert_eq!(case.contact.bond.bond_rate, 0.0);
    assert_eq!(case.numerics.dt_s, Some(1.5e-7));
    assert!(case.sweep.is_none());
    // Replicates: a sweep over the seed (an integer field).
    let mut seeds = common::small_scene();
    seeds.sweep = Some(Sweep {
        mode: SweepMode::Grid,
        parameters: vec![SweepParameter {
            key: "seed".into(),
            values: vec![3.0, 4.0],
        }],
    });
    let first = &sweep::cases(&seeds, Path::new("s.ron")).unwrap()[1];
    assert_eq!(
        sweep::case_scene(&seeds, first, Path::new("s.ron"))
            .unwrap()
            .seed,
        4
    );
}

#[test]
fn shards_merge_into_the_single_machine_table_and_failures_are_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let (s, p) = (scene(), Path::new("<test>"));
    let all = SweepOptions {
        packings: Some(common::packings().clone()),
        ..threads(2)
    };
    let whole = sweep::run(&s, p, &tmp.path().join("whole"), &all, &()).unwrap();
    // dt_s = 1e-5 s blows up: those cases fail, the others run.
    let failed: Vec<usize> = whole
        .cases
        .iter()
        .filter(|c| c.error.is_some())
        .map(|c| c.case.index)
        .collect();
    assert_eq!(failed, vec![1, 3]);
    assert!(
        whole.cases[1]
            .error
            .as_deref()
            .unwrap()
            .contains("instability")
    );
    assert_eq!(whole.cases[0].strength_kpa.len(), 1);
    // The table so far, read from the case folders (no sweep.json yet): the completed
    // cases with the run's values, the failed ones with their errors; the one whose summary
    // is gone is unfinished.
    let folder = tmp.path().join("whole");
    std::fs::rename(folder.join("sweep.json"), tmp.path().join("sweep.json")).unwrap();
    let summary = folder.join("case_000/summary.json");
    std::fs::rename(&summary, tmp.path().join("summary.json")).unwrap();
    let so_far = sweep::collect(&s, p, &folder).unwrap();
    assert_eq!(so_far.report.total_cases, 4);
    let timeless = |c: &sweep::CaseResult| sweep::CaseResult {
        wall_seconds: 0.0,
        ..c.clone()
    };
    let so_far_rows: Vec<_> = so_far.report.cases.iter().map(timeless).collect();
    let expected: Vec<_> = whole.cases[1..].iter().map(timeless).collect();
    assert_eq!(so_far_rows, expected);
    let unfinished: Vec<usize> = so_far.unfinished.iter().map(|c| c.index).collect();
    assert_eq!(unfinished, vec![0]);
    // Cases 2 and 3 at another bond rate are other scenes: their folders' runs are not
    // their results.
    let mut other = s.clone();
    other.sweep.as_mut().unwrap().parameters[0].values = vec![1.0, 0.5];
    let other = sweep::collect(&other, p, &folder).unwrap();
    let rows: Vec<usize> = other.report.cases.iter().map(|c| c.case.index).collect();
    let unfinished: Vec<usize> = other.unfinished.iter().map(|c| c.index).collect();
    assert_eq!((rows, unfinished), (vec![1], vec![0, 2, 3]));
    std::fs::rename(tmp.path().join("summary.json"), &summary).unwrap();
    std::fs::rename(tmp.path().join("sweep.json"), folder.join("sweep.json")).unwrap();
    for k in 0..2 {
        let dir = tmp.path().join(format!("shard{k}"));
        sweep::run(
            &s,
            p,
            &dir,
            &SweepOptions {
                shard: Some(Shard { k, n: 2 }),
                ..threads(1)
            },
            &(),
        )
        .unwrap();
    }
    let shards = [tmp.path().join("shard0"), tmp.path().join("shard1")];
    sweep::merge(&shards, &tmp.path().join("merged")).unwrap();
    assert_eq!(
        table(&tmp.path().join("whole")),
        table(&tmp.path().join("merged"))
    );

    // Resume: a completed case is read back, not rerun (its time is kept); a case that
    // never finished (no summary) runs again; the table is the same.
    let whole = tmp.path().join("whole");
    let before = table(&whole);
    let summary = whole.join("case_002/summary.json");
    let mut kept: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    kept["wall_seconds"] = 12345.0.into();
    std::fs::write(&summary, kept.to_string()).unwrap();
    std::fs::remove_file(whole.join("case_000/summary.json")).unwrap();
    let resumed = sweep::resume(&s, p, &whole, &threads(2), &()).unwrap();
    assert_eq!(
        resumed.cases[2].wall_seconds, 12345.0,
        "case 2 was not rerun"
    );
    assert!(
        whole.join("case_000/summary.json").exists(),
        "case 0 ran again"
    );
    assert_eq!(table(&whole), before);

    // Resume after the scene changed: bond rate 0.0 is now 0.5, so cases 2 and 3 are other
    // scenes and run again; cases 0 and 1 are the same and kept.
    let summary = whole.join("case_000/summary.json");
    let mut kept: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    kept["wall_seconds"] = 54321.0.into();
    std::fs::write(&summary, kept.to_string()).unwrap();
    let mut changed = s.clone();
    changed.sweep.as_mut().unwrap().parameters[0].values = vec![1.0, 0.5];
    let again = sweep::resume(&changed, p, &whole, &threads(2), &()).unwrap();
    assert_eq!(again.cases[0].wall_seconds, 54321.0, "case 0 was kept");
    assert_ne!(
        again.cases[2].wall_seconds, 12345.0,
        "case 2 ran again at its new bond rate"
    );
    assert_ne!(
        again.cases[2].strength_kpa, resumed.cases[2].strength_kpa,
        "bond rate 0.5 is not 0.0"
    );
}

#[test]
fn a_case_out_of_range_stops_the_sweep_before_any_case_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let mut s = scene();
    s.sweep.as_mut().unwrap().parameters[0].values = vec![1.0, 1.5];
    let out = tmp.path().join("out");
    let e = sweep::run(&s, Path::new("s.ron"), &out, &threads(1), &())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("case 2") && e.contains("contact.bond.bond_rate"),
        "{e}"
    );
    assert!(!out.exists(), "nothing is written for a refused sweep");
}

#[test]
fn shard_syntax_is_checked() {
    assert_eq!("1/4".parse::<Shard>(), Ok(Shard { k: 1, n: 4 }));
    assert!("4/4".parse::<Shard>().is_err());
    assert!("x".parse::<Shard>().is_err());
}

#[test]
fn cases_run_into_a_shared_folder_are_collected_with_the_errors_of_those_that_failed() {
    // Two cases, the second with grains 2.1 times larger, too few across this box to pack
    // as densely as the porosity asks: its genesis fails before there is a summary, and
    // its task's record of the error is what the table gathers.
    let tmp = tempfile::tempdir().unwrap();
    let mut s = common::small_scene();
    s.protocol.final_strain = 0.002;
    s.sweep = Some(Sweep {
        mode: SweepMode::Zip,
        parameters: vec![SweepParameter {
            key: "size_factor".into(),
            values: vec![19.1, 40.0],
        }],
    });
    let (p, out) = (Path::new("<test>"), tmp.path().join("shared"));
    for k in 0..2 {
        let only = SweepOptions {
            cases: Some(vec![k]),
            packings: Some(common::packings().clone()),
            ..threads(1)
        };
        let part = sweep::run(&s, p, &out, &only, &()).unwrap();
        assert_eq!(part.cases.len(), 1);
    }
    assert!(!out.join("sweep.csv").exists(), "a share writes no table");
    let collected = sweep::collect(&s, p, &out).unwrap();
    assert!(collected.unfinished.is_empty());
    let rows = &collected.report.cases;
    assert!(rows[0].error.is_none(), "{:?}", rows[0].error);
    let error = rows[1].error.as_deref().unwrap();
    assert!(error.contains("porosity"), "{error}");
    // The same cases run in one process give the same table.
    let all = SweepOptions {
        packings: Some(common::packings().clone()),
        ..threads(2)
    };
    let whole = sweep::run(&s, p, &tmp.path().join("whole"), &all, &()).unwrap();
    assert_eq!(whole.cases[1].error.as_deref(), Some(error));
    assert_eq!(whole.cases[0].strength_kpa, rows[0].strength_kpa);
}
