//! Contact geometry: overlap, normal and relative velocity, computed once per contact.

use crate::math::{Vec2, from_glam, perp, to_glam};
use crate::world::discs::Disc;
use crate::world::walls::Wall;
use parry2d_f64::math::Pose;
use parry2d_f64::shape::{Ball, Cuboid};

/// Kinematics of one contact between body A and body B (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal from A to B.
    pub normal: Vec2,
    /// Overlap `U_n` \[m\], positive in compression, negative for a gap.
    pub overlap: f64,
    /// Closing speed along the normal [m/s], positive when approaching.
    pub closing_speed: f64,
    /// Sliding speed of B relative to A along the tangent `perp(normal)` [m/s].
    pub sliding_speed: f64,
    /// Lever arm of the contact point from A's centre \[m\] (0 for a wall).
    pub arm_a: f64,
    /// Lever arm of the contact point from B's centre \[m\].
    pub arm_b: f64,
    /// Relative spin `ω_B − ω_A` [rad/s] (a wall does not turn).
    pub spin: f64,
}

/// How far apart two discs' centres are: the first part of their geometry, enough to tell a
/// gap from a contact before the rest is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// From A's centre to B's [m].
    offset: Vec2,
    /// Centre distance [m].
    distance: f64,
    /// Overlap `U_n` \[m\], positive in compression, negative for a gap.
    pub overlap: f64,
}

/// The separation of discs `a` and `b`.
#[inline]
pub fn separation(a: &Disc, b: &Disc) -> Separation {
    let offset = b.pos - a.pos;
    let distance = offset.norm();
    Separation {
        offset,
        distance,
        overlap: a.radius + b.radius - distance,
    }
}

impl Separation {
    /// The rest of the geometry of the discs it was taken from; the contact point sits in
    /// the middle of the overlap (or of the gap, for a bond across one), so the two lever arms
    /// add up to the centre distance.
    #[inline]
    pub fn geometry(&self, a: &Disc, b: &Disc) -> ContactGeometry {
        let normal = self.offset / self.distance;
        let t = perp(normal);
        let overlap = self.overlap;
        let (arm_a, arm_b) = (a.radius - 0.5 * overlap, b.radius - 0.5 * overlap);
        // v_B + ω_B × (−arm_B n) − (v_A + ω_A × (arm_A n)); ω × (r n) = ω r perp(n) in 2D.
        let rel = b.vel - a.vel - t * (b.omega * arm_b + a.omega * arm_a);
        ContactGeometry {
            normal,
            overlap,
            closing_speed: -rel.dot(&normal),
            sliding_speed: rel.dot(&t),
            arm_a,
            arm_b,
            spin: b.omega - a.omega,
        }
    }
}

/// Disc–disc geometry ([`separation`], then [`Separation::geometry`]).
#[inline]
pub fn disc_disc(a: &Disc, b: &Disc) -> ContactGeometry {
    separation(a, b).geometry(a, b)
}

/// Wall–disc geometry from parry's contact query, or `None` when they do not touch.
#[inline]
pub fn wall_disc(wall: &Wall, disc: &Disc) -> Option<ContactGeometry> {
    let c = wall_query(wall, disc, 0.0)?;
    let normal = from_glam(c.normal1);
    let t = perp(normal);
    let arm = disc.radius + 0.5 * c.dist; // mid-overlap, as for two discs
    let rel = disc.vel - t * (disc.omega * arm) - wall.velocity;
    Some(ContactGeometry {
        normal,
        overlap: -c.dist,
        closing_speed: -rel.dot(&normal),
        sliding_speed: rel.dot(&t),
        arm_a: 0.0,
        arm_b: arm,
        spin: disc.omega,
    })
}

/// parry's cuboid–ball contact query within `prediction` \[m\] of touching, in the world frame
/// (walls are not rotated). The typed query, not the `dyn Shape` dispatcher: the dispatcher's
/// downcasts cost more than the whole disc–disc law.
#[inline]
pub fn wall_query(
    wall: &Wall,
    disc: &Disc,
    prediction: f64,
) -> Option<parry2d_f64::query::Contact> {
    let relative = Pose::from_translation(to_glam(disc.pos - wall.centre));
    parry2d_f64::query::details::contact_convex_polyhedron_ball(
        &relative,
        &Cuboid::new(to_glam(wall.half_extents)),
        &Ball::new(disc.radius),
        prediction,
    )
}
