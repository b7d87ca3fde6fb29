//! What a job reports: each test's analysed outcome, the oedometer's points, the job's status
//! and its failed tests, together `summary.json`.

use crate::analysis::{curves, mohr_coulomb};
use crate::error::{Error, Result};
use crate::params::Params;
use crate::protocol::{SpecimenReport, StopReason, TestRun};
use crate::units::to_kpa;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The analysed outcome of one test.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TestSummary {
    /// Confining pressure \[kPa\].
    pub confining_kpa: f64,
    /// Deviatoric stress at failure \[kPa\].
    pub strength_kpa: f64,
    /// Measured axial stress σ1 at failure \[kPa\] (the Mohr–Coulomb fit's σ1f).
    pub sigma1_at_strength_kpa: f64,
    /// Axial strain at failure.
    pub strain_at_strength: f64,
    /// `"softening"` or `"hardening"`.
    pub curve_type: curves::CurveType,
    /// Modulus of the initial linear part \[kPa\].
    pub modulus_kpa: Option<f64>,
    /// Fit window of the modulus, as fractions of the strength.
    pub modulus_window: [f64; 2],
    /// Disc–disc contacts when bonds were installed.
    pub contacts_at_bonding: usize,
    /// Bonds installed.
    pub bonds_installed: usize,
    /// Achieved bond rate `bonds / contacts`.
    pub bond_rate_installed: f64,
    /// Steps of consolidation plus shearing.
    pub steps: u64,
    /// Steps of consolidation.
    pub consolidation_steps: u64,
    /// Why consolidation ended.
    pub consolidation_stop: StopReason,
    /// Time step of shearing \[s\].
    pub dt_s: f64,
    /// Duration of the platens' ramp-up to the loading rate \[s\].
    pub ramp_s: f64,
    /// Neighbour list refreshes over the test.
    pub neighbour_refreshes: u64,
    /// Mean measured lateral stress over the shear records \[kPa\].
    pub sigma3_mean_kpa: f64,
    /// Largest relative deviation of a record's measured σ3 from the target.
    pub sigma3_max_error: f64,
    /// Wall-clock time of this test \[s\].
    pub wall_seconds: f64,
}

/// Axial strains at which an oedometer test is summarised (those up to its final strain,
/// and the final strain).
pub const OEDOMETER_STRAINS: [f64; 6] = [0.0025, 0.005, 0.01, 0.02, 0.05, 0.1];

/// An oedometer (K0) test at one axial strain.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct OedometerPoint {
    /// Axial strain of the record.
    pub axial_strain: f64,
    /// Mean axial stress of the two platens \[kPa\].
    pub sigma1_kpa: f64,
    /// Axial stress on the top platen \[kPa\].
    pub sigma_top_kpa: f64,
    /// Axial stress on the bottom platen \[kPa\].
    pub sigma_bottom_kpa: f64,
    /// Lateral stress on the fixed walls \[kPa\].
    pub sigma3_kpa: f64,
    /// K0 = σ3 / σ1.
    pub k0: f64,
    /// Constrained modulus, the secant `(σ1 − σ1,0) / ε_a` from the start \[kPa\].
    pub constrained_modulus_kpa: f64,
}

/// The oedometer test's summary: the points of [`OEDOMETER_STRAINS`], steps and time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct OedometerSummary {
    /// The test at each summary strain reached (the first record at or past it).
    pub points: Vec<OedometerPoint>,
    /// Steps of the loading.
    pub steps: u64,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Wall-clock time of the test \[s\].
    pub wall_seconds: f64,
}

