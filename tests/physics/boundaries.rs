//! The other boundaries and tests: rigid servo walls, the oedometer, particles from a file,
//! and a snapshot of the state continuing bit for bit.

use crate::common;
use loess_dem::protocol::{self, step_params};
use loess_dem::scene::{Lateral, Particles, TestKind};
use loess_dem::step::StepPipeline;
use loess_dem::world::World;

#[test]
fn rigid_servo_walls_hold_the_confining_pressure() {
    let mut scene = common::small_scene();
    scene.boundary.lateral = Lateral::RigidWalls { friction: 0.0 };
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    let run = protocol::run_test(world, 150.0e3, &params, &()).unwrap();
    let shear = &run.records[1..];
    let mean = shear.iter().map(|r| r.sigma3_kpa).sum::<f64>() / shear.len() as f64;
    // A proportional servo lags a dilating specimen by about v k Δt / (α A): with the walls
    // moving out at ~0.02 m/s, Σk ~ 1e10 N/m, Δt ~ 2e-7 s, α = 0.5 and A = 0.02 m² that is
    // ~4 kPa, hence 5 % here; the membrane has no such lag (tests/physics/membrane_servo.rs).
    assert!(
        (mean - 150.0).abs() < 0.05 * 150.0,
        "mean lateral stress {mean} kPa"
    );
}

#[test]
fn oedometer_keeps_the_width_and_gives_k0_below_one() {
    let mut scene = common::small_scene();
    scene.protocol.test = TestKind::Oedometer;
    scene.contact.bond.bond_rate = 0.0;
    scene.protocol.final_strain = 0.004;
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    let width = world.width();
    let last = Last(std::sync::Mutex::new(None));
    let run = protocol::run_test(world, 0.0, &params, &last).unwrap();
    let r = last.0.into_inner().unwrap().unwrap();
    assert_eq!(run.records.last(), Some(&r), "the sink saw every record");
    assert!(
        r.sigma1_kpa > 10.0,
        "the platen loads the specimen: σ1 = {}",
        r.sigma1_kpa
    );
    let k0 = r.sigma3_kpa / r.sigma1_kpa;
    assert!(k0 > 0.0 && k0 < 1.0, "K0 = {k0}");
    // Volumetric strain equals axial strain when the width is fixed.
    assert!((r.volumetric_strain - r.axial_strain).abs() < 1e-9, "{r:?}");
    assert!(width > 0.0);
}

#[test]
fn a_specimen_written_out_loads_back_from_csv() {
    let params = common::params(&common::small_scene());
    let (world, original) = common::prepare(&params);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("specimen.csv");
    loess_dem::output::write_particles(&file, world.discs.grains()).unwrap();
    let mut scene = common::small_scene();
    scene.specimen.particles = Particles::FromCsv(file);
    let params = common::params(&scene);
    let (loaded, report) = common::prepare(&params);
    assert_eq!(loaded.discs.grains, world.discs.grains);
    let (a, b) = (world.discs.grain_volume(), loaded.discs.grain_volume());
    assert!((a - b).abs() < 1e-12 * a, "same solid area");
    assert!(report.bonds.contacts_at_bonding > 0);
    // Relaxed with the contact friction, the jammed packing keeps its stress: the file
    // drops the shear history, which friction rebuilds as the grains settle.
    let before = original.stress_kpa;
    let kept = report.stress_kpa / before;
    assert!(
        (kept - 1.0).abs() < 0.02,
        "{before} kPa became {} kPa",
        report.stress_kpa
    );
}

#[test]
fn a_snapshot_continues_bit_for_bit_with_a_fresh_pipeline() {
    let params = common::params(&common::small_scene());
    let (mut world, _) = common::prepare(&params);
    world.control.platens = loess_dem::world::PlatenDrive::Velocity {
        speed: 0.05,
        top_only: false,
    };
    let sp = step_params(&params, world.discs.mean_grain_radius());
    let mut pipeline = StepPipeline::new();
    for _ in 0..500 {
        pipeline.step(&mut world, &sp).unwrap();
    }
    let text = serde_json::to_string(&world).unwrap();
    let mut restored: World = serde_json::from_str(&text).unwrap();
    let mut fresh = StepPipeline::new();
    for _ in 0..3000 {
        pipeline.step(&mut world, &sp).unwrap();
        fresh.step(&mut restored, &sp).unwrap();
    }
    assert!(
        world.verlet.refreshes > 1,
        "the run crossed neighbour refreshes"
    );
    assert_eq!(
        serde_json::to_string(&world).unwrap(),
        serde_json::to_string(&restored).unwrap()
    );
}

/// An observer that keeps the last record it was given.
struct Last(std::sync::Mutex<Option<loess_dem::records::Record>>);

