//! Contact bonds: strengths as forces and the two failure tests (SPEC §2).

use crate::world::contacts::BreakMode;

/// The failure a bond suffers under normal force `force_n` (negative in tension) and shear
/// force `force_s`, if any: tension first (`−F_n ≥ F_t,max`), then shear (`|F_s| ≥ F_s,max`).
#[inline]
pub fn failure(force_n: f64, force_s: f64, tension: f64, shear: f64) -> Option<BreakMode> {
    if -force_n >= tension {
        Some(BreakMode::Tension)
    } else if force_s.abs() >= shear {
        Some(BreakMode::Shear)
    } else {
        None
    }
}
