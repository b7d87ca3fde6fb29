//! Two discs colliding head-on through the full step pipeline, against the analytic
//! linear-spring collision: half a period `π sqrt(m_eff / kn)` in contact, peak overlap
//! `v sqrt(m_eff / kn)`, and (undamped) the same speed after as before.

use crate::common;
use loess_dem::protocol::step_params;
use loess_dem::step::StepPipeline;

#[test]
fn undamped_head_on_collision_matches_the_closed_form() {
    let mut scene = common::small_scene();
    scene.contact.damping.local = 0.0;
    // dt = 0.1 sqrt(m/kn): about 22 steps in contact, so the O(dt²) error is a few 1e-3.
    scene.numerics.dt_safety = 0.1;
    let params = common::params(&scene);
    let (r, v) = (0.5e-3, 0.05);
    let mut world = common::head_on_pair(r, v);
    let a = world.discs.discs[0];
    let sp = step_params(&params, r);
    let mut pipeline = StepPipeline::new();
    let kn = match params.law.stiffness {
        loess_dem::params::StiffnessModel::Deformability { emod, .. } => emod, // equal discs: Emod·t
        _ => unreachable!(),
    };
    let m_eff = 0.5 * a.mass;
    let (mut max_overlap, mut contact_time) = (0.0f64, 0.0);
    for _ in 0..200_000 {
        pipeline.step(&mut world, &sp).unwrap();
        let d = &world.discs.discs;
        let overlap = 2.0 * r - (d[1].pos - d[0].pos).norm();
        if overlap > 0.0 {
            contact_time += world.clock.dt;
            max_overlap = max_overlap.max(overlap);
        } else if max_overlap > 0.0 {
            break;
        }
    }
    let d = &world.discs.discs;
    let expected_overlap = 2.0 * v * (m_eff / kn).sqrt();
    let expected_time = std::f64::consts::PI * (m_eff / kn).sqrt();
    let energy = 0.5 * a.mass * (d[0].vel.norm_squared() + d[1].vel.norm_squared());
    let initial = a.mass * v * v;
    let err = |x: f64, y: f64| (x - y).abs() / y;
    // Overlap: sampled once a step, so within (ωΔt)²/8 ≈ 0.3 % of the peak, plus O(dt²).
    assert!(
        err(max_overlap, expected_overlap) < 0.01,
        "{max_overlap} vs {expected_overlap}"
    );
    // Contact time: counted in whole steps, ±1 of about 22.
    assert!(
        err(contact_time, expected_time) < 0.06,
        "{contact_time} vs {expected_time}"
    );
    // Elastic: the speeds come back reversed; central differences keep the energy to O(dt²).
    assert!(
        err(-d[0].vel.x, v) < 5e-3 && err(d[1].vel.x, v) < 5e-3,
        "{:?}",
        (d[0].vel, d[1].vel)
    );
    assert!(err(energy, initial) < 1e-3, "energy {energy} vs {initial}");
}

#[test]
fn normal_dashpot_gives_the_linear_restitution_coefficient() {
    let beta = 0.3;
    let mut scene = common::small_scene();
    scene.contact.damping.local = 0.0;
    scene.contact.damping.viscous_normal = beta;
    scene.numerics.dt_safety = 0.1;
    let params = common::params(&scene);
    let (r, v) = (0.5e-3, 0.05);
    let mut world = common::head_on_pair(r, v);
    let sp = step_params(&params, r);
    let mut pipeline = StepPipeline::new();
    let mut touched = false;
    for _ in 0..200_000 {
        pipeline.step(&mut world, &sp).unwrap();
        let d = &world.discs.discs;
        let gap = (d[1].pos - d[0].pos).norm() - 2.0 * r;
        touched |= gap < 0.0;
        if touched && gap > 1e-7 {
            break;
        }
    }
    let d = &world.discs.discs;
    let e = (d[1].vel.x - d[0].vel.x) / (2.0 * v);
    // Reference: the spring–dashpot ODE δ'' = −ω²δ − 2βωδ' integrated finely, the contact ending
    // when the force would pull (F = 0) as the law has it. That gives e ≈ 0.451 for β = 0.3,
    // above the linear theory's exp(−πβ/sqrt(1−β²)) = 0.372, which lets the dashpot pull.
    let (mut x, mut xv, h) = (0.0f64, 1.0f64, 1e-5);
    while !(x > 0.0 && x + 2.0 * beta * xv < 0.0) {
        xv -= (x + 2.0 * beta * xv) * h;
        x += xv * h;
    }
    // ~22 steps per contact: a 2 % discretisation allowance.
    assert!(
        (e - xv.abs()).abs() < 0.02 * xv.abs(),
        "e = {e}, reference {}",
        xv.abs()
    );
}
