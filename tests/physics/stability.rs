//! The engine driven into corners: every run either stays physically sane or stops with a
//! clear error (instability naming step and body, or a scene error naming the field) — never
//! a panic, never silent garbage.

use crate::common;
use loess_dem::Error;
use loess_dem::job::{self, JobOptions};
use loess_dem::scene::{Particles, Scene, SizeBand};
use std::path::Path;

/// Runs `scene` and checks the outcome; returns a short description for the log.
fn outcome(scene: &Scene) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let options = JobOptions {
        out_dir: tmp.path().join("out"),
        threads: Some(1),

        ..Default::default()
    };
    let run = std::panic::catch_unwind(|| job::run(scene, Path::new("corner.ron"), &options, &()));
    match run.unwrap_or_else(|_| panic!("the engine panicked on {scene:?}")) {
        Ok(summary) => {
            let curves = std::fs::read_to_string(tmp.path().join("out/curves.csv")).unwrap();
            for line in curves.lines().skip(1) {
                for cell in line.split(',') {
                    let v: f64 = cell.parse().unwrap();
                    assert!(v.is_finite() && v.abs() < 1e9, "insane value {v} in {line}");
                }
            }
            let t = &summary.tests[0];
            format!("ok: strength {:.1} kPa", t.strength_kpa)
        }
        Err(e @ Error::Instability { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains("step") && (text.contains("disc")),
                "unclear: {text}"
            );
            text
        }
        Err(e @ (Error::Invalid { .. } | Error::Generation(_))) => e.to_string(),
        Err(e) => panic!("unexpected error kind: {e}"),
    }
}

fn corner() -> Scene {
    let mut s = common::small_scene();
    s.protocol.final_strain = 0.004;
    // The corners probe the test stages; a coarse genesis is enough (tests/physics/genesis.rs holds
    // genesis to its defaults), and keeps dt_safety 0.1 affordable.
    s.generation.porosity_tolerance = 0.01;
    s.generation.equilibrium_ratio = 0.05;
    s
}

#[test]
fn time_step_factors_across_the_range() {
    for safety in [0.1, 0.5, 1.0] {
        let mut s = corner();
        s.numerics.dt_safety = safety;
        let o = outcome(&s);
        assert!(o.starts_with("ok"), "dt_safety {safety}: {o}");
    }
    let mut s = corner();
    s.numerics.dt_safety = 2.0;
    assert!(outcome(&s).contains("numerics.dt_safety"));
}

#[test]
fn stiffness_contrasts() {
    for kratio in [0.1, 100.0] {
        let mut s = corner();
        s.contact.stiffness = loess_dem::scene::Stiffness::Deformability {
            emod_kpa: 5.0e5,
            kratio,
        };
        eprintln!("kratio {kratio}: {}", outcome(&s));
    }
    for emod_kpa in [5.0e3, 5.0e7] {
        let mut s = corner();
        s.contact.stiffness = loess_dem::scene::Stiffness::Deformability {
            emod_kpa,
            kratio: 3.0,
        };
        eprintln!("Emod {emod_kpa}: {}", outcome(&s));
    }
}

#[test]
fn size_ratio_of_fifty() {
    let mut s = corner();
    s.material.psd = vec![
        SizeBand::new(0.06, 0.066, 0.05),
        SizeBand::new(0.0012, 0.0013, 0.95),
    ];
    s.specimen.width_mm = 6.0;
    s.specimen.height_mm = 12.0;
    eprintln!("size ratio 50: {}", outcome(&s));
}

#[test]
fn fast_loading_unconfined_and_unbonded() {
    let mut s = corner();
    s.protocol.loading_rate_m_s = 1.0;
    eprintln!("1 m/s: {}", outcome(&s));
    let mut s = corner();
    s.protocol.confining_kpa = vec![0.0];
    assert!(outcome(&s).starts_with("ok"));
    // Bonds of zero strength all break at once.
    let mut s = corner();
    s.contact.bond.cb_tens_kpa = 0.0;
    s.contact.bond.cb_shears_kpa = 0.0;
    assert!(outcome(&s).starts_with("ok"));
}

#[test]
fn a_disc_overlapping_two_others_by_nearly_half_a_radius() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("p.csv");
    let (r, w, h) = (0.5e-3, 0.01, 0.02);
    let mut rows = String::from("x_m,y_m,radius_m\n");
    for k in 0..6 {
        for l in 0..18 {
            let (x, y) = (1e-3 + k as f64 * 1.5e-3, 1e-3 + l as f64 * 1.05e-3);
            rows += &format!("{x},{y},{r}\n");
        }
    }
    // Midway between the first two discs of the bottom row, 0.55 mm from each centre: it
    // overlaps both by 0.45 of a radius, just inside the overlap limit.
    rows += &format!("{},{},{r}\n", 1.75e-3, 1e-3);
    std::fs::write(&file, rows).unwrap();
    let mut s = corner();
    s.specimen.width_mm = w * 1e3;
    s.specimen.height_mm = h * 1e3;
    s.specimen.particles = Particles::FromCsv(file);
    let o = outcome(&s);
    assert!(o.starts_with("ok"), "the overlap is pushed apart: {o}");
}
