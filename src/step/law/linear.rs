//! Linear springs: stiffness by the deformability method or given directly (SPEC §2).

use crate::math::bond_section;
use crate::params::StiffnessModel;

/// Normal and shear stiffness `(kn, ks)` [N/m] of a contact between radii `ra`, `rb`
/// (`rb = None` for a wall): `kn = Emod A_c / L`, `A_c = 2 min(R) t`, `L = R_A + R_B`
/// (disc–disc) or `R_A` (disc–wall); `ks = kn / kratio`. In 3D `A_c = π min(R)²`, as
/// PFC3D's deformability method has it.
#[inline]
pub fn stiffness(model: &StiffnessModel, ra: f64, rb: Option<f64>) -> (f64, f64) {
    match *model {
        StiffnessModel::Deformability { emod, kratio } => {
            let (area, length) = match rb {
                Some(rb) => (bond_section(ra.min(rb)), ra + rb),
                None => (bond_section(ra), ra),
            };
            let kn = emod * area / length;
            (kn, kn / kratio)
        }
        StiffnessModel::Direct { kn, ks } => (kn, ks),
    }
}

/// Contact area `A_c = 2 min(R_A, R_B) t` (`π min(R)²` in 3D) \[m²\] that turns bond
/// stresses into forces.
#[inline]
pub fn bond_area(ra: f64, rb: f64) -> f64 {
    bond_section(ra.min(rb))
}
