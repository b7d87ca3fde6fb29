//! Unit conversions between the scene's units (named in each field: `_kpa`, `_mm`, `_g_cm3`)
//! and the SI units the engine computes in. One place, so no bare `1e3` hides a unit.

/// Pascals in a kilopascal.
pub const KPA: f64 = 1.0e3;
/// Metres in a millimetre.
pub const MM: f64 = 1.0e-3;
/// Density of water ρw [kg/m³], the unit of the specific gravity.
pub const WATER_DENSITY: f64 = 1.0e3;

/// A stress \[Pa\] in kPa.
pub fn to_kpa(pa: f64) -> f64 {
    pa / KPA
}

/// A stress \[kPa\] in Pa.
pub fn from_kpa(kpa: f64) -> f64 {
    kpa * KPA
}

/// A length \[m\] in mm.
pub fn to_mm(m: f64) -> f64 {
    m / MM
}

/// A length \[mm\] in m.
pub fn from_mm(mm: f64) -> f64 {
    mm * MM
}
