//! Mohr–Coulomb strength parameters from several confining pressures (SPEC §4).

use super::fit_line;
use serde::{Deserialize, Serialize};

/// Cohesion and friction angle of a least-squares envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MohrCoulomb {
    /// Cohesion c \[kPa\].
    pub cohesion_kpa: f64,
    /// Friction angle φ \[degrees\].
    pub friction_angle_deg: f64,
    /// R² of the line σ1f = a σ3 + b.
    pub r2: f64,
}

/// Fits `σ1f = a σ3 + b` to `(σ3, σ1f)` pairs \[kPa\]; `φ = 2 atan(√a) − 90°`, `c = b / (2√a)`.
/// Refuses, with the reason, fewer than three pressures, pressures that span less than
/// [`MIN_SPAN_KPA`] (the slope would be noise over a vanishing difference) and a strength that
/// does not rise with σ3 (`a <= 0`: no friction angle).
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
pub fn fit(points: &[(f64, f64)]) -> Result<MohrCoulomb, String> {
    if points.len() < 3 {
        return Err(format!(
            "needs at least three confining pressures, got {}",
            points.len()
        ));
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    if (hi - lo).is_nan() || hi - lo < MIN_SPAN_KPA {
        return Err(format!(
            "the confining pressures span {:e} kPa; a fit needs at least {MIN_SPAN_KPA} kPa",
            hi - lo
        ));
    }
    let (a, b, r2) = fit_line(points).ok_or("the points do not define a line")?;
    if a.is_nan() || a <= 0.0 {
        return Err(format!(
            "σ1 at failure does not rise with σ3 (slope {a:.4}): no friction angle"
        ));
    }
    let root = a.sqrt();
    Ok(MohrCoulomb {
        cohesion_kpa: b / (2.0 * root),
        friction_angle_deg: 2.0 * root.atan().to_degrees() - 90.0,
        r2,
    })
}

/// Smallest span of the confining pressures that a fit accepts \[kPa\]: its slope is the
/// strength difference over the pressure difference, noise over a smaller one (the scene's
/// pressures must differ by at least as much).
pub const MIN_SPAN_KPA: f64 = 1.0;
