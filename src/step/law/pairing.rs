//! Contact pairing: the one place that turns a pair's kind and its bodies into a contact
//! record's properties (stiffness, friction, dashpots, rolling, the bond it is born with). A
//! neighbour refresh, genesis's rebuild of the records and a stage's change of friction all
//! come here, so a contact's properties are written by one function whichever made it.

use super::contact_bond::strengths;
use super::{linear, rolling, viscous};
use crate::params::ContactLaw;
use crate::world::World;
use crate::world::contacts::{Contact, DiscId, Pair};
use crate::world::discs::{Disc, DiscSet};
use crate::world::walls::Wall;

/// Contact properties that depend on the pair's kind, beside the law's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairKinds {
    /// Grain–grain friction.
    pub grain_friction: f64,
    /// Grain–membrane friction.
    pub membrane_friction: f64,
    /// Grain–membrane normal dashpot, fraction of critical damping.
    pub membrane_damping: f64,
}

/// The bodies of one contact, by the kind of pair they make.
#[derive(Debug, Clone, Copy)]
pub enum Bodies<'a> {
    /// Two grains, `pair` numbering them: the full law, sub-models and bonds included.
    Grains(Pair, &'a Disc, &'a Disc),
    /// A grain and a membrane disc: the grains' springs, the membrane's friction and normal
    /// dashpot, free rolling, never born bonded.
    GrainMembrane(&'a Disc, &'a Disc),
    /// A wall and a grain: `L = R` in the deformability method, the wall's friction, free
    /// rolling.
    WallGrain(&'a Wall, &'a Disc),
}

impl<'a> Bodies<'a> {
    /// The discs `a`, `b` of `pair` in `set`, by its kind; `None` for two membrane discs,
    /// which meet through their links only.
    pub fn discs(set: &DiscSet, pair: Pair, a: &'a Disc, b: &'a Disc) -> Option<Self> {
        match (set.is_grain(pair.i.index()), set.is_grain(pair.j.index())) {
            (true, true) => Some(Bodies::Grains(pair, a, b)),
            (false, false) => None,
            _ => Some(Bodies::GrainMembrane(a, b)),
        }
    }
}

/// The friction coefficient of a pair: the one function that sets a contact's friction.
pub fn friction(kinds: &PairKinds, bodies: &Bodies) -> f64 {
    match bodies {
        Bodies::Grains(..) => kinds.grain_friction,
        Bodies::GrainMembrane(..) => kinds.membrane_friction,
        Bodies::WallGrain(wall, _) => wall.friction,
    }
}

/// A fresh record for `bodies`: without history, unbonded, or
/// [`Bond::Ready`](crate::world::contacts::Bond::Ready) for a grain
/// pair when the law bonds new contacts; dashpots from the pair's reduced mass (SPEC §2).
pub fn contact(law: &ContactLaw, kinds: &PairKinds, bodies: Bodies) -> Contact {
    let mu = friction(kinds, &bodies);
    let (ra, rb, mass) = match bodies {
        Bodies::Grains(_, a, b) | Bodies::GrainMembrane(a, b) => (
            a.radius,
            Some(b.radius),
            a.mass * b.mass / (a.mass + b.mass),
        ),
        Bodies::WallGrain(_, disc) => (disc.radius, None, disc.mass),
    };
    let (kn, ks) = linear::stiffness(&law.stiffness, ra, rb);
    let dashpot = |ratio: f64, k: f64| viscous::coefficient(ratio, mass, k);
    let cn = match bodies {
        Bodies::GrainMembrane(..) => dashpot(kinds.membrane_damping, kn),
        _ => dashpot(law.viscous_normal, kn) + mass * law.normal_gamma,
    };
    let mut c = Contact::new(kn, ks, mu, cn, dashpot(law.viscous_shear, ks));
    if let Bodies::Grains(pair, a, b) = bodies {
        if let Some(r) = &law.rolling {
            c.kr = rolling::stiffness(r, ks, a.radius, b.radius);
            c.roll_arm = rolling::arm(r, a.radius, b.radius);
        }
        if law.bond_new_contacts {
            c.bond = strengths(law, pair, a.radius, b.radius).ready();
        }
    }
    c
}

/// Sets every record's friction from its pair's kind, as [`contact`] sets a new record's:
/// for a change of `kinds` or of the walls' friction between stages.
pub fn set_friction(world: &mut World, kinds: &PairKinds) {
    let set = &world.discs;
    for (p, c) in world.contacts.iter_mut() {
        let (a, b) = (&set.discs[p.i.index()], &set.discs[p.j.index()]);
        if let Some(bodies) = Bodies::discs(set, p, a, b) {
            c.mu = friction(kinds, &bodies);
        }
    }
    let walls = &world.walls.walls;
    for (p, c) in world.wall_contacts.iter_mut() {
        let bodies = Bodies::WallGrain(&walls[p.i.index()], &set.discs[p.j.index()]);
        c.mu = friction(kinds, &bodies);
    }
}

/// Remakes every record's properties with the discs as they are (their radii and masses),
/// keeping the history: [`rebuild`] at the current radii, to put a stage's law on them.
pub fn restamp(world: &mut World, law: &ContactLaw, kinds: &PairKinds) {
    let radii: Vec<f64> = world.discs.discs.iter().map(|d| d.radius).collect();
    rebuild(world, law, kinds, &radii);
}

/// Remakes every record's properties with the discs at `radii` (one per disc) and their
/// current masses, keeping the history (forces, moment, bond): when a record is made depends
/// on the skin, so records made before and after a change of the radii must be made alike.
pub fn rebuild(world: &mut World, law: &ContactLaw, kinds: &PairKinds, radii: &[f64]) {
    let set = &world.discs;
    let sized = |k: DiscId| Disc {
        radius: radii[k.index()],
        ..set.discs[k.index()]
    };
    let keep_history = |c: &mut Contact, fresh: Contact| {
        *c = Contact {
            force_n: c.force_n,
            force_s: c.force_s,
            bond: c.bond,
            moment: c.moment,
            ..fresh
        }
    };
    for (p, c) in world.contacts.iter_mut() {
        let (a, b) = (sized(p.i), sized(p.j));
        if let Some(bodies) = Bodies::discs(set, p, &a, &b) {
            keep_history(c, contact(law, kinds, bodies));
        }
    }
    let walls = &world.walls.walls;
    for (p, c) in world.wall_contacts.iter_mut() {
        let disc = sized(p.j);
        keep_history(
            c,
            contact(law, kinds, Bodies::WallGrain(&walls[p.i.index()], &disc)),
        );
    }
}
