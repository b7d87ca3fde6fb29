//! Consolidation (SPEC §4 step 3): platen servo and lateral boundary at σ3 until the
//! stresses and the unbalanced-force ratio are within tolerance.

use super::executor::{CHECK_EVERY, REFERENCE_STRESS, force_floor};
use super::stop::StopReason;
use crate::error::Result;
use crate::params::Params;
use crate::step::{StepParams, StepPipeline};
use crate::world::{LateralDrive, PlatenDrive, World};
use serde::{Deserialize, Serialize};

/// Consolidation in progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Consolidation {
    /// Steps taken so far.
    pub steps: u64,
}

impl Consolidation {
    /// Starts consolidating `world` to `confining` \[Pa\] with the lateral boundary `lateral`.
    pub fn start(world: &mut World, confining: f64, lateral: LateralDrive) -> Self {
        world.control.platens = PlatenDrive::Servo { target: confining };
        world.control.lateral = lateral;
        Consolidation { steps: 0 }
    }

    /// Takes one step; returns why consolidation ended once it has.
    pub fn step(
        &mut self,
        world: &mut World,
        pipeline: &mut StepPipeline,
        sp: &StepParams,
        params: &Params,
        confining: f64,
    ) -> Result<Option<StopReason>> {
        let p = &params.protocol;
        pipeline.step(world, sp)?;
        self.steps += 1;
        if self.steps.is_multiple_of(CHECK_EVERY) {
            let floor_stress = confining.max(REFERENCE_STRESS);
            let floor = force_floor(world);
            let err_a = (world.axial_stress() - confining).abs() / floor_stress;
            let err_l = (world.lateral_stress() - confining).abs() / floor_stress;
            let ratio = world.unbalanced_ratio(floor);
            if err_a < p.consolidation_stress_tol
                && err_l < p.consolidation_stress_tol
                && ratio < p.consolidation_ratio
            {
                return Ok(Some(StopReason::Equilibrium { ratio }));
            }
        }
        Ok((self.steps >= p.max_stage_steps).then_some(StopReason::MaxSteps(p.max_stage_steps)))
    }

    /// The fraction of the step limit used.
    pub fn progress(&self, params: &Params) -> f64 {
        (self.steps as f64 / params.protocol.max_stage_steps as f64).min(1.0)
    }
}
