//! Contact bonds: strengths as forces and the two failure tests (SPEC §2).

use super::{linear, strength_scatter};
use crate::math::{Tangent, Tangential};
use crate::params::ContactLaw;
use crate::world::contacts::{Bond, BreakMode, Pair};

/// The failure a bond suffers under normal force `force_n` (negative in tension) and shear
/// force `force_s`, if any: tension first (`−F_n ≥ F_t,max`), then shear (`|F_s| ≥ F_s,max`).
#[inline]
pub fn failure(force_n: f64, force_s: Tangent, tension: f64, shear: f64) -> Option<BreakMode> {
    if -force_n >= tension {
        Some(BreakMode::Tension)
    } else if force_s.magnitude() >= shear {
        Some(BreakMode::Shear)
    } else {
        None
    }
}

/// The shear strength \[N\] of a bond of strength `shear` at no normal force under `force_n`:
/// Mohr–Coulomb, `F_s,max = cb_shears A_c + tan φ_b F_n` (PFC's parallel-bond `pb_coh`,
/// `pb_fa`), lowered in tension and never below zero; `shear` itself when `friction`
/// (`tan φ_b`) is 0.
#[inline(always)]
pub fn shear_limit(shear: f64, friction: f64, force_n: f64) -> f64 {
    if friction == 0.0 {
        return shear;
    }
    (shear + friction * force_n).max(0.0)
}

/// A bond's strengths as forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strengths {
    /// Tensile strength `F_t,max` \[N\].
    pub tension: f64,
    /// Shear strength at no normal force \[N\].
    pub shear: f64,
    /// Growth of the shear strength with compression, `tan φ_b`.
    pub friction: f64,
}

/// The strengths of the bond of `pair` between radii `ra`, `rb`: the law's stresses over
/// `A_c` ([`linear::bond_area`]), scattered as the law says ([`strength_scatter`]).
pub fn strengths(law: &ContactLaw, pair: Pair, ra: f64, rb: f64) -> Strengths {
    let area = linear::bond_area(ra, rb);
    let (tension, shear) =
        strength_scatter::draw(&law.scatter, pair, law.cb_tens * area, law.cb_shears * area);
    Strengths {
        tension,
        shear,
        friction: law.bond_friction,
    }
}

impl Strengths {
    /// The bond a touching pair is born with when it first touches.
    pub fn ready(self) -> Bond {
        Bond::Ready {
            tension: self.tension,
            shear: self.shear,
            friction: self.friction,
        }
    }

    /// An intact bond, stress-free at surface gap `gap0` \[m\].
    pub fn intact(self, gap0: f64) -> Bond {
        Bond::Intact {
            gap0,
            tension: self.tension,
            shear: self.shear,
            friction: self.friction,
        }
    }
}
