//! Energy of an undamped bonded lattice vibrating elastically: central differences are
//! symplectic, so the total energy oscillates but does not drift; with damping it only falls.

use crate::common;
use crate::common::energy;
use loess_dem::math::Vector;
use loess_dem::protocol::step_params;
use loess_dem::step::{StepPipeline, law::linear};
use loess_dem::world::World;
use loess_dem::world::contacts::Bond;
use loess_dem::world::discs::{Disc, DiscSet};
use loess_dem::world::walls::WallSet;
use rand::{Rng, SeedableRng};

/// A 10 × 10 hexagonal lattice of touching discs, every neighbour pair bonded (unbreakable),
/// with small random velocities, in a box far from every disc.
fn lattice(local_damping: f64) -> (World, StepPipeline, loess_dem::step::StepParams) {
    let mut scene = common::small_scene();
    scene.contact.damping.local = local_damping;
    let params = common::params(&scene);
    let r = 0.5e-3;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut discs = Vec::new();
    for row in 0..10 {
        for col in 0..10 {
            let x = 5e-3 + (2 * col + row % 2) as f64 * r;
            let y = 5e-3 + row as f64 * r * 3f64.sqrt();
            let mut d = Disc::new(Vector::new(x, y), r, 2716.0);
            d.vel = Vector::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * 1e-3;
            discs.push(d);
        }
    }
    // No net momentum nor angular momentum: internal forces cannot take the energy of a rigid
    // motion out, damped or not.
    let n = discs.len() as f64;
    let mean = discs.iter().map(|d| d.vel).sum::<Vector>() / n;
    let centre = discs.iter().map(|d| d.pos).sum::<Vector>() / n;
    discs.iter_mut().for_each(|d| d.vel -= mean);
    let spin: f64 = discs
        .iter()
        .map(|d| loess_dem::math::cross(d.pos - centre, d.vel))
        .sum();
    let inertia: f64 = discs.iter().map(|d| (d.pos - centre).norm_squared()).sum();
    let omega = spin / inertia;
    discs
        .iter_mut()
        .for_each(|d| d.vel -= loess_dem::math::perp(d.pos - centre) * omega);
    let mut world = World::new(
        DiscSet::from_grains(discs),
        WallSet::rigid_box(Vector::new(40e-3, 40e-3), 2e-3),
        rand_chacha::ChaCha8Rng::seed_from_u64(1),
    );
    let sp = step_params(&params, r);
    let mut pipeline = StepPipeline::new();
    pipeline.refresh(&mut world, &sp, 1e-9);
    for (_, c) in world.contacts.iter_mut() {
        let area = linear::bond_area(r, r);
        c.bond = Bond::Intact {
            gap0: 0.0,
            tension: 1e12 * area,
            shear: 1e12 * area,
            friction: 0.0,
        };
    }
    (world, pipeline, sp)
}

/// Total energy each step of the lattice ([`energy::series`]).
fn energies(local_damping: f64, steps: usize) -> Vec<f64> {
    let (mut world, mut pipeline, sp) = lattice(local_damping);
    assert!(
        world.contacts.len() > 250,
        "the lattice is bonded: {}",
        world.contacts.len()
    );
    energy::series(&mut world, &mut pipeline, &sp, steps)
}

#[test]
fn undamped_bonded_lattice_conserves_energy() {
    let drift = energy::drift(&energies(0.0, 100_000), 5_000);
    eprintln!("energy drift over 1e5 steps: {drift:.2e}");
    assert!(drift < 1e-4, "relative drift {drift:e}");
}

#[test]
fn damped_lattice_only_loses_energy() {
    let windows = energy::window_means(&energies(0.7, 20_000), 1_000);
    // Non-increasing, up to round-off in the last digits.
    assert!(
        windows.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)),
        "{windows:?}"
    );
    // The motion dies out; what is left is the self-stress the incremental shear springs lock
    // in, so the energy settles rather than vanishing.
    assert!(windows.last().unwrap() < &windows[0]);
}
