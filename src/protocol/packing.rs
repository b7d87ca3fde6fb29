//! One specimen's packing: genesis for a generated specimen, relaxation in its box for an
//! imported particle list, each a stage that can be checkpointed and continued; and the
//! packed specimen it leaves, before bonding.

use super::executor::{self, CHECK_EVERY, Flow, Progress, Stage, force_floor};
use super::genesis::{self, Genesis, Packer};
use super::observer::{Observer, Task};
use super::settings::step_params;
use super::stop::StopReason;
use crate::error::Result;
use crate::params::Params;
use crate::specimen;
use crate::step::law::pairing;
use crate::step::{StepParams, StepPipeline};
use crate::store;
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The packed specimen before bonding, as genesis (or settling) left it.
#[derive(Debug, Serialize, Deserialize)]
pub struct Packing {
    /// The packed grains.
    pub(super) world: World,
    /// Genesis's report (none for an imported particle list).
    pub(super) genesis: Option<genesis::GenesisReport>,
    /// Steps of genesis or of the relaxation.
    pub(super) steps: u64,
    /// How its last equilibrium ended.
    pub(super) stop: StopReason,
    /// Read from a store rather than made in this process.
    #[serde(skip)]
    pub(super) stored: bool,
}

/// A specimen's packing between two steps: a genesis, or an imported packing's relaxation.
/// Its checkpoint holds the one the scene makes (genesis unless it imports its particles).
#[derive(Debug, Clone)]
pub enum SpecimenState {
    /// Genesis of a generated specimen.
    Genesis(Box<Genesis>),
    /// Relaxation of an imported particle list.
    Relaxation(Box<Relaxation>),
}

impl SpecimenState {
    /// The packing's start: genesis for a generated specimen, relaxation for an imported one.
    pub fn start(params: &Params) -> Result<SpecimenState> {
        let specimen::Specimen {
            mut world,
            target_radii,
        } = specimen::build(params)?;
        Ok(match params.specimen.particles {
            None => SpecimenState::Genesis(Box::new(Genesis::new(world, target_radii, params))),
            Some(_) => {
                let sp = relaxation_step_params(params, &world);
                pairing::set_friction(&mut world, &sp.kinds);
                let floor = force_floor(&world);
                SpecimenState::Relaxation(Box::new(Relaxation {
                    world,
                    floor,
                    steps: 0,
                }))
            }
        })
    }

    /// Reads the checkpoint of `params`'s packing at `path`, written for `scene`.
    pub fn read(path: &Path, scene: &str, params: &Params) -> Result<SpecimenState> {
        Ok(match params.specimen.particles {
            None => SpecimenState::Genesis(Box::new(store::read(path, scene)?)),
            Some(_) => SpecimenState::Relaxation(Box::new(store::read(path, scene)?)),
        })
    }

    /// Steps taken so far (a resumed packing continues from the most advanced checkpoint).
    pub fn steps(&self) -> u64 {
        match self {
            SpecimenState::Genesis(g) => g.steps(),
            SpecimenState::Relaxation(r) => r.steps,
        }
    }
}

/// Makes the packing of `params` from `start` (a checkpoint's), or from the beginning.
pub(super) fn pack(
    params: &Params,
    observer: &dyn Observer,
    start: Option<SpecimenState>,
) -> Result<Packing> {
    let start = match start {
        Some(s) => s,
        None => SpecimenState::start(params)?,
    };
    match start {
        SpecimenState::Genesis(state) => {
            let mut run = Packer::new(*state, params);
            let report = executor::run(&mut run, Task::Specimen, observer)?;
            Ok(Packing {
                world: run.state.into_world(),
                steps: report.steps,
                stop: report.stop,
                genesis: Some(report),
                stored: false,
            })
        }
        SpecimenState::Relaxation(state) => {
            let mut run = Relaxing {
                sp: relaxation_step_params(params, &state.world),
                state: *state,
                params,
            };
            let stop = executor::run(&mut run, Task::Specimen, observer)?;
            Ok(Packing {
                world: run.state.world,
                genesis: None,
                steps: run.state.steps,
                stop,
                stored: false,
            })
        }
    }
}

/// An imported particle list keeps its radii: it relaxes in its fixed box, with the grain
/// friction `specimen.relax_friction` (the contact's by default, so that a jammed packing
/// keeps its stress), until the unbalanced-force ratio is under the generation's tolerance.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Relaxation {
    world: World,
    /// The floor of the unbalanced-force ratio (from the radii).
    floor: f64,
    steps: u64,
}

/// The step settings of a relaxation: the plain law, as genesis's, at the relaxation friction.
fn relaxation_step_params(params: &Params, world: &World) -> StepParams {
    let mut sp = step_params(params, world.discs.mean_grain_radius());
    sp.law.rolling = None;
    sp.kinds.grain_friction = params.specimen.relax_friction;
    sp
}

/// A relaxation run under its parameters.
struct Relaxing<'a> {
    state: Relaxation,
    params: &'a Params,
    sp: StepParams,
}

impl Stage for Relaxing<'_> {
    type Output = StopReason;

    fn step(&mut self, pipeline: &mut StepPipeline, _: &dyn Observer) -> Result<Flow<StopReason>> {
        let s = &mut self.state;
        pipeline.step(&mut s.world, &self.sp)?;
        s.steps += 1;
        let (tol, max) = (
            self.params.generation.equilibrium_ratio,
            self.params.protocol.max_stage_steps,
        );
        if s.steps.is_multiple_of(CHECK_EVERY) {
            let ratio = s.world.unbalanced_ratio(s.floor);
            if ratio < tol {
                return Ok(Flow::Done(StopReason::Equilibrium { ratio }));
            }
        }
        Ok(match s.steps >= max {
            true => Flow::Done(StopReason::MaxSteps(max)),
            false => Flow::Continue,
        })
    }

    fn steps(&self) -> u64 {
        self.state.steps
    }

    fn progress(&self) -> Progress {
        let max = self.params.protocol.max_stage_steps;
        Progress {
            task: "specimen".into(),
            stage: "settling",
            fraction: (self.state.steps as f64 / max as f64).min(1.0),
        }
    }

    fn world(&self) -> &World {
        &self.state.world
    }

    fn checkpoint(&self) -> impl Serialize {
        &self.state
    }
}
