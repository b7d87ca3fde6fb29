//! Bond installation at an exact bond rate (SPEC §2, Eq. 6): bond every candidate contact,
//! then delete at random down to `round(BR · N_c)`.

use crate::params::ContactLaw;
use crate::step::law::linear::bond_area;
use crate::world::World;
use crate::world::contacts::{Bond, BondCounts};
use rand::seq::SliceRandom;

/// Bonds `round(rate · N_c)` of the grain–grain pairs whose surface gap is below `gap` \[m\]
/// (the contacts at the end of genesis), chosen uniformly with the world's random stream,
/// each stress-free as it stands; unbonded contacts keep their force. The world's contact
/// table must already hold every pair within `gap`. Returns the bond counts.
pub fn install(world: &mut World, law: &ContactLaw, rate: f64, gap: f64) -> BondCounts {
    let discs = &world.discs;
    let (pairs, contacts) = world.contacts.records_mut();
    let mut candidates: Vec<(usize, f64)> = pairs
        .iter()
        .enumerate()
        .filter(|(_, p)| discs.is_grain(p.i.index()) && discs.is_grain(p.j.index()))
        .map(|(k, p)| {
            let (a, b) = (&discs.discs[p.i.index()], &discs.discs[p.j.index()]);
            (k, (b.pos - a.pos).norm() - a.radius - b.radius)
        })
        .filter(|&(_, g)| g < gap)
        .collect();
    let target = (rate * candidates.len() as f64).round() as usize;
    candidates.shuffle(&mut world.rng);
    let mut counts = BondCounts {
        contacts_at_bonding: candidates.len(),
        ..BondCounts::default()
    };
    for &(k, g) in &candidates[..target] {
        let (p, c) = (pairs[k], &mut contacts[k]);
        let area = bond_area(
            discs.discs[p.i.index()].radius,
            discs.discs[p.j.index()].radius,
        );
        // Stress-free at installation: its reference is the pair's gap (or overlap, g < 0)
        // now, and its forces start from zero (SPEC §2).
        c.bond = Bond::Intact {
            gap0: g,
            tension: law.cb_tens * area,
            shear: law.cb_shears * area,
        };
        c.force_n = 0.0;
        c.force_s = 0.0;
        counts.installed += 1;
        if g > 0.0 {
            counts.spanning_gap += 1;
        }
    }
    world.bonds = counts;
    counts
}
