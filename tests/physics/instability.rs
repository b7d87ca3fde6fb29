//! The engine stops with a clear instability error instead of producing garbage.

use crate::common;
use loess_dem::Error;
use loess_dem::protocol::step_params;
use loess_dem::step::StepPipeline;

/// Two discs closing at `speed` [m/s], stepped until something happens.
fn collide(speed: f64, dt_safety: f64) -> Result<(), Error> {
    collide_at(speed, dt_safety, None)
}

/// [`collide`], with the time step fixed at `dt_s` when given.
fn collide_at(speed: f64, dt_safety: f64, dt_s: Option<f64>) -> Result<(), Error> {
    let mut scene = common::small_scene();
    scene.numerics.dt_safety = dt_safety;
    scene.numerics.dt_s = dt_s;
    scene.contact.damping.local = 0.0; // so that the closed-form estimates below hold
    let params = common::params(&scene);
    let r = 0.5e-3;
    let mut world = common::head_on_pair(r, speed);
    let sp = step_params(&params, r);
    let mut pipeline = StepPipeline::new();
    for _ in 0..20_000 {
        pipeline.step(&mut world, &sp)?;
    }
    Ok(())
}

#[test]
fn an_impact_beyond_half_a_radius_of_overlap_is_an_instability() {
    // Peak overlap v_rel sqrt(m_eff / kn) ≈ 0.29 mm at 2 × 100 m/s: beyond half the radius.
    // dt_safety 0.3: each disc moves 0.12 R per step, under the per-step limit.
    match collide(100.0, 0.3) {
        Err(Error::Instability { body, cause, .. }) => {
            assert_eq!(body, "discs 0 and 1");
            assert!(cause.contains("overlap"), "{cause}");
        }
        other => panic!("expected an instability, got {other:?}"),
    }
}

#[test]
fn a_disc_crossing_a_quarter_radius_in_one_step_is_an_instability() {
    // At dt_safety 0.8 the pair has one contact, dt ≈ 1.65 µs, and 100 m/s is 0.33 R per step.
    match collide(100.0, 0.8) {
        Err(Error::Instability { body, cause, .. }) => {
            assert!(body == "disc 0" || body == "disc 1", "{body}");
            assert!(cause.contains("one step"), "{cause}");
        }
        other => panic!("expected an instability, got {other:?}"),
    }
}

#[test]
fn the_advice_names_the_setting_that_sets_the_time_step() {
    // The step above (1.65 µs), fixed: dt_safety no longer applies, so it must not be advised.
    match collide_at(100.0, 0.8, Some(1.65e-6)) {
        Err(Error::Instability { cause, .. }) => {
            assert!(
                cause.contains("numerics.dt_s") && !cause.contains("lower numerics.dt_safety"),
                "{cause}"
            );
        }
        other => panic!("expected an instability, got {other:?}"),
    }
    match collide(100.0, 0.8) {
        Err(Error::Instability { cause, .. }) => {
            assert!(cause.contains("numerics.dt_safety"), "{cause}")
        }
        other => panic!("expected an instability, got {other:?}"),
    }
}

#[test]
fn a_gentle_impact_is_not_an_instability() {
    assert!(collide(0.1, 0.8).is_ok());
}
