//! Neighbour search: Rapier's BVH broad phase used as a Verlet list.
//!
//! Discs and walls are parentless Rapier colliders mirrored from the [`World`]. On a refresh
//! (when the skin demands it) their poses are pushed to Rapier, `BroadPhaseBvh::update` reports
//! the pairs whose boxes, loosened by half the skin, overlap, and the pairs closer than the skin
//! are merged into the world's contact tables, history kept
//! ([`ContactTable::merge`](crate::world::contacts::ContactTable::merge)).
//!
//! Rapier's solver and narrow phase are never called: our contact law replaces the solver, and
//! a narrow phase every step would cost about 3 ms on 7,000 discs where the whole force pass
//! costs 0.1–0.2 ms (rapier2d-f64 0.36, one core). What the broad phase needs when driven by
//! hand: a `length_unit` of about a diameter (it fattens every box by 4 % of it, and 1 m would
//! pair every disc with thousands), and its pair events applied as sorted sets (their order
//! shifts as pairs come and go).

use crate::math::to_glam;
use crate::params::ContactLaw;
use crate::step::geometry;
use crate::step::law::pairing::{self, Bodies, PairKinds};
use crate::world::World;
use crate::world::contacts::{DiscId, Pair, WallId};
use rapier::dynamics::{IntegrationParameters, RigidBodySet};
use rapier::geometry::{
    ActiveCollisionTypes, BroadPhaseBvh, BroadPhasePairEvent, ColliderBuilder, ColliderHandle,
    ColliderSet, Cuboid, SharedShape,
};

/// Rapier's mirror of the world's bodies, with the broad phase's current pair set.
pub struct BroadPhase {
    colliders: ColliderSet,
    bodies: RigidBodySet,
    bvh: BroadPhaseBvh,
    handles: Vec<ColliderHandle>,
    radii: Vec<f64>,
    discs: usize,
    walls: usize,
    length_unit: f64,
    events: Vec<BroadPhasePairEvent>,
    /// Collider-index pairs `(a < b)` the broad phase reports, sorted.
    pairs: Vec<(u32, u32)>,
    added: Vec<(u32, u32)>,
    removed: Vec<(u32, u32)>,
}

impl BroadPhase {
    /// Mirrors `world`'s discs and walls; `length_unit` should be about a disc diameter, since
    /// Rapier fattens every box by 4 % of it.
    pub fn new(world: &World, length_unit: f64) -> Self {
        let mut colliders = ColliderSet::new();
        let mut handles = Vec::with_capacity(world.discs.len() + world.walls.walls.len());
        for d in &world.discs.discs {
            let c = ColliderBuilder::ball(d.radius)
                .translation(to_glam(d.pos))
                .active_collision_types(ActiveCollisionTypes::all());
            handles.push(colliders.insert(c));
        }
        for w in &world.walls.walls {
            let c = ColliderBuilder::new(SharedShape::new(Cuboid::new(to_glam(w.half_extents))))
                .translation(to_glam(w.centre))
                .active_collision_types(ActiveCollisionTypes::all());
            handles.push(colliders.insert(c));
        }
        BroadPhase {
            colliders,
            bodies: RigidBodySet::new(),
            bvh: BroadPhaseBvh::new(),
            radii: world.discs.discs.iter().map(|d| d.radius).collect(),
            handles,
            discs: world.discs.len(),
            walls: world.walls.walls.len(),
            length_unit,
            events: Vec::new(),
            pairs: Vec::new(),
            added: Vec::new(),
            removed: Vec::new(),
        }
    }

    /// Whether this mirror still matches the world's bodies.
    pub fn matches(&self, world: &World) -> bool {
        self.discs == world.discs.len() && self.walls == world.walls.walls.len()
    }

