//! Optional viscous dashpots, as fractions of critical damping.

/// Dashpot coefficient `2 β sqrt(m_eff k)` [N s/m] for a critical-damping ratio β.
#[inline]
pub fn coefficient(ratio: f64, effective_mass: f64, stiffness: f64) -> f64 {
    2.0 * ratio * (effective_mass * stiffness).sqrt()
}
