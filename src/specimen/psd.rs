//! Particle size distribution: particle count (Eq. 7) and seeded diameters.

use crate::params::MaterialParams;
use rand::Rng;

/// Particle count of Eq. 7, [`particle_estimate`] rounded to the nearest integer.
pub fn particle_count(volume: f64, porosity: f64, mean_diameter: f64) -> usize {
    particle_estimate(volume, porosity, mean_diameter).round() as usize
}

/// Eq. 7, `M = 4 A (1 − n2d) / (π D²)` for a box of area (2D volume) `A`, or its 3D analogue
/// `M = 6 V (1 − n3d) / (π D³)`, before rounding.
pub fn particle_estimate(volume: f64, porosity: f64, mean_diameter: f64) -> f64 {
    let d = mean_diameter;
    #[cfg(feature = "dim2")]
    return 4.0 * volume * (1.0 - porosity) / (std::f64::consts::PI * d * d);
    #[cfg(feature = "dim3")]
    return 6.0 * volume * (1.0 - porosity) / (std::f64::consts::PI * d * d * d);
}

/// Draws `count` diameters \[m\]: the band counts follow the fractions (largest remainders),
/// and diameters are uniform within a band.
pub fn sample_diameters(material: &MaterialParams, count: usize, rng: &mut impl Rng) -> Vec<f64> {
    let exact: Vec<f64> = material
        .bands
        .iter()
        .map(|b| b.fraction * count as f64)
        .collect();
    let mut counts: Vec<usize> = exact.iter().map(|x| x.floor() as usize).collect();
    let mut order: Vec<usize> = (0..counts.len()).collect();
    order.sort_by(|&a, &b| (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor())));
    let missing = count - counts.iter().sum::<usize>();
    for &k in order.iter().take(missing) {
        counts[k] += 1;
    }
    let mut diameters = Vec::with_capacity(count);
    for (band, &n) in material.bands.iter().zip(&counts) {
        for _ in 0..n {
            diameters.push(band.d_min + (band.d_max - band.d_min) * rng.random::<f64>());
        }
    }
    diameters
}
