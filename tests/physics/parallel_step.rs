//! The parallel step: bitwise the same state on one, two and three threads, with the paper's
//! law and with every sub-model on. A test binary of its own, so that no other test's pipeline
//! keeps the pool's threads counted as busy and the step really splits.

use crate::common;
use loess_dem::job;
use std::path::Path;

/// One test, both laws one after the other: a second test running beside it would count its
/// pipeline as busy and keep the step from splitting.
#[test]
fn the_step_is_bitwise_the_same_on_one_two_and_three_threads() {
    use loess_dem::scene::{Rolling, ShearStrength, StrengthScatter};
    check_threads(|_| ());
    check_threads(|scene| {
        scene.contact.rolling = Rolling::Linear {
            mu_r: 0.2,
            kr_ratio: 1.0,
        };
        scene.contact.bond.shear_strength = ShearStrength::MohrCoulomb { phi_b_deg: 25.0 };
        scene.contact.bond.strength_scatter = StrengthScatter::Weibull { m: 4.0 };
    });
}

/// Steps the quickstart specimen at size factor 60, with `edit` applied to its scene and the
/// test's law on every record, 300 steps on one, two and three threads.
fn check_threads(edit: impl FnOnce(&mut loess_dem::scene::Scene)) {
    use loess_dem::scene::Scene;
    use loess_dem::step::law::pairing;
    use loess_dem::step::{CHUNK, StepPipeline};
    use loess_dem::world::PlatenDrive;
    let path = Path::new("scenes/quickstart.ron");
    let mut scene = Scene::load(path).unwrap();
    scene.material.size_factor = 60.0;
    edit(&mut scene);
    let params = common::params(&scene);
    let (mut start, _) = common::prepare(&params);
    // The disc pass cuts the table into a part per thread, with shared discs at the cuts and
    // the membrane's, and the integration splits into several chunks.
    assert!(start.contacts.len() > 2 * CHUNK && start.discs.grains > CHUNK);
    start.control.platens = PlatenDrive::Velocity {
        speed: 0.5,
        top_only: false,
    };
    let sp = loess_dem::protocol::step_params(&params, start.discs.mean_grain_radius());
    pairing::restamp(&mut start, &params.law, &sp.kinds);
    let run = |threads: usize| {
        let pool = job::thread_pool(Some(threads), path).unwrap();
        let mut world = start.clone();
        let mut pipeline = StepPipeline::new();
        pool.install(|| {
            for _ in 0..300 {
                pipeline.step(&mut world, &sp).unwrap();
            }
        });
        world
    };
    let one = run(1);
    assert!(one.discs.discs != start.discs.discs, "the discs moved");
    for threads in [2, 3] {
        let other = run(threads);
        assert!(
            one.discs == other.discs,
            "discs differ on {threads} threads"
        );
        assert!(
            one.contacts == other.contacts,
            "contacts differ on {threads} threads"
        );
        assert!(
            one.forces == other.forces,
            "forces differ on {threads} threads"
        );
    }
}
