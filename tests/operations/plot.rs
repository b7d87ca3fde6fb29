//! `loess-dem plot` draws every figure of a run, and refuses a folder without one.

use crate::common;
use loess_dem::job::{self, JobOptions};
use std::path::Path;

#[test]
fn a_run_with_three_pressures_gets_curves_and_mohr_circles() {
    let tmp = tempfile::tempdir().unwrap();
    let mut scene = common::small_scene();
    scene.protocol.confining_kpa = vec![50.0, 100.0, 150.0];
    scene.protocol.final_strain = 0.003;
    let out = tmp.path().join("run");
    let options = JobOptions {
        out_dir: out.clone(),
        threads: Some(2),

        ..Default::default()
    };
    job::run(&scene, Path::new("<test>"), &options, &()).unwrap();
    let files = loess_dem::output::plot::plot(&out).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into())
        .collect();
    for name in ["stress_strain", "volumetric", "mohr"] {
        for ext in ["svg", "png"] {
            assert!(
                names.contains(&format!("{name}.{ext}")),
                "{name}.{ext} missing from {names:?}"
            );
        }
    }
    let png = std::fs::read(out.join("mohr.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(out.join("stress_strain.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("σ3 = 100 kPa"));
}

#[test]
fn a_folder_without_curves_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let e = loess_dem::output::plot::plot(tmp.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("curves.csv"), "{e}");
}
