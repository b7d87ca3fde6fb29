//! Contact geometry: overlap, normal and relative velocity, computed once per contact.

use crate::math::{AngVector, Tangent, Vector, from_glam, spin_velocity, tangential, to_glam};
use crate::world::discs::Disc;
use crate::world::walls::{Wall, WallShape};
use parry::math::Pose;
use parry::shape::{Ball, Cuboid};

/// Kinematics of one contact between body A and body B (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal from A to B.
    pub normal: Vector,
    /// Overlap `U_n` \[m\], positive in compression, negative for a gap.
    pub overlap: f64,
    /// Closing speed along the normal [m/s], positive when approaching.
    pub closing_speed: f64,
    /// Sliding velocity of B relative to A [m/s], along the tangent `perp(normal)` (in 3D
    /// in the tangent plane).
    pub sliding: Tangent,
    /// Lever arm of the contact point from A's centre \[m\] (0 for a wall).
    pub arm_a: f64,
    /// Lever arm of the contact point from B's centre \[m\].
    pub arm_b: f64,
    /// Relative spin `ω_B − ω_A` [rad/s] (a wall does not turn).
    pub spin: AngVector,
    /// The contact frame's spin about the normal, `(ω_A + ω_B)/2 · n` [rad/s], which turns
    /// the shear force with the bodies (3D; in 2D the tangent is always `perp(n)`).
    #[cfg(feature = "dim3")]
    pub twist: f64,
}

impl ContactGeometry {
    /// The tangential history `s` of the last step (a shear force, a rolling moment) carried
    /// with the contact frame over the step `dt`: in 3D into the new tangent plane and turned
    /// by the twist ([`math::carried`](crate::math)); in 2D `s` itself, a component along the
    /// tangent `perp(n)` that turns with `n`.
    #[inline(always)]
    pub fn carry(&self, s: Tangent, dt: f64) -> Tangent {
        #[cfg(feature = "dim3")]
        return crate::math::carried(s, self.normal, self.twist * dt);
        #[cfg(feature = "dim2")]
        {
            let _ = dt;
            s
        }
    }
}

/// How far apart two discs' centres are: the first part of their geometry, enough to tell a
/// gap from a contact before the rest is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// From A's centre to B's [m].
    offset: Vector,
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
        let overlap = self.overlap;
        let (arm_a, arm_b) = (a.radius - 0.5 * overlap, b.radius - 0.5 * overlap);
        // v_B + ω_B × (−arm_B n) − (v_A + ω_A × (arm_A n)).
        let rel = b.vel - a.vel - spin_velocity(b.omega * arm_b + a.omega * arm_a, normal);
        ContactGeometry {
            normal,
            overlap,
            closing_speed: -rel.dot(&normal),
            sliding: tangential(rel, normal),
            arm_a,
            arm_b,
            spin: b.omega - a.omega,
            #[cfg(feature = "dim3")]
            twist: 0.5 * (a.omega + b.omega).dot(&normal),
        }
    }
}

/// Disc–disc geometry ([`separation`], then [`Separation::geometry`]).
#[inline]
pub fn disc_disc(a: &Disc, b: &Disc) -> ContactGeometry {
    separation(a, b).geometry(a, b)
}

/// Wall–disc geometry from [`wall_query`], or `None` when they do not touch.
#[inline]
pub fn wall_disc(wall: &Wall, disc: &Disc) -> Option<ContactGeometry> {
    let c = wall_query(wall, disc, 0.0)?;
    let normal = c.normal;
    let arm = disc.radius + 0.5 * c.dist; // mid-overlap, as for two discs
    let rel = disc.vel - spin_velocity(disc.omega * arm, normal) - wall.velocity;
    Some(ContactGeometry {
        normal,
        overlap: -c.dist,
        closing_speed: -rel.dot(&normal),
        sliding: tangential(rel, normal),
        arm_a: 0.0,
        arm_b: arm,
        spin: disc.omega,
        #[cfg(feature = "dim3")]
        twist: 0.5 * disc.omega.dot(&normal),
    })
}

/// Where a disc meets a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallTouch {
    /// The wall's unit normal at the contact, pointing into the specimen (toward the disc).
    pub normal: Vector,
    /// Surface distance \[m\], negative in overlap.
    pub dist: f64,
}

/// Whether a disc lies within `prediction` \[m\] of touching a wall, and where. A slab by
/// parry's cuboid–ball contact query in the world frame (walls are not rotated): the typed
/// query, not the `dyn Shape` dispatcher, whose downcasts cost more than the whole disc–disc
/// law. A tube, which parry has not (its inside bounds the specimen), in closed form.
#[inline]
pub fn wall_query(wall: &Wall, disc: &Disc, prediction: f64) -> Option<WallTouch> {
    match wall.shape {
        WallShape::Slab => {
            let relative = Pose::from_translation(to_glam(disc.pos - wall.centre));
            let c = parry::query::details::contact_convex_polyhedron_ball(
                &relative,
                &Cuboid::new(to_glam(wall.half_extents)),
                &Ball::new(disc.radius),
                prediction,
            )?;
            Some(WallTouch {
                normal: from_glam(c.normal1),
                dist: c.dist,
            })
        }
        #[cfg(feature = "dim3")]
        WallShape::Tube { radius } => {
            let out = crate::math::radial(disc.pos - wall.centre);
            let rho = out.norm();
            let dist = radius - rho - disc.radius;
            (dist <= prediction && rho > 0.0).then(|| WallTouch {
                normal: -out / rho,
                dist,
            })
        }
    }
}
