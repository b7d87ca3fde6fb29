//! Small 2D vector helpers on top of nalgebra.

/// A 2D vector in metres (positions), m/s (velocities) or newtons (forces).
pub type Vec2 = nalgebra::Vector2<f64>;

/// The vector turned a quarter turn counter-clockwise: the contact tangent of a normal.
#[inline]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The scalar 2D cross product `a × b` (the z component).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Converts to the glam vector type used by Rapier and parry.
#[inline]
pub fn to_glam(v: Vec2) -> parry2d_f64::math::Vector {
    parry2d_f64::math::Vector::new(v.x, v.y)
}

/// Converts from the glam vector type used by Rapier and parry.
#[inline]
pub fn from_glam(v: parry2d_f64::math::Vector) -> Vec2 {
    Vec2::new(v.x, v.y)
}
