//! Coulomb slip limit of unbonded contacts.

/// Caps the shear force at `mu · F_n` (SPEC §2), keeping its sign. A limit that is not a
/// number (a state already blown up, which the instability check then reports) caps at 0
/// instead of panicking in `clamp`.
#[inline]
pub fn slip(force_s: f64, force_n: f64, mu: f64) -> f64 {
    let limit = (mu * force_n).max(0.0);
    force_s.clamp(-limit, limit)
}
