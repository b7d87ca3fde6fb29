//! Same scene and seed, same bytes: twice, and for any thread count.

use crate::common;
use loess_dem::job::{self, JobOptions};
use std::path::Path;

fn curves(threads: usize, dir: &Path) -> Vec<u8> {
    let mut scene = common::small_scene();
    scene.protocol.confining_kpa = vec![100.0, 300.0];
    scene.protocol.final_strain = 0.004;
    let options = JobOptions {
        out_dir: dir.to_path_buf(),
        threads: Some(threads),

        ..Default::default()
    };
    job::run(&scene, Path::new("<test>"), &options, &()).unwrap();
    std::fs::read(dir.join("curves.csv")).unwrap()
}

#[test]
fn curves_are_byte_identical_across_runs_and_thread_counts() {
    let tmp = tempfile::tempdir().unwrap();
    let one = curves(1, &tmp.path().join("a"));
    let again = curves(1, &tmp.path().join("b"));
    let two = curves(2, &tmp.path().join("c"));
    assert!(one.len() > 200, "curves were written");
    assert!(one == again, "two runs differ");
    assert!(one == two, "1 and 2 threads differ");
}

#[test]
fn a_different_seed_gives_a_different_specimen() {
    let tmp = tempfile::tempdir().unwrap();
    let mut scene = common::small_scene();
    scene.protocol.final_strain = 0.002;
    let mut run = |seed: u64, sub: &str| {
        scene.seed = seed;
        let options = JobOptions {
            out_dir: tmp.path().join(sub),
            threads: Some(1),

            ..Default::default()
        };
        job::run(&scene, Path::new("<test>"), &options, &()).unwrap();
        std::fs::read(tmp.path().join(sub).join("curves.csv")).unwrap()
    };
    assert!(run(1, "s1") != run(2, "s2"));
}
