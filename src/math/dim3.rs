//! The 3D build's vectors: spheres in space, turning about any axis.

use super::Tangential;

/// The number of dimensions of this build.
pub const DIM: usize = 3;

/// A 3D vector in metres (positions), m/s (velocities) or newtons (forces).
pub type Vector = nalgebra::Vector3<f64>;

/// A tangential quantity at a contact: a vector in the tangent plane.
pub type Tangent = Vector;

/// An angular quantity (spin, torque, rolling moment): an axial vector.
pub type AngVector = Vector;

/// The mass \[kg\] of a sphere of radius `r` and density `density`: `ρ 4/3 π R³`.
#[inline]
pub fn grain_mass(density: f64, r: f64) -> f64 {
    density * (4.0 / 3.0) * std::f64::consts::PI * r * r * r
}

/// The volume \[m³\] of a grain of diameter `d`: `π D³ / 6`.
#[inline]
pub fn volume_of_diameter(d: f64) -> f64 {
    std::f64::consts::PI * d * d * d / 6.0
}

/// The side of a cube of volume `x`: what scales a length with a volume in 3D.
#[inline]
pub fn root_dim(x: f64) -> f64 {
    x.cbrt()
}

/// The volume \[m³\] of a grain of radius `r`: `4/3 π R³`.
#[inline]
pub fn grain_volume(r: f64) -> f64 {
    (4.0 / 3.0) * std::f64::consts::PI * r * r * r
}

/// The volume \[m³\] a grain gains growing from radius `r` to `to`: `4/3 π (to³ − R³)`.
#[inline]
pub fn grown_volume(r: f64, to: f64) -> f64 {
    (4.0 / 3.0) * std::f64::consts::PI * (to * to * to - r * r * r)
}

/// A grain's moment of inertia over `m R²`: `2/5` for a sphere.
pub const INERTIA_FACTOR: f64 = 0.4;

/// The cross-section \[m²\] of a bond of radius `r`: the disc `π R²` (PFC3D's
/// deformability method).
#[inline]
pub fn bond_section(r: f64) -> f64 {
    std::f64::consts::PI * r * r
}

/// `ω × n`: the velocity a spin `ω` gives a point at unit lever `n`.
#[inline(always)]
pub fn spin_velocity(omega: AngVector, n: Vector) -> Vector {
    omega.cross(&n)
}

/// The tangential part of velocity `v` at a contact of unit normal `n`: `v − (v·n) n`.
#[inline(always)]
pub fn tangential(v: Vector, n: Vector) -> Tangent {
    v - n * v.dot(&n)
}

/// The vector of the tangential quantity `s` at a contact of unit normal `n`: `s` itself.
#[inline(always)]
pub fn from_tangential(s: Tangent, _n: Vector) -> Vector {
    s
}

/// `n × s`: the moment of the tangential force `s` about a point at unit lever `−n` (the
/// torque on B is `−arm_B n × s`).
#[inline(always)]
pub fn moment_of(s: Tangent, n: Vector) -> AngVector {
    n.cross(&s)
}

/// The part of a relative spin `ω` that rolls a contact of unit normal `n`, its twist about
/// `n` left out: `ω − (ω·n) n`, in the tangent plane (PFC3D's `rrlinear` and LIGGGHTS'
/// rolling models resist bending only).
#[inline(always)]
pub fn bending(omega: AngVector, n: Vector) -> AngVector {
    omega - n * omega.dot(&n)
}

/// Converts to the glam vector type used by Rapier and parry.
#[inline]
pub fn to_glam(v: Vector) -> parry::math::Vector {
    parry::math::Vector::new(v.x, v.y, v.z)
}

/// Converts from the glam vector type used by Rapier and parry.
#[inline]
pub fn from_glam(v: parry::math::Vector) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

impl Tangential for Vector {
    #[inline(always)]
    fn magnitude(self) -> f64 {
        self.norm()
    }

    #[inline(always)]
    fn squared(self) -> f64 {
        self.norm_squared()
    }

    #[inline(always)]
    fn capped(self, limit: f64) -> Vector {
        let limit = limit.max(0.0);
        let size = self.norm();
        if size > limit {
            self * (limit / size)
        } else {
            self
        }
    }
}

/// The tangential vector `s` of the last step carried with its contact's frame into the
/// tangent plane of the new unit normal `n`, and turned by `twist` \[rad\] about `n`
/// (PFC3D's two rotations of the shear force): the part along `n` taken away, the twist
/// added to first order, `+ θ n × s`, and the whole scaled back to the old size, as LAMMPS's
/// `gran/hooke/history` does for the tilt. The turn of one step is small (`θ = ω Δt`, about
/// 1e-6 rad), so the first order costs no accuracy and spares a sine and a cosine a contact.
#[inline(always)]
pub fn carried(s: Vector, n: Vector, twist: f64) -> Vector {
    let inplane = s - n * n.dot(&s);
    let turned = inplane + n.cross(&inplane) * twist;
    let left = turned.norm_squared();
    if left == 0.0 {
        return turned;
    }
    turned * (s.norm_squared() / left).sqrt()
}

/// The part of `v` across the vertical axis, `(x, 0, z)`: a point's offset from a cylinder's
/// axis, or a force's radial part.
#[inline]
pub fn radial(v: Vector) -> Vector {
    Vector::new(v.x, 0.0, v.z)
}
