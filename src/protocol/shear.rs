//! Shearing (SPEC §4 step 4): platens at the loading rate (the top one only for the
//! oedometer), ramped up from rest, the lateral boundary as in consolidation, a record every
//! strain interval.

use super::observer::Observer;
use super::stop::StopReason;
use crate::error::Result;
use crate::params::Params;
use crate::records::{Record, StressMeter};
use crate::step::law;
use crate::step::{StepParams, StepPipeline};
use crate::world::{LateralDrive, PlatenDrive, World};
use serde::{Deserialize, Serialize};

/// Shearing in progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shearing {
    /// The stress and strain meter, with its running means.
    pub meter: StressMeter,
    /// Records so far (the first at the start of shearing).
    pub records: Vec<Record>,
    /// Axial strain of the next record.
    pub next: f64,
    /// Steps taken so far.
    pub steps: u64,
    /// Largest deviatoric stress recorded after the ramp \[kPa\].
    pub peak: f64,
    /// Time at the start of shearing \[s\].
    pub t0: f64,
    /// Duration of the platens' ramp-up \[s\].
    pub ramp: f64,
    /// How consolidation ended, and its steps.
    pub consolidation: (StopReason, u64),
}

impl Shearing {
    /// Starts shearing `world` (the first record goes to `observer`).
    pub fn start(
        world: &mut World,
        confining: f64,
        lateral: LateralDrive,
        consolidation: (StopReason, u64),
        params: &Params,
        observer: &dyn Observer,
    ) -> Result<Self> {
        world.control.lateral = lateral;
        let mut meter = StressMeter::new(world, confining);
        let first = meter.record(world);
        observer.record(confining, &first)?;
        Ok(Shearing {
            meter,
            records: vec![first],
            next: params.protocol.record_interval,
            steps: 0,
            peak: f64::NEG_INFINITY,
            t0: world.clock.time,
            ramp: ramp_time(params, world),
            consolidation,
        })
    }

    /// Takes one step, recording when a strain interval is complete; returns whether
    /// shearing has ended (final strain, or past the peak as `post_peak_stop` asks).
    pub fn step(
        &mut self,
        world: &mut World,
        pipeline: &mut StepPipeline,
        sp: &StepParams,
        params: &Params,
        observer: &dyn Observer,
    ) -> Result<bool> {
        let p = &params.protocol;
        // SPEC §4: the platens ramp up from rest, so no inertial jump starts the curve.
        let elapsed = world.clock.time - self.t0;
        let ramped = elapsed >= self.ramp;
        let speed = if ramped {
            p.loading_rate
        } else {
            p.loading_rate * elapsed / self.ramp
        };
        world.control.platens = PlatenDrive::Velocity {
            speed,
            top_only: p.top_only,
        };
        pipeline.step(world, sp)?;
        self.steps += 1;
        self.meter.accumulate(world);
        let strain = self.meter.axial_strain(world);
        if strain + 1e-12 < self.next.min(p.final_strain) {
            return Ok(false);
        }
        let r = self.meter.record(world);
        observer.record(self.meter.confining(), &r)?;
        if ramped {
            self.peak = self.peak.max(r.deviatoric_kpa);
        }
        let past_peak = p
            .post_peak_stop
            .is_some_and(|f| self.peak > 0.0 && r.deviatoric_kpa < f * self.peak);
        self.records.push(r);
        self.next += p.record_interval;
        Ok(past_peak || strain + 1e-12 >= p.final_strain)
    }

    /// The fraction of the final strain reached.
    pub fn progress(&self, world: &World, params: &Params) -> f64 {
        self.meter.axial_strain(world) / params.protocol.final_strain
    }
}

/// Duration of the platens' ramp-up \[s\]: `loading_ramp_transits` elastic wave transits of
/// the specimen height, at the bar speed `sqrt(E / ρ)` with `E` the contact modulus (Emod,
/// or kn / t for given stiffnesses) and `ρ` the bulk density of the grains.
pub fn ramp_time(params: &Params, world: &World) -> f64 {
    let modulus = law::bar_modulus(&params.law, world.discs.mean_grain_radius());
    let density = world.discs.grain_volume() / world.enclosed_volume()
        * params.material.grain_density
        * params.numerics.density_scaling;
    params.protocol.loading_ramp_transits * world.height() / (modulus / density).sqrt()
}