impl protocol::Monitor for Last {
    fn progress(&self, _: &str, _: &str, _: f64) {}
}

impl protocol::Observer for Last {
    fn record(&self, _: f64, r: &loess_dem::records::Record) -> loess_dem::Result<()> {
        *self.0.lock().unwrap() = Some(r.clone());
        Ok(())
    }
}

#[test]
fn the_top_platen_alone_takes_twice_the_time_to_the_same_strain() {
    let mut scene = common::small_scene();
    scene.protocol.final_strain = 0.002;
    scene.protocol.loading_ramp_transits = 0.0;
    let both = common::params(&scene);
    scene.protocol.platen_motion = Some(loess_dem::scene::PlatenMotion::Top);
    let top = common::params(&scene);
    let (world, _) = common::prepare(&both);
    let time_to_end = |params| {
        let run = protocol::run_test(world.clone(), 100e3, params, &()).unwrap();
        let last = run.records.last().unwrap().clone();
        last.time_s / last.axial_strain
    };
    // One platen at the loading rate closes the height at half the rate of two.
    let ratio = time_to_end(&top) / time_to_end(&both);
    assert!((ratio - 2.0).abs() < 0.02, "time ratio {ratio}");
}

#[test]
fn the_oedometer_is_one_k0_test_and_its_frictional_walls_carry_load() {
    let mut scene = common::small_scene();
    scene.protocol.test = TestKind::Oedometer;
    scene.protocol.confining_kpa = vec![100.0, 200.0];
    scene.protocol.final_strain = 0.004;
    scene.contact.bond.bond_rate = 0.0;
    scene.boundary.lateral = loess_dem::scene::Lateral::RigidWalls { friction: 0.5 };
    let tmp = tempfile::tempdir().unwrap();
    let options = loess_dem::job::JobOptions {
        threads: Some(1),
        ..loess_dem::job::JobOptions::new(tmp.path().join("out"))
    };
    let summary =
        loess_dem::job::run(&scene, std::path::Path::new("<test>"), &options, &()).unwrap();
    assert!(summary.tests.is_empty() && summary.mohr_coulomb.is_none());
    let k0 = summary.oedometer.expect("an oedometer summary");
    let end = k0.points.last().unwrap();
    assert!((end.axial_strain - 0.004).abs() < 1e-4, "{end:?}");
    assert!(end.k0 > 0.0 && end.k0 < 1.0, "{end:?}");
    assert!(end.constrained_modulus_kpa > 0.0, "{end:?}");
    // Wall friction holds part of the load up: the moving top platen reads more than the
    // fixed bottom one.
    assert!(end.sigma_top_kpa > end.sigma_bottom_kpa, "{end:?}");
    let curves = std::fs::read_to_string(tmp.path().join("out/curves.csv")).unwrap();
    let rows: Vec<&str> = curves.lines().skip(1).collect();
    let confining = |r: &str| r.split(',').next().unwrap().parse::<f64>().unwrap();
    assert!(
        rows.iter().all(|r| confining(r) == 0.0),
        "one test, no confining pressure"
    );
    let contacts_at_start: usize = rows[0].rsplit(',').next().unwrap().parse().unwrap();
    assert!(contacts_at_start > 0, "record 0 counts the contacts");
}

#[test]
fn the_rigid_wall_servo_holds_sigma3_while_the_specimen_dilates_with_dashpots_on() {
    let mut scene = common::small_scene();
    scene.boundary.lateral = loess_dem::scene::Lateral::RigidWalls { friction: 0.0 };
    scene.contact.bond.bond_rate = 0.5;
    scene.contact.damping.viscous_normal = 0.3;
    scene.protocol.final_strain = 0.02;
    let params = common::params(&scene);
    let (world, _) = common::prepare(&params);
    let run = protocol::run_test(world, 100e3, &params, &()).unwrap();
    let r = &run.records;
    // Dilating: the volume grows from record to record over the second half.
    let dilating: Vec<_> = r
        .windows(2)
        .filter(|w| w[1].volumetric_strain < w[0].volumetric_strain)
        .map(|w| &w[1])
        .collect();
    assert!(dilating.len() >= r.len() / 2, "the specimen dilates");
    let mean = dilating.iter().map(|r| r.sigma3_kpa).sum::<f64>() / dilating.len() as f64;
    // A proportional servo lagged 14 % here; the integral holds the mean to 0.5 %. Single
    // records of this 435-disc specimen jump by a few % when bonds break in a burst.
    assert!(
        (mean / 100.0 - 1.0).abs() < 0.005,
        "mean σ3 {mean} kPa while dilating"
    );
    let worst = r
        .iter()
        .map(|r| (r.sigma3_kpa / 100.0 - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.04, "a record's σ3 is {:.1} % off", 100.0 * worst);
}
