//! The one stage loop, as argmin's `Executor` is for solvers: a [`Stage`] takes its steps,
//! and every [`CHECK_EVERY`] of them the executor reports its progress, writes a ParaView
//! frame or a checkpoint when the observer asks for one, and stops on an interrupt after
//! writing a checkpoint, from which `resume` continues bit for bit.

use super::observer::{Observer, Saved, Task};
use crate::error::{Error, Result};
use crate::math;
use crate::step::StepPipeline;
use crate::world::World;
use serde::Serialize;

/// Steps between two checks: a stage's equilibrium test, the observer's progress and
/// checkpoints, and the interrupt.
pub const CHECK_EVERY: u64 = 100;

/// Stress scale \[Pa\] that floors the mean contact force in the unbalanced-force ratio, so that
/// a loose, force-free packing reads as balanced (SPEC §1 note).
pub const REFERENCE_STRESS: f64 = crate::units::KPA;

/// The force that floors the mean contact force of `world`'s unbalanced-force ratio
/// \[N\]: [`REFERENCE_STRESS`] on the section of a mean grain (a diameter of the slice in
/// 2D).
pub fn force_floor(world: &World) -> f64 {
    REFERENCE_STRESS * math::bond_section(world.discs.mean_grain_radius())
}

/// What a stage's step leads to.
#[derive(Debug)]
pub enum Flow<T> {
    /// Another step.
    Continue,
    /// The stage (and those after it in the same state) has ended with this result.
    Done(T),
}

/// Where a stage stands, for the progress report.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// What runs, as the progress bar names it (`"σ3 = 100 kPa"`).
    pub task: String,
    /// The stage (`"generation"`, `"shearing"`).
    pub stage: &'static str,
    /// Fraction of the stage done.
    pub fraction: f64,
}

/// A process of one world that [`run`] steps: genesis, a relaxation, a test. It holds every
/// bit its next step reads, so that its checkpoint continues it exactly.
pub trait Stage {
    /// What it gives when done.
    type Output;

    /// Takes one step (with what the stage does around it: servos, records, the end of an
    /// equilibrium and the next one's start).
    fn step(
        &mut self,
        pipeline: &mut StepPipeline,
        observer: &dyn Observer,
    ) -> Result<Flow<Self::Output>>;

    /// Steps taken: the executor checks on every [`CHECK_EVERY`]-th.
    fn steps(&self) -> u64;

    /// Where it stands.
    fn progress(&self) -> Progress;

    /// The axial strain, while the stage shears (frames and strain-driven checkpoints follow
    /// it); `None` before.
    fn strain(&self) -> Option<f64> {
        None
    }

    /// The world it steps.
    fn world(&self) -> &World;

    /// What a checkpoint of it holds.
    fn checkpoint(&self) -> impl Serialize;
}

/// Runs `stage` of `task` to its end under `observer`, on a pipeline of its own (a fresh one
/// continues a world exactly: it holds only scratch).
pub fn run<S: Stage>(stage: &mut S, task: Task, observer: &dyn Observer) -> Result<S::Output> {
    let mut pipeline = StepPipeline::new();
    loop {
        if let Flow::Done(output) = stage.step(&mut pipeline, observer)? {
            return Ok(output);
        }
        if stage.steps().is_multiple_of(CHECK_EVERY) {
            check(stage, task, observer)?;
        }
    }
}

/// Reports progress; writes a frame and a checkpoint when due; stops on an interrupt, after
/// a checkpoint.
fn check<S: Stage>(stage: &S, task: Task, observer: &dyn Observer) -> Result<()> {
    let p = stage.progress();
    observer.progress(&p.task, p.stage, p.fraction);
    let strain = stage.strain();
    if let (Task::Test(confining), Some(e)) = (task, strain)
        && observer.frame_due(confining, e)
    {
        observer.frame(confining, e, stage.world())?;
    }
    let strain = strain.unwrap_or(0.0);
    let interrupted = observer.interrupted();
    if interrupted || observer.checkpoint_due(task, strain) {
        let state = stage.checkpoint();
        let saved = Saved {
            state: &state,
            strain,
            finished: false,
        };
        observer.checkpoint(task, &saved)?;
    }
    if interrupted {
        return Err(Error::Interrupted {
            step: stage.world().clock.step,
        });
    }
    Ok(())
}
