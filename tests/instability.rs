//! The engine stops with a clear instability error instead of producing garbage.

mod common;
use loess_dem::Error;
use loess_dem::math::Vec2;
use loess_dem::protocol::step_params;
use loess_dem::step::StepPipeline;
use loess_dem::world::World;
use loess_dem::world::discs::{Disc, DiscSet};
use loess_dem::world::walls::WallSet;
use rand::SeedableRng;

/// Two discs closing at `speed` [m/s], stepped until something happens.
fn collide(speed: f64, dt_safety: f64) -> Result<(), Error> {
    let mut scene = common::small_scene();
    scene.numerics.dt_safety = dt_safety;
    let params = common::params(&scene);
    let r = 0.5e-3;
    let mut a = Disc::new(Vec2::new(4.0e-3, 10.0e-3), r, 2716.0);
    let mut b = Disc::new(Vec2::new(4.0e-3 + 2.0 * r + 1e-6, 10.0e-3), r, 2716.0);
    a.vel.x = speed;
    b.vel.x = -speed;
    let mut world = World::new(
        DiscSet::from_grains(vec![a, b]),
        WallSet::rigid_box(10.0e-3, 20.0e-3, 2.0e-3),
        rand_chacha::ChaCha8Rng::seed_from_u64(1),
    );
    let sp = step_params(&params, r, false);
    let mut pipeline = StepPipeline::new();
    for _ in 0..20_000 {
        pipeline.step(&mut world, &sp)?;
    }
    Ok(())
}

#[test]
fn an_impact_beyond_half_a_radius_of_overlap_is_an_instability() {
    // Peak overlap v_rel sqrt(m_eff / kn) ≈ 0.29 mm at 2 × 100 m/s: beyond half the radius.
    match collide(100.0, 0.8) {
        Err(Error::Instability { body, cause, .. }) => {
            assert_eq!(body, "discs 0 and 1");
            assert!(cause.contains("overlap"), "{cause}");
        }
        other => panic!("expected an instability, got {other:?}"),
    }
}

#[test]
fn a_gentle_impact_is_not_an_instability() {
    assert!(collide(0.1, 0.8).is_ok());
}
