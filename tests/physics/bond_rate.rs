//! Bond installation (SPEC §2, Eq. 6) and the neighbour lists it relies on, against brute force.

use crate::common;
use loess_dem::params::BondingParams;
use loess_dem::specimen::bonds;
use loess_dem::world::World;
use loess_dem::world::contacts::Bond;

/// Grain pairs with a surface gap below `gap`, by checking every pair.
fn brute_force_pairs(world: &World, gap: f64) -> Vec<(u32, u32)> {
    let g = world.discs.grains();
    let mut pairs = Vec::new();
    for i in 0..g.len() {
        for j in i + 1..g.len() {
            if (g[j].pos - g[i].pos).norm() - g[i].radius - g[j].radius < gap {
                pairs.push((i as u32, j as u32));
            }
        }
    }
    pairs
}

#[test]
fn installed_bond_rate_is_exact_for_every_target() {
    let params = common::params(&common::small_scene());
    let (world, report) = common::prepare(&params);
    let gap = params.bonding.gap_ratio * world.discs.mean_grain_radius();
    let expected = brute_force_pairs(&world, gap);
    assert_eq!(
        report.bonds.contacts_at_bonding,
        expected.len(),
        "candidate contacts"
    );
    assert!(
        expected.len() > world.discs.grains,
        "a bonded skeleton needs Z > 2"
    );
    for k in 0..=5 {
        let rate = 0.2 * k as f64;
        let mut w = world.clone();
        w.contacts.iter_mut().for_each(|(_, c)| c.bond = Bond::None);
        let bonding = BondingParams {
            rate,
            ..params.bonding
        };
        let counts = bonds::install(&mut w, &params.law, &bonding, gap);
        let n_c = counts.contacts_at_bonding as f64;
        let achieved = counts.installed as f64 / n_c;
        assert!(
            (achieved - rate).abs() <= 1.0 / n_c,
            "BR {rate}: achieved {achieved}"
        );
        let bonded: Vec<(u32, u32)> = w
            .contacts
            .iter()
            .filter(|(_, c)| c.is_bonded())
            .map(|(p, _)| (p.i.0, p.j.0))
            .collect();
        assert_eq!(bonded.len(), counts.installed);
        assert!(
            bonded.iter().all(|p| expected.binary_search(p).is_ok()),
            "only candidate pairs are bonded"
        );
    }
}

#[test]
fn verlet_list_holds_every_pair_within_the_skin() {
    let params = common::params(&common::small_scene());
    let (world, _) = common::prepare(&params);
    let skin = params.numerics.skin_ratio * world.discs.mean_grain_radius();
    let listed: Vec<(u32, u32)> = world.contacts.iter().map(|(p, _)| (p.i.0, p.j.0)).collect();
    assert!(
        listed.windows(2).all(|w| w[0] < w[1]),
        "the table is sorted and unique"
    );
    for p in brute_force_pairs(&world, skin) {
        assert!(
            listed.binary_search(&p).is_ok(),
            "pair {p:?} within the skin is missing"
        );
    }
}