    /// Pushes the world's poses to Rapier and updates the pair set for a search range [m].
    fn update(&mut self, world: &World, range: f64) {
        for (k, d) in world.discs.discs.iter().enumerate() {
            let c = &mut self.colliders[self.handles[k]];
            c.set_translation(to_glam(d.pos));
            if self.radii[k] != d.radius {
                c.set_shape(SharedShape::ball(d.radius));
                self.radii[k] = d.radius;
            }
        }
        for (k, w) in world.walls.walls.iter().enumerate() {
            self.colliders[self.handles[self.discs + k]].set_translation(to_glam(w.centre));
        }
        let params = IntegrationParameters {
            length_unit: self.length_unit,
            normalized_prediction_distance: range / self.length_unit,
            ..IntegrationParameters::default()
        };
        self.events.clear();
        self.bvh.update(
            &params,
            &self.colliders,
            &self.bodies,
            &self.handles,
            &[],
            &mut self.events,
        );
        self.added.clear();
        self.removed.clear();
        for e in &self.events {
            match e {
                BroadPhasePairEvent::AddPair(p) => self.added.push(key(p.collider1, p.collider2)),
                BroadPhasePairEvent::DeletePair(p) => {
                    self.removed.push(key(p.collider1, p.collider2))
                }
            }
        }
        // Event order is not deterministic: apply the events as sorted sets.
        self.removed.sort_unstable();
        let removed = &self.removed;
        self.pairs.retain(|p| removed.binary_search(p).is_err());
        self.pairs.extend_from_slice(&self.added);
        self.pairs.sort_unstable();
        self.pairs.dedup();
    }
}

fn key(a: ColliderHandle, b: ColliderHandle) -> (u32, u32) {
    let (a, b) = (a.into_raw_parts().0, b.into_raw_parts().0);
    (a.min(b), a.max(b))
}

/// Refreshes the Verlet lists of `world`: every pair closer than `range` \[m\] plus every pair
/// with an intact bond, history carried over; then resets the skin reference.
pub fn refresh(
    bp: &mut BroadPhase,
    world: &mut World,
    law: &ContactLaw,
    kinds: PairKinds,
    range: f64,
) {
    bp.update(world, range);
    let discs = &world.discs;
    let mut disc_pairs = Vec::with_capacity(world.contacts.len() + 16);
    let mut wall_pairs = Vec::with_capacity(world.wall_contacts.len() + 16);
    for &(a, b) in &bp.pairs {
        let (a, b) = (a as usize, b as usize);
        if b < bp.discs {
            let (da, db) = (&discs.discs[a], &discs.discs[b]);
            let pair = Pair {
                i: DiscId::of(a),
                j: DiscId::of(b),
            };
            let Some(bodies) = Bodies::discs(discs, pair, da, db) else {
                continue;
            };
            if (db.pos - da.pos).norm() - da.radius - db.radius < range {
                disc_pairs.push((pair, pairing::contact(law, &kinds, bodies)));
            }
        } else if a < bp.discs {
            let wall = &world.walls.walls[b - bp.discs];
            let disc = &discs.discs[a];
            if wall.active && discs.is_grain(a) && geometry::wall_query(wall, disc, range).is_some()
            {
                let pair = Pair {
                    i: WallId::of(b - bp.discs),
                    j: DiscId::of(a),
                };
                let bodies = Bodies::WallGrain(wall, disc);
                wall_pairs.push((pair, pairing::contact(law, &kinds, bodies)));
            }
        }
    }
    world.contacts.merge(disc_pairs);
    world.wall_contacts.merge(wall_pairs);
    let v = &mut world.verlet;
    v.disc_ref.clear();
    v.disc_ref.extend(discs.discs.iter().map(|d| d.pos));
    v.radius_ref.clear();
    v.radius_ref.extend(discs.discs.iter().map(|d| d.radius));
    v.wall_ref.clear();
    v.wall_ref
        .extend(world.walls.walls.iter().map(|w| w.centre));
    v.max_disc_move = 0.0;
    v.max_growth = 0.0;
    v.refreshes += 1;
}

/// Whether the skin demands a refresh: two discs, each moved and grown by at most
/// `move + growth`, may have closed the skin, or a disc and a wall.
pub fn needs_refresh(world: &World, skin: f64) -> bool {
    let v = &world.verlet;
    if v.disc_ref.len() != world.discs.len() || v.wall_ref.len() != world.walls.walls.len() {
        return true;
    }
    let wall_move = world
        .walls
        .walls
        .iter()
        .zip(&v.wall_ref)
        .map(|(w, r)| (w.centre - r).norm())
        .fold(0.0, f64::max);
    let reach = v.max_disc_move + v.max_growth;
    2.0 * reach > skin || reach + wall_move > skin
}
