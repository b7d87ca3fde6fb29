//! Stress–strain curve analysis: strength rule and initial modulus (SPEC §4, paper §3.6(4)).

use super::fit_line;
use crate::records::Record;
use serde::{Deserialize, Serialize};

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
