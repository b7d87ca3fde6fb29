//! The Verlet skin: the refresh test with growing radii, the lever arms of a bond installed
//! across a gap, and results that do not depend on the skin.

use crate::common;
use loess_dem::math::Vector;
use loess_dem::params::{ContactLaw, StiffnessModel};
use loess_dem::step::{geometry, law, neighbours};
use loess_dem::world::contacts::Bond;
use loess_dem::world::discs::Disc;

#[test]
fn motion_and_growth_add_up_against_the_skin() {
    let mut world = common::head_on_pair(0.5e-3, 0.0);
    let skin = 1.0e-4;
    world.verlet.disc_ref = world.discs.discs.iter().map(|d| d.pos).collect();
    world.verlet.radius_ref = world.discs.discs.iter().map(|d| d.radius).collect();
    world.verlet.wall_ref = world.walls.walls.iter().map(|w| w.centre).collect();
    world.verlet.max_disc_move = 0.3 * skin;
    world.verlet.max_growth = 0.1 * skin;
    assert!(
        !neighbours::needs_refresh(&world, skin),
        "2 × 0.4 of the skin is still inside it"
    );
    // Each disc moved 0.3 and grew 0.25 of the skin: a gap can close by 1.1 skins.
    world.verlet.max_growth = 0.25 * skin;
    assert!(neighbours::needs_refresh(&world, skin));
}

#[test]
fn a_pair_bonded_across_a_gap_spinning_rigidly_has_no_shear() {
    let law = ContactLaw::linear_contact_bond(
        StiffnessModel::Deformability {
            emod: 5e8,
            kratio: 3.0,
        },
        0.5,
        1e12,
        1e12,
    );
    let (r, gap, omega) = (0.5e-3, 0.1 * 0.5e-3, 100.0);
    let mut a = Disc::new(Vector::zeros(), r, 2716.0);
    let mut b = Disc::new(Vector::new(2.0 * r + gap, 0.0), r, 2716.0);
    // Rigid rotation about the midpoint: v = ω × (x − centre), every disc spinning at ω.
    let centre = Vector::new(r + 0.5 * gap, 0.0);
    for d in [&mut a, &mut b] {
        let x = d.pos - centre;
        d.vel = Vector::new(-omega * x.y, omega * x.x);
        d.omega = omega;
    }
    let mut c = common::grain_contact(&law, &a, &b);
    c.bond = Bond::Intact {
        gap0: gap,
        tension: 1e9,
        shear: 1e9,
        friction: 0.0,
    };
    let g = geometry::disc_disc(&a, &b);
    assert!(g.sliding.abs() < 1e-12 * omega * r, "sliding {}", g.sliding);
    assert!(
        (g.arm_a + g.arm_b - (2.0 * r + gap)).abs() < 1e-15,
        "the arms span the centres"
    );
    let f = law::evaluate(&mut c, &g, 1e-7, 0);
    assert!(f.shear.abs() < 1e-9, "shear {}", f.shear);
}

/// SPEC §5: the skin only decides how often the lists are refreshed. The time step comes from
/// the current contacts, not from the Verlet pairs; a pair that is not touching adds nothing to
/// a force sum; and genesis remakes its records from the shape radii after every refresh, so
/// no contact property depends on the step the skin let the pair in. Two skins (0.2 and 0.6 of
/// a radius) must then give the same curve to the last bit, genesis and shear alike: any
/// difference at all would be amplified by the packing's chaos into another specimen (before
/// the records were remade, they parted after about 1,300 steps of genesis and gave 805 and
/// 669 kPa).
#[test]
fn two_skins_give_the_same_bits() {
    use loess_dem::job::{self, JobOptions};
    let tmp = tempfile::tempdir().unwrap();
    let run = |skin: f64, sub: &str| {
        let mut scene = common::small_scene();
        scene.protocol.final_strain = 0.004;
        scene.numerics.verlet_skin_ratio = skin;
        let options = JobOptions {
            out_dir: tmp.path().join(sub),
            threads: Some(1),
            ..Default::default()
        };
        let summary = job::run(&scene, std::path::Path::new("<test>"), &options, &()).unwrap();
        let curves = std::fs::read(options.out_dir.join("curves.csv")).unwrap();
        (
            summary.tests[0].strength_kpa,
            summary.tests[0].neighbour_refreshes,
            curves,
        )
    };
    let (narrow, refreshes_narrow, curves_narrow) = run(0.2, "narrow");
    let (wide, refreshes_wide, curves_wide) = run(0.6, "wide");
    assert!(
        refreshes_narrow > refreshes_wide,
        "the wider skin refreshes less often ({refreshes_narrow} against {refreshes_wide})"
    );
    assert_eq!(
        narrow.to_bits(),
        wide.to_bits(),
        "skin 0.2: {narrow} kPa, skin 0.6: {wide} kPa"
    );
    assert!(curves_narrow == curves_wide, "the curves differ");
}
