//! The calibration's objective: how far a simulated q(ε) lies from the lab's (docs/calibration.md).
//!
//! For one confining pressure, with the lab points `(ε_i, q_i)`, `i = 1..n`, and the lab peak
//! `q_peak`:
//!
//! ```text
//! e_curve = sqrt( Σ (q_sim(ε_i) − q_i)² / n ) / q_peak      q_sim linear between records
//! e_peak  = | max q_sim(ε ≤ ε_n) − q_peak | / q_peak
//! e_mod   = | E_sim − E_lab | / E_lab                          both by analysis::curves::modulus
//! e_vol   = sqrt( Σ (εv_sim(ε_i) − εv_i)² / n ) / max |εv_i|   when the lab gives εv
//! misfit  = e_curve + w_peak · e_peak + w_mod · e_mod + w_vol · e_vol
//! ```
//!
//! and a point's misfit is the mean over its pressures and seeds.

use super::lab::LabCurve;
use crate::analysis::curves;
use crate::records::Record;
use serde::{Deserialize, Serialize};

/// The misfit given to a simulation that failed (unstable, not generated): far above any
/// curve that ran (a simulated curve at zero everywhere scores about 0.7), yet finite, so the
/// search goes on.
pub const FAILED: f64 = 10.0;

/// The weights of the objective's terms beyond the whole curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Objective {
    /// Weight of the relative error in peak strength.
    pub peak_weight: f64,
    /// Weight of the relative error in the initial modulus.
    pub modulus_weight: f64,
    /// Weight of the error in the volumetric curve (lab files with `volumetric_strain`).
    pub volumetric_weight: f64,
}

impl Default for Objective {
    fn default() -> Self {
        Objective {
            peak_weight: 0.0,
            modulus_weight: 0.0,
            volumetric_weight: 0.0,
        }
    }
}

/// The root mean square of `sim − lab` over the lab points' strains.
fn rms(
    records: &[Record],
    lab: impl Iterator<Item = (f64, f64)>,
    value: fn(&Record) -> f64,
) -> f64 {
    let (mut squares, mut n) = (0.0, 0usize);
    for (strain, measured) in lab {
        squares += (curves::at(records, strain, value) - measured).powi(2);
        n += 1;
    }
    (squares / n.max(1) as f64).sqrt()
}

/// The lab curve's initial modulus \[kPa\], fitted in the same window as the simulation's.
pub fn lab_modulus(lab: &LabCurve, window: [f64; 2]) -> Option<f64> {
    let records: Vec<Record> = lab
        .points
        .iter()
        .map(|&(e, q)| Record::point(lab.confining_kpa, e, q))
        .collect();
    curves::modulus(&records, lab.peak_kpa(), window)
}

impl Objective {
    /// The misfit of one simulated test's `records` against its `lab` curve; `window` is the
    /// modulus fit window (the scene's `protocol.modulus_window`).
    pub fn misfit(&self, lab: &LabCurve, records: &[Record], window: [f64; 2]) -> f64 {
        let peak = lab.peak_kpa();
        let mut misfit = rms(records, lab.points.iter().copied(), |r| r.deviatoric_kpa) / peak;
        if self.peak_weight > 0.0 {
            let sim_peak = records
                .iter()
                .filter(|r| r.axial_strain <= lab.final_strain())
                .map(|r| r.deviatoric_kpa)
                .fold(0.0, f64::max);
            misfit += self.peak_weight * (sim_peak - peak).abs() / peak;
        }
        if self.modulus_weight > 0.0 {
            let sim = curves::strength(records)
                .and_then(|s| curves::modulus(records, s.strength_kpa, window));
            misfit += match (sim, lab_modulus(lab, window)) {
                (Some(s), Some(l)) => self.modulus_weight * (s - l).abs() / l,
                // A simulated curve without a linear start is as wrong as a failed one.
                _ => self.modulus_weight * FAILED,
            };
        }
        if self.volumetric_weight > 0.0
            && let Some(volumetric) = &lab.volumetric
        {
            let range = volumetric.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let points = lab
                .points
                .iter()
                .zip(volumetric)
                .map(|(&(e, _), &v)| (e, v));
            let error = rms(records, points, |r| r.volumetric_strain);
            misfit += self.volumetric_weight * if range > 0.0 { error / range } else { error };
        }
        misfit
    }
}
