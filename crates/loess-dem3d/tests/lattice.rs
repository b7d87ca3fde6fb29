//! A simple cubic lattice of bonded spheres between rigid walls, stepped by the 3D engine:
//! its modulus against the closed form, its energy without damping, and its state for any
//! thread count.

// The 3D library, under the name the shared test code uses.
extern crate loess_dem3d as loess_dem;

#[path = "../../../tests/common/energy.rs"]
mod energy;

use loess_dem3d::math::Vector;
use loess_dem3d::params::{BondingParams, ContactLaw, ServoParams, StiffnessModel};
use loess_dem3d::specimen::bonds;
use loess_dem3d::step::law::pairing::PairKinds;
use loess_dem3d::step::{StepParams, StepPipeline};
use loess_dem3d::world::discs::DiscSet;
use loess_dem3d::world::walls::WallSet;
use loess_dem3d::world::{PlatenDrive, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const EMOD: f64 = 1.0e8; // Pa
const R: f64 = 0.5e-3;

fn law() -> ContactLaw {
    let stiffness = StiffnessModel::Deformability {
        emod: EMOD,
        kratio: 2.0,
    };
    ContactLaw::linear_contact_bond(stiffness, 0.5, 1e12, 1e12)
}

fn step_params(local_damping: f64) -> StepParams {
    StepParams {
        law: law(),
        kinds: PairKinds {
            grain_friction: 0.5,
            membrane_friction: 0.0,
            membrane_damping: 0.0,
        },
        servo: ServoParams {
            gain: 0.5,
            max_velocity: 1.0,
        },
        dt_safety: 0.5,
        fixed_dt: None,
        skin: 0.1 * R,
        max_overlap_ratio: 0.5,
        rotation: true,
        local_damping,
    }
}

/// `n³` touching spheres on a cubic grid of spacing `2R`, `margin` \[m\] from the walls of
/// their box on every side, every sphere–sphere pair bonded (unbreakable); each sphere given
/// a random velocity of size up to `jiggle` [m/s], the rigid motion taken away.
fn lattice(n: usize, jiggle: f64, margin: f64, sp: &StepParams) -> (World, StepPipeline) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut set = DiscSet::lattice(n, R, 2716.0, Vector::repeat(margin));
    let discs = &mut set.discs;
    for d in discs.iter_mut() {
        let mut random = || rng.random::<f64>() - 0.5;
        d.vel = Vector::new(random(), random(), random()) * jiggle;
    }
    // No net momentum nor angular momentum, as in 2D (tests/physics/energy.rs): internal
    // forces cannot take the energy of a rigid motion out, damped or not.
    let mean = discs.iter().map(|d| d.vel).sum::<Vector>() / discs.len() as f64;
    let centre = discs.iter().map(|d| d.pos).sum::<Vector>() / discs.len() as f64;
    discs.iter_mut().for_each(|d| d.vel -= mean);
    let momentum: Vector = discs.iter().map(|d| (d.pos - centre).cross(&d.vel)).sum();
    let inertia: nalgebra::Matrix3<f64> = discs
        .iter()
        .map(|d| {
            let r = d.pos - centre;
            nalgebra::Matrix3::identity() * r.norm_squared() - r * r.transpose()
        })
        .sum();
    if let Some(spin) = inertia.try_inverse().map(|i| i * momentum) {
        discs
            .iter_mut()
            .for_each(|d| d.vel -= spin.cross(&(d.pos - centre)));
    }
    let side = 2.0 * R * n as f64 + 2.0 * margin;
    let mut world = World::new(
        set,
        WallSet::rigid_box(Vector::repeat(side), 2.0 * R),
        ChaCha8Rng::seed_from_u64(1),
    );
    let mut pipeline = StepPipeline::new();
    pipeline.refresh(&mut world, sp, sp.skin);
    // Every touching pair, stress-free as it stands.
    let all = BondingParams {
        rate: 1.0,
        gap_ratio: 0.0,
        absolute: false,
        new_contacts: false,
    };
    bonds::install(&mut world, &sp.law, &all, 1e-3 * R);
    (world, pipeline)
}

