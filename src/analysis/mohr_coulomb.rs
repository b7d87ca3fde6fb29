//! Mohr–Coulomb strength parameters from several confining pressures (SPEC §4).

use super::fit_line;
use serde::Serialize;

/// Cohesion and friction angle of a least-squares envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MohrCoulomb {
    /// Cohesion c [kPa].
    pub cohesion_kpa: f64,
    /// Friction angle φ [degrees].
    pub friction_angle_deg: f64,
    /// R² of the line σ1f = a σ3 + b.
    pub r2: f64,
}

/// Fits `σ1f = a σ3 + b` to `(σ3, σ1f)` pairs [kPa]; `φ = 2 atan(√a) − 90°`, `c = b / (2√a)`.
/// Needs at least three pressures and `a > 0`.
///
/// # Example
/// ```
/// use loess_dem::analysis::mohr_coulomb::fit;
/// // σ1f = 3 σ3 + 2·50·√3: φ = 30°, c = 50 kPa.
/// let points: Vec<(f64, f64)> = [100.0, 200.0, 300.0]
///     .iter()
///     .map(|&s3| (s3, 3.0 * s3 + 100.0 * 3f64.sqrt()))
///     .collect();
/// let mc = fit(&points).unwrap();
/// assert!((mc.friction_angle_deg - 30.0).abs() < 1e-9);
/// assert!((mc.cohesion_kpa - 50.0).abs() < 1e-9);
/// ```
pub fn fit(points: &[(f64, f64)]) -> Option<MohrCoulomb> {
    if points.len() < 3 {
        return None;
    }
    let (a, b, r2) = fit_line(points)?;
    if a <= 0.0 {
        return None;
    }
    let root = a.sqrt();
    Some(MohrCoulomb {
        cohesion_kpa: b / (2.0 * root),
        friction_angle_deg: 2.0 * root.atan().to_degrees() - 90.0,
        r2,
    })
}