impl OedometerSummary {
    /// The summary of a finished oedometer test to `final_strain` that took `secs`.
    pub fn of(run: &TestRun, secs: f64, final_strain: f64) -> Self {
        let start = &run.records[0];
        let targets = OEDOMETER_STRAINS
            .iter()
            .copied()
            .filter(|&e| e < final_strain)
            .chain([final_strain]);
        let points = targets
            .filter_map(|e| run.records.iter().find(|r| r.axial_strain + 1e-12 >= e))
            .map(|r| OedometerPoint {
                axial_strain: r.axial_strain,
                sigma1_kpa: r.sigma1_kpa,
                sigma_top_kpa: r.sigma_top_kpa,
                sigma_bottom_kpa: r.sigma_bottom_kpa,
                sigma3_kpa: r.sigma3_kpa,
                k0: r.sigma3_kpa / r.sigma1_kpa,
                constrained_modulus_kpa: (r.sigma1_kpa - start.sigma1_kpa) / r.axial_strain,
            })
            .collect();
        OedometerSummary {
            points,
            steps: run.steps[1],
            dt_s: run.dt,
            wall_seconds: secs,
        }
    }
}

/// How a job ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every test finished.
    Complete,
    /// Some tests failed; the others finished.
    Failed,
    /// SIGINT or SIGTERM stopped it; `loess-dem resume DIR` continues it.
    Interrupted,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    /// How the job ended.
    pub status: Status,
    /// Scene name.
    pub scene: String,
    /// Seed used.
    pub seed: u64,
    /// Grains in the specimen.
    pub particles: usize,
    /// Wall-clock time of the whole job \[s\].
    pub wall_seconds: f64,
    /// Density scaling factor used (1 = physical density).
    pub density_scaling: f64,
    /// Generation and bonding report.
    pub specimen: SpecimenReport,
    /// One entry per confining pressure that finished, in scene order (biaxial tests).
    pub tests: Vec<TestSummary>,
    /// The oedometer test, when the scene's test is one.
    pub oedometer: Option<OedometerSummary>,
    /// Mohr–Coulomb fit over the finished tests (≥ 3 pressures), or null.
    pub mohr_coulomb: Option<mohr_coulomb::MohrCoulomb>,
    /// Why there is no Mohr–Coulomb fit of a biaxial series, or null.
    pub mohr_coulomb_note: Option<String>,
    /// Tests that failed, with their errors.
    pub failed: Vec<FailedTest>,
}

impl Summary {
    /// Reads a `summary.json`.
    pub fn read(path: &Path) -> Result<Summary> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::Input {
            path: path.to_path_buf(),
            reason: format!("not a summary.json of this version: {e}"),
        })
    }
}

/// A test that stopped with an error.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FailedTest {
    /// Confining pressure \[kPa\].
    pub confining_kpa: f64,
    /// The error.
    pub error: String,
}

impl TestSummary {
    /// The summary of a finished biaxial test that took `secs` of wall time.
    pub fn of(run: &TestRun, specimen: &SpecimenReport, params: &Params, secs: f64) -> Self {
        let s = curves::strength(&run.records).expect("a test always has its first record");
        let window = params.protocol.modulus_window;
        let target = to_kpa(run.confining);
        let shear = &run.records[1..];
        let sigma3_mean_kpa =
            shear.iter().map(|r| r.sigma3_kpa).sum::<f64>() / shear.len().max(1) as f64;
        let sigma3_max_error = shear
            .iter()
            .map(|r| (r.sigma3_kpa - target).abs() / target.max(1.0))
            .fold(0.0, f64::max);
        let b = &specimen.bonds;
        TestSummary {
            confining_kpa: target,
            strength_kpa: s.strength_kpa,
            sigma1_at_strength_kpa: s.sigma1_kpa,
            strain_at_strength: s.strain,
            curve_type: s.curve_type,
            modulus_kpa: curves::modulus(&run.records, s.strength_kpa, window),
            modulus_window: window,
            contacts_at_bonding: b.contacts_at_bonding,
            bonds_installed: b.installed,
            bond_rate_installed: if b.contacts_at_bonding > 0 {
                b.installed as f64 / b.contacts_at_bonding as f64
            } else {
                0.0
            },
            steps: run.steps[0] + run.steps[1],
            consolidation_steps: run.steps[0],
            consolidation_stop: run.consolidation,
            dt_s: run.dt,
            ramp_s: run.ramp,
            neighbour_refreshes: run.refreshes,
            sigma3_mean_kpa,
            sigma3_max_error,
            wall_seconds: secs,
        }
    }
}
