//! Rolling resistance between grains (PFC's `rrlinear`; docs/scene.md, Sub-models): a moment
//! spring on the relative rotation, capped like Coulomb friction.

use super::coulomb;
use crate::math::{AngVector, bending};
use crate::params::Rolling;
use crate::step::geometry::ContactGeometry;
use crate::world::contacts::Contact;

/// The effective radius `R̄ = R_A R_B / (R_A + R_B)` \[m\].
#[inline]
pub fn effective_radius(ra: f64, rb: f64) -> f64 {
    ra * rb / (ra + rb)
}

/// Rolling stiffness `k_r = kr_ratio · ks R̄²` [N m/rad] of a contact of shear stiffness `ks`.
#[inline]
pub fn stiffness(r: &Rolling, ks: f64, ra: f64, rb: f64) -> f64 {
    r.kr_ratio * ks * effective_radius(ra, rb).powi(2)
}

/// Rolling limit per unit normal force, `μ_r R̄` \[m\].
#[inline]
pub fn arm(r: &Rolling, ra: f64, rb: f64) -> f64 {
    r.mu_r * effective_radius(ra, rb)
}

/// Advances contact `c`'s rolling moment on B by the relative rotation `Δθ = spin · dt`
/// (`spin = ω_B − ω_A`): `M_r ← M_r − k_r Δθ`, capped at `μ_r R̄ F_n` with the contact's
/// elastic normal force (none in tension or across a gap). Returns the moment on B.
///
/// In 3D `Δθ` is the bending part of the relative rotation only (the twist about the normal
/// is not resisted, as in PFC3D's `rrlinear`), and the moment of the last step is first
/// carried with the contact frame, as the shear force is, so it stays in the tangent plane.
/// In 2D both are the identity.
#[inline(always)]
pub fn moment(c: &mut Contact, g: &ContactGeometry, dt: f64) -> AngVector {
    let trial = g.carry(c.moment, dt) - c.kr * bending(g.spin, g.normal) * dt;
    c.moment = coulomb::slip(trial, c.force_n, c.roll_arm);
    c.moment
}
