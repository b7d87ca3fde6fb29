//! The 2D build's vectors: discs in the plane, turning about the out-of-plane axis.

use super::Tangential;

/// The number of dimensions of this build.
pub const DIM: usize = 2;

/// A 2D vector in metres (positions), m/s (velocities) or newtons (forces).
pub type Vector = nalgebra::Vector2<f64>;

/// A tangential quantity at a contact: its component along `perp(n)`.
pub type Tangent = f64;

/// An angular quantity (spin, torque, rolling moment): its out-of-plane component.
pub type AngVector = f64;

/// Out-of-plane thickness of every disc \[m\] (PFC 2D convention, SPEC §1).
pub const THICKNESS: f64 = 1.0;

/// The mass \[kg\] of a disc of radius `r` and density `density`: `ρ π R² t`.
#[inline]
pub fn grain_mass(density: f64, r: f64) -> f64 {
    density * std::f64::consts::PI * r * r * THICKNESS
}

/// The volume \[m³\] of a grain of diameter `d`: the disc's area `π D² / 4` times the unit
/// thickness.
#[inline]
pub fn volume_of_diameter(d: f64) -> f64 {
    0.25 * std::f64::consts::PI * d * d
}

/// The side of a square of area `x`: what scales a length with a volume in 2D.
#[inline]
pub fn root_dim(x: f64) -> f64 {
    x.sqrt()
}

/// The volume \[m³\] of a grain of radius `r`: `π R² t`.
#[inline]
pub fn grain_volume(r: f64) -> f64 {
    std::f64::consts::PI * r * r * THICKNESS
}

/// The volume \[m³\] a grain gains growing from radius `r` to `to`: `π (to² − R²) t`.
#[inline]
pub fn grown_volume(r: f64, to: f64) -> f64 {
    std::f64::consts::PI * (to * to - r * r) * THICKNESS
}

/// A grain's moment of inertia over `m R²`: `1/2` for a disc.
pub const INERTIA_FACTOR: f64 = 0.5;

/// The cross-section \[m²\] of a bond of radius `r` (SPEC §2): the strip `2 R t` through
/// the discs' thickness.
#[inline]
pub fn bond_section(r: f64) -> f64 {
    2.0 * r * THICKNESS
}

/// `ω × n`: the velocity a spin `ω` gives a point at unit lever `n`, `ω perp(n)` in 2D.
#[inline(always)]
pub fn spin_velocity(omega: AngVector, n: Vector) -> Vector {
    perp(n) * omega
}

/// The tangential part of velocity `v` at a contact of unit normal `n`: along `perp(n)`.
#[inline(always)]
pub fn tangential(v: Vector, n: Vector) -> Tangent {
    v.dot(&perp(n))
}

/// The vector of the tangential quantity `s` at a contact of unit normal `n`.
#[inline(always)]
pub fn from_tangential(s: Tangent, n: Vector) -> Vector {
    perp(n) * s
}

/// `n × s`: the moment of the tangential force `s` about a point at unit lever `−n` (the
/// torque on B is `−arm_B n × s`), `s` itself in 2D.
#[inline(always)]
pub fn moment_of(s: Tangent, _n: Vector) -> AngVector {
    s
}

/// The part of a relative spin `ω` that rolls a contact of unit normal `n`, its twist about
/// `n` left out: all of it in 2D, where every spin is about the out-of-plane axis.
#[inline(always)]
pub fn bending(omega: AngVector, _n: Vector) -> AngVector {
    omega
}

/// The vector turned a quarter turn counter-clockwise: the contact tangent of a normal.
#[inline]
pub fn perp(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// The scalar 2D cross product `a × b` (the z component).
#[inline]
pub fn cross(a: Vector, b: Vector) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Converts to the glam vector type used by Rapier and parry.
#[inline]
pub fn to_glam(v: Vector) -> parry::math::Vector {
    parry::math::Vector::new(v.x, v.y)
}

/// Converts from the glam vector type used by Rapier and parry.
#[inline]
pub fn from_glam(v: parry::math::Vector) -> Vector {
    Vector::new(v.x, v.y)
}

impl Tangential for f64 {
    #[inline(always)]
    fn magnitude(self) -> f64 {
        self.abs()
    }

    #[inline(always)]
    fn squared(self) -> f64 {
        self * self
    }

    #[inline(always)]
    fn capped(self, limit: f64) -> f64 {
        let limit = limit.max(0.0);
        self.clamp(-limit, limit)
    }
}
