//! Void ratio and 2D porosity (paper Eq. 8–13, SPEC §1).

use crate::tables::Table;
use std::path::Path;
use std::sync::OnceLock;

/// 3D void ratio from the dry density, Eq. 9: `e = Gs ρw / ρd − 1` (ρ in g/cm³, ρw = 1).
pub fn void_ratio(specific_gravity: f64, dry_density_g_cm3: f64) -> f64 {
    specific_gravity / dry_density_g_cm3 - 1.0
}

/// Porosity from a void ratio, Eq. 10: `n = e / (1 + e)`.
pub fn porosity(void_ratio: f64) -> f64 {
    void_ratio / (1.0 + void_ratio)
}

/// Table 1 of the paper ([`Table::paper`]): (dry density [g/cm³], 2D porosity), by
/// increasing density.
pub fn table1() -> &'static [(f64, f64)] {
    static POINTS: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    POINTS.get_or_init(|| {
        let name = "table1_specimens.csv";
        let table = Table::paper(name).expect("the shipped Table 1 is well formed");
        let column = |c| {
            table
                .column(c, Path::new(name))
                .expect("Table 1 has its columns")
        };
        (column("dry_density_g_cm3").into_iter())
            .zip(column("porosity_2d"))
            .collect()
    })
}

/// The Table 1 2D porosity for a dry density listed there.
pub fn table1_porosity_2d(dry_density_g_cm3: f64) -> Option<f64> {
    table1()
        .iter()
        .find(|(rho, _)| (rho - dry_density_g_cm3).abs() < 1e-9)
        .map(|&(_, n)| n)
}

/// Packing factor of the loosest regular packing (square / simple cubic), `(36π)^(1/3) / 4`.
pub fn epsilon_loose() -> f64 {
    (36.0 * std::f64::consts::PI).cbrt() / 4.0
}

/// Packing factor of the densest regular packing (hexagonal / fcc), `(18π)^(1/3) / (2√3)`.
pub fn epsilon_dense() -> f64 {
    (18.0 * std::f64::consts::PI).cbrt() / (2.0 * 3f64.sqrt())
}

/// SPEC §1's reconstruction of Eq. 11–13: `1 − n2d = ε (1 − n3d)^(2/3)`,
/// `ε = ε_L + Dr (ε_D − ε_L)`, `Dr = (e_max − e)/(e_max − e_min)`.
pub fn reconstructed_porosity_2d(void_ratio_3d: f64, e_max: f64, e_min: f64) -> f64 {
    let relative_density = (e_max - void_ratio_3d) / (e_max - e_min);
    let epsilon = epsilon_loose() + relative_density * (epsilon_dense() - epsilon_loose());
    1.0 - epsilon * (1.0 - porosity(void_ratio_3d)).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_factors_match_spec_values() {
        // SPEC §1 quotes ε_L = 1.2090 and ε_D = 1.1080.
        assert!((epsilon_loose() - 1.2090).abs() < 5e-5);
        assert!((epsilon_dense() - 1.1080).abs() < 5e-5);
    }
}
