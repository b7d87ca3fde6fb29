//! The bond options of the floors issue, each against its formula on two discs: PFC's
//! absolute install (a bond across a gap starts in tension `kn g`) and bonds born on the
//! contacts that form during a test.

use crate::common;
use loess_dem::params::{BondingParams, StiffnessModel};
use loess_dem::protocol::{step_params, test_step_params};
use loess_dem::specimen::bonds;
use loess_dem::step::StepPipeline;
use loess_dem::world::World;
use loess_dem::world::contacts::Bond;

const R: f64 = 0.5e-3;
/// The head-on pair's gap [m] (`common::head_on_pair`).
const GAP: f64 = 1.0e-6;

/// kn of two equal discs by the deformability method: Emod · t.
fn kn(params: &loess_dem::params::Params) -> f64 {
    match params.law.stiffness {
        StiffnessModel::Deformability { emod, .. } => emod,
        StiffnessModel::Direct { .. } => unreachable!("the small scene is deformable"),
    }
}

/// The normal force of the pair's one contact after one step.
fn force_after_one_step(world: &mut World, params: &loess_dem::params::Params) -> f64 {
    let sp = step_params(params, R);
    StepPipeline::new().step(world, &sp).expect("the step runs");
    let (_, c) = world.contacts.iter().next().expect("the pair is listed");
    c.force_n
}

#[test]
fn an_absolute_bond_across_a_gap_starts_in_tension_kn_g_and_an_incremental_one_at_rest() {
    let params = common::params(&common::small_scene());
    for absolute in [false, true] {
        let mut world = common::head_on_pair(R, 0.0);
        let sp = step_params(&params, R);
        let bonding = BondingParams {
            rate: 1.0,
            absolute,
            ..params.bonding
        };
        // A bonding gap of 10 µm takes the pair, 1 µm apart.
        StepPipeline::new().refresh(&mut world, &sp, 10.0 * GAP);
        let counts = bonds::install(&mut world, &params.law, &bonding, 10.0 * GAP);
        assert_eq!((counts.installed, counts.spanning_gap), (1, 1));
        let force = force_after_one_step(&mut world, &params);
        let expected = if absolute { -kn(&params) * GAP } else { 0.0 };
        // The discs have not moved when the forces are taken: the law's own product.
        assert!(
            (force - expected).abs() <= 1e-9 * kn(&params) * GAP,
            "absolute {absolute}: force {force} N, expected {expected} N"
        );
    }
}

/// The extreme normal forces of the head-on pair closing at `v` each, undamped, over
/// `steps`, with contacts that form born bonded or not; and the world after.
fn collide(born_bonded: bool, v: f64, steps: usize) -> (f64, f64, World) {
    let mut scene = common::small_scene();
    scene.contact.damping.local = 0.0;
    scene.numerics.dt_safety = 0.1;
    scene.contact.bond.bond_new_contacts = born_bonded;
    let params = common::params(&scene);
    let mut world = common::head_on_pair(R, v);
    let sp = test_step_params(&params, R);
    let mut pipeline = StepPipeline::new();
    let (mut most, mut least) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        pipeline.step(&mut world, &sp).expect("the step runs");
        if let Some((_, c)) = world.contacts.iter().next() {
            most = most.max(c.force_n);
            least = least.min(c.force_n);
        }
    }
    (most, least, world)
}

#[test]
fn a_contact_born_bonded_holds_the_pair_in_tension_as_hard_as_it_pushed() {
    let v = 0.05;
    let params = common::params(&common::small_scene());
    let m_eff = 0.5 * common::head_on_pair(R, v).discs.discs[0].mass;
    // Peak compression of the linear collision: kn · 2v sqrt(m_eff / kn).
    let peak = 2.0 * v * (m_eff * kn(&params)).sqrt();
    // Enough steps for the approach over 1 µm (1e-5 s) and two periods in contact.
    let period = 2.0 * std::f64::consts::PI * (m_eff / kn(&params)).sqrt();
    let dt = 0.1 * (common::head_on_pair(R, v).discs.discs[0].mass / kn(&params)).sqrt();
    let steps = ((GAP / (2.0 * v) + 2.0 * period) / dt) as usize;
    let (most, least, world) = collide(true, v, steps);
    // Born at zero overlap, the bond is a spring about touching: the pair oscillates through
    // it, as far into tension as into compression. 1 %: the overlap is sampled once a step,
    // about 22 steps per half period ((ωΔt)²/8 ≈ 0.3 %), plus the O(dt²) energy error.
    assert!(
        (most / peak - 1.0).abs() < 0.01,
        "compression {most} vs {peak}"
    );
    assert!(
        (-least / peak - 1.0).abs() < 0.01,
        "tension {least} vs {peak}"
    );
    assert_eq!(world.bonds.formed, 1, "one bond born");
    assert_eq!(world.bonds.intact(), 1, "and it holds (strengths 2 MPa)");
    // Without the option the same pair bounces apart: no tension, nothing born.
    let (most_plain, least_plain, plain) = collide(false, v, steps);
    assert!((most_plain / peak - 1.0).abs() < 0.01);
    assert_eq!(least_plain, 0.0);
    assert_eq!(plain.bonds.formed, 0);
}

#[test]
fn installation_readies_every_listed_pair_beyond_the_bonding_gap_and_no_candidate() {
    let params = common::params(&common::small_scene());
    let (world, _) = common::prepare(&params);
    let gap = params.bonding.gap_ratio * world.discs.mean_grain_radius();
    let mut w = world.clone();
    w.contacts.iter_mut().for_each(|(_, c)| c.bond = Bond::None);
    let bonding = BondingParams {
        rate: 0.5,
        new_contacts: true,
        ..params.bonding
    };
    let counts = bonds::install(&mut w, &params.law, &bonding, gap);
    let surface_gap = |p: loess_dem::world::contacts::Pair| {
        let (a, b) = (&w.discs.discs[p.i.index()], &w.discs.discs[p.j.index()]);
        (b.pos - a.pos).norm() - a.radius - b.radius
    };
    let (mut ready, mut bonded, mut deleted) = (0, 0, 0);
    for (p, c) in w.contacts.iter() {
        let candidate = surface_gap(p) < gap;
        match c.bond {
            Bond::Ready { .. } => {
                assert!(!candidate, "a candidate is bonded or deleted, never ready");
                ready += 1;
            }
            Bond::Intact { .. } => bonded += 1,
            Bond::None => {
                assert!(candidate, "a pair beyond the gap is ready");
                deleted += 1;
            }
            Bond::Broken { .. } => unreachable!("nothing has broken"),
        }
    }
    assert!(
        ready > 0,
        "the Verlet list holds pairs beyond the bonding gap"
    );
    assert_eq!(bonded, counts.installed);
    assert_eq!(bonded + deleted, counts.contacts_at_bonding);
}
