//! Observation during a run: boundary stresses and strains, read from the world only.

use crate::units::to_kpa;
use crate::world::World;
use crate::world::walls::WallRole;

/// The stresses a record averages: σ1, σ3, and the top and bottom platens' [Pa].
fn stresses(world: &World) -> [f64; 4] {
    [
        world.axial_stress(),
        world.lateral_stress(),
        world.platen_stress(WallRole::Top),
        world.platen_stress(WallRole::Bottom),
    ]
}
use serde::{Deserialize, Serialize};

/// One row of `curves.csv` (SPEC §4); column names are the field names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Confining pressure of the test \[kPa\] (the target).
    pub confining_kpa: f64,
    /// Step count of the world.
    pub step: u64,
    /// Time since the start of shearing \[s\].
    pub time_s: f64,
    /// Axial strain `(H0 − H) / H0`.
    pub axial_strain: f64,
    /// Volumetric strain `(A0 − A) / A0` of the enclosed area (compression positive).
    pub volumetric_strain: f64,
    /// Axial stress σ1 \[kPa\], mean over the steps since the previous record.
    pub sigma1_kpa: f64,
    /// Lateral stress σ3 measured on the boundary \[kPa\], mean over the same steps.
    pub sigma3_kpa: f64,
    /// Deviatoric stress `σ1 − σ3` \[kPa\].
    pub deviatoric_kpa: f64,
    /// Axial stress on the top platen alone \[kPa\], mean over the same steps (0 when read
    /// from a file written before the column existed).
    #[serde(default)]
    pub sigma_top_kpa: f64,
    /// Axial stress on the bottom platen alone \[kPa\], mean over the same steps.
    #[serde(default)]
    pub sigma_bottom_kpa: f64,
    /// Bonds still intact.
    pub bonds_intact: usize,
    /// Bonds broken in tension so far.
    pub bonds_broken_tension: usize,
    /// Bonds broken in shear so far.
    pub bonds_broken_shear: usize,
    /// Force-carrying grain–grain contacts.
    pub contacts: usize,
}

impl Record {
    /// A point `(ε_a, q)` of a curve at `confining_kpa`, e.g. a lab curve's, as a record
    /// (σ1 = q + σ3 on both platens; steps, time, volume and counts zero).
    pub fn point(confining_kpa: f64, axial_strain: f64, deviatoric_kpa: f64) -> Record {
        let sigma1_kpa = deviatoric_kpa + confining_kpa;
        Record {
            confining_kpa,
            step: 0,
            time_s: 0.0,
            axial_strain,
            volumetric_strain: 0.0,
            sigma1_kpa,
            sigma3_kpa: confining_kpa,
            deviatoric_kpa,
            sigma_top_kpa: sigma1_kpa,
            sigma_bottom_kpa: sigma1_kpa,
            bonds_intact: 0,
            bonds_broken_tension: 0,
            bonds_broken_shear: 0,
            contacts: 0,
        }
    }
}

/// Measures the shearing stage: reference height and area, and stresses averaged between
/// records (a transducer's low-pass, so one noisy step does not stand for the interval).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StressMeter {
    confining: f64,
    height0: f64,
    volume0: f64,
    time0: f64,
    /// Running sums of σ1, σ3, σ_top and σ_bottom [Pa].
    sum: [f64; 4],
    samples: usize,
}

impl StressMeter {
    /// Starts measuring from the current state.
    pub fn new(world: &World, confining: f64) -> Self {
        StressMeter {
            confining,
            height0: world.height(),
            volume0: world.enclosed_volume(),
            time0: world.clock.time,
            sum: [0.0; 4],
            samples: 0,
        }
    }

    /// The confining pressure of the test measured \[Pa\].
    pub fn confining(&self) -> f64 {
        self.confining
    }

    /// Adds the current stresses to the running means.
    pub fn accumulate(&mut self, world: &World) {
        for (sum, s) in self.sum.iter_mut().zip(stresses(world)) {
            *sum += s;
        }
        self.samples += 1;
    }

    /// Axial strain of the current state.
    pub fn axial_strain(&self, world: &World) -> f64 {
        (self.height0 - world.height()) / self.height0
    }

    /// A record of the current state with the stresses averaged since the last record
    /// (the current values when nothing was accumulated), then restarts the means.
    pub fn record(&mut self, world: &World) -> Record {
        let [s1, s3, top, bottom] = if self.samples == 0 {
            stresses(world)
        } else {
            self.sum.map(|s| s / self.samples as f64)
        };
        self.sum = [0.0; 4];
        self.samples = 0;
        let b = &world.bonds;
        Record {
            confining_kpa: to_kpa(self.confining),
            step: world.clock.step,
            time_s: world.clock.time - self.time0,
            axial_strain: self.axial_strain(world),
            volumetric_strain: (self.volume0 - world.enclosed_volume()) / self.volume0,
            sigma1_kpa: to_kpa(s1),
            sigma3_kpa: to_kpa(s3),
            deviatoric_kpa: to_kpa(s1 - s3),
            sigma_top_kpa: to_kpa(top),
            sigma_bottom_kpa: to_kpa(bottom),
            bonds_intact: b.intact(),
            bonds_broken_tension: b.broken_tension,
            bonds_broken_shear: b.broken_shear,
            contacts: world.grain_contacts(),
        }
    }
}
