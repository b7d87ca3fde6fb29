//! Bond installation at an exact bond rate (SPEC §2, Eq. 6): bond every candidate contact,
//! then delete at random down to `round(BR · N_c)`.

use crate::params::{BondingParams, ContactLaw};
use crate::step::law::contact_bond::strengths;
use crate::world::World;
use crate::world::contacts::{BondCounts, Contact, Pair};
use rand::seq::SliceRandom;

/// Bonds `round(rate · N_c)` of the grain–grain pairs whose surface gap is below `gap` \[m\]
/// (the contacts at the end of genesis), chosen uniformly with the world's random stream;
/// each is stress-free as it stands, or, in the absolute mode, referred to zero overlap.
/// Unbonded contacts keep their force. With `new_contacts`, every listed grain pair that is
/// not a candidate gets a [`Bond::Ready`](crate::world::contacts::Bond::Ready): it is born
/// bonded when it touches. The world's contact table must already hold every pair within
/// `gap`. Returns the bond counts.
pub fn install(
    world: &mut World,
    law: &ContactLaw,
    bonding: &BondingParams,
    gap: f64,
) -> BondCounts {
    let discs = &world.discs;
    let (pairs, contacts) = world.contacts.records_mut();
    let grain_pairs = pairs
        .iter()
        .enumerate()
        .filter(|(_, p)| discs.is_grain(p.i.index()) && discs.is_grain(p.j.index()))
        .map(|(k, p)| {
            let (a, b) = (&discs.discs[p.i.index()], &discs.discs[p.j.index()]);
            (k, (b.pos - a.pos).norm() - a.radius - b.radius)
        });
    let (mut candidates, beyond): (Vec<_>, Vec<_>) = grain_pairs.partition(|&(_, g)| g < gap);
    let target = (bonding.rate * candidates.len() as f64).round() as usize;
    candidates.shuffle(&mut world.rng);
    let mut counts = BondCounts {
        contacts_at_bonding: candidates.len(),
        ..BondCounts::default()
    };
    let radii = |k: usize| {
        let p = pairs[k];
        (
            discs.discs[p.i.index()].radius,
            discs.discs[p.j.index()].radius,
        )
    };
    for &(k, g) in &candidates[..target] {
        let (ra, rb) = radii(k);
        bond(&mut contacts[k], law, bonding, pairs[k], ra, rb, g);
        counts.installed += 1;
        if g > 0.0 {
            counts.spanning_gap += 1;
        }
    }
    if bonding.new_contacts {
        for &(k, _) in &beyond {
            let (ra, rb) = radii(k);
            contacts[k].bond = strengths(law, pairs[k], ra, rb).ready();
        }
    }
    world.bonds = counts;
    counts
}

/// Bonds every grain–membrane pair whose surface gap is below `gap` \[m\] (the membrane's
/// `bond_grains`), with the grains' strengths over the pair's `A_c`, stress-free as it stands
/// or, in the absolute mode, referred to zero overlap; the bond rate does not reach them.
/// The contact table must already hold every pair within `gap`. Returns how many it bonded.
pub fn tie_membrane(
    world: &mut World,
    law: &ContactLaw,
    bonding: &BondingParams,
    gap: f64,
) -> usize {
    let discs = &world.discs;
    let (pairs, contacts) = world.contacts.records_mut();
    let mut tied = 0;
    for (p, c) in pairs.iter().zip(contacts.iter_mut()) {
        let (a, b) = (&discs.discs[p.i.index()], &discs.discs[p.j.index()]);
        let g = (b.pos - a.pos).norm() - a.radius - b.radius;
        // Membrane discs are numbered after the grains: a grain–membrane pair has its
        // grain first.
        if discs.is_grain(p.j.index()) || !discs.is_grain(p.i.index()) || g >= gap {
            continue;
        }
        bond(c, law, bonding, *p, a.radius, b.radius, g);
        tied += 1;
    }
    tied
}

/// Bonds contact `c` of `pair` between radii `ra`, `rb` at surface gap `g` \[m\], with its
/// drawn [`strengths`]. Stress-free at installation: its reference is the pair's gap (or
/// overlap, g < 0) now, and its forces start from zero (SPEC §2). In the absolute mode the
/// reference is zero overlap, and the next step gives it the force `kn · overlap`: a tension
/// `kn g` across a gap.
fn bond(
    c: &mut Contact,
    law: &ContactLaw,
    bonding: &BondingParams,
    pair: Pair,
    ra: f64,
    rb: f64,
    g: f64,
) {
    let gap0 = if bonding.absolute { 0.0 } else { g };
    c.bond = strengths(law, pair, ra, rb).intact(gap0);
    c.force_n = 0.0;
    c.force_s = nalgebra::zero();
}