#[test]
fn bonded_cubic_lattice_has_the_modulus_of_its_columns() {
    // Each column of n spheres is n − 1 grain springs kn = Emod π R² / 2R and two wall
    // springs of twice that in series, over a section (2R)² and a height 2Rn: E = Emod π / 4,
    // whatever n. The lateral neighbours move together, so no shear spring takes part.
    let expected = EMOD * PI / 4.0;
    let sp = step_params(0.7);
    let (mut world, mut pipeline) = lattice(4, 0.0, 0.0, &sp);
    assert_eq!(
        world.contacts.iter().filter(|(_, c)| c.is_bonded()).count(),
        3 * 4 * 4 * 3
    );
    let h0 = world.height();
    // Strain 1e-4 over about 20,000 steps: the wave crosses the lattice in ~25 steps.
    world.control.platens = PlatenDrive::Velocity {
        speed: 2.5e-5,
        top_only: false,
    };
    let mut curve = Vec::new();
    while (h0 - world.height()) / h0 < 1e-4 {
        pipeline.step(&mut world, &sp).unwrap();
        curve.push(((h0 - world.height()) / h0, world.axial_stress()));
    }
    let at = |strain: f64| curve.iter().find(|(e, _)| *e >= strain).unwrap();
    let ((e1, s1), (e2, s2)) = (at(3e-5), at(9e-5));
    let modulus = (s2 - s1) / (e2 - e1);
    eprintln!(
        "{} steps; E {modulus:.6e} Pa against {expected:.6e}",
        curve.len()
    );
    assert!(
        (modulus - expected).abs() < 0.01 * expected,
        "E {modulus:e} against {expected:e}"
    );
    // Nothing pushes the lateral walls: the lattice does not bulge (Poisson's ratio 0).
    assert!(
        world.lateral_stress().abs() < 1e-6 * s2,
        "{}",
        world.lateral_stress()
    );
}

/// Total energy each step of a jiggled lattice ([`energy::series`]).
fn energies(local_damping: f64, steps: usize) -> Vec<f64> {
    let sp = step_params(local_damping);
    // The walls stand off: a contact that closes and opens within a few steps, as a vibrating
    // sphere's on a wall does, gains energy under central differences (the force starts a
    // little late and stops a little late).
    let (mut world, mut pipeline) = lattice(5, 1e-3, 5e-3, &sp);
    energy::series(&mut world, &mut pipeline, &sp, steps)
}

#[test]
fn undamped_bonded_lattice_conserves_energy() {
    // Central differences are symplectic: the energy oscillates but does not drift, in 3D as
    // in 2D (tests/physics/energy.rs, the same bound), the shear springs turning with their
    // contacts included.
    let drift = energy::drift(&energies(0.0, 100_000), 5_000);
    eprintln!("energy drift over 1e5 steps: {drift:.2e}");
    assert!(drift < 1e-4, "relative drift {drift:e}");
}

#[test]
fn damped_lattice_only_loses_energy() {
    let windows = energy::window_means(&energies(0.7, 20_000), 1_000);
    // Non-increasing, to within the undamped scheme's own error: the shear force is carried
    // with its contact frame to first order in the frame's turn, so energy is kept to second
    // order in it, not to round-off; the test above bounds that drift by 1e-4 over 1e5 steps,
    // 1e-6 of the energy per window. (Once the motion has died, the energy left is the
    // self-stress the incremental shear springs lock in, flat to 2e-9 of itself.)
    let slack = 1e-6 * windows[0];
    assert!(
        windows.windows(2).all(|w| w[1] <= w[0] + slack),
        "{windows:?}"
    );
    assert!(windows.last().unwrap() < &(0.5 * windows[0]), "{windows:?}");
}

#[test]
fn the_step_is_the_same_for_any_thread_count() {
    // 1,000 spheres and about 2,700 bonded pairs, 488 of the spheres on the walls: above a
    // chunk, so two threads split the disc pass, the wall pass and the integration.
    let sp = step_params(0.7);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut world, mut pipeline) = lattice(10, 1e-2, 0.0, &sp);
            world.control.platens = PlatenDrive::Velocity {
                speed: 1e-3,
                top_only: false,
            };
            for _ in 0..300 {
                pipeline.step(&mut world, &sp).unwrap();
            }
            world
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one.contacts.len() > 2 * 512 && one.wall_contacts.len() > 512);
    assert_eq!(one.discs, two.discs);
    assert_eq!(one.contacts.contacts(), two.contacts.contacts());
    assert_eq!(one.wall_contacts.contacts(), two.wall_contacts.contacts());
    let loads = |w: &World| w.walls.walls.iter().map(|w| w.force).collect::<Vec<_>>();
    assert_eq!(loads(&one), loads(&two));
}
