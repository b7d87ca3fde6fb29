//! Stress–strain curve analysis: strength rule and initial modulus (SPEC §4, paper §3.6(4)).

use super::fit_line;
use crate::records::Record;
use serde::{Deserialize, Serialize};

/// `y` at `x` on the polyline through `points` (sorted by `x`, each read as `(x, y)` by `xy`):
/// linear between two points, held at the first and the last; NaN on no points.
pub fn interpolate<P>(points: &[P], x: f64, xy: impl Fn(&P) -> (f64, f64)) -> f64 {
    let k = points.partition_point(|p| xy(p).0 < x);
    match (
        k.checked_sub(1).map(|j| xy(&points[j])),
        points.get(k).map(&xy),
    ) {
        (Some((x0, y0)), Some((x1, y1))) => y0 + (x - x0) / (x1 - x0) * (y1 - y0),
        (None, Some((_, y))) | (Some((_, y)), None) => y,
        (None, None) => f64::NAN,
    }
}

/// `value` of a test's records at axial strain `strain`, by [`interpolate`].
pub fn at(records: &[Record], strain: f64, value: impl Fn(&Record) -> f64) -> f64 {
    interpolate(records, strain, |r| (r.axial_strain, value(r)))
}

/// Shape of a stress–strain curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CurveType {
    /// A peak before the final strain: the strength is the peak.
    Softening,
    /// No peak before the final strain: the strength is `q` at the final strain.
    Hardening,
}

/// A curve drops this far below its peak by the end to count as softening (relative; it keeps
/// record-to-record noise on a plateau from making a hardening curve "soften").
pub const SOFTENING_DROP: f64 = 0.01;

/// Strength of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Strength {
    /// Deviatoric stress at failure \[kPa\].
    pub strength_kpa: f64,
    /// Measured axial stress σ1 at failure \[kPa\].
    pub sigma1_kpa: f64,
    /// Axial strain at failure.
    pub strain: f64,
    /// Curve shape.
    pub curve_type: CurveType,
}

/// The strength rule: the peak if the curve ends more than [`SOFTENING_DROP`] below it,
/// otherwise the value at the last record.
pub fn strength(records: &[Record]) -> Option<Strength> {
    let peak = records
        .iter()
        .max_by(|a, b| a.deviatoric_kpa.total_cmp(&b.deviatoric_kpa))?;
    let last = records.last()?;
    Some(
        if last.deviatoric_kpa < peak.deviatoric_kpa * (1.0 - SOFTENING_DROP) {
            Strength {
                strength_kpa: peak.deviatoric_kpa,
                sigma1_kpa: peak.sigma1_kpa,
                strain: peak.axial_strain,
                curve_type: CurveType::Softening,
            }
        } else {
            Strength {
                strength_kpa: last.deviatoric_kpa,
                sigma1_kpa: last.sigma1_kpa,
                strain: last.axial_strain,
                curve_type: CurveType::Hardening,
            }
        },
    )
}

/// Modulus \[kPa\]: slope of a least-squares line of `q − q0` against the axial strain over the
/// records before the curve first reaches `window[1]` of the strength, from the first reaching
/// `window[0]` of it (q0 is the deviator at the start of shearing).
pub fn modulus(records: &[Record], strength_kpa: f64, window: [f64; 2]) -> Option<f64> {
    let q0 = records.first()?.deviatoric_kpa;
    let rise = strength_kpa - q0;
    let (lo, hi) = (q0 + window[0] * rise, q0 + window[1] * rise);
    let end = records
        .iter()
        .position(|r| r.deviatoric_kpa > hi)
        .unwrap_or(records.len());
    let points: Vec<(f64, f64)> = records[..end]
        .iter()
        .filter(|r| r.deviatoric_kpa >= lo)
        .map(|r| (r.axial_strain, r.deviatoric_kpa))
        .collect();
    // Too few records in the window: take the chord from the start to the window's top.
    match fit_line(&points) {
        Some((slope, _, _)) if points.len() >= 3 => Some(slope),
        _ => {
            let top = records.get(end.min(records.len() - 1))?;
            (top.axial_strain > 0.0).then(|| (top.deviatoric_kpa - q0) / top.axial_strain)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::interpolate;

    #[test]
    fn interpolation_is_linear_inside_and_held_at_the_ends() {
        let points = [(0.0, 1.0), (0.01, 3.0), (0.03, 2.0)];
        let y = |x| interpolate(&points, x, |&p| p);
        assert_eq!(y(0.005), 2.0);
        assert!((y(0.02) - 2.5).abs() < 1e-12);
        assert_eq!(y(0.01), 3.0);
        assert_eq!((y(-1.0), y(1.0)), (1.0, 2.0));
        assert!(interpolate(&[], 0.0, |&p: &(f64, f64)| p).is_nan());
    }
}
