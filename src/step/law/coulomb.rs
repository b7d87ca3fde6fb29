//! Coulomb slip limit of unbonded contacts.

use crate::math::Tangential;

/// Caps the shear force at `mu · F_n` (SPEC §2), keeping its direction. A limit that is not a
/// number (a state already blown up, which the instability check then reports) caps at 0
/// instead of panicking.
#[inline]
pub fn slip<T: Tangential>(force_s: T, force_n: f64, mu: f64) -> T {
    force_s.capped(mu * force_n)
}
